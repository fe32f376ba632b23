// The terms of the momentum assembly, each alone on one cell
// (source/continuum/momentum_terms.h, doc/theory/two_fluid.md), in 2D and
// 3D, on a Q1 cell stretched into a box (QGauss(2) integrates the linear
// fields below exactly there):
// - viscous stress: the matrix is symmetric, and the energy u^T K u of a
//   velocity field is int 2 mu S(u):S(u) + lambda (div u)^2: zero for a
//   rigid rotation (no stress without strain; fails if S lost its
//   transposed part), mu |cell| for the shear u = (y, 0, ...),
//   (2 mu dim + lambda dim^2) |cell| for the dilation u = x (zero for the
//   gas in 3D, whose lambda is -2/3 mu); each phase with its own
//   viscosities and no coupling between them;
// - convection: phi_v eps rho (u . grad phi_w) applied to f = x gives, in
//   every row, int phi_v eps rho u_x = eps rho u_x |cell| / 2^dim;
// - each node's lumped terms: at u = u^n only the gas-medium drag and
//   the particles' force f V remain, the drag couples the phases with
//   -beta both ways (it only exchanges momentum), the diagonals are
//   a + beta + K V;
// - the granular temperature models as the input selects them (the name
//   selected; only pde has a Theta of its own);
// - the medium's stress: none below the dilute limit (the freeboard);
//   with the algebraic model the closure's Theta, P_kin, mu and lambda,
//   Schaeffer's friction added at packing (below its cap); with the PDE
//   the nodal Theta (0 if negative) in Lun's closures with beta / eps_m;
//   with the constant model the given Theta.
// Tolerances: 1e-12 relative for the integrals (exact up to round-off),
// 1e-15 where a closure's value is reproduced, absolute bounds (printed)
// for quantities that are zero.

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q.h>

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/tria.h>

#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <flotsam/simulation/parameters.h>

#include "../../source/continuum/momentum_terms.h"
#include "../closures/closure_check.h"

#include <cmath>
#include <functional>
#include <iomanip>
#include <sstream>

using namespace dealii;
namespace continuum = flotsam::continuum;
namespace closures  = flotsam::closures;
using closure_check::check;
using closure_check::check_true;

namespace
{
  // |measured| <= 1e-12 scale; the value itself, round-off, is not printed
  // (it would differ between machines).
  void
  check_small(const std::string &what, const double measured, const double scale)
  {
    std::ostringstream bound;
    bound << std::scientific << std::setprecision(2) << 1e-12 * scale;
    check_true(what + " (|value| <= " + bound.str() + ")",
               std::abs(measured) <= 1e-12 * scale);
  }

  template <int dim>
  void
  test_cell()
  {
    std::cout << "-- " << dim << "D --" << std::endl;
    Triangulation<dim> tria;
    Point<dim>         lower, upper;
    for (unsigned int d = 0; d < dim; ++d)
      {
        lower[d] = 0.1 * d;
        upper[d] = lower[d] + 0.3 + 0.2 * d;
      }
    GridGenerator::hyper_rectangle(tria, lower, upper);
    const double       volume = tria.begin_active()->measure();
    const FE_Q<dim>    fe_scalar(1);
    const FESystem<dim> fe_velocity(FE_Q<dim>(1), 2 * dim);
    const MappingQ<dim> mapping(1);
    const QGauss<dim>   quad(2);
    FEValues<dim>       fv(mapping, fe_scalar, quad,
                     update_values | update_gradients | update_JxW_values);
    fv.reinit(tria.begin_active());
    const unsigned int        n_v = fe_velocity.n_dofs_per_cell();
    const unsigned int        n_s = fe_scalar.n_dofs_per_cell();
    std::vector<unsigned int> comp(n_v), vertex(n_v);
    for (unsigned int i = 0; i < n_v; ++i)
      {
        comp[i]   = fe_velocity.system_to_component_index(i).first;
        vertex[i] = fe_velocity.system_to_component_index(i).second;
      }
    const auto &vertices = [&](const unsigned int v) {
      return tria.begin_active()->vertex(v);
    };

    // Viscous stress, gas mu_g, lambda_g and medium mu_m, lambda_m.
    const double       mu_g = 1.8e-5, lambda_g = -2. / 3. * mu_g, mu_m = 0.7, lambda_m = 0.25;
    FullMatrix<double> K(n_v, n_v);
    for (unsigned int q = 0; q < quad.size(); ++q)
      continuum::internal::add_viscous_stress(K, fv, q, comp, vertex, mu_g, lambda_g, mu_m,
                                              lambda_m, fv.JxW(q));
    // The velocity field of one phase (the other at rest) at the dofs.
    const auto energy = [&](const bool gas,
                            const std::function<Tensor<1, dim>(const Point<dim> &)> &u) {
      Vector<double> x(n_v), Kx(n_v);
      for (unsigned int i = 0; i < n_v; ++i)
        if ((comp[i] < dim) == gas)
          x[i] = u(vertices(vertex[i]))[comp[i] % dim];
      K.vmult(Kx, x);
      return x * Kx;
    };
    for (const bool gas : {true, false})
      {
        const std::string phase = gas ? "gas" : "medium";
        const double      mu = gas ? mu_g : mu_m, lambda = gas ? lambda_g : lambda_m;
        check_small(phase + ": stress energy of a rigid rotation",
                    energy(gas, [](const Point<dim> &p) {
                      Tensor<1, dim> u;
                      u[0] = -p[1];
                      u[1] = p[0];
                      return u;
                    }),
                    mu * volume);
        check(phase + ": stress energy of the shear u = (y, 0) / mu |cell|",
              energy(gas,
                     [](const Point<dim> &p) {
                       Tensor<1, dim> u;
                       u[0] = p[1];
                       return u;
                     }) /
                (mu * volume),
              1., 1e-12);
        const double dilation =
          energy(gas, [](const Point<dim> &p) { return Tensor<1, dim>(p); });
        const double expected = (2. * mu * dim + lambda * dim * dim) * volume;
        // The gas's lambda = -2/3 mu (no bulk viscosity): in 3D a uniform
        // dilation has no viscous stress at all.
        if (std::abs(expected) <= 1e-12 * mu * volume)
          check_small(phase + ": stress energy of the dilation u = x (Stokes: none in 3D)",
                      dilation, mu * volume);
        else
          check(phase +
                  ": stress energy of the dilation u = x / ((2 mu dim + lambda dim^2) |cell|)",
                dilation / expected, 1., 1e-12);
      }
    // No coupling between the phases through the stress.
    double coupling = 0., largest = 0.;
    for (unsigned int i = 0; i < n_v; ++i)
      for (unsigned int j = 0; j < n_v; ++j)
        {
          largest = std::max(largest, std::abs(K(i, j)));
          if ((comp[i] < dim) != (comp[j] < dim))
            coupling = std::max(coupling, std::abs(K(i, j)));
        }
    check_small("largest gas-medium entry of the stress matrix", coupling, largest);
    double asymmetry = 0.;
    for (unsigned int i = 0; i < n_v; ++i)
      for (unsigned int j = 0; j < n_v; ++j)
        asymmetry = std::max(asymmetry, std::abs(K(i, j) - K(j, i)));
    check_small("largest |K_ij - K_ji| of the stress matrix", asymmetry, largest);

    // Convection of phase fraction 0.4, density 4200, velocity u.
    Tensor<1, dim> u;
    for (unsigned int d = 0; d < dim; ++d)
      u[d] = 0.3 - 0.2 * d;
    FullMatrix<double> C(n_s, n_s);
    for (unsigned int q = 0; q < quad.size(); ++q)
      continuum::internal::add_convection(C, fv, q, 0.4, 4200., u, fv.JxW(q));
    Vector<double> f(n_s), Cf(n_s);
    for (unsigned int v = 0; v < n_s; ++v)
      f[v] = vertices(v)[0];
    C.vmult(Cf, f);
    const double row = 0.4 * 4200. * u[0] * volume / n_s;
    double       worst = 0.;
    for (unsigned int v = 0; v < n_s; ++v)
      worst = std::max(worst, std::abs(Cf[v] / row - 1.));
    check_small("convection of f = x: largest |row / (eps rho u_x |cell| / 2^dim) - 1|", worst,
                1.);

    // The lumped terms of a node: rows 0 (gas) and 1 (medium) of one
    // velocity component.
    {
      const continuum::internal::LumpedNode node{2e-6, 3., 50., 400.};
      const double K_g = 1e3, K_m = 2e3, f_g = -5., f_m = 7., u_old_g = 0.2, u_old_m = -0.1;
      FullMatrix<double> M(2, 2);
      Vector<double>     b(2);
      continuum::internal::add_lumped_node_terms(M, b, 0, 1, true, node, K_g, u_old_g, f_g);
      continuum::internal::add_lumped_node_terms(M, b, 1, 0, false, node, K_m, u_old_m, f_m);
      // At u = u^n the inertia and the particles' implicit part vanish:
      // what is left is the drag between the phases and the particles'
      // force f V.
      const double drag_on_gas = -node.drag * (u_old_g - u_old_m);
      check("gas row at u = u^n: b - M u = f_g V - beta (u_g - u_m) [N]",
            b[0] - (M(0, 0) * u_old_g + M(0, 1) * u_old_m), f_g * node.volume + drag_on_gas,
            1e-12);
      check("medium row at u = u^n: b - M u = f_m V + beta (u_g - u_m) [N]",
            b[1] - (M(1, 0) * u_old_g + M(1, 1) * u_old_m), f_m * node.volume - drag_on_gas,
            1e-12);
      // The drag only exchanges momentum: -beta both ways, so that the
      // rows' drag forces sum to zero for any u_g, u_m.
      check_small("gas-medium drag: |M_gm + beta| + |M_mg + beta|",
                  std::abs(M(0, 1) + node.drag) + std::abs(M(1, 0) + node.drag), node.drag);
      check("gas diagonal: a_g + beta + K_g V", M(0, 0),
            node.inertia_gas + node.drag + K_g * node.volume, 1e-12);
      check("medium diagonal: a_m + beta + K_m V", M(1, 1),
            node.inertia_medium + node.drag + K_m * node.volume, 1e-12);
    }

    // The medium's stress at a point, for each granular temperature model
    // as the input selects it; otherwise the defaults of the input
    // (magnetite of 0.2 mm packed at 0.6, 30 deg).
    Tensor<2, dim> grad_u;
    grad_u[0][1] = 2.;
    grad_u[1][0] = 0.5;
    const double beta = 1e4;
    for (const std::string name : {"algebraic", "pde", "constant"})
      {
        continuum::TwoFluidParameters prm;
        {
          ParameterHandler handler;
          flotsam::Parameters::declare_parameters(handler);
          handler.enter_subsection("medium");
          handler.set("granular temperature model", name);
          handler.set("constant granular temperature", "3e-4");
          handler.leave_subsection();
          flotsam::Parameters all;
          all.parse_parameters(handler);
          prm = all.fluid;
        }
        check_true(name + ": the input selects the model of that name",
                   prm.granular_temperature->name() == name);
        check_true(name + ": Theta is a state of its own equation only for pde",
                   prm.granular_temperature->transported() == (name == "pde"));
        const auto freeboard = continuum::internal::medium_stress<dim>(
          prm, 5e-5, prm.dilute_limit, 0., 1e-3, beta, grad_u);
        check_true(name + ": no medium stress in the freeboard (eps_m = 5e-5)",
                   freeboard.theta == 0. && freeboard.p_kin == 0. && freeboard.mu == 0. &&
                     freeboard.lambda == 0.);
        // Looser than packed: kinetic stress, no friction.
        const auto loose = continuum::internal::medium_stress<dim>(prm, 0.45, 0.45, 0.05,
                                                                   -1e-6, beta, grad_u);
        if (name == "pde")
          {
            check_true("pde: a negative nodal Theta gives Theta = 0 and P_kin = 0",
                       loose.theta == 0. && loose.p_kin == 0.);
            const auto   s  = continuum::internal::medium_stress<dim>(prm, 0.45, 0.45, 0.05,
                                                                   2e-5, beta, grad_u);
            const double g0 = closures::radial_distribution_function(0.45, prm.medium);
            const auto   c =
              closures::lun_transport_coefficients(0.45, 2e-5, g0, beta / 0.45, prm.medium);
            check("pde: Theta is the nodal value [m^2/s^2]", s.theta, 2e-5, 1e-15);
            check("pde: P_kin as Lun's [Pa]", s.p_kin,
                  closures::lun_granular_pressure(0.45, 2e-5, g0, prm.medium), 1e-15);
            check("pde: mu as Lun's with beta / eps_m [Pa s]", s.mu, c.mu, 1e-15);
            check("pde: lambda as Lun's [Pa s]", s.lambda, c.lambda, 1e-15);
          }
        if (name == "constant")
          check("constant: Theta [m^2/s^2]", loose.theta, 3e-4, 1e-15);
        if (name == "algebraic")
          {
            const double g0 = closures::radial_distribution_function(0.45, prm.medium);
            const auto   a =
              closures::algebraic_granular_temperature<dim>(0.45, g0, grad_u, prm.medium);
            check("algebraic: Theta as the closure's [m^2/s^2]", loose.theta, a.theta, 1e-15);
            check("algebraic: P_kin as the closure's [Pa]", loose.p_kin, a.p_kin, 1e-15);
            check("algebraic: mu as the closure's (no friction below packing) [Pa s]",
                  loose.mu, a.mu, 1e-15);
            check("algebraic: lambda as the closure's [Pa s]", loose.lambda, a.lambda, 1e-15);
            // Just past packing (eps_g = 0.3995 < eps_g* = 0.4) Schaeffer's
            // friction adds, below its cap.
            const double em = 0.5705, ep = 0.03;
            const auto   packed =
              continuum::internal::medium_stress<dim>(prm, em, em, ep, 0., beta, grad_u);
            const double g0p = closures::radial_distribution_function(em, prm.medium);
            const auto   ap =
              closures::algebraic_granular_temperature<dim>(em, g0p, grad_u, prm.medium);
            const double friction = closures::schaeffer_frictional_viscosity(
              closures::frictional_pressure(1. - em - ep, prm.packed_void_fraction()),
              closures::deviatoric_strain_rate_invariant<dim>(grad_u), prm.friction_angle);
            check_true("algebraic: friction just past packing is > 0 and below the 100 Pa s cap",
                       friction > 0. && friction < 99.);
            check("algebraic: mu just past packing = closure + friction [Pa s]", packed.mu,
                  ap.mu + friction, 1e-15);
          }
      }
  }
} // namespace

int
main()
{
  test_cell<2>();
  test_cell<3>();
  std::cout << (closure_check::n_failed == 0 ? "all checks passed" : "CHECKS FAILED")
            << std::endl;
  return closure_check::n_failed == 0 ? 0 : 1;
}

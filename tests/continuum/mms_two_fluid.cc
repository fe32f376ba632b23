// Two-fluid manufactured solution with a prescribed variable medium
// fraction (doc/verification.md): eps_m = 0.3 + 0.1 sin(pi x) sin(pi y) held
// fixed, gas and medium velocities that differ (so the Gidaspow drag
// couples them), a pressure, the Lun stress and kinetic pressure at a
// constant granular temperature, in the unit square with both velocities
// imposed on the whole boundary. The parameters make drag, viscous stress
// and pressure forces of one order and keep the flow viscous (cell
// Reynolds numbers below 0.01, so the first-order upwinding of the
// convection stays below the Q1 error).
// Expected L2 orders: 2 for both velocities; 1.5 for the pressure, as in
// mms_gas.cc, and here also because the kinetic pressure P_m enters as the
// gradient of its lumped nodal projection, which is one-sided at the
// boundary nodes (with P_m made negligible, Theta = 1e-6, the pressure
// order measured 1.9-2.0). In a drag-dominated medium (d_m = 1 m, beta_gm
// 34 instead of 3.8 kg/(m^3 s)) u_m converged at 1.7-1.8: the medium
// velocity then follows the local, lumped balance with grad p_h.

#include "manufactured_tools.h"

namespace
{
  using dealii::Point;
  using dealii::Tensor;

  struct TwoFluidField : test::ExactFields<2>
  {
    static constexpr double U = 0.01, P = 0.05; // [m/s], [Pa]
    double
    medium_fraction(const Point<2> &x) const override
    {
      return 0.3 + 0.1 * std::sin(M_PI * x[0]) * std::sin(M_PI * x[1]);
    }
    Tensor<1, 2>
    velocity(const unsigned int phase, const Point<2> &x) const override
    {
      const double sx = std::sin(M_PI * x[0]), cx = std::cos(M_PI * x[0]);
      const double sy = std::sin(M_PI * x[1]), cy = std::cos(M_PI * x[1]);
      Tensor<1, 2> u;
      if (phase == 0)
        {
          u[0] = U * sx * cy;
          u[1] = -U * cx * sy;
        }
      else
        {
          u[0] = 0.5 * U * cx * sy;
          u[1] = 0.5 * U * sx * cy;
        }
      return u;
    }
    double
    pressure(const Point<2> &x) const override
    {
      return P * std::cos(M_PI * x[0]) * std::sin(M_PI * x[1]); // 0 at the outlet
    }
  };
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const auto parameters = [](const unsigned int n) {
    return test::unit_square_parameters(n, R"(
      subsection medium
        set diameter                      = 3
        set density                       = 2
        set granular temperature model    = constant
        set constant granular temperature = 0.01
      end
    )");
  };
  const auto field = std::make_shared<TwoFluidField>();
  {
    // The balance of the exact solution, so the output shows what is tested.
    dealii::ParameterHandler handler;
    flotsam::Parameters::declare_parameters(handler);
    handler.parse_input_from_string(parameters(8));
    flotsam::Parameters prm;
    prm.parse_parameters(handler);
    const test::ManufacturedSources<2> s(*field, prm.fluid, prm.control.gravity<2>());
    const Point<2> x(0.3, 0.6);
    const double   em = field->medium_fraction(x);
    const double   g0 = flotsam::closures::radial_distribution_function(em, prm.fluid.medium);
    const auto     c  = flotsam::closures::lun_transport_coefficients(
      em, s.granular_temperature(), g0, s.beta(x) / em, prm.fluid.medium);
    test::out() << "at (0.3, 0.6): beta_gm " << std::setprecision(3) << s.beta(x)
                << " kg/(m^3 s), mu_m " << c.mu << " Pa s, P_m " << s.medium_pressure(x)
                << " Pa, |f_g| " << s.momentum(0, x).norm() << ", |f_m| "
                << s.momentum(1, x).norm() << " N/m^3, S " << s.volume(x) << " 1/s"
                << std::endl;
  }
  test::convergence_study<2>(parameters, field, {8, 16, 32},
                             /*dt [s]=*/0.01, /*max_time [s]=*/5., {2., 2., 1.5},
                             {true, true, true});
  return test::exit_code();
}

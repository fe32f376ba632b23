// Manufactured solutions for the continuum (doc/verification.md, MMS rungs):
// exact fields, the sources that make them a steady solution of the
// continuous equations the solver discretises, and a convergence study.
// Not a test itself (no .output next to it).
//
// The sources are the residuals of doc/theory/model.md (M2)-(M6), in the form
// the solver implements them (doc/theory/two_fluid.md), at the exact fields:
//   eps_k rho_k (u_k . grad) u_k - div tau_k + beta (u_k - u_l)
//     + eps_k grad p [+ grad P_m] - eps_k rho_k g = f_k,
//   div(eps_g u_g + eps_m u_m) = S,
// with the closures of the solver (the same functions) evaluated at the
// exact state. Derivatives are central differences of the exact fields;
// their error (~1e-7 relative) is far below the discretisation errors
// measured.
#ifndef flotsam_tests_continuum_manufactured_tools_h
#define flotsam_tests_continuum_manufactured_tools_h

#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/numerics/vector_tools.h>

#include <flotsam/closures/drag.h>
#include <flotsam/closures/kinetic_theory.h>

#include "continuum_test_tools.h"

#include <vector>

namespace test
{
  using dealii::Point;
  using dealii::Tensor;

  template <int dim>
  struct ExactFields
  {
    virtual ~ExactFields() = default;
    virtual double
    medium_fraction(const Point<dim> &x) const = 0;
    // phase 0: gas, 1: medium [m/s]
    virtual Tensor<1, dim>
    velocity(unsigned int phase, const Point<dim> &x) const = 0;
    virtual double
    pressure(const Point<dim> &x) const = 0;
  };

  template <int dim>
  class ManufacturedSources
  {
  public:
    ManufacturedSources(const ExactFields<dim>                        &exact,
                        const flotsam::continuum::TwoFluidParameters &f,
                        const Tensor<1, dim>                          &gravity)
      : exact(exact)
      , f(f)
      , gravity(gravity)
      , theta(constant_theta(f))
    {}

    // Theta of the constant model [m^2/s^2].
    double
    granular_temperature() const
    {
      return theta;
    }

    // The manufactured sources need Theta known everywhere.
    static double
    constant_theta(const flotsam::continuum::TwoFluidParameters &f)
    {
      const auto *model = dynamic_cast<const flotsam::continuum::ConstantGranularTemperature *>(
        f.granular_temperature.get());
      AssertThrow(model != nullptr,
                  dealii::ExcMessage("the manufactured sources use the constant "
                                     "granular temperature"));
      return model->theta;
    }

    Tensor<1, dim>
    momentum(const unsigned int phase, const Point<dim> &x) const
    {
      const double em    = exact.medium_fraction(x);
      const double e_eff = std::max(em, f.dilute_limit);
      const double e_k   = phase == 0 ? 1. - em : e_eff;
      const double rho_k = phase == 0 ? f.gas.density : f.medium.density;
      const auto   u_k   = exact.velocity(phase, x);
      const auto   u_l   = exact.velocity(1 - phase, x);
      Tensor<1, dim> r = e_k * rho_k * (gradient(phase, x) * u_k) -
                         stress_divergence(phase, x) + beta(x) * (u_k - u_l) +
                         e_k * (pressure_gradient(x) - rho_k * gravity);
      if (phase == 1)
        r += central_gradient([this](const Point<dim> &y) { return medium_pressure(y); },
                              x);
      return r;
    }

    double
    volume(const Point<dim> &x) const
    {
      double div = 0.;
      for (unsigned int b = 0; b < dim; ++b)
        {
          const Tensor<1, dim> d = step(b);
          div += (mixture_flux(x + d)[b] - mixture_flux(x - d)[b]) / (2. * d[b]);
        }
      return div;
    }

    // The solver's closures at the exact state.
    double
    beta(const Point<dim> &x) const
    {
      const double em = exact.medium_fraction(x);
      return flotsam::closures::gidaspow_beta(
        1. - em, std::max(em, f.dilute_limit),
        (exact.velocity(0, x) - exact.velocity(1, x)).norm(), f.medium.diameter, f.gas,
        f.drag_switch);
    }

    double
    medium_pressure(const Point<dim> &x) const
    {
      const double em = exact.medium_fraction(x);
      const double p_star =
        flotsam::closures::frictional_pressure(1. - em, f.packed_void_fraction());
      if (em < kinetic_theory_dilute_limit)
        return p_star;
      const double g0 = flotsam::closures::radial_distribution_function(em, f.medium);
      return p_star + flotsam::closures::lun_granular_pressure(
                        em, theta, g0, f.medium);
    }

    Tensor<2, dim>
    stress(const unsigned int phase, const Point<dim> &x) const
    {
      const Tensor<2, dim> G  = gradient(phase, x);
      const double         em = exact.medium_fraction(x);
      double mu = 0., lambda = 0.;
      if (phase == 0)
        {
          mu     = (1. - em) * f.gas.viscosity;
          lambda = -2. / 3. * mu;
        }
      else if (em >= kinetic_theory_dilute_limit)
        {
          const double g0 = flotsam::closures::radial_distribution_function(em, f.medium);
          const auto   c  = flotsam::closures::lun_transport_coefficients(
            em, theta, g0, beta(x) / std::max(em, f.dilute_limit),
            f.medium);
          mu = c.mu + flotsam::closures::schaeffer_frictional_viscosity(
                        flotsam::closures::frictional_pressure(1. - em,
                                                               f.packed_void_fraction()),
                        flotsam::closures::deviatoric_strain_rate_invariant<dim>(G),
                        f.friction_angle);
          lambda = c.lambda;
        }
      return mu * (G + dealii::transpose(G)) +
             lambda * dealii::trace(G) * dealii::unit_symmetric_tensor<dim>();
    }

  private:
    // The solver's: no medium stress below this fraction.
    static constexpr double kinetic_theory_dilute_limit = 1e-4;

    Tensor<1, dim>
    step(const unsigned int b, const double h = 1e-4) const
    {
      Tensor<1, dim> d;
      d[b] = h;
      return d;
    }

    template <typename F>
    Tensor<1, dim>
    central_gradient(const F &g, const Point<dim> &x) const
    {
      Tensor<1, dim> r;
      for (unsigned int b = 0; b < dim; ++b)
        {
          const Tensor<1, dim> d = step(b);
          r[b] = (g(x + d) - g(x - d)) / (2. * d[b]);
        }
      return r;
    }

    Tensor<1, dim>
    pressure_gradient(const Point<dim> &x) const
    {
      return central_gradient([this](const Point<dim> &y) { return exact.pressure(y); },
                              x);
    }

    // G_ab = d u_a / d x_b
    Tensor<2, dim>
    gradient(const unsigned int phase, const Point<dim> &x) const
    {
      Tensor<2, dim> G;
      for (unsigned int b = 0; b < dim; ++b)
        {
          const Tensor<1, dim> d = step(b, 1e-5);
          const auto       du = exact.velocity(phase, x + d) - exact.velocity(phase, x - d);
          for (unsigned int a = 0; a < dim; ++a)
            G[a][b] = du[a] / (2. * d[b]);
        }
      return G;
    }

    Tensor<1, dim>
    stress_divergence(const unsigned int phase, const Point<dim> &x) const
    {
      Tensor<1, dim> r;
      for (unsigned int b = 0; b < dim; ++b)
        {
          const Tensor<1, dim> d  = step(b);
          const Tensor<2, dim> dt = stress(phase, x + d) - stress(phase, x - d);
          for (unsigned int a = 0; a < dim; ++a)
            r[a] += dt[a][b] / (2. * d[b]);
        }
      return r;
    }

    Tensor<1, dim>
    mixture_flux(const Point<dim> &x) const
    {
      const double em = exact.medium_fraction(x);
      return (1. - em) * exact.velocity(0, x) + em * exact.velocity(1, x);
    }

    const ExactFields<dim>                        &exact;
    const flotsam::continuum::TwoFluidParameters  f;
    const Tensor<1, dim>                           gravity;
    const double                                   theta; // [m^2/s^2]
  };

  // One outer iteration per step: a fixed point of the time stepping is the
  // discrete steady state whether or not each step converges.
  inline const std::string steady_state_stepping = R"(
    subsection continuum
      set maximum nonlinear iterations = 1
      set velocity tolerance           = 1e6
    end
  )";

  // The unit square on n x n cells without gravity and a viscous gas
  // (1 kg/m^3, 1 Pa s), stepped to its steady state, with the given
  // medium section.
  inline std::string
  unit_square_parameters(const unsigned int n, const std::string &medium)
  {
    return R"(
      subsection simulation
        set dimension = 2
        set gravity   = 0
      end
      subsection geometry
        set width  = 1
        set height = 1
        set cells  = )" +
           std::to_string(n) + ", " + std::to_string(n) + R"(
      end
      subsection gas
        set density   = 1
        set viscosity = 1
      end
    )" + medium + steady_state_stepping;
  }

  // A Function<dim> of n components from a callable filling them.
  template <int dim>
  class FunctionOf : public dealii::Function<dim>
  {
  public:
    using Fill = std::function<void(const Point<dim> &, dealii::Vector<double> &)>;
    FunctionOf(const unsigned int n, Fill fill)
      : dealii::Function<dim>(n)
      , fill(std::move(fill))
    {}
    void
    vector_value(const Point<dim> &x, dealii::Vector<double> &v) const override
    {
      fill(x, v);
    }
    double
    value(const Point<dim> &x, const unsigned int c) const override
    {
      dealii::Vector<double> v(this->n_components);
      fill(x, v);
      return v(c);
    }

  private:
    Fill fill;
  };

  template <int dim>
  std::shared_ptr<const flotsam::continuum::ManufacturedSolution<dim>>
  make_manufactured_solution(std::shared_ptr<const ExactFields<dim>> exact,
                             const flotsam::Parameters              &prm)
  {
    auto sources = std::make_shared<ManufacturedSources<dim>>(
      *exact, prm.fluid, prm.control.template gravity<dim>());
    constexpr unsigned int n = 2 * dim;
    auto m = std::make_shared<flotsam::continuum::ManufacturedSolution<dim>>();
    m->velocity = std::make_shared<FunctionOf<dim>>(n, [exact](const Point<dim> &x, auto &v) {
      for (unsigned int phase = 0; phase < 2; ++phase)
        for (unsigned int a = 0; a < dim; ++a)
          v(phase * dim + a) = exact->velocity(phase, x)[a];
    });
    m->pressure = std::make_shared<FunctionOf<dim>>(
      1, [exact](const Point<dim> &x, auto &v) { v(0) = exact->pressure(x); });
    m->medium_fraction = std::make_shared<FunctionOf<dim>>(
      1, [exact](const Point<dim> &x, auto &v) { v(0) = exact->medium_fraction(x); });
    m->momentum_source =
      std::make_shared<FunctionOf<dim>>(n, [exact, sources](const Point<dim> &x, auto &v) {
        for (unsigned int phase = 0; phase < 2; ++phase)
          {
            const auto r = sources->momentum(phase, x);
            for (unsigned int a = 0; a < dim; ++a)
              v(phase * dim + a) = r[a];
          }
      });
    m->volume_source = std::make_shared<FunctionOf<dim>>(
      1, [exact, sources](const Point<dim> &x, auto &v) { v(0) = sources->volume(x); });
    return m;
  }

  // Relative L2 errors of the discrete steady state (absolute where the
  // exact field is zero); the pressure also
  // away from the boundary (cells whose centre is 1/8 of the width or more
  // from it).
  struct Errors
  {
    double gas_velocity, medium_velocity, pressure, interior_pressure;
  };

  template <int dim>
  Errors
  relative_errors(const ContinuumBed<dim>                                       &bed,
                  const flotsam::continuum::ManufacturedSolution<dim> &exact)
  {
    using namespace dealii;
    const auto &solver = *bed.solver;
    const QGauss<dim> quad(3);
    const double margin = bed.prm.geometry.width / 8.;
    auto error = [&](const auto &dof, const auto &vector, const Function<dim> &f,
                     const Function<dim> *weight, const bool interior = false) {
      auto zero = vector;
      zero      = 0.;
      double norms[2];
      for (unsigned int k = 0; k < 2; ++k)
        {
          dealii::Vector<double> cellwise(bed.tria.n_active_cells());
          VectorTools::integrate_difference(bed.mapping, dof, k == 0 ? vector : zero, f,
                                            cellwise, quad, VectorTools::L2_norm, weight);
          if (interior)
            for (const auto &cell : bed.tria.active_cell_iterators())
              if (cell->is_locally_owned())
                for (unsigned int a = 0; a < dim; ++a)
                  if (std::min(cell->center()[a],
                               bed.prm.geometry.template extent<dim>(a) -
                                 cell->center()[a]) < margin)
                    cellwise(cell->active_cell_index()) = 0.;
          norms[k] = VectorTools::compute_global_error(bed.tria, cellwise,
                                                       VectorTools::L2_norm);
        }
      return norms[1] > 0. ? norms[0] / norms[1] : norms[0];
    };
    constexpr unsigned int n = 2 * dim;
    const ComponentSelectFunction<dim> gas({0, dim}, n), medium({dim, n}, n);
    return {error(solver.velocity_dof_handler(), solver.velocities(), *exact.velocity, &gas),
            error(solver.velocity_dof_handler(), solver.velocities(), *exact.velocity,
                  &medium),
            error(solver.scalar_dof_handler(), solver.pressure(), *exact.pressure, nullptr),
            error(solver.scalar_dof_handler(), solver.pressure(), *exact.pressure, nullptr,
                  true)};
  }

  // Fixed steps until the velocity changes by less than tolerance max|u|
  // in a step; fails when that takes longer than max_time.
  template <int dim>
  void
  run_to_steady_state(ContinuumBed<dim> &bed,
                      const double       dt,
                      const double       tolerance,
                      const double       max_time)
  {
    using namespace dealii;
    const auto &owned = bed.solver->velocity_dof_handler().locally_owned_dofs();
    while (true)
      {
        const auto previous = bed.solver->velocities();
        const auto report   = bed.solver->advance(dt);
        AssertThrow(report.accepted, ExcMessage(report.failure));
        bed.time += dt;
        ++bed.n_steps;
        const auto &u      = bed.solver->velocities();
        double      change = 0., size = 0.;
        for (const auto i : owned)
          {
            change = std::max(change, std::abs(u(i) - previous(i)));
            size   = std::max(size, std::abs(u(i)));
          }
        change = Utilities::MPI::max(change, MPI_COMM_WORLD);
        size   = Utilities::MPI::max(size, MPI_COMM_WORLD);
        if (change <= tolerance * size)
          return;
        AssertThrow(bed.time < max_time,
                    ExcMessage("no steady state by t = " + std::to_string(max_time) +
                               " s (change per step " + std::to_string(change / size) +
                               " of max |u|)"));
      }
  }

  // Errors on meshes of n, 2n, 4n, ... cells per side and the observed
  // orders; each order must lie within 0.2 of the design order given.
  template <int dim>
  void
  convergence_study(const std::function<std::string(unsigned int)>  &parameters,
                    std::shared_ptr<const ExactFields<dim>>          exact,
                    const std::vector<unsigned int>                 &cells,
                    const double                                     dt,
                    const double                                     max_time,
                    const std::array<double, 3>                     &design_order,
                    const std::array<bool, 3>                       &checked)
  {
    const char *names[3] = {"u_g", "u_m", "p"};
    std::vector<Errors> errors;
    out() << "cells per side | L2 error (relative) of u_g, u_m, p, p in the interior"
          << std::endl;
    for (const unsigned int n : cells)
      {
        std::shared_ptr<const flotsam::continuum::ManufacturedSolution<dim>> m;
        ContinuumBed<dim> bed(parameters(n), [&](const flotsam::Parameters &prm) {
          m = make_manufactured_solution<dim>(exact, prm);
          return m;
        });
        run_to_steady_state(bed, dt, 1e-7, max_time);
        errors.push_back(relative_errors(bed, *m));
        out() << std::setw(4) << n << std::scientific << std::setprecision(3) << "  "
              << errors.back().gas_velocity << "  " << errors.back().medium_velocity
              << "  " << errors.back().pressure << "  " << errors.back().interior_pressure
              << std::defaultfloat << std::endl;
      }
    for (unsigned int k = 0; k < 3; ++k)
      if (checked[k])
        for (unsigned int i = 1; i < errors.size(); ++i)
          {
            const double e0[3] = {errors[i - 1].gas_velocity,
                                  errors[i - 1].medium_velocity, errors[i - 1].pressure};
            const double e1[3] = {errors[i].gas_velocity, errors[i].medium_velocity,
                                  errors[i].pressure};
            const double order =
              std::log(e0[k] / e1[k]) / std::log(double(cells[i]) / cells[i - 1]);
            check_within(std::string("observed L2 order of ") + names[k] + ", " +
                           std::to_string(cells[i - 1]) + " -> " +
                           std::to_string(cells[i]) + " cells",
                         order, design_order[k], 0.2);
          }
  }
} // namespace test

#endif

// The eps_m transport alone (doc/theory/two_fluid.md), a guard for changes
// of the time step and the iteration: a square box of 0.1 m with the
// divergence-free cellular flow of stream function
//   psi = A sin(pi x / W) sin(pi y / H),  u = (dpsi/dy, -dpsi/dx),
// 0.1 m/s at most and with no flow through the walls, carries a profile of
// eps_m over 0.25 s, at a CFL number of 0.5 on 16, 32 and 64 cells across.
// The exact eps_m is the initial one at the foot of the characteristic,
// found by integrating the flow backwards (RK4, 400 steps).
//   - A Gaussian (peak 0.3, sigma 12 mm): the implicit upwind scheme is
//     first order in h and dt together, so the L1 error must fall with an
//     observed order of at least 0.8 between the two finer meshes (16
//     cells put only 4 across the Gaussian's 2 sigma: there the order is
//     printed, not checked).
//   - A disc of eps_m = 0.3 (radius 15 mm): a first-order scheme converges
//     like h^(1/2) in L1 for a discontinuity; the observed order must be at
//     least 0.4. The scheme is bounded: eps_m stays in [0, 0.3] without
//     the clipping step ever acting, and the medium mass is conserved to
//     1e-12.
// Both profiles stay below the packed fraction, so the compaction is idle.

#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/numerics/vector_tools.h>

#include "continuum_test_tools.h"

namespace
{
  using namespace dealii;

  constexpr double box = 0.1, u_max = 0.1, duration = 0.25;
  const double     amplitude = u_max * box / M_PI;

  Tensor<1, 2>
  cellular_flow(const Point<2> &x)
  {
    const double k = M_PI / box;
    return Tensor<1, 2>({amplitude * k * std::sin(k * x[0]) * std::cos(k * x[1]),
                         -amplitude * k * std::cos(k * x[0]) * std::sin(k * x[1])});
  }

  class CellularFlow : public Function<2>
  {
  public:
    CellularFlow()
      : Function<2>(2)
    {}
    void
    vector_value(const Point<2> &x, Vector<double> &values) const override
    {
      const auto u = cellular_flow(x);
      values(0)    = u[0];
      values(1)    = u[1];
    }
  };

  // eps_m carried by the flow: the profile at the foot of the
  // characteristic through x, duration seconds back.
  class Carried : public Function<2>
  {
  public:
    explicit Carried(std::function<double(const Point<2> &)> profile, const double t)
      : profile(std::move(profile))
      , t(t)
    {}
    double
    value(const Point<2> &x, const unsigned int = 0) const override
    {
      Point<2>           y       = x;
      const unsigned int n_steps = 400;
      const double       h       = -t / n_steps;
      for (unsigned int n = 0; n < n_steps; ++n)
        {
          const auto k1 = cellular_flow(y);
          const auto k2 = cellular_flow(y + 0.5 * h * k1);
          const auto k3 = cellular_flow(y + 0.5 * h * k2);
          const auto k4 = cellular_flow(y + h * k3);
          y += h / 6. * (k1 + 2. * k2 + 2. * k3 + k4);
        }
      return profile(y);
    }

  private:
    std::function<double(const Point<2> &)> profile;
    double                                  t;
  };

  struct Result
  {
    double l1_error, mass_change, eps_min, eps_max, clipped;
  };

  double
  integral(const test::ContinuumBed<2> &bed, const Function<2> &f, const bool difference)
  {
    const auto    &solver = *bed.solver;
    Vector<double> cellwise(bed.tria.n_active_cells());
    Functions::ZeroFunction<2> zero;
    VectorTools::integrate_difference(bed.mapping, solver.scalar_dof_handler(),
                                      solver.medium_fraction(),
                                      difference ? f : zero, cellwise, QGauss<2>(4),
                                      VectorTools::L1_norm);
    return VectorTools::compute_global_error(bed.tria, cellwise, VectorTools::L1_norm);
  }

  Result
  transport(const std::function<double(const Point<2> &)> &profile,
            const unsigned int                              cells)
  {
    test::ContinuumBed<2> bed(R"(
      subsection geometry
        set width  = 0.1
        set height = 0.1
        set cells  = )" + std::to_string(cells) + ", " + std::to_string(cells) + R"(
      end
      subsection medium
        set initial bed height = 0.05
      end
    )");
    const double       dt      = 0.5 * (box / cells) / u_max;
    const unsigned int n_steps = static_cast<unsigned int>(std::lround(duration / dt));
    const ScalarFunctionFromFunctionObject<2> initial(profile);
    bed.solver->transport_through_velocity_field(initial, CellularFlow(), dt, 0);
    const double mass_before = integral(bed, initial, false);
    Result       r;
    r.clipped =
      bed.solver->transport_through_velocity_field(initial, CellularFlow(), dt, n_steps);
    r.mass_change = integral(bed, initial, false) / mass_before - 1.;
    r.l1_error    = integral(bed, Carried(profile, n_steps * dt), true) / mass_before;
    const auto &eps = bed.solver->medium_fraction();
    r.eps_min       = eps.min();
    r.eps_max       = eps.max();
    return r;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const Point<2> start(0.5 * box, 0.25 * box);
  const auto     gaussian = [&](const Point<2> &x) {
    return 0.3 * std::exp(-(x - start).norm_square() / (2. * 0.012 * 0.012));
  };
  const auto disc = [&](const Point<2> &x) {
    return (x - start).norm() < 0.015 ? 0.3 : 0.;
  };

  for (const auto &[name, profile, order] :
       std::vector<std::tuple<std::string, std::function<double(const Point<2> &)>,
                              double>>{{"Gaussian", gaussian, 0.8}, {"disc", disc, 0.4}})
    {
      double previous = 0.;
      for (const unsigned int cells : {16u, 32u, 64u})
        {
          const Result r = transport(profile, cells);
          const std::string at = name + ", " + std::to_string(cells) + " cells";
          test::out() << at << ": relative L1 error " << std::setprecision(3)
                      << r.l1_error << std::endl;
          if (cells == 32)
            test::out() << at << ": observed order of the L1 error (pre-asymptotic) "
                        << std::log2(previous / r.l1_error) << std::endl;
          if (cells == 64)
            test::check_above(at + ": observed order of the L1 error",
                              std::log2(previous / r.l1_error), order, 3);
          previous = r.l1_error;
          test::check_below(at + ": |relative change of the medium mass|",
                            std::abs(r.mass_change), 1e-12);
          test::check_below(at + ": -min eps_m", -r.eps_min, 0.);
          test::check_below(at + ": max eps_m - 0.3", r.eps_max - 0.3, 1e-12);
          test::check_below(at + ": largest clipped mass fraction", r.clipped, 0.);
        }
    }
  return test::exit_code();
}

// DEM with a fluid force model (FluidForceModel): a linear drag
// F = c (u - v), coefficient c treated implicitly, on two particles
// released at rest, far from the walls, with c chosen per class so that the
// relaxation time tau = m/c = 0.01 s:
//  - class 0 (1400 kg/m^3): gravity, still fluid (u = 0, explicit part 0):
//    v_y(t) = -v_t (1 - exp(-t/tau)), v_t = m g / c = g tau,
//    y(t) = y0 - v_t (t - tau (1 - exp(-t/tau)));
//  - class 1 (2700 kg/m^3): the explicit part cancels gravity, fluid
//    velocity u = (0.05, 0) m/s: v(t) = u (1 - exp(-t/tau)).
// Accuracy: each half kick is v <- (v + h/2 F/m + a u)/(1 + a), a = h/(2 tau)
// (backward Euler over the half step), which relaxes at the rate
// 2 ln(1 + a)/h = (1/tau)(1 - h/(4 tau) + ...) to the exact terminal
// velocity. The scheme is first order in the drag: the leading relative
// velocity error is (h/(4 tau)) x e^-x / (1 - e^-x), x = t/tau, and that
// of the fall distance (h/(4 tau)) (1 - (1 + x) e^-x) / (x - 1 + e^-x);
// both are below h/(4 tau) = 1.3e-4 (h = 5.2e-6 s) at all times.
// Tolerance 3e-4 relative; the ratio of the measured velocity error to its
// leading term is printed for information (1.00 for this scheme; a
// second-order scheme would give less, which the tolerance allows).
// Also: the explicit part and the fluid velocity are used (class 1 keeps
// v_y = 0 exactly, which needs the first half kick after the insertion to
// see the fluid forces too), and the model is evaluated once per DEM step
// (plus at most once before the first step).

#include <flotsam/dem/dem_solver.h>

#include "dem_test_tools.h"

#include <vector>

using namespace dealii;
using namespace flotsam::dem;

namespace
{
  constexpr double tau = 0.01;

  class LinearDrag : public FluidForceModel<2>
  {
  public:
    Tensor<1, 2>       gravity, u;
    unsigned long long n_calls = 0;

    void
    evaluate(const ParticleState<2> &state, FluidForces<2> &forces) override
    {
      ++n_calls;
      for (unsigned int i = 0; i < state.position.size() &&
                               i < forces.coefficient.size();
           ++i)
        {
          forces.coefficient[i] = state.mass[i] / tau;
          if (state.density_class[i] == 1)
            {
              forces.explicit_part[i]  = -state.mass[i] * gravity;
              forces.fluid_velocity[i] = u;
            }
        }
    }
  };
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);

  test::Bed<2>  bed(0.1, 0.2, 0., {{4, 8, 1}});
  DEMParameters prm = test::reference_parameters();
  prm.densities     = {1400., 2700.};
  Tensor<1, 2> g;
  g[1] = -9.81;
  DEMSolver<2> dem(bed.tria, bed.mapping, bed.geometry, prm, g, 20.);
  LinearDrag   drag;
  drag.gravity = g;
  drag.u[0]    = 0.05;
  dem.set_fluid_force_model(&drag);

  const Point<2> x0(0.0313, 0.1513), x1(0.0613, 0.1013);
  dem.insert_particles({{x0, {}, {}, 0}, {x1, {}, {}, 1}});
  const double h   = dem.time_step();
  const double v_t = 9.81 * tau;
  std::cout << "DEM step h = " << std::setprecision(4) << h
            << " s, h/(4 tau) = " << h / (4. * tau) << std::endl;

  for (const double t : {0.005, 0.01, 0.02, 0.05})
    {
      dem.advance_to(t);
      const double x        = t / tau;
      const double decay    = std::exp(-x);
      const double estimate = h / (4. * tau) * x * decay / (1. - decay);
      std::cout << "--- t = " << t << " s = " << x << " tau" << std::endl;

      const unsigned int i0 = test::index_of(dem, 0), i1 = test::index_of(dem, 1);
      const double       vy_exact = -v_t * (1. - decay);
      const double       vy       = dem.velocities()[i0][1];
      test::check_relative("class 0: settling velocity [m/s]", vy, vy_exact, 3e-4);
      std::cout << "  relative error / leading first-order term: "
                << std::setprecision(2) << std::fixed
                << std::abs(vy / vy_exact - 1.) / estimate << std::defaultfloat
                << std::endl;
      const double fall_exact = v_t * (t - tau * (1. - decay));
      test::check_relative("class 0: fall distance [m]",
                           x0[1] - dem.positions()[i0][1], fall_exact, 3e-4);
      test::check_bound("class 0: |v_x| [m/s]", std::abs(dem.velocities()[i0][0]),
                        1e-15);

      test::check_relative("class 1: v_x towards the fluid's [m/s]",
                           dem.velocities()[i1][0], (1. - decay) * drag.u[0],
                           3e-4);
      test::check_bound("class 1: |v_y| (explicit part cancels gravity) [m/s]",
                        std::abs(dem.velocities()[i1][1]), 1e-14);
    }
  test::report("fluid model evaluated once per DEM step (" +
                 std::to_string(dem.n_steps()) +
                 " steps), plus at most once before the first",
               drag.n_calls >= dem.n_steps() && drag.n_calls <= dem.n_steps() + 1);

  std::cout << (test::n_failed() == 0 ? "all checks passed" : "SOME CHECKS FAILED")
            << std::endl;
  return test::n_failed() == 0 ? 0 : 1;
}

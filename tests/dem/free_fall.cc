// DEM free fall (doc/verification.md, DEM): one particle thrown upwards and
// sideways under gravity, far from the walls. Velocity Verlet integrates a
// constant force exactly, so position and velocity match
// x0 + v0 t + g t^2/2 and v0 + g t to round-off (tolerance 1e-9 relative,
// the accumulated round-off of ~3e4 steps is ~1e-13); the trajectory
// crosses cells and neighbour-list rebuilds, which must not disturb it.

#include <flotsam/dem/dem_solver.h>

#include "dem_test_tools.h"

using namespace dealii;
using namespace flotsam::dem;

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);

  test::Bed<2>        bed(0.1, 0.3, 0., {{4, 12, 1}});
  const DEMParameters prm = test::reference_parameters();
  Tensor<1, 2>        g;
  g[1] = -9.81;
  DEMSolver<2> dem(bed.tria, bed.mapping, bed.geometry, prm, g, 20.);

  const double m = test::sphere_mass(1400., prm.diameter);
  test::check_relative("particle mass [kg]", dem.particle_mass(0), m, 1e-14);

  Point<2>     x0(0.03, 0.27);
  Tensor<1, 2> v0;
  v0[0] = 0.2;
  v0[1] = 0.5;
  dem.insert_particles({{x0, v0, {}, 0}});
  test::report("one particle inserted", dem.n_particles() == 1);

  for (const double t : {0.05, 0.1, 0.25})
    {
      dem.advance_to(t);
      std::cout << "--- t = " << t << " s" << std::endl;
      const Point<2>     x_ref = x0 + v0 * t + 0.5 * g * t * t;
      const Tensor<1, 2> v_ref = v0 + g * t;
      test::check_vector("position [m]", dem.positions()[0], Tensor<1, 2>(x_ref), 1e-9);
      test::check_vector("velocity [m/s]", dem.velocities()[0], v_ref, 1e-9);
      test::check_relative("kinetic energy [J]", dem.kinetic_energy(),
                           0.5 * m * v_ref.norm_square(), 1e-9);
      test::check_bound("|angular velocity| [1/s]",
                        dem.angular_velocities()[0].norm(), 0.);
      test::check_bound("|floor force| [N]", dem.wall_force(2).norm(), 0.);
    }
  std::cout << "number of DEM steps " << dem.n_steps() << ", neighbour list builds > 2: "
            << (dem.n_neighbour_list_builds() > 2 ? "yes" : "no") << std::endl;

  std::cout << (test::n_failed() == 0 ? "all checks passed" : "SOME CHECKS FAILED")
            << std::endl;
  return test::n_failed() == 0 ? 0 : 1;
}

// DEM settled packing under gravity (doc/verification.md, DEM): 2 x 50
// particles (1400 and 2700 kg/m^3) placed by random_particle_seeds in a
// 0.1 m x 0.2 m bed (static bed height 0, 10 x 20 cells of 0.01 m, larger
// than d + skin = 7.4e-3 m), released at rest and settled for 0.8 s,
// friction 0.
//
// To keep the Debug run short the contact is softer and more dissipative
// than the reference (k_n = 2e3 N/m, e_n = 0.5: 2e4 steps): the checks are
// balance laws that do not depend on k_n; the largest overlap (impact at
// ~1.5 m/s) is ~8 % of d and the static ones < 1 %.
//
// Checks:
//  - no particle lost or removed, all inside the box;
//  - kinetic energy decays: KE(0.8 s)/max KE < 1e-4;
//  - global momentum balance of the reported wall forces, to round-off:
//    with velocity Verlet the momentum changes in a step by
//    h/2 (F_old + F_new) of the total force F = M g - sum_w F_w (the
//    particle-particle forces cancel pairwise), so, summed over the run,
//      sum_w sum_k h/2 (F_w,k-1 + F_w,k) = M g T - (P(T) - P(0));
//  - friction 0: no tangential force on any wall;
//  - settled state, averaged over the last 0.1 s: floor force (wall 2,
//    y component) = total weight within 1 %, the side walls' horizontal
//    forces cancel within 1 % of the weight.
// The settling is chaotic (round-off changes the final packing), so the
// values of KE ratio and time averages are not printed, only the bounds
// they satisfy; the round-off checks print their bound only.

#include <flotsam/dem/dem_solver.h>
#include <flotsam/dem/particle_insertion.h>

#include "dem_test_tools.h"

#include <algorithm>
#include <vector>

using namespace dealii;
using namespace flotsam::dem;

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);

  const double  width = 0.1, height = 0.2;
  test::Bed<2>  bed(width, height, 0., {{10, 20, 1}});
  DEMParameters prm                         = test::reference_parameters();
  prm.densities                             = {1400., 2700.};
  prm.number_per_density                    = 50;
  prm.insertion_volume_fraction             = 0.3;
  prm.contact_law.normal_stiffness          = 2e3;
  prm.contact_law.tangential_stiffness      = 2. / 7. * 2e3;
  prm.contact_law.restitution               = 0.5;
  const double r                            = 0.5 * prm.diameter;
  Tensor<1, 2> g;
  g[1] = -9.81;
  DEMSolver<2> dem(bed.tria, bed.mapping, bed.geometry, prm, g, 20.);

  const auto seeds = random_particle_seeds<2>(bed.geometry, prm);
  dem.insert_particles(seeds);
  const unsigned int n = seeds.size();
  const double       M = prm.number_per_density *
                   (test::sphere_mass(1400., prm.diameter) +
                    test::sphere_mass(2700., prm.diameter));
  const double W = M * 9.81;
  std::cout << n << " particles inserted, total weight " << std::setprecision(6)
            << W << " N" << std::endl;
  test::report("all particles inserted", dem.n_particles() == n && n == 100);

  const auto momentum = [&]() {
    Tensor<1, 2> p;
    for (unsigned int i = 0; i < dem.n_local(); ++i)
      p += dem.particle_mass(dem.ids()[i] % 2) * dem.velocities()[i];
    return p;
  };
  // random_particle_seeds alternates the classes, and ids follow the seed
  // order: check that this is how the classes were assigned.
  bool classes_alternate = true;
  for (unsigned int k = 0; k < n; ++k)
    classes_alternate = classes_alternate && seeds[k].density_class == k % 2;
  test::report("seed classes alternate (used to find particle masses)",
               classes_alternate);

  const double       T        = 0.8, T_average = 0.1;
  const unsigned int n_steps  = static_cast<unsigned int>(std::round(T / dem.time_step()));
  const unsigned int n_avg    = static_cast<unsigned int>(std::round(T_average / dem.time_step()));
  const Tensor<1, 2> p0       = momentum();
  Tensor<1, 2>       wall_impulse, floor_average, side_average;
  // The wall forces of the previous step; zero at the start, as no
  // particle starts in contact with a wall.
  std::array<Tensor<1, 2>, DEMSolver<2>::n_walls> previous;
  double             ke_peak = 0., worst_tangential = 0.;
  bool               lost    = false;
  for (unsigned int s = 1; s <= n_steps; ++s)
    {
      const double h = test::step_once(dem);
      for (unsigned int w = 0; w < DEMSolver<2>::n_walls; ++w)
        {
          // Velocity Verlet: the momentum changes by h/2 (F_old + F_new).
          wall_impulse += 0.5 * h * (previous[w] + dem.wall_force(w));
          previous[w] = dem.wall_force(w);
        }
      ke_peak = std::max(ke_peak, dem.kinetic_energy());
      worst_tangential =
        std::max({worst_tangential, std::abs(dem.wall_force(0)[1]),
                  std::abs(dem.wall_force(1)[1]), std::abs(dem.wall_force(2)[0])});
      if (s > n_steps - n_avg)
        {
          floor_average += dem.wall_force(2) / n_avg;
          side_average += (dem.wall_force(0) + dem.wall_force(1)) / n_avg;
        }
      if (s % 1000 == 0 && dem.n_particles() != n)
        lost = true;
    }

  std::cout << "--- after " << T << " s (" << n_steps << " DEM steps)" << std::endl;
  bool inside = true;
  for (unsigned int i = 0; i < dem.n_local(); ++i)
    {
      const Point<2> &x = dem.positions()[i];
      inside            = inside && x[0] > 0. && x[0] < width && x[1] > 0.9 * r &&
               x[1] < height;
    }
  test::report("no particle lost (100 particles, none removed, all inside)",
               !lost && dem.n_particles() == n && dem.n_removed_particles() == 0 &&
                 inside);

  const double ke_ratio = dem.kinetic_energy() / ke_peak;
  std::cout << "KE(final) / max KE <= 1e-4 (chaotic value, not printed): "
            << (ke_ratio <= 1e-4 ? "PASS" : "FAIL") << std::endl;
  if (ke_ratio > 1e-4)
    ++test::n_failed();

  // Momentum balance: wall impulse = M g T - (P(T) - P(0)).
  const Tensor<1, 2> dp    = momentum() - p0;
  const double       T_run = dem.time();
  test::check_bound("|wall impulse - (M g T - momentum change)| / (M g T)",
                    (wall_impulse - (M * g * T_run - dp)).norm() / (W * T_run),
                    1e-10);
  test::check_bound("largest tangential wall force / weight (friction 0)",
                    worst_tangential / W, 1e-14);

  const double floor_dev = std::abs(-floor_average[1] / W - 1.);
  const double side_dev  = std::abs(side_average[0]) / W;
  std::cout << "time-averaged floor force / weight within 1 % (chaotic value, "
               "not printed): "
            << (floor_dev <= 1e-2 ? "PASS" : "FAIL") << std::endl;
  std::cout << "time-averaged sum of the side walls' x forces within 1 % of the "
               "weight (chaotic value, not printed): "
            << (side_dev <= 1e-2 ? "PASS" : "FAIL") << std::endl;
  if (floor_dev > 1e-2)
    ++test::n_failed();
  if (side_dev > 1e-2)
    ++test::n_failed();
  if (argc > 1) // for the developer: the chaotic values
    std::cout << "KE ratio " << ke_ratio << ", floor deviation " << floor_dev
              << ", side deviation " << side_dev << std::endl;

  std::cout << (test::n_failed() == 0 ? "all checks passed" : "SOME CHECKS FAILED")
            << std::endl;
  return test::n_failed() == 0 ? 0 : 1;
}

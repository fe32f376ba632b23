// DEM wall bounce (VERIFICATION.md, DEM): no gravity, reference contact
// parameters (k_n = 1e5 N/m, e_n = 0.9, d = 6.7e-3 m, 1400 kg/m^3, 20 DEM
// steps per collision time). Three particles approach the floor and the
// two side walls at 1 m/s (the floor one with a tangential velocity, which
// friction 0 must leave alone).
// Checks per wall:
//  - rebound/impact speed ratio = e_n within 0.5 %;
//  - contact duration = t_c of the wall contact (m_eff = m), computed here
//    as sqrt(m/k) sqrt(pi^2 + ln^2 e), within 2 %; measured by stepping
//    advance_to in DEM-step increments and interpolating linearly where the
//    overlap crosses zero;
//  - the force reported by wall_force(w), summed over the steps, is minus
//    the particle's momentum change (to round-off: velocity Verlet changes
//    the momentum by the trapezoidal sum of the step forces, which equals
//    the plain sum since the force vanishes outside the contact).

#include <flotsam/dem/dem_solver.h>

#include "dem_test_tools.h"

#include <vector>

using namespace dealii;
using namespace flotsam::dem;

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);

  const double        width = 0.1;
  test::Bed<2>        bed(width, 0.2, 0., {{4, 8, 1}});
  const DEMParameters prm = test::reference_parameters();
  const double        r   = 0.5 * prm.diameter;
  DEMSolver<2> dem(bed.tria, bed.mapping, bed.geometry, prm, Tensor<1, 2>(), 20.);

  const double m   = test::sphere_mass(1400., prm.diameter);
  const double k   = prm.contact_law.normal_stiffness;
  const double e   = prm.contact_law.restitution;
  const double t_c = test::reference_collision_time(m, k, e);
  std::cout << "wall collision time t_c(m_eff = m) = " << std::setprecision(6)
            << t_c << " s, DEM steps per wall contact ~ "
            << std::setprecision(3) << t_c / dem.time_step() << std::endl;

  // Particle p heads for wall[p] across a gap of about 2 mm, offset by a
  // third of a DEM step of travel per particle so the contacts begin at
  // different phases of the step.
  const double                        gap  = 2e-3;
  const double                        dgap = dem.time_step() * 1. / 3.;
  const std::vector<unsigned int>     wall = {2, 0, 1};
  const std::vector<std::string>      name = {"floor (wall 2)", "x = 0 (wall 0)",
                                              "x = width (wall 1)"};
  std::vector<ParticleSeed<2>>        seeds(3);
  seeds[0].position = Point<2>(0.03, r + gap);
  seeds[0].velocity[0] = 0.3;
  seeds[0].velocity[1] = -1.;
  seeds[1].position = Point<2>(r + gap + dgap, 0.1);
  seeds[1].velocity[0] = -1.;
  seeds[2].position = Point<2>(width - r - gap - 2. * dgap, 0.15);
  seeds[2].velocity[0] = 1.;
  for (auto &s : seeds)
    s.density_class = 0;
  dem.insert_particles(seeds);

  const auto overlap = [&](const unsigned int p, const Point<2> &x) {
    switch (wall[p])
      {
        case 0:
          return r - x[0];
        case 1:
          return r - (width - x[0]);
        default:
          return r - x[1];
      }
  };

  std::vector<double>       t_start(3, -1.), t_end(3, -1.), o_prev(3);
  std::vector<Tensor<1, 2>> impulse(3);
  for (unsigned int p = 0; p < 3; ++p)
    o_prev[p] = overlap(p, seeds[p].position);
  const double h       = dem.time_step();
  double       t_prev  = 0.;
  // 2 gap / (1 m/s): well past the end of the contacts.
  for (unsigned int s = 1; t_prev < 2. * gap / 1. + 2. * t_c; ++s)
    {
      const double t = s * h;
      dem.advance_to(t);
      for (unsigned int p = 0; p < 3; ++p)
        {
          const unsigned int i = test::index_of(dem, p);
          const double       o = overlap(p, dem.positions()[i]);
          if (o_prev[p] <= 0. && o > 0.)
            t_start[p] = t_prev + (t - t_prev) * (-o_prev[p]) / (o - o_prev[p]);
          if (o_prev[p] > 0. && o <= 0.)
            t_end[p] = t_prev + (t - t_prev) * o_prev[p] / (o_prev[p] - o);
          o_prev[p] = o;
          impulse[p] += (t - t_prev) * dem.wall_force(wall[p]);
        }
      t_prev = t;
    }

  for (unsigned int p = 0; p < 3; ++p)
    {
      std::cout << "=== particle " << p << " towards " << name[p] << std::endl;
      const unsigned int i = test::index_of(dem, p);
      const unsigned int d = (wall[p] == 2) ? 1 : 0;
      const Tensor<1, 2> v = dem.velocities()[i];
      test::report("contact began and ended", t_start[p] > 0. && t_end[p] > t_start[p]);
      test::check_relative("rebound/impact speed ratio", -v[d] / seeds[p].velocity[d],
                           e, 5e-3);
      test::check_relative("contact duration [s]", t_end[p] - t_start[p], t_c, 2e-2);
      test::check_bound("|tangential velocity change| [m/s]",
                        std::abs(v[1 - d] - seeds[p].velocity[1 - d]), 1e-14);
      test::check_vector("wall impulse [N s]", impulse[p],
                         Tensor<1, 2>(-m * (v - seeds[p].velocity)), 1e-10);
    }

  std::cout << (test::n_failed() == 0 ? "all checks passed" : "SOME CHECKS FAILED")
            << std::endl;
  return test::n_failed() == 0 ? 0 : 1;
}

// DEM wall bounce (doc/verification.md, DEM): no gravity, reference contact
// parameters (k_n = 1e5 N/m, e_n = 0.9, d = 6.7e-3 m, 1400 kg/m^3). Three
// particles approach the floor and the two side walls at 1 m/s (the floor
// one with a tangential velocity, which friction 0 must leave alone).
//
// Where in a DEM step a contact begins and ends is arbitrary, and the
// rebound speed depends on it: the contact force jumps by eta_n v at the
// first and last sampled step (the dashpot acts from zero overlap on, and
// the end phase is attractive), which the step resolves only to
// +-eta_n v h/2 of impulse; with the spring's kink, the leading terms bound
// the relative error of the ratio by
//   (zeta w0 h + (w0 h)^2 / 8) (1 + e) / e,   zeta w0 = eta_n / (2 m).
// This is first order in h. So each check is run over a sweep of 30
// entry phases spread evenly over a step (10 runs x 3 walls, the walls'
// gaps offset by a third of a step):
//  - contact duration = t_c of the wall contact (m_eff = m), computed here
//    as sqrt(m/k) sqrt(pi^2 + ln^2 e), within 2 % for every phase; measured
//    by stepping advance_to in DEM-step increments and interpolating
//    linearly where the overlap crosses zero;
//  - rebound/impact speed ratio = e_n within 0.5 % for the phase mean (the
//    systematic error) at the default 20 DEM steps per collision, within
//    the bound above for every phase, and within 0.5 % for every phase at
//    40 steps per collision;
//  - the force reported by wall_force(w), summed over the steps, is minus
//    the particle's momentum change (to round-off: velocity Verlet changes
//    the momentum by the trapezoidal sum of the step forces, which equals
//    the plain sum since the force vanishes outside the contact), and the
//    tangential velocity is unchanged.

#include <flotsam/dem/dem_solver.h>

#include "dem_test_tools.h"

#include <algorithm>
#include <vector>

using namespace dealii;
using namespace flotsam::dem;

namespace
{
  constexpr double width = 0.1;

  struct Bounce
  {
    std::array<double, 3> ratio, duration;
    // Worst relative deviation of the wall impulse from -(momentum change),
    // worst tangential velocity change, contacts found.
    double impulse_error = 0., tangential_change = 0.;
    bool   contacts      = true;
    double steps_per_contact;
  };

  // One run: particle p heads for wall[p] at 1 m/s across a gap of 2 mm
  // plus (phase + p/3) DEM steps of travel.
  Bounce
  bounce(const double dem_steps_per_collision, const double phase)
  {
    test::Bed<2>        bed(width, 0.2, 0., {{4, 8, 1}});
    const DEMParameters prm = test::reference_parameters();
    const double        r   = 0.5 * prm.diameter;
    DEMSolver<2>        dem(bed.tria, bed.mapping, bed.geometry, prm,
                     Tensor<1, 2>(), dem_steps_per_collision);
    const double        h   = dem.time_step();
    const double        m   = test::sphere_mass(1400., prm.diameter);
    const double        t_c = test::reference_collision_time(
      m, prm.contact_law.normal_stiffness, prm.contact_law.restitution);

    const std::array<unsigned int, 3> wall = {{2, 0, 1}};
    std::array<double, 3>             gap;
    for (unsigned int p = 0; p < 3; ++p)
      gap[p] = 2e-3 + (phase + p / 3.) * h * 1.;
    std::vector<ParticleSeed<2>> seeds(3);
    seeds[0].position    = Point<2>(0.03, r + gap[0]);
    seeds[0].velocity[0] = 0.3;
    seeds[0].velocity[1] = -1.;
    seeds[1].position    = Point<2>(r + gap[1], 0.1113);
    seeds[1].velocity[0] = -1.;
    seeds[2].position    = Point<2>(width - r - gap[2], 0.1613);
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

    std::array<double, 3>       t_start{{-1., -1., -1.}}, t_end{{-1., -1., -1.}},
      o_prev;
    std::array<Tensor<1, 2>, 3> impulse;
    for (unsigned int p = 0; p < 3; ++p)
      o_prev[p] = overlap(p, seeds[p].position);
    double t_prev = 0.;
    // Until well past the end of the contacts (travel 2 gap at 1 m/s).
    while (t_prev < 2. * 2.4e-3 / 1. + 2. * t_c)
      {
        test::step_once(dem);
        const double t = dem.time();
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

    Bounce b;
    b.steps_per_contact = t_c / h;
    for (unsigned int p = 0; p < 3; ++p)
      {
        const unsigned int  i  = test::index_of(dem, p);
        const unsigned int  d  = (wall[p] == 2) ? 1 : 0;
        const Tensor<1, 2> &v  = dem.velocities()[i];
        const Tensor<1, 2>  dp = m * (v - seeds[p].velocity);
        b.contacts    = b.contacts && t_start[p] > 0. && t_end[p] > t_start[p];
        b.ratio[p]    = -v[d] / seeds[p].velocity[d];
        b.duration[p] = t_end[p] - t_start[p];
        b.impulse_error =
          std::max(b.impulse_error, (impulse[p] + dp).norm() / dp.norm());
        b.tangential_change =
          std::max(b.tangential_change,
                   std::abs(v[1 - d] - seeds[p].velocity[1 - d]));
      }
    return b;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);

  const DEMParameters prm = test::reference_parameters();
  const double        m   = test::sphere_mass(1400., prm.diameter);
  const double        k   = prm.contact_law.normal_stiffness;
  const double        e   = prm.contact_law.restitution;
  const double        t_c = test::reference_collision_time(m, k, e);
  const double        l   = std::log(e);
  const double        zeta = -l / std::sqrt(M_PI * M_PI + l * l);
  std::cout << "wall collision time t_c(m_eff = m) = " << std::setprecision(6)
            << t_c << " s, damping ratio zeta = " << zeta << std::endl;

  for (const double n_dem : {20., 40.})
    {
      std::cout << "=== " << n_dem << " DEM steps per (particle-particle) "
                << "collision time" << std::endl;
      double max_ratio_dev = 0., mean_ratio_dev = 0., max_duration_dev = 0.,
             max_impulse_error = 0., max_tangential = 0., steps = 0.;
      bool   contacts = true;
      const unsigned int n_phases = 10;
      std::cout << "phase of the entry in a step (floor, x = 0, x = width): "
                   "speed ratio / e_n - 1"
                << std::endl;
      for (unsigned int q = 0; q < n_phases; ++q)
        {
          const double phase = q / (3. * n_phases);
          const Bounce b     = bounce(n_dem, phase);
          steps              = b.steps_per_contact;
          std::cout << "  " << std::fixed << std::setprecision(3) << phase
                    << ", " << phase + 1. / 3. << ", " << phase + 2. / 3.
                    << ":" << std::scientific << std::setprecision(1);
          for (unsigned int p = 0; p < 3; ++p)
            {
              const double dev = b.ratio[p] / e - 1.;
              std::cout << ' ' << std::setw(8) << dev;
              max_ratio_dev = std::max(max_ratio_dev, std::abs(dev));
              mean_ratio_dev += dev / (3. * n_phases);
              max_duration_dev =
                std::max(max_duration_dev, std::abs(b.duration[p] / t_c - 1.));
            }
          std::cout << std::defaultfloat << std::endl;
          max_impulse_error = std::max(max_impulse_error, b.impulse_error);
          max_tangential    = std::max(max_tangential, b.tangential_change);
          contacts          = contacts && b.contacts;
        }
      const double w0_h  = std::sqrt(k / m) * t_c / steps;
      const double bound = (zeta * w0_h + w0_h * w0_h / 8.) * (1. + e) / e;
      std::cout << "DEM steps per wall contact " << std::setprecision(3)
                << steps << ", w0 h = " << w0_h << std::endl;

      test::report("all contacts began and ended", contacts);
      test::check_bound("worst |contact duration / t_c - 1|", max_duration_dev,
                        2e-2);
      test::check_relative("phase-mean rebound/impact speed ratio",
                           e * (1. + mean_ratio_dev), e, 5e-3);
      if (n_dem == 20.)
        test::check_bound("worst |speed ratio / e_n - 1| (bound of the "
                          "leading discretisation terms)",
                          max_ratio_dev, bound);
      else
        test::check_bound("worst |speed ratio / e_n - 1|", max_ratio_dev, 5e-3);
      test::check_bound("worst |wall impulse + momentum change| / |momentum "
                        "change|",
                        max_impulse_error, 1e-10);
      test::check_bound("worst |tangential velocity change| [m/s]",
                        max_tangential, 1e-14);
    }

  std::cout << (test::n_failed() == 0 ? "all checks passed" : "SOME CHECKS FAILED")
            << std::endl;
  return test::n_failed() == 0 ? 0 : 1;
}

// DEM head-on pair (doc/verification.md, DEM): two particles of different
// density classes (1400 and 2700 kg/m^3, reference contact law, no
// gravity) collide head-on along an oblique line u = (0.6, 0.8), at
// +0.6 u and -0.4 u m/s.
// Checks:
//  - total momentum conserved to round-off at every step (the pair forces
//    are computed twice, once per particle, and must be exactly opposite);
//    relative to sum |m_i v_i|, tolerance 1e-12;
//  - the motion stays on the line of centres (no rotation; transverse
//    velocity at round-off, 1e-12 m/s, from the rounding of the oblique
//    normal: friction 0);
//  - relative-velocity ratio = e_n: as for the wall bounce (see
//    wall_bounce.cc) the ratio depends on where in a step the contact
//    begins and ends, with a leading error bound
//      (zeta w0 h + (w0 h)^2 / 8) (1 + e) / e,  w0 = sqrt(k_n / m_eff);
//    over a sweep of 20 entry phases: the phase mean within 0.5 % and
//    every phase within that bound at the default 20 DEM steps per
//    collision; every phase within 0.5 % at 60;
//  - contact duration = t_c(m_eff) within 2 %, with
//    t_c = sqrt(m_eff/k) sqrt(pi^2 + ln^2 e) computed here.

#include <flotsam/dem/dem_solver.h>

#include "dem_test_tools.h"

#include <algorithm>
#include <vector>

using namespace dealii;
using namespace flotsam::dem;

namespace
{
  struct Collision
  {
    double ratio, duration, momentum_error, transverse, spin;
    bool   contact;
    double steps_per_contact;
  };

  Collision
  collide(const double dem_steps_per_collision, const double phase)
  {
    test::Bed<2>  bed(0.1, 0.2, 0., {{4, 8, 1}});
    DEMParameters prm = test::reference_parameters();
    prm.densities     = {1400., 2700.};
    const double r    = 0.5 * prm.diameter;
    DEMSolver<2> dem(bed.tria, bed.mapping, bed.geometry, prm, Tensor<1, 2>(),
                     dem_steps_per_collision);
    const double h = dem.time_step();

    const double m1 = test::sphere_mass(1400., prm.diameter);
    const double m2 = test::sphere_mass(2700., prm.diameter);
    const double m_eff = m1 * m2 / (m1 + m2);
    const double t_c   = test::reference_collision_time(
      m_eff, prm.contact_law.normal_stiffness, prm.contact_law.restitution);

    Tensor<1, 2> u;
    u[0] = 0.6;
    u[1] = 0.8;
    const Point<2>               centre(0.0513, 0.1013);
    std::vector<ParticleSeed<2>> seeds(2);
    // Gap 1 mm + phase steps of travel at the relative speed 1 m/s.
    seeds[0].position      = centre - (r + 0.5e-3) * u;
    seeds[0].velocity      = 0.6 * u;
    seeds[0].density_class = 0;
    seeds[1].position      = centre + (r + 0.5e-3 + phase * h * 1.) * u;
    seeds[1].velocity      = -0.4 * u;
    seeds[1].density_class = 1;
    dem.insert_particles(seeds);
    const Tensor<1, 2> p0 = m1 * seeds[0].velocity + m2 * seeds[1].velocity;
    const double       p_scale =
      m1 * seeds[0].velocity.norm() + m2 * seeds[1].velocity.norm();

    Collision c;
    c.steps_per_contact = t_c / h;
    c.momentum_error    = 0.;
    double t_start = -1., t_end = -1., o_prev = -1., t_prev = 0.;
    while (t_prev < 3e-3 + 2. * t_c)
      {
        test::step_once(dem);
        const double t = dem.time();
        const unsigned int i1 = test::index_of(dem, 0), i2 = test::index_of(dem, 1);
        const Tensor<1, 2> p =
          m1 * dem.velocities()[i1] + m2 * dem.velocities()[i2];
        c.momentum_error = std::max(c.momentum_error, (p - p0).norm() / p_scale);
        const double o =
          2. * r - (dem.positions()[i2] - dem.positions()[i1]).norm();
        if (o_prev <= 0. && o > 0.)
          t_start = t_prev + (t - t_prev) * (-o_prev) / (o - o_prev);
        if (o_prev > 0. && o <= 0.)
          t_end = t_prev + (t - t_prev) * o_prev / (o_prev - o);
        o_prev = o;
        t_prev = t;
      }
    const unsigned int i1 = test::index_of(dem, 0), i2 = test::index_of(dem, 1);
    const Tensor<1, 2> w  = dem.velocities()[i2] - dem.velocities()[i1];
    c.ratio    = (w * u) / 1.;
    c.duration = (t_end - t_start) / t_c;
    c.contact  = t_start > 0. && t_end > t_start;
    Tensor<1, 2> n_perp;
    n_perp[0]    = -u[1];
    n_perp[1]    = u[0];
    c.transverse = std::max(std::abs(dem.velocities()[i1] * n_perp),
                            std::abs(dem.velocities()[i2] * n_perp));
    c.spin = std::max(dem.angular_velocities()[i1].norm(),
                      dem.angular_velocities()[i2].norm());
    return c;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);

  const DEMParameters prm = test::reference_parameters();
  const double        e   = prm.contact_law.restitution;
  const double        l   = std::log(e);
  const double        zeta = -l / std::sqrt(M_PI * M_PI + l * l);

  for (const double n_dem : {20., 60.})
    {
      std::cout << "=== " << n_dem << " DEM steps per (smallest) collision time"
                << std::endl;
      const unsigned int n_phases = 20;
      double max_dev = 0., mean_dev = 0., max_duration_dev = 0.,
             max_momentum_error = 0., max_transverse = 0., max_spin = 0.,
             steps = 0.;
      bool   contacts = true;
      for (unsigned int q = 0; q < n_phases; ++q)
        {
          const Collision c = collide(n_dem, q / double(n_phases));
          const double    dev = c.ratio / e - 1.;
          max_dev             = std::max(max_dev, std::abs(dev));
          mean_dev += dev / n_phases;
          max_duration_dev = std::max(max_duration_dev, std::abs(c.duration - 1.));
          max_momentum_error = std::max(max_momentum_error, c.momentum_error);
          max_transverse     = std::max(max_transverse, c.transverse);
          max_spin           = std::max(max_spin, c.spin);
          contacts           = contacts && c.contact;
          steps              = c.steps_per_contact;
        }
      const double w0_h  = M_PI / std::sqrt(1. - zeta * zeta) / steps;
      const double bound = (zeta * w0_h + w0_h * w0_h / 8.) * (1. + e) / e;
      std::cout << "DEM steps per contact of the pair " << std::setprecision(3)
                << steps << ", w0 h = " << w0_h << std::endl;

      test::report("all contacts began and ended", contacts);
      test::check_bound("worst relative momentum error", max_momentum_error, 1e-12);
      test::check_bound("worst transverse velocity [m/s]", max_transverse, 1e-12);
      test::check_bound("worst |angular velocity| [1/s]", max_spin, 1e-14);
      test::check_bound("worst |contact duration / t_c - 1|", max_duration_dev, 2e-2);
      test::check_relative("phase-mean relative-velocity ratio",
                           e * (1. + mean_dev), e, 5e-3);
      if (n_dem == 20.)
        test::check_bound("worst |ratio / e_n - 1| (bound of the leading "
                          "discretisation terms)",
                          max_dev, bound);
      else
        test::check_bound("worst |ratio / e_n - 1|", max_dev, 5e-3);
    }

  std::cout << (test::n_failed() == 0 ? "all checks passed" : "SOME CHECKS FAILED")
            << std::endl;
  return test::n_failed() == 0 ? 0 : 1;
}

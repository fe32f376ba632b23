// DEM oblique impact on the floor with friction (doc/verification.md, DEM):
// reference contact law (k_t = 2/7 k_n, eta_t = eta_n/2, e_n = 0.9), no
// gravity, normal impact speed v_n = 1 m/s, no initial spin; a sweep of 10
// entry phases over a DEM step (see wall_bounce.cc) at the default 20 DEM
// steps per collision.
//
// Sign convention (2D): omega is the z component; the contact point's
// velocity is v_x + r omega, so rolling on the floor is v_x = -r omega.
// The tangential contact force F_t acts at the lever arm r below the
// centre: m dv_x/dt = F_t and I domega/dt = r F_t with I = m d^2/10
// = (2/5) m r^2. Hence Q = I omega - m r v_x (the angular momentum about
// the contact point) is conserved whatever F_t is, and velocity Verlet
// conserves it exactly (both kicks use the same F_t).
//
// Sliding regime (mu = 0.1, tangential speed 2 m/s): the slip never
// stops, |F_t| = mu |F_n| throughout, so
//   v_t change        = -mu (1 + e) v_n,
//   r omega           = -(5/2) mu (1 + e) v_n,
//   slip at the end   = v_t0 - (7/2) mu (1 + e) v_n,
// with e = e_n; tolerance 2 %: the cap uses |F_n|, and the linear model's
// attractive end phase makes the integral of |F_n| exceed the normal
// impulse (by ~0.2 % here), plus the phase error of e (< 0.7 %).
//
// Sticking regime (mu = 1, tangential speed 0.1 m/s): the Coulomb limit is
// never reached (checked: the outcome is the same with mu = 10). The slip
// u = v_x + r omega then obeys m* s'' + eta_t s' + k_t s = 0 (s the spring
// elongation, u = -s') with the reduced mass m* = 2m/7, so
// w_t = sqrt(k_t/m*) = sqrt(k_n/m) = w0 and zeta_t = (7/4) zeta_n; from
// u(0) = u0, s(0) = 0 the slip when the contact ends, at
// t_c = pi / (w0 sqrt(1 - zeta_n^2)), is
//   u(t_c)/u0 = exp(-zeta_t w0 t_c) [cos(w_td t_c)
//               - zeta_t / sqrt(1 - zeta_t^2) sin(w_td t_c)],
//   w_td = w0 sqrt(1 - zeta_t^2),
// i.e. the slip is reversed: u(t_c)/u0 = -0.832. The tolerance, 3 %, is
// from measurement (worst phase 2 % at 20 steps per collision, 0.4 % at
// 80). With Q this gives v_x = (5 v_t0 + 2 u(t_c))/7 = 0.477 v_t0: the
// no-slip rolling value 5/7 v_t0 of a rigid sphere does NOT hold for this
// law (the tangential spring stores and returns the tangential energy
// within the contact), so it is printed but not asserted.

#include <flotsam/dem/dem_solver.h>

#include "dem_test_tools.h"

#include <algorithm>
#include <vector>

using namespace dealii;
using namespace flotsam::dem;

namespace
{
  struct Outcome
  {
    double v_t, v_n, r_omega, q_error;
  };

  Outcome
  impact(const double mu, const double v_t0, const double phase)
  {
    test::Bed<2>  bed(0.1, 0.2, 0., {{4, 8, 1}});
    DEMParameters prm                    = test::reference_parameters();
    prm.contact_law.friction_coefficient = mu;
    const double r                       = 0.5 * prm.diameter;
    DEMSolver<2> dem(bed.tria, bed.mapping, bed.geometry, prm, Tensor<1, 2>(), 20.);
    const double h = dem.time_step();
    const double m = test::sphere_mass(1400., prm.diameter);
    const double I = m * prm.diameter * prm.diameter / 10.;

    ParticleSeed<2> s;
    s.position      = Point<2>(0.02, r + 1e-3 + phase * h * 1.);
    s.velocity[0]   = v_t0;
    s.velocity[1]   = -1.;
    s.density_class = 0;
    dem.insert_particles({s});
    const double q0 = -m * r * v_t0;
    double       q_error = 0.;
    while (dem.time() < 2e-3)
      {
        test::step_once(dem);
        const double q =
          I * dem.angular_velocities()[0][0] - m * r * dem.velocities()[0][0];
        q_error = std::max(q_error, std::abs(q - q0) / std::abs(q0));
      }
    return {dem.velocities()[0][0], dem.velocities()[0][1],
            r * dem.angular_velocities()[0][0], q_error};
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);

  const double       e        = test::reference_parameters().contact_law.restitution;
  const double       v_n      = 1.;
  const unsigned int n_phases = 10;

  {
    std::cout << "=== sliding regime: mu = 0.1, v_t0 = 2 m/s" << std::endl;
    const double mu = 0.1, v_t0 = 2.;
    const double dv = mu * (1. + e) * v_n;
    double       worst_vt = 0., worst_spin = 0., worst_slip = 0., worst_q = 0.,
           min_slip = 1e300;
    for (unsigned int q = 0; q < n_phases; ++q)
      {
        const Outcome o = impact(mu, v_t0, q / double(n_phases));
        worst_vt   = std::max(worst_vt, std::abs((v_t0 - o.v_t) / dv - 1.));
        worst_spin = std::max(worst_spin, std::abs(-o.r_omega / (2.5 * dv) - 1.));
        const double slip = o.v_t + o.r_omega;
        worst_slip = std::max(worst_slip, std::abs(slip / (v_t0 - 3.5 * dv) - 1.));
        min_slip   = std::min(min_slip, slip);
        worst_q    = std::max(worst_q, o.q_error);
        if (q == 0)
          {
            test::check_relative("tangential velocity change, phase 0 [m/s]",
                                 v_t0 - o.v_t, dv, 2e-2);
            test::check_relative("r omega, phase 0 [m/s]", o.r_omega, -2.5 * dv,
                                 2e-2);
            test::check_relative("slip velocity at the end, phase 0 [m/s]", slip,
                                 v_t0 - 3.5 * dv, 2e-2);
          }
      }
    test::check_bound("worst |v_t change / (mu (1+e) v_n) - 1| over phases",
                      worst_vt, 2e-2);
    test::check_bound("worst |r omega / (-5/2 mu (1+e) v_n) - 1| over phases",
                      worst_spin, 2e-2);
    test::check_bound("worst |slip / (v_t0 - 7/2 mu (1+e) v_n) - 1| over phases",
                      worst_slip, 2e-2);
    test::check_bound("smallest final slip [m/s] (still sliding)", min_slip, 0.,
                      false);
    test::check_bound("worst relative change of I omega - m r v_x", worst_q, 1e-12);
  }

  {
    std::cout << "=== sticking regime: mu = 1, v_t0 = 0.1 m/s" << std::endl;
    const double v_t0  = 0.1;
    const double l     = std::log(e);
    const double z_n   = -l / std::sqrt(M_PI * M_PI + l * l);
    const double z_t   = 7. / 4. * z_n;
    const double w0_tc = M_PI / std::sqrt(1. - z_n * z_n);
    const double w_td  = std::sqrt(1. - z_t * z_t);
    const double slip_ratio =
      std::exp(-z_t * w0_tc) *
      (std::cos(w_td * w0_tc) - z_t / w_td * std::sin(w_td * w0_tc));
    std::cout << "predicted slip ratio u(t_c)/u0 = " << std::setprecision(5)
              << slip_ratio << std::endl;

    double worst_slip = 0., worst_q = 0., worst_mu_dependence = 0.;
    for (unsigned int q = 0; q < n_phases; ++q)
      {
        const double  phase = q / double(n_phases);
        const Outcome o     = impact(1., v_t0, phase);
        const Outcome o10   = impact(10., v_t0, phase);
        const double  ratio = (o.v_t + o.r_omega) / v_t0;
        worst_slip = std::max(worst_slip, std::abs(ratio / slip_ratio - 1.));
        worst_q    = std::max({worst_q, o.q_error, o10.q_error});
        worst_mu_dependence =
          std::max({worst_mu_dependence, std::abs(o10.v_t - o.v_t) / v_t0,
                    std::abs(o10.r_omega - o.r_omega) / v_t0});
        if (q == 0)
          {
            test::check_relative("slip ratio u(t_c)/u0, phase 0", ratio,
                                 slip_ratio, 3e-2);
            std::cout << "final v_t / v_t0, phase 0: " << std::setprecision(4)
                      << o.v_t / v_t0 << " (from Q and the predicted slip: "
                      << (5. + 2. * slip_ratio) / 7.
                      << "; rigid-sphere rolling value 5/7 = " << 5. / 7.
                      << ", not asserted)" << std::endl;
          }
      }
    test::check_bound("worst |slip ratio / prediction - 1| over phases",
                      worst_slip, 3e-2);
    test::check_bound("worst |outcome(mu = 10) - outcome(mu = 1)| / v_t0",
                      worst_mu_dependence, 1e-8);
    test::check_bound("worst relative change of I omega - m r v_x", worst_q, 1e-12);
  }

  std::cout << (test::n_failed() == 0 ? "all checks passed" : "SOME CHECKS FAILED")
            << std::endl;
  return test::n_failed() == 0 ? 0 : 1;
}

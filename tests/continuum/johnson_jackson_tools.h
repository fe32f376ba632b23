// Shared by the Johnson-Jackson slip tests (side walls, distributor): the
// medium's shear viscosity and the wall's slip coefficient computed by hand,
// and the stepping of a manufactured bed to its steady velocities. Not a
// test itself (no .output next to it).
#ifndef flotsam_tests_continuum_johnson_jackson_tools_h
#define flotsam_tests_continuum_johnson_jackson_tools_h

#include "manufactured_tools.h"

namespace test
{
  struct SlipByHand
  {
    double mu_m; // shear viscosity [Pa s]
    double c_w;  // slip coefficient of mu_m du/dn = -c_w u_s [kg/(m^2 s)]
  };

  // Lun et al. (1984) with beta = 0 and Carnahan-Starling g0
  // (doc/theory/model.md 3.1), and the Johnson & Jackson (1987) slip
  // coefficient (3.3), at a given eps_m and Theta.
  inline SlipByHand
  slip_by_hand(const flotsam::Parameters &prm,
               const double               eps,
               const double               theta,
               const double               specularity)
  {
    const auto  &m = prm.fluid.medium;
    const double e = m.restitution, eta = 0.5 * (1. + e), rho = m.density, d = m.diameter;
    const double g0    = (1. - 0.5 * eps) / std::pow(1. - eps, 3);
    const double Sigma = eps * g0, spi = std::sqrt(M_PI);
    const double mu_dil = 5. / 96. * rho * d * spi * std::sqrt(theta);
    const double mu_b   = 256. / (5. * M_PI) * mu_dil * eps * Sigma;
    SlipByHand   s;
    s.mu_m = (2. + 1.6) / 3. *
             (mu_dil / (eta * (2. - eta) * g0) * (1. + 1.6 * eta * Sigma) *
                (1. + 1.6 * eta * (3. * eta - 2.) * Sigma) +
              0.6 * eta * mu_b);
    s.c_w = M_PI * std::sqrt(3.) * specularity * rho * eps * g0 * std::sqrt(theta) /
            (6. * m.packing_fraction);
    return s;
  }

  // Steps of dt until no velocity changes by more than tolerance * scale in
  // a step (at most max_steps), and checks that it got there.
  template <int dim>
  void
  step_to_steady_velocities(ContinuumBed<dim> &bed,
                            const double       dt,
                            const double       scale,
                            const double       tolerance,
                            const unsigned int max_steps)
  {
    const auto  &u      = bed.solver->velocities();
    double       change = 1.;
    unsigned int steps  = 0;
    while (change > tolerance && steps < max_steps)
      {
        const auto previous = u;
        const auto report   = bed.solver->advance(dt);
        AssertThrow(report.accepted, dealii::ExcMessage(report.failure));
        change = 0.;
        for (const auto i : u.locally_owned_elements())
          change = std::max(change, std::abs(u(i) - previous(i)));
        change /= scale;
        ++steps;
      }
    check_below("relative change of the velocity in the last step", change, tolerance);
  }
} // namespace test

#endif

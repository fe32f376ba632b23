#ifndef flotsam_continuum_phase_fractions_h
#define flotsam_continuum_phase_fractions_h

#include <algorithm>

namespace flotsam::continuum
{
  // The phase fractions that every term of the continuum and the coupling
  // uses at a point, from the interpolated eps_m and eps_p: one definition,
  // so that the pressure forces of the three phases add up to -grad p
  // wherever the state is physical (doc/theory/momentum_budget.md).
  struct PhaseFractions
  {
    double medium;          // eps_m in [0, 1]
    double medium_momentum; // eps_m, at least the dilute limit: the medium
                            // momentum coefficients stay defined without medium
    double particles;       // eps_p >= 0
    double gas;             // 1 - eps_m - eps_p, at least eps_g_min
  };

  inline PhaseFractions
  phase_fractions(const double eps_m,
                  const double eps_p,
                  const double eps_g_min,
                  const double dilute_limit)
  {
    PhaseFractions f;
    f.medium          = std::clamp(eps_m, 0., 1.);
    f.medium_momentum = std::max(f.medium, dilute_limit);
    f.particles       = std::max(eps_p, 0.);
    f.gas             = std::max(1. - f.medium - f.particles, eps_g_min);
    return f;
  }
} // namespace flotsam::continuum

#endif

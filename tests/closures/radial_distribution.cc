// Carnahan-Starling g0 and its regularisation (doc/theory/model.md section
// 3.1): values below the cap eps_c = eps_m,max - 0.005 = 0.595, value and
// slope continuity at the cap, the linear extrapolation above it (finite even
// at eps_m >= 1) and strict monotonicity on 0 <= eps_m <= 1.5.
//
// Reference numbers: literals computed with /usr/bin/python3:
//   cs(x)  = (1-x/2)/(1-x)**3
//   dcs(x) = (2.5-x)/(1-x)**4            (also as -0.5/(1-x)**3
//                                         + 3*(1-x/2)/(1-x)**4)
//   above the cap: cs(0.595) + dcs(0.595)*(x-0.595)

#include <flotsam/closures/kinetic_theory.h>

#include "closure_check.h"

#include <cmath>
#include <iostream>

namespace cl = flotsam::closures;
using closure_check::check;
using closure_check::check_true;

int
main()
{
  const cl::MediumProperties m{2e-4, 4200., 0.9, 0.6};
  const double               tol   = 1e-12;
  const double               eps_c = m.packing_fraction - m.g0_cap_offset;
  const auto g0 = [&](const double e) { return cl::radial_distribution_function(e, m); };

  std::cout << "--- Carnahan-Starling range (eps_m <= 0.595)" << std::endl;
  check("g0(0)", g0(0.), 1., tol);
  check("g0(0.3) dilute", g0(0.3), 2.4781341107871726, tol);
  // (1 - 0.25)/0.5^3 = 6 exactly
  check("g0(0.5) dense", g0(0.5), 6., tol);
  check("g0(0.595) at the cap", g0(0.595), 10.575021498153134, tol);
  check("g0(-0.01) (undershoot clamped)", g0(-0.01), 1., tol);

  std::cout << "--- extrapolation above the cap" << std::endl;
  check("g0(0.62) near/above packing", g0(0.62), 12.345191170310047, tol);
  check("g0(0.7)", g0(0.7), 18.009734121212155, tol);
  check("g0(1.0) (CS itself is infinite)", g0(1.0), 39.25177018709508, tol);
  check("g0(1.2)", g0(1.2), 53.41312756435036, tol);
  check_true("  g0(1.0), g0(1.2) finite",
             std::isfinite(g0(1.0)) && std::isfinite(g0(1.2)));

  std::cout << "--- derivative and continuity at the cap" << std::endl;
  check("dg0/deps(0.595)", cl::carnahan_starling_g0_derivative(0.595, eps_c),
        70.8067868862764, tol);
  check("dg0/deps(0.7) (constant above the cap)",
        cl::carnahan_starling_g0_derivative(0.7, eps_c), 70.8067868862764, tol);
  // dcs(0.5) = 2/0.5**4 = 32
  check("dg0/deps(0.5)", cl::carnahan_starling_g0_derivative(0.5, eps_c), 32.,
        tol);
  const double h = 1e-7;
  // Value jump across the cap: of order slope * 2h = 1.4e-5.
  check("g0(cap+h) - g0(cap-h) vs 2h slope (value continuous)",
        g0(eps_c + h) - g0(eps_c - h), 2. * h * 70.8067868862764, 1e-5);
  // One-sided slopes on either side agree with the analytic slope.
  check("one-sided slope below the cap (FD, h 1e-7)",
        (g0(eps_c) - g0(eps_c - h)) / h, 70.8067868862764, 1e-4);
  check("one-sided slope above the cap (FD, h 1e-7)",
        (g0(eps_c + h) - g0(eps_c)) / h, 70.8067868862764, 1e-6);
  // Central FD of the derivative function elsewhere:
  check("dg0/deps(0.4) vs central FD",
        cl::carnahan_starling_g0_derivative(0.4, eps_c),
        (g0(0.4 + h) - g0(0.4 - h)) / (2. * h), 1e-7);

  std::cout << "--- monotone on 0 <= eps_m <= 1.5" << std::endl;
  {
    bool   increasing = true;
    double min_step   = 1e300;
    double prev       = g0(0.);
    for (unsigned int k = 1; k <= 15000; ++k)
      {
        const double g = g0(1e-4 * k);
        increasing     = increasing && (g > prev) && std::isfinite(g);
        min_step       = std::min(min_step, g - prev);
        prev           = g;
      }
    std::cout << "smallest increase over a step of 1e-4: "
              << std::setprecision(3) << min_step << std::setprecision(10)
              << std::endl;
    check_true("  g0 strictly increasing and finite", increasing);
  }

  return closure_check::finish();
}

// Johnson & Jackson (1987) partial-slip wall closures in the MFIX form
// (doc/theory/model.md section 3.3): the slip coefficient c_w of
//   mu_m du_slip/dn = -c_w u_slip
// and the granular energy flux kappa_m dTheta/dn = production - dissipation,
// at a dense and a dilute state. rho_m = 4200 kg/m^3, eps_m,max = 0.6,
// specularity 0.05, e_w = 0.2.
//
// Reference numbers: literals computed with /usr/bin/python3:
//   cw   = pi*sqrt(3)*sp*rho*em*g*sqrt(th)/(6*emax)
//   prod = pi*sqrt(3)*sp*rho*em*g*sqrt(th)*us**2/(6*emax)
//   diss = pi*sqrt(3)*(1-ew**2)*rho*em*g*th**1.5/(4*emax)

#include <flotsam/closures/kinetic_theory.h>

#include "closure_check.h"

#include <iostream>

namespace cl = flotsam::closures;
using closure_check::check;
using closure_check::check_true;

int
main()
{
  const cl::MediumProperties m{2e-4, 4200., 0.9, 0.6};
  const double               tol = 1e-12, sp = 0.05, ew = 0.2;

  std::cout << "--- dense: eps_m 0.5, Theta 0.01, g0 6, |u_slip| 0.2"
            << std::endl;
  {
    const double g0 = cl::radial_distribution_function(0.5, m);
    check("g0", g0, 6., tol);
    check("c_w [kg/(m^2 s)]",
          cl::johnson_jackson_slip_coefficient(0.5, 0.01, g0, sp, m),
          95.22446662229645, tol);
    const auto q = cl::johnson_jackson_energy_flux(0.5, 0.01, g0, 0.2, sp, ew, m);
    check("production [W/m^2]", q.production, 3.8089786648918587, tol);
    check("dissipation [W/m^2]", q.dissipation, 27.42464638722138, tol);
    check("net flux [W/m^2]", q.total(), -23.61566772232952, tol);
    // production = c_w |u_slip|^2 (the work of the slip stress)
    check("production = c_w |u_slip|^2", q.production,
          cl::johnson_jackson_slip_coefficient(0.5, 0.01, g0, sp, m) * 0.04,
          tol);
  }
  std::cout << "--- dilute: eps_m 0.05, Theta 0.1, |u_slip| 1.5" << std::endl;
  {
    const double g0 = cl::radial_distribution_function(0.05, m);
    check("g0", g0, 1.1371920104971571, tol);
    check("c_w [kg/(m^2 s)]",
          cl::johnson_jackson_slip_coefficient(0.05, 0.1, g0, sp, m),
          5.707305212880578, tol);
    const auto q = cl::johnson_jackson_energy_flux(0.05, 0.1, g0, 1.5, sp, ew, m);
    check("production [W/m^2]", q.production, 12.8414367289813, tol);
    check("dissipation [W/m^2]", q.dissipation, 16.437039013096065, tol);
    check("net flux [W/m^2]", q.total(), -3.595602284114765, tol);
  }
  std::cout << "--- limits" << std::endl;
  {
    const auto q = cl::johnson_jackson_energy_flux(0.5, 0.01, 6., 0.2, sp, 1., m);
    check_true("  e_w = 1: no wall dissipation", q.dissipation == 0.);
    check_true("  Theta = 0: c_w = 0, no flux",
               cl::johnson_jackson_slip_coefficient(0.5, 0., 6., sp, m) == 0. &&
                 cl::johnson_jackson_energy_flux(0.5, 0., 6., 0.2, sp, ew, m)
                     .total() == 0.);
    check_true("  specularity 0: free slip (c_w = 0)",
               cl::johnson_jackson_slip_coefficient(0.5, 0.01, 6., 0., m) == 0.);
  }

  return closure_check::finish();
}

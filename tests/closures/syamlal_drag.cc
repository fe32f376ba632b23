// Syamlal (1987) medium-particle drag D_mp with the Lebowitz (1964) g0_mp
// and the Gera et al. (2004) C1 P* term (doc/theory/model.md M13), at a
// dilute, a dense and a compacted (eps_g < eps_g* = 0.4) state. Magnetite
// d_m = 200 um, rho_m = 4200 kg/m^3; coal d_p = 5 mm, rho_p = 1400 kg/m^3;
// e_mp = 0.9, C_f = 0.1.
//
// Reference numbers: literals computed with /usr/bin/python3, with
//   leb(eg,em,ep,dm,dp) = 1/eg + 3*dm*dp*(em/dm + ep/dp)/(eg**2*(dm+dp))
//   pref = 3*(1+0.9)*(pi/2 + 0.1*pi**2/8)
//   D = pref*em*rm*rp*(dm+dp)**2*leb(...)*w/(2*pi*(rm*dm**3+rp*dp**3))
//       + C1*1e24*max(0,0.4-eg)**10

#include <flotsam/closures/drag.h>
#include <flotsam/closures/kinetic_theory.h>

#include "closure_check.h"

#include <iostream>

namespace cl = flotsam::closures;
using closure_check::check;

int
main()
{
  const double d_m = 2e-4, rho_m = 4200., d_p = 5e-3, rho_p = 1400.;
  const double tol = 1e-12;
  cl::SolidSolidDragParameters par; // e_mp 0.9, C_f 0.1, C1 0
  cl::SolidSolidDragParameters par_c1 = par;
  par_c1.hindrance_coefficient       = 3000.; // s/m^2 (MFIX 0.3 in CGS)

  std::cout << "--- Lebowitz g0_mp" << std::endl;
  // equal diameters reduce to 1/eg + 3 (1 - eg)/(2 eg^2): eg 0.5 -> 5
  check("g0_mp equal sizes (eps_g 0.5, eps_m 0.3, eps_p 0.2)",
        cl::lebowitz_g0(0.5, 0.3, 0.2, 1e-3, 1e-3), 5., tol);
  check("g0_mp dilute (eps_g 0.9, eps_m 0.08, eps_p 0.02)",
        cl::lebowitz_g0(0.9, 0.08, 0.02, d_m, d_p), 1.398860398860399, tol);
  check("g0_mp dense (eps_g 0.45, eps_m 0.5, eps_p 0.05)",
        cl::lebowitz_g0(0.45, 0.5, 0.05, d_m, d_p), 9.373219373219374, tol);
  check("g0_mp compacted (eps_g 0.38, eps_m 0.55, eps_p 0.07)",
        cl::lebowitz_g0(0.38, 0.55, 0.07, d_m, d_p), 13.674621777114853, tol);

  std::cout << "--- D_mp (C1 = 0)" << std::endl;
  check("D_mp dilute (w 0.5)",
        cl::syamlal_drag_per_particle_volume(0.9, 0.08, 0.02, 0.5, d_m, rho_m,
                                             d_p, rho_p, 0., par),
        78117.43990646244, tol);
  check("D_mp dense (w 0.1)",
        cl::syamlal_drag_per_particle_volume(0.45, 0.5, 0.05, 0.1, d_m, rho_m,
                                             d_p, rho_p, 0., par),
        654293.2212124784, tol);
  // P* > 0 below eps_g* does not matter with C1 = 0 (python: the D formula
  // above without the C1 term, 1050005.6781634355)
  const double p_star = cl::frictional_pressure(0.38, 0.4);
  check("D_mp compacted (w 0.1, C1 0)",
        cl::syamlal_drag_per_particle_volume(0.38, 0.55, 0.07, 0.1, d_m, rho_m,
                                             d_p, rho_p, p_star, par),
        1050005.6781634355, tol);

  std::cout << "--- D_mp with the hindrance term C1 P* (C1 = 3000 s/m^2)"
            << std::endl;
  // P* = 1e24*(0.4-0.38)**10 = 10240000.00000009 Pa
  check("P*(eps_g 0.38)", p_star, 10240000.00000009, tol);
  check("D_mp compacted (w 0.1, C1 3000)",
        cl::syamlal_drag_per_particle_volume(0.38, 0.55, 0.07, 0.1, d_m, rho_m,
                                             d_p, rho_p, p_star, par_c1),
        30721050005.67843, tol);
  // Above eps_g* the term vanishes with P*:
  check("D_mp dense (w 0.1, C1 3000, P* = 0)",
        cl::syamlal_drag_per_particle_volume(0.45, 0.5, 0.05, 0.1, d_m, rho_m,
                                             d_p, rho_p,
                                             cl::frictional_pressure(0.45, 0.4),
                                             par_c1),
        654293.2212124784, tol);
  // Linear in the slip (without C1 P*):
  check("D_mp(w 0.2)/D_mp(w 0.1) (dense)",
        cl::syamlal_drag_per_particle_volume(0.45, 0.5, 0.05, 0.2, d_m, rho_m,
                                             d_p, rho_p, 0., par) /
          cl::syamlal_drag_per_particle_volume(0.45, 0.5, 0.05, 0.1, d_m,
                                               rho_m, d_p, rho_p, 0., par),
        2., tol);

  return closure_check::finish();
}

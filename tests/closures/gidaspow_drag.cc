// Gidaspow gas-solid drag (doc/theory/model.md M8, M12): both branches, the
// drag coefficient on both sides of Re = 1000, zero slip, the Huilin &
// Gidaspow (2003) blended switch (continuity across eps_g = 0.8, where the
// sharp form jumps), and D_gp = beta_gp / eps_p computed directly.
//
// Reference numbers: literals computed with /usr/bin/python3 from the
// formulas exactly as written in doc/theory/model.md (each term carrying its
// eps_s factor); the python expressions are given next to each literal.
// rho_g = 1.205 kg/m^3, mu_g = 1.8e-5 Pa s, d_m = 200 um.

#include <flotsam/closures/drag.h>

#include "closure_check.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <string>
#include <utility>

namespace cl = flotsam::closures;
using closure_check::check;
using closure_check::check_true;

int
main()
{
  const cl::GasProperties gas{1.205, 1.8e-5};
  const double            d_m = 2e-4;
  const double            tol = 1e-12;

  std::cout << "--- drag coefficient C_d" << std::endl;
  // Re = 1.205*0.9*1.0*2e-4/1.8e-5 = 12.05
  const double Re1 = cl::particle_reynolds_number(0.9, 1.0, d_m, gas);
  check("Re (eps_g 0.9, w 1, d 200um)", Re1, 12.05, tol);
  // 24/12.05*(1+0.15*12.05**0.687)
  check("C_d(12.05)", cl::drag_coefficient(Re1), 3.6434863861254465, tol);
  // 24/1000*(1+0.15*1000**0.687): the Re <= 1000 branch at its end
  check("C_d(1000)", cl::drag_coefficient(1000.), 0.438288140019997, tol);
  check("C_d(1000.001) (> 1000: constant)", cl::drag_coefficient(1000.001),
        0.44, tol);
  check("C_d(5000)", cl::drag_coefficient(5000.), 0.44, tol);
  check("C_d Re at Re = 0 (finite limit 24)",
        cl::drag_coefficient_times_reynolds(0.), 24., tol);

  std::cout << "--- beta_gm, Ergun branch (eps_g <= 0.8)" << std::endl;
  // eps_g 0.45, eps_m 0.5 (eps_p 0.05, so 1-eps_g = 0.55), w 0.3:
  // 150*0.5*0.55*mu/(0.45*2e-4**2) + 1.75*1.205*0.5*0.3/2e-4
  check("beta dense (eps_g 0.45, eps_m 0.5, w 0.3)",
        cl::gidaspow_beta(0.45, 0.5, 0.3, d_m, gas), 42831.56249999999, tol);
  // eps_g 0.7, eps_m 0.3, w 0.5:
  // 150*0.3*0.3*mu/(0.7*2e-4**2) + 1.75*1.205*0.3*0.5/2e-4
  check("beta (eps_g 0.7, eps_m 0.3, w 0.5)",
        cl::gidaspow_beta(0.7, 0.3, 0.5, d_m, gas), 10260.13392857143, tol);

  std::cout << "--- beta_gm, Wen-Yu branch (eps_g > 0.8)" << std::endl;
  // eps_g 0.9, eps_m 0.1, w 1, Re = 12.05 <= 1000:
  // 0.75*Cd*0.1*0.9*1.205*1.0*0.9**-2.65/2e-4
  check("beta dilute (eps_g 0.9, eps_m 0.1, w 1, Re 12.05)",
        cl::gidaspow_beta(0.9, 0.1, 1.0, d_m, gas), 1959.004010943897, tol);
  // w = 0: C_d w -> 24 mu/(rho_g eps_g d):
  // 0.75*(24*mu/(1.205*0.9*2e-4))*0.1*0.9*1.205*0.9**-2.65/2e-4
  check("beta dilute at zero slip (finite)",
        cl::gidaspow_beta(0.9, 0.1, 0.0, d_m, gas), 1070.8838496142594, tol);

  std::cout << "--- D_gp = beta_gp/eps_p for a 10 mm particle (M12)"
            << std::endl;
  // eps_g 0.95, eps_p 0.03, w 1: Re = 1.205*0.95*1*0.01/1.8e-5 = 635.97
  const double Re5 = cl::particle_reynolds_number(0.95, 1.0, 0.01, gas);
  check("Re (eps_g 0.95, w 1, d 10mm)", Re5, 635.9722222222222, tol);
  check_true("  Re <= 1000", Re5 <= 1000.);
  // beta = 0.75*Cd*0.03*0.95*1.205*1.0*0.95**-2.65/0.01 = 1.5198363684810279,
  // D = beta/0.03
  const double D5 = cl::gidaspow_drag_per_solid_volume(0.95, 1.0, 0.01, gas);
  check("D_gp (Re 636)", D5, 50.66121228270093, tol);
  check("D_gp * eps_p vs beta_gp (Re 636)", D5 * 0.03, 1.5198363684810279,
        tol);
  // w 2: Re = 1271.9 > 1000, C_d = 0.44:
  // beta = 0.75*0.44*0.03*0.95*1.205*2.0*0.95**-2.65/0.01
  const double Re4 = cl::particle_reynolds_number(0.95, 2.0, 0.01, gas);
  check("Re (eps_g 0.95, w 2, d 10mm)", Re4, 1271.9444444444443, tol);
  check_true("  Re > 1000", Re4 > 1000.);
  const double D4 = cl::gidaspow_drag_per_solid_volume(0.95, 2.0, 0.01, gas);
  check("D_gp (Re 1272)", D4, 86.55397819654229, tol);
  check("D_gp * eps_p vs beta_gp (Re 1272)", D4 * 0.03, 2.5966193458962685,
        tol);
  // Ergun branch, 5 mm particle, eps_g 0.6, w 0.4, vanishing eps_p:
  // 150*0.4*mu/(0.6*5e-3**2) + 1.75*1.205*0.4/5e-3 (no eps_p anywhere)
  for (const auto &[eps_p, label] :
       {std::pair<double, const char *>{1e-12, "1e-12"}, {0.05, "0.05"}})
    {
      const double D = cl::gidaspow_drag_per_solid_volume(0.6, 0.4, 5e-3, gas);
      check(std::string("D_gp (eps_g 0.6, d 5mm, eps_p ") + label + ")",
            D, 240.70000000000002, tol);
      // beta_gp written with its eps_p factors, then compared with eps_p D:
      const double beta = 150. * eps_p * 0.4 * 1.8e-5 / (0.6 * 5e-3 * 5e-3) +
                          1.75 * 1.205 * eps_p * 0.4 / 5e-3;
      check("  D_gp * eps_p vs beta_gp", D * eps_p, beta, tol);
    }

  std::cout << "--- switch at eps_g = 0.8 (eps_m 0.2, w 0.5)" << std::endl;
  // Ergun at 0.8: 150*0.2*0.2*mu/(0.8*2e-4**2) + 1.75*1.205*0.2*0.5/2e-4
  //   = 4429.375
  // Wen-Yu at 0.8: Re = 1.205*0.8*0.5*2e-4/1.8e-5,
  //   0.75*Cd*0.2*0.8*1.205*0.5*0.8**-2.65/2e-4 = 4316.645481519164
  const double h       = 1e-9;
  const double below_s = cl::gidaspow_beta(0.8 - h, 0.2, 0.5, d_m, gas);
  const double at_s    = cl::gidaspow_beta(0.8, 0.2, 0.5, d_m, gas);
  const double above_s = cl::gidaspow_beta(0.8 + h, 0.2, 0.5, d_m, gas);
  check("sharp at eps_g = 0.8 (Ergun)", at_s, 4429.375, tol);
  check("sharp at eps_g = 0.8 + 1e-9 (Wen-Yu)", above_s, 4316.645481519164,
        1e-7);
  // The jump is a property of the correlation: Wen-Yu - Ergun at 0.8.
  check("sharp jump beta(0.8+1e-9) - beta(0.8-1e-9)", above_s - below_s,
        4316.645481519164 - 4429.375, 1e-5);
  const auto   blend   = cl::DragSwitch::arctan_blend;
  const double below_b = cl::gidaspow_beta(0.8 - h, 0.2, 0.5, d_m, gas, blend);
  const double at_b    = cl::gidaspow_beta(0.8, 0.2, 0.5, d_m, gas, blend);
  const double above_b = cl::gidaspow_beta(0.8 + h, 0.2, 0.5, d_m, gas, blend);
  // phi(0.8) = 1/2: the mean of the two branches, 4373.010240759582
  check("blended at eps_g = 0.8 (mean of branches)", at_b, 4373.010240759582,
        tol);
  std::cout << "blended jump beta(0.8+1e-9) - beta(0.8-1e-9): "
            << std::scientific << std::setprecision(1)
            << above_b - below_b << std::defaultfloat
            << " (sharp: " << std::setprecision(10) << above_s - below_s
            << ")" << std::endl;
  // Continuity: the change over 2e-9 is of order |d beta/d eps_g| 2e-9,
  // about 262.5/pi * 113 * 2e-9 = 2e-5 here, against a jump of 113.
  check_true("  blended |jump| < 1e-3 (sharp |jump| = 113)",
             std::abs(above_b - below_b) < 1e-3);
  // A coarser look: blended beta is continuous and monotone in eps_g across
  // the switch (eps_g 0.79 ... 0.81 in steps of 1e-4).
  {
    double max_step = 0., prev = cl::gidaspow_beta(0.79, 0.2, 0.5, d_m, gas, blend);
    bool   monotone = true;
    for (unsigned int k = 1; k <= 200; ++k)
      {
        const double eg = 0.79 + 1e-4 * k;
        const double b  = cl::gidaspow_beta(eg, 0.2, 0.5, d_m, gas, blend);
        max_step        = std::max(max_step, std::abs(b - prev));
        monotone        = monotone && (b < prev);
        prev            = b;
      }
    std::cout << "blended, eps_g 0.79..0.81 step 1e-4: largest change "
              << std::setprecision(3) << max_step << std::setprecision(10)
              << std::endl;
    // Smooth variation alone is about 3 per step here (the Ergun viscous term
    // and the blend weight, slope -262.5/pi * 113 ~ -9.4e3).
    check_true("  blended largest change < 10 (sharp jump 113)", max_step < 10.);
    check_true("  blended decreasing in eps_g at fixed eps_m", monotone);
  }

  std::cout << "--- blended values away from the switch" << std::endl;
  // eps_g 0.45: phi = 0.5 + atan(262.5*(0.55-0.2))/pi = 0.9965355394056129,
  //   (1-phi)*WenYu(0.45) + phi*42831.56249999999, WenYu(0.45) =
  //   0.75*Cd(Re)*0.5*0.45*1.205*0.3*0.45**-2.65/2e-4, Re =
  //   1.205*0.45*0.3*2e-4/1.8e-5
  check("phi(eps_g 0.45)", cl::huilin_gidaspow_blend_weight(0.45),
        0.9965355394056129, tol);
  check("blended (eps_g 0.45, eps_m 0.5, w 0.3)",
        cl::gidaspow_beta(0.45, 0.5, 0.3, d_m, gas, blend), 42825.83660338404,
        tol);
  // eps_g 0.9: phi = 0.5 + atan(262.5*(0.1-0.2))/pi = 0.012120230019730394,
  //   (1-phi)*1959.004010943897 + phi*(150*0.1*0.1*mu/(0.9*2e-4**2)
  //   + 1.75*1.205*0.1*1.0/2e-4)
  check("blended (eps_g 0.9, eps_m 0.1, w 1)",
        cl::gidaspow_beta(0.9, 0.1, 1.0, d_m, gas, blend), 1957.1298717635334,
        tol);

  return closure_check::finish();
}

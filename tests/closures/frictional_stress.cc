// Frictional pressure P* (MFIX form) and its derivative dP*/d eps_m, the
// deviatoric strain-rate invariant I_2D and the Schaeffer (1987) frictional
// viscosity with its 100 Pa s cap and the I_2D -> 0 guard (doc/theory/model.md
// 3.1). eps_g* = 0.4, phi = 30 deg.
//
// Reference numbers: literals computed with /usr/bin/python3:
//   P*      = 1e24*max(0,0.4-eg)**10
//   dP*/dem = 10*1e24*max(0,0.4-eg)**9
//   (0.4 - 0.39 = 0.010000000000000009 in binary, hence the 1e4*(1+9e-15))

#include <deal.II/base/tensor.h>

#include <flotsam/closures/kinetic_theory.h>

#include "closure_check.h"

#include <cmath>
#include <iostream>
#include <string>
#include <utility>

namespace cl = flotsam::closures;
using closure_check::check;
using closure_check::check_true;
using closure_check::check_zero;
using dealii::Tensor;

int
main()
{
  const double tol    = 1e-12;
  const double eg_s   = 0.4;
  const double phi    = M_PI / 6.;

  std::cout << "--- P* = 1e24 max(0, eps_g* - eps_g)^10" << std::endl;
  check_true("  P*(0.45) = 0 (above eps_g*)", cl::frictional_pressure(0.45, eg_s) == 0.);
  check_true("  P*(0.4) = 0", cl::frictional_pressure(0.4, eg_s) == 0.);
  check("P*(0.39)", cl::frictional_pressure(0.39, eg_s), 10000.000000000087, tol);
  check("P*(0.38)", cl::frictional_pressure(0.38, eg_s), 10240000.00000009, tol);
  check("P*(0.35)", cl::frictional_pressure(0.35, eg_s), 97656250000.00085, tol);

  std::cout << "--- dP*/d eps_m = 1e25 max(0, eps_g* - eps_g)^9" << std::endl;
  check_true("  dP*/deps_m(0.45) = 0",
             cl::frictional_pressure_derivative(0.45, eg_s) == 0.);
  check("dP*/deps_m(0.39)", cl::frictional_pressure_derivative(0.39, eg_s),
        10000000.000000078, tol);
  check("dP*/deps_m(0.38)", cl::frictional_pressure_derivative(0.38, eg_s),
        5120000000.00004, tol);
  check("dP*/deps_m(0.35)", cl::frictional_pressure_derivative(0.35, eg_s),
        19531250000000.152, tol);
  // Central finite difference in eps_m at fixed eps_p: eps_g = eg - h when
  // eps_m = em + h. Truncation error ~ h^2 P'''/6 / P' = 12 h^2/(0.4-eg)^2.
  for (const auto &[eg, label] : {std::pair<double, const char *>{0.39, "0.39"},
                                  {0.38, "0.38"},
                                  {0.35, "0.35"}})
    {
      const double h  = 1e-7;
      const double fd = (cl::frictional_pressure(eg - h, eg_s) -
                         cl::frictional_pressure(eg + h, eg_s)) /
                        (2. * h);
      check(std::string("dP*/deps_m(") + label +
              ") vs central FD (h 1e-7)",
            cl::frictional_pressure_derivative(eg, eg_s), fd, 1e-6);
    }

  std::cout << "--- I_2D" << std::endl;
  {
    // 3D grad u = [[1,2,0],[0,-1,4],[2,0,3]]: D11 1, D22 -1, D33 3,
    // D12 1, D23 2, D13 1:
    // (1/6)((1+1)**2+(-1-3)**2+(3-1)**2) + 1 + 4 + 1 = 10;
    // also (1/2) D':D' with D' diag (0,-2,2): (8 + 2*6)/2 = 10.
    Tensor<2, 3> g;
    g[0][0] = 1.;
    g[0][1] = 2.;
    g[1][1] = -1.;
    g[1][2] = 4.;
    g[2][0] = 2.;
    g[2][2] = 3.;
    check("I_2D 3D", cl::deviatoric_strain_rate_invariant(g), 10., tol);
    // 2D (plane strain, D33 = 0): diag(2, 0): D' = (4/3, -2/3, -2/3),
    // (1/2)(16+4+4)/9 = 4/3
    Tensor<2, 2> g2;
    g2[0][0] = 2.;
    check("I_2D 2D uniaxial diag(2,0)", cl::deviatoric_strain_rate_invariant(g2),
          4. / 3., tol);
    // 2D simple shear du_x/dy = 200: D12 = 100, I_2D = 1e4
    Tensor<2, 2> s;
    s[0][1] = 200.;
    check("I_2D 2D simple shear 200/s", cl::deviatoric_strain_rate_invariant(s),
          1e4, tol);
    // pure rotation has no strain rate
    Tensor<2, 2> w;
    w[0][1] = 3.;
    w[1][0] = -3.;
    check_zero("I_2D rigid rotation", cl::deviatoric_strain_rate_invariant(w),
               1e-15);
  }

  std::cout << "--- Schaeffer mu_fr = P* sin(phi)/(2 sqrt(I_2D)), cap 100 Pa s"
            << std::endl;
  {
    const double p = cl::frictional_pressure(0.39, eg_s); // 1e4 Pa
    // 1e4*0.5/(2*sqrt(1e4)) = 25 (python: 24.999999999999996)
    check("mu_fr (P* 1e4, I_2D 1e4)",
          cl::schaeffer_frictional_viscosity(p, 1e4, phi), 24.999999999999996,
          tol);
    // 1e4*0.5/(2*sqrt(25)) = 500 > 100: capped
    check("mu_fr (P* 1e4, I_2D 25): capped",
          cl::schaeffer_frictional_viscosity(p, 25., phi), 100., tol);
    // exactly at the cap: I_2D = (P* sin phi / 200)^2 = 625
    check("mu_fr (P* 1e4, I_2D 625): at the cap",
          cl::schaeffer_frictional_viscosity(1e4, 625., phi), 100., tol);
    check("mu_fr (P* 1e4, I_2D 0): guarded",
          cl::schaeffer_frictional_viscosity(p, 0., phi), 100., tol);
    check("mu_fr (P* 1e4, I_2D -1e-30 round-off): guarded",
          cl::schaeffer_frictional_viscosity(p, -1e-30, phi), 100., tol);
    check_true("  mu_fr = 0 where P* = 0 (eps_g >= eps_g*), also at I_2D 0",
               cl::schaeffer_frictional_viscosity(
                 cl::frictional_pressure(0.45, eg_s), 0., phi) == 0.);
    check_true("  mu_fr finite for I_2D = 0",
               std::isfinite(cl::schaeffer_frictional_viscosity(p, 0., phi)));
  }

  return closure_check::finish();
}

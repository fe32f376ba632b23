// Lun et al. (1984) granular pressure, viscosity, bulk term, conductivity and
// collisional dissipation in the MFIX form (doc/theory/model.md section 3.1),
// at a dilute, a dense and a near-packing state, plus the beta = 0 limit
// (mu* = mu_dil, kappa* = kappa_dil). d_m = 200 um, rho_m = 4200 kg/m^3,
// e = 0.9, alpha = 1.6. The gas interaction enters as D = beta_gm/eps_m.
//
// Reference numbers: literals computed with /usr/bin/python3, writing every
// formula of doc/theory/model.md 3.1 out with beta = D*em (so the division by
// eps_m of the formula is performed as written),
// g0 = cs(em) = (1-em/2)/(1-em)**3, eta = 0.95, S = em*g:
//   P    = rho*em*th*(1+4*eta*em*g)
//   mud  = 5/96*rho*d*sqrt(pi*th);  mub = 256/(5*pi)*mud*em*S
//   mus  = rho*em*g*th*mud/(rho*S*th + 2*beta*mud/(rho*em))
//   mu   = (2+1.6)/3*(mus/(eta*(2-eta)*g)*(1+8/5*eta*S)
//          *(1+8/5*eta*(3*eta-2)*S) + 3/5*eta*mub)
//   lam  = eta*mub - 2/3*mu
//   kd   = 75*rho*d*sqrt(pi*th)/(48*eta*(41-33*eta))
//   ks   = rho*em*g*th*kd/(rho*S*th + 1.2*beta*kd/(rho*em))
//   ka   = ks/g*((1+12/5*eta*S)*(1+12/5*eta**2*(4*eta-3)*S)
//          + 64/(25*pi)*(41-33*eta)*(eta*S)**2)
//   ga   = 48/sqrt(pi)*eta*(1-eta)*rho*em*S*th**1.5/d

#include <flotsam/closures/kinetic_theory.h>

#include "closure_check.h"

#include <iostream>
#include <string>

namespace cl = flotsam::closures;
using closure_check::check;
using closure_check::check_true;

namespace
{
  struct State
  {
    const char *name;
    double      eps_m, theta, D;
    double      g0, p, mu, lambda, kappa, gamma; // python references
  };
} // namespace

int
main()
{
  const cl::MediumProperties m{2e-4, 4200., 0.9, 0.6};
  const double               tol = 1e-12;

  const State states[] = {
    {"dilute (eps_m 0.05, Theta 1e-2, D 5e3)", 0.05, 0.01, 5000.,
     1.1371920104971571, 2.5537396121883655, 0.009739337431192154,
     -0.006151564737008536, 0.027781356593233192, 76.79854885190244},
    {"dense (eps_m 0.5, Theta 1e-3, D 1e5)", 0.5, 1e-3, 1e5, 6.0, 26.04,
     0.05421039637009102, 0.020808977540869106, 0.1477289061365519,
     1281.3579402209216},
    {"near packing (eps_m 0.595, Theta 1e-4, D 2e5)", 0.595, 1e-4, 2e5,
     10.575021498153134, 6.2250398894703265, 0.040639130466365914,
     0.0178554021674874, 0.10546769910106898, 101.1333505763956}};

  for (const auto &s : states)
    {
      std::cout << "--- " << s.name << std::endl;
      const double g0 = cl::radial_distribution_function(s.eps_m, m);
      check("g0", g0, s.g0, tol);
      check("P_kin [Pa]", cl::lun_granular_pressure(s.eps_m, s.theta, g0, m),
            s.p, tol);
      const auto c = cl::lun_transport_coefficients(s.eps_m, s.theta, g0, s.D, m);
      check("mu_m [Pa s]", c.mu, s.mu, tol);
      check("lambda_m [Pa s]", c.lambda, s.lambda, tol);
      check("kappa_m [kg/(m s)]", c.kappa, s.kappa, tol);
      check("gamma_m [W/m^3]",
            cl::lun_collisional_dissipation(s.eps_m, s.theta, g0, m), s.gamma,
            tol);
    }

  std::cout << "--- beta = 0 (eps_m 0.3, Theta 0.02): mu* = mu_dil" << std::endl;
  {
    const double g0 = cl::radial_distribution_function(0.3, m);
    const auto   c  = cl::lun_transport_coefficients(0.3, 0.02, g0, 0., m);
    // as above with mus -> mud and ks -> kd
    check("mu_m", c.mu, 0.049496909376940214, tol);
    check("kappa_m", c.kappa, 0.1461086597454433, tol);
  }

  std::cout << "--- Theta = 0" << std::endl;
  {
    const auto c = cl::lun_transport_coefficients(0.5, 0., 6., 1e5, m);
    check_true("  mu, lambda, kappa = 0", c.mu == 0. && c.lambda == 0. &&
                                              c.kappa == 0.);
    check_true("  P_kin, gamma = 0",
               cl::lun_granular_pressure(0.5, 0., 6., m) == 0. &&
                 cl::lun_collisional_dissipation(0.5, 0., 6., m) == 0.);
  }

  return closure_check::finish();
}

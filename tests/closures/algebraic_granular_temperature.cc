// MFIX algebraic granular temperature (doc/theory/model.md section 3.1):
// K1..K4, the positive root sqrt(Theta) of
//   K4 eps_m Theta + K1 eps_m (tr D) sqrt(Theta) - (K2 (tr D)^2 + 2 K3 D:D) = 0,
// and P_kin = K1 eps_m^2 Theta, mu = K3 eps_m sqrt(Theta),
// lambda = K2 eps_m sqrt(Theta), for simple shear (tr D = 0), a compressing
// (tr D < 0), an expanding (tr D > 0, the cancellation-free branch) and a 3D
// near-packing state. d_m = 200 um, rho_m = 4200 kg/m^3, e = 0.9.
//
// Reference numbers: literals computed with /usr/bin/python3 using the
// textbook quadratic formula (not the implementation's cancellation-free
// form), g = cs(em) = (1-em/2)/(1-em)**3, D = (G + G^T)/2:
//   K1 = 2*(1+e)*rho*g
//   K3 = d*rho/2*(sqrt(pi)/(3*(3-e))*(0.5*(3*e+1)+0.4*(1+e)*(3*e-1)*em*g)
//        + 8*em*g*(1+e)/(5*sqrt(pi)))
//   K2 = 4*d*rho*(1+e)*em*g/(3*sqrt(pi)) - 2/3*K3
//   K4 = 12*(1-e*e)*rho*g/(d*sqrt(pi))
//   x  = (-K1*em*tr + sqrt((K1*em*tr)**2 + 4*K4*em*(K2*tr**2+2*K3*dd)))
//        / (2*K4*em);  theta = x*x
// The residual of the quadratic is evaluated here with separately written
// K's, relative to the largest of its three terms.

#include <deal.II/base/tensor.h>

#include <flotsam/closures/kinetic_theory.h>

#include "closure_check.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <utility>

namespace cl = flotsam::closures;
using closure_check::check;
using closure_check::check_true;
using closure_check::check_zero;
using dealii::Tensor;

namespace
{
  const cl::MediumProperties m{2e-4, 4200., 0.9, 0.6};

  struct Reference
  {
    double theta, p, mu, lambda;
  };

  template <int dim>
  void
  run(const std::string &name, const double eps_m, const Tensor<2, dim> &G,
      const Reference &ref)
  {
    std::cout << "--- " << name << std::endl;
    const double g0 = cl::radial_distribution_function(eps_m, m);
    const auto   s  = cl::algebraic_granular_temperature(eps_m, g0, G, m);
    check("Theta [m^2/s^2]", s.theta, ref.theta, 1e-12);
    check("P_kin [Pa]", s.p_kin, ref.p, 1e-12);
    check("mu [Pa s]", s.mu, ref.mu, 1e-12);
    check("lambda [Pa s]", s.lambda, ref.lambda, 1e-12);
    check_true("  Theta > 0", s.theta > 0.);

    // Residual with independently written coefficients.
    double tr = 0., dd = 0.;
    for (unsigned int i = 0; i < dim; ++i)
      tr += G[i][i];
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int j = 0; j < dim; ++j)
        dd += 0.25 * (G[i][j] + G[j][i]) * (G[i][j] + G[j][i]);
    const double e = 0.9, rho = 4200., d = 2e-4, sp = std::sqrt(M_PI);
    const double K1 = 2. * 1.9 * rho * g0;
    const double K3 = d * rho / 2. *
                      (sp / (3. * 2.1) * (0.5 * 3.7 + 0.4 * 1.9 * 1.7 * eps_m * g0) +
                       8. * eps_m * g0 * 1.9 / (5. * sp));
    const double K2 = 4. * d * rho * 1.9 * eps_m * g0 / (3. * sp) - 2. / 3. * K3;
    const double K4 = 12. * (1. - e * e) * rho * g0 / (d * sp);
    const double t1 = K4 * eps_m * s.theta;
    const double t2 = K1 * eps_m * tr * std::sqrt(s.theta);
    const double t3 = K2 * tr * tr + 2. * K3 * dd;
    const double scale = std::max({std::abs(t1), std::abs(t2), std::abs(t3)});
    check_zero("quadratic residual / largest term", (t1 + t2 - t3) / scale,
               1e-12);
  }
} // namespace

int
main()
{
  {
    Tensor<2, 2> G; // simple shear du_x/dy = 10/s
    G[0][1] = 10.;
    run("simple shear 10/s, eps_m 0.5 (tr D 0, D:D 50)", 0.5, G,
        {3.5015668585563523e-06, 0.08382751059383907, 0.002654997394065897,
         0.0015999183759611618});
  }
  {
    Tensor<2, 2> G;
    G[0][0] = -1.;
    G[0][1] = 3.;
    G[1][0] = 0.5;
    G[1][1] = -0.5;
    run("compressing, eps_m 0.3 (tr D -1.5, D:D 7.375)", 0.3, G,
        {1.8911858309896841e-06, 0.0067318496457392, 0.00035795634032554383,
         0.00012960256121314896});
  }
  {
    Tensor<2, 2> G;
    G[0][0] = 2.;
    G[0][1] = 1.;
    G[1][0] = 1.;
    G[1][1] = 1.;
    run("expanding, eps_m 0.05 (tr D 3, D:D 7, K2 < 0)", 0.05, G,
        {5.195460174509571e-07, 2.3573860847220713e-05, 9.667397101232079e-06,
         -3.984662902715184e-06});
  }
  {
    Tensor<2, 3> G;
    G[0][0] = 0.5;
    G[0][1] = 2.;
    G[1][1] = -1.;
    G[1][2] = 4.;
    G[2][0] = 1.;
    G[2][2] = 0.3;
    run("3D, near packing eps_m 0.59 (tr D -0.2, D:D 11.84)", 0.59, G,
        {9.106908510156883e-07, 0.051754179852399725, 0.00308964434252465,
         0.0020198949802202057});
  }

  std::cout << "--- degenerate states" << std::endl;
  {
    const double g0 = cl::radial_distribution_function(0.5, m);
    const auto   s  = cl::algebraic_granular_temperature(0.5, g0, 0., 0., m);
    check_true("  no deformation: Theta = 0", s.theta == 0. && s.mu == 0.);
    // pure expansion/compression with D:D = (tr D)^2/3 (3D isotropic) gives
    // c = (tr D)^2 4 d rho (1+e) eps g0/(3 sqrt(pi)) >= 0: a real root
    for (const auto &[tr, label] : {std::pair<double, const char *>{-3., "-3"},
                                    {3., "3"}})
      {
        const auto s2 =
          cl::algebraic_granular_temperature(0.5, g0, tr, tr * tr / 3., m);
        check_true(std::string("  isotropic tr D ") + label +
                     ": Theta finite and > 0",
                   std::isfinite(s2.theta) && s2.theta > 0.);
      }
    const auto s3 = cl::algebraic_granular_temperature(0., 1., 3., 7., m);
    check_true("  eps_m = 0: all zero", s3.theta == 0. && s3.p_kin == 0.);
  }

  return closure_check::finish();
}

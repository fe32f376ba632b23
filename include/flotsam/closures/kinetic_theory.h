#ifndef flotsam_closures_kinetic_theory_h
#define flotsam_closures_kinetic_theory_h

#include <deal.II/base/tensor.h>

#include <algorithm>
#include <cmath>

// Kinetic theory of granular flow, frictional stress and Johnson-Jackson wall
// closures for the medium (doc/theory/model.md sections 3.1 and 3.3). Pure
// functions, SI units: Theta [m^2/s^2], pressures [Pa], viscosities [Pa s],
// conductivity kappa [kg/(m s)], dissipation gamma [W/m^3 = kg/(m s^3)].
// See doc/theory/closures.md.
namespace flotsam::closures
{
  struct MediumProperties
  {
    double diameter;         // d_m [m]
    double density;          // rho_m [kg/m^3]
    double restitution;      // e (particle-particle) [-]
    double packing_fraction; // eps_m,max = 1 - eps_g* [-]
    // g0 follows Carnahan-Starling up to eps_m,max - g0_cap_offset and is
    // extrapolated linearly (C1) above (carnahan_starling_g0).
    double g0_cap_offset = 0.005;
  };

  // ---------------------------------------------------------------- g0

  // Carnahan & Starling (1969), J. Chem. Phys. 51:635, hard-sphere radial
  // distribution function at contact, regularised [-]:
  //   g0 = (1 - eps/2) / (1 - eps)^3                       for eps <= eps_c,
  //   g0 = g0_CS(eps_c) + g0_CS'(eps_c) (eps - eps_c)      for eps >  eps_c,
  //   g0_CS'(eps) = (5/2 - eps) / (1 - eps)^4,
  // so g0 is continuous with a continuous, positive slope: finite and
  // strictly increasing for every eps > eps_c (even eps >= 1). Negative eps
  // (undershoot) is clamped to 0, giving g0 = 1.
  inline double
  carnahan_starling_g0(const double eps, const double eps_c)
  {
    const double e = std::max(eps, 0.);
    if (e <= eps_c)
      {
        const double q = 1. - e;
        return (1. - 0.5 * e) / (q * q * q);
      }
    const double q  = 1. - eps_c;
    const double g  = (1. - 0.5 * eps_c) / (q * q * q);
    const double dg = (2.5 - eps_c) / (q * q * q * q);
    return g + dg * (e - eps_c);
  }

  // d g0 / d eps of carnahan_starling_g0 [-] (0 for eps < 0).
  inline double
  carnahan_starling_g0_derivative(const double eps, const double eps_c)
  {
    if (eps < 0.)
      return 0.;
    const double q = 1. - std::min(eps, eps_c);
    return (2.5 - std::min(eps, eps_c)) / (q * q * q * q);
  }

  inline double
  radial_distribution_function(const double eps_m, const MediumProperties &m)
  {
    return carnahan_starling_g0(eps_m, m.packing_fraction - m.g0_cap_offset);
  }

  // ------------------------------------------- Lun et al. (1984) KTGF
  // Lun, Savage, Jeffrey & Chepurniy (1984), J. Fluid Mech. 140:223, in the
  // form of the MFIX theory guide (Syamlal, Rogers & O'Brien 1993;
  // Benyahia et al. 2012), with eta = (1 + e)/2 and Sigma = eps_m g0.
  // Every function takes g0 as an argument so that callers evaluate it once.

  // Kinetic + collisional granular pressure [Pa]:
  //   P_kin = rho_m eps_m Theta (1 + 4 eta eps_m g0).
  inline double
  lun_granular_pressure(const double            eps_m,
                        const double            theta,
                        const double            g0,
                        const MediumProperties &m)
  {
    const double eta = 0.5 * (1. + m.restitution);
    return m.density * eps_m * theta * (1. + 4. * eta * eps_m * g0);
  }

  struct LunTransportCoefficients
  {
    double mu;     // shear viscosity mu_m [Pa s]
    double lambda; // coefficient of (div u_m) I in tau_m [Pa s]
    double kappa;  // granular conductivity kappa_m [kg/(m s)]
  };

  // Lun et al. (1984) shear viscosity, bulk term and conductivity, with the
  // gas-interaction reduction of Gidaspow (1994) (mu*, kappa*) as in MFIX:
  //   mu_dil = (5/96) rho_m d_m sqrt(pi Theta)
  //   mu_b   = (256/(5 pi)) mu_dil eps_m Sigma
  //   mu*    = rho_m eps_m g0 Theta mu_dil
  //            / (rho_m Sigma Theta + 2 beta mu_dil / (rho_m eps_m))
  //   mu_m   = ((2 + alpha)/3) [ mu*/(eta (2 - eta) g0)
  //              (1 + (8/5) eta Sigma)(1 + (8/5) eta (3 eta - 2) Sigma)
  //              + (3/5) eta mu_b ]
  //   lambda = eta mu_b - (2/3) mu_m
  //   kappa_dil = 75 rho_m d_m sqrt(pi Theta) / (48 eta (41 - 33 eta))
  //   kappa* = rho_m eps_m g0 Theta kappa_dil
  //            / (rho_m Sigma Theta + 1.2 beta kappa_dil / (rho_m eps_m))
  //   kappa_m = (kappa*/g0) [ (1 + (12/5) eta Sigma)
  //              (1 + (12/5) eta^2 (4 eta - 3) Sigma)
  //              + (64/(25 pi)) (41 - 33 eta) (eta Sigma)^2 ]
  // drag_per_volume is beta_gm / eps_m [kg/(m^3 s)]
  // (gidaspow_drag_per_solid_volume), so beta/(rho_m eps_m) is evaluated as
  // drag_per_volume / rho_m without a division by eps_m. alpha = 1.6.
  // Theta <= 0 gives zero coefficients.
  inline LunTransportCoefficients
  lun_transport_coefficients(const double            eps_m,
                             const double            theta,
                             const double            g0,
                             const double            drag_per_volume,
                             const MediumProperties &m,
                             const double            alpha = 1.6)
  {
    if (theta <= 0.)
      return {0., 0., 0.};
    const double eta   = 0.5 * (1. + m.restitution);
    const double rho   = m.density;
    const double sigma = eps_m * g0;
    const double sq    = std::sqrt(M_PI * theta);

    const double mu_dil = 5. / 96. * rho * m.diameter * sq;
    const double mu_b   = 256. / (5. * M_PI) * mu_dil * eps_m * sigma;
    const double mu_den =
      rho * sigma * theta + 2. * drag_per_volume * mu_dil / rho;
    const double mu_star =
      (mu_den > 0.) ? rho * eps_m * g0 * theta * mu_dil / mu_den : mu_dil;
    const double mu = (2. + alpha) / 3. *
                      (mu_star / (eta * (2. - eta) * g0) *
                         (1. + 1.6 * eta * sigma) *
                         (1. + 1.6 * eta * (3. * eta - 2.) * sigma) +
                       0.6 * eta * mu_b);
    const double lambda = eta * mu_b - 2. / 3. * mu;

    const double k_dil =
      75. * rho * m.diameter * sq / (48. * eta * (41. - 33. * eta));
    const double k_den =
      rho * sigma * theta + 1.2 * drag_per_volume * k_dil / rho;
    const double k_star =
      (k_den > 0.) ? rho * eps_m * g0 * theta * k_dil / k_den : k_dil;
    const double es    = eta * sigma;
    const double kappa = k_star / g0 *
                         ((1. + 2.4 * es) *
                            (1. + 2.4 * eta * eta * (4. * eta - 3.) * sigma) +
                          64. / (25. * M_PI) * (41. - 33. * eta) * es * es);
    return {mu, lambda, kappa};
  }

  // Collisional dissipation of granular energy (Lun et al. 1984) [W/m^3]:
  //   gamma_m = (48/sqrt(pi)) eta (1 - eta) rho_m eps_m Sigma Theta^{3/2} / d_m
  inline double
  lun_collisional_dissipation(const double            eps_m,
                              const double            theta,
                              const double            g0,
                              const MediumProperties &m)
  {
    const double eta = 0.5 * (1. + m.restitution);
    const double t   = std::max(theta, 0.);
    return 48. / std::sqrt(M_PI) * eta * (1. - eta) * m.density * eps_m *
           eps_m * g0 * t * std::sqrt(t) / m.diameter;
  }

  // --------------------------------------------------- frictional stress

  // Frictional pressure, MFIX form (Syamlal, Rogers & O'Brien 1993; the
  // MFIX 1e25 dyn/cm^2 = 1e24 Pa) [Pa]:
  //   P* = 1e24 max(0, eps_g* - eps_g)^10.
  inline double
  frictional_pressure(const double eps_g, const double eps_g_star)
  {
    const double x  = std::max(0., eps_g_star - eps_g);
    const double x2 = x * x;
    const double x4 = x2 * x2;
    return 1e24 * x4 * x4 * x2;
  }

  // dP*/d eps_m at fixed eps_p (eps_g = 1 - eps_m - eps_p) [Pa]:
  //   dP*/d eps_m = -dP*/d eps_g = 1e25 max(0, eps_g* - eps_g)^9.
  inline double
  frictional_pressure_derivative(const double eps_g, const double eps_g_star)
  {
    const double x  = std::max(0., eps_g_star - eps_g);
    const double x2 = x * x;
    const double x4 = x2 * x2;
    return 1e25 * x4 * x4 * x;
  }

  // Second invariant of the deviatoric strain rate [1/s^2], as in MFIX:
  //   I_2D = (1/6)[(D11-D22)^2 + (D22-D33)^2 + (D33-D11)^2]
  //          + D12^2 + D23^2 + D13^2  = (1/2) D':D',
  // with D = sym(grad u) (only the symmetric part of the argument is used).
  // For dim < 3 the missing components are zero (plane strain: D33 = 0
  // still enters the deviator).
  template <int dim>
  inline double
  deviatoric_strain_rate_invariant(const dealii::Tensor<2, dim> &grad_u)
  {
    double d[3][3] = {{0., 0., 0.}, {0., 0., 0.}, {0., 0., 0.}};
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int j = 0; j < dim; ++j)
        d[i][j] = 0.5 * (grad_u[i][j] + grad_u[j][i]);
    const double a = d[0][0] - d[1][1], b = d[1][1] - d[2][2],
                 c = d[2][2] - d[0][0];
    return (a * a + b * b + c * c) / 6. + d[0][1] * d[0][1] +
           d[1][2] * d[1][2] + d[0][2] * d[0][2];
  }

  // Schaeffer (1987), J. Differential Equations 66:19, frictional viscosity
  // [Pa s]:
  //   mu_fr = min(P* sin(phi) / (2 sqrt(I_2D)), mu_fr,max),
  // phi the angle of internal friction [rad] (30 deg in doc/theory/model.md),
  // mu_fr,max = 100 Pa s (MFIX's 1000 poise). The cap is tested before
  // dividing, so I_2D -> 0 (including I_2D = 0) returns the cap when
  // P* > 0, and P* = 0 returns 0.
  inline double
  schaeffer_frictional_viscosity(const double p_star,
                                 const double I_2D,
                                 const double friction_angle,
                                 const double mu_max = 100.)
  {
    if (p_star <= 0.)
      return 0.;
    const double num = p_star * std::sin(friction_angle);
    const double den = 2. * std::sqrt(std::max(I_2D, 0.));
    return (num >= mu_max * den) ? mu_max : num / den;
  }

  // ---------------------------------------- algebraic granular temperature

  struct AlgebraicGranularState
  {
    double theta;  // [m^2/s^2]
    double p_kin;  // K1 eps_m^2 Theta [Pa]
    double mu;     // K3 eps_m sqrt(Theta) [Pa s]
    double lambda; // K2 eps_m sqrt(Theta) [Pa s]
  };

  // MFIX's algebraic granular energy (local equilibrium of production and
  // dissipation; Syamlal, Rogers & O'Brien 1993; Benyahia et al. 2012):
  //   K1 = 2 (1 + e) rho_m g0
  //   K3 = (d_m rho_m/2) [ sqrt(pi)/(3 (3 - e)) (1/2 (3e + 1)
  //         + 0.4 (1 + e)(3e - 1) eps_m g0) + 8 eps_m g0 (1 + e)/(5 sqrt(pi)) ]
  //   K2 = 4 d_m rho_m (1 + e) eps_m g0 / (3 sqrt(pi)) - (2/3) K3
  //   K4 = 12 (1 - e^2) rho_m g0 / (d_m sqrt(pi))
  // and sqrt(Theta) = x >= 0 is the positive root of
  //   a x^2 + b x - c = 0,  a = K4 eps_m, b = K1 eps_m tr D,
  //   c = K2 (tr D)^2 + 2 K3 D:D,
  // evaluated without cancellation (x = 2c/(b + sqrt(b^2 + 4ac)) for b > 0).
  // c >= 0 for every symmetric D (D:D >= (tr D)^2/3), so x is real, >= 0.
  // eps_m <= 0 returns all zeros (the root diverges like 1/sqrt(eps_m)
  // while P_kin, mu, lambda -> 0).
  inline AlgebraicGranularState
  algebraic_granular_temperature(const double            eps_m,
                                 const double            g0,
                                 const double            trace_D,
                                 const double            D_colon_D,
                                 const MediumProperties &m)
  {
    if (eps_m <= 0.)
      return {0., 0., 0., 0.};
    const double e   = m.restitution;
    const double rho = m.density;
    const double d   = m.diameter;
    const double spi = std::sqrt(M_PI);
    const double eg  = eps_m * g0;

    const double K1 = 2. * (1. + e) * rho * g0;
    const double K3 =
      0.5 * d * rho *
      (spi / (3. * (3. - e)) *
         (0.5 * (3. * e + 1.) + 0.4 * (1. + e) * (3. * e - 1.) * eg) +
       8. * eg * (1. + e) / (5. * spi));
    const double K2 = 4. * d * rho * (1. + e) * eg / (3. * spi) - 2. / 3. * K3;
    const double K4 = 12. * (1. - e * e) * rho * g0 / (d * spi);

    const double a = K4 * eps_m;
    const double b = K1 * eps_m * trace_D;
    const double c = std::max(K2 * trace_D * trace_D + 2. * K3 * D_colon_D, 0.);
    const double s = std::sqrt(b * b + 4. * a * c);
    const double x = (b > 0.) ? ((s > 0.) ? 2. * c / (b + s) : 0.) :
                                (s - b) / (2. * a);
    const double theta = x * x;
    return {theta, K1 * eps_m * eps_m * theta, K3 * eps_m * x, K2 * eps_m * x};
  }

  // tr D and D : D of the strain rate D = sym(grad u).
  struct StrainRateInvariants
  {
    double trace, D_colon_D;
  };

  template <int dim>
  inline StrainRateInvariants
  strain_rate_invariants(const dealii::Tensor<2, dim> &grad_u)
  {
    double tr = 0., dd = 0.;
    for (unsigned int i = 0; i < dim; ++i)
      {
        tr += grad_u[i][i];
        for (unsigned int j = 0; j < dim; ++j)
          {
            const double dij = 0.5 * (grad_u[i][j] + grad_u[j][i]);
            dd += dij * dij;
          }
      }
    return {tr, dd};
  }

  // Same, from the strain rate D = sym(grad u) (only the symmetric part of
  // the argument is used).
  template <int dim>
  inline AlgebraicGranularState
  algebraic_granular_temperature(const double                  eps_m,
                                 const double                  g0,
                                 const dealii::Tensor<2, dim> &grad_u,
                                 const MediumProperties       &m)
  {
    const StrainRateInvariants d = strain_rate_invariants<dim>(grad_u);
    return algebraic_granular_temperature(eps_m, g0, d.trace, d.D_colon_D, m);
  }

  // --------------------------------------------- Johnson & Jackson walls
  // Johnson & Jackson (1987), J. Fluid Mech. 176:67, partial-slip wall
  // conditions in the MFIX form (doc/theory/model.md section 3.3), with
  // specularity phi' and particle-wall restitution e_w.

  // Slip coefficient c_w [kg/(m^2 s)] of
  //   mu_m d u_slip / d n = -c_w u_slip,
  //   c_w = pi sqrt(3) phi' rho_m eps_m g0 sqrt(Theta) / (6 eps_m,max).
  inline double
  johnson_jackson_slip_coefficient(const double            eps_m,
                                   const double            theta,
                                   const double            g0,
                                   const double            specularity,
                                   const MediumProperties &m)
  {
    return M_PI * std::sqrt(3.) * specularity * m.density * eps_m * g0 *
           std::sqrt(std::max(theta, 0.)) / (6. * m.packing_fraction);
  }

  struct JohnsonJacksonEnergyFlux
  {
    double production;  // slip heating, >= 0 [W/m^2]
    double dissipation; // inelastic wall collisions, >= 0 [W/m^2]
    double total() const
    {
      return production - dissipation;
    }
  };

  // Granular energy flux kappa_m dTheta/dn = production - dissipation
  // [W/m^2 = kg/s^3]:
  //   production  = pi sqrt(3) phi' rho_m eps_m g0 sqrt(Theta) |u_slip|^2
  //                 / (6 eps_m,max)
  //   dissipation = pi sqrt(3) (1 - e_w^2) rho_m eps_m g0 Theta^{3/2}
  //                 / (4 eps_m,max)
  // returned separately so that the energy equation can treat the
  // dissipation implicitly (it is proportional to Theta^{3/2}).
  inline JohnsonJacksonEnergyFlux
  johnson_jackson_energy_flux(const double            eps_m,
                              const double            theta,
                              const double            g0,
                              const double            slip_speed,
                              const double            specularity,
                              const double            wall_restitution,
                              const MediumProperties &m)
  {
    const double t    = std::max(theta, 0.);
    const double base = M_PI * std::sqrt(3.) * m.density * eps_m * g0 *
                        std::sqrt(t) / m.packing_fraction;
    return {base * specularity * slip_speed * slip_speed / 6.,
            base * (1. - wall_restitution * wall_restitution) * t / 4.};
  }
} // namespace flotsam::closures

#endif

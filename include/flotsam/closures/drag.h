#ifndef flotsam_closures_drag_h
#define flotsam_closures_drag_h

#include <cmath>

// Interphase momentum exchange closures (doc/theory/model.md sections 3.2 and
// 5, M8 and M13). Pure functions, SI units throughout. See
// doc/theory/closures.md.
//
// Units: a momentum exchange coefficient beta multiplies a velocity
// difference to give a force per unit mixture volume, so
// [beta] = N s / m^4 = kg / (m^3 s). A per-solid-volume coefficient
// D = beta / eps_s has the same units; V_i D (u - v_i) is then a force in N.
namespace flotsam::closures
{
  struct GasProperties
  {
    double density;   // rho_g [kg/m^3]
    double viscosity; // mu_g [Pa s]
  };

  // How the Gidaspow (1994) correlation switches between its Ergun and
  // Wen-Yu branches.
  enum class DragSwitch
  {
    // Reference setting (M8): Ergun for eps_g <= 0.8, Wen-Yu above.
    sharp,
    // Lu Huilin & Gidaspow (2003) (the blend of MFIX's GIDASPOW_BLEND):
    //   phi = 1/2 + atan(262.5 (eps_s - 0.2)) / pi,   eps_s = 1 - eps_g,
    //   beta = (1 - phi) beta_WenYu + phi beta_Ergun,
    // (262.5 = 150 * 1.75). Smooth (C-infinity) in eps_g; phi = 1/2 at
    // eps_g = 0.8. Note that the blend weights both branches everywhere, so
    // it differs from the sharp form by about 0.6 % at eps_g = 0.6.
    arctan_blend
  };

  // Particle Reynolds number as in M8: Re = rho_g eps_g w d / mu_g [-].
  inline double
  particle_reynolds_number(const double         eps_g,
                           const double         slip,
                           const double         d,
                           const GasProperties &gas)
  {
    return gas.density * eps_g * slip * d / gas.viscosity;
  }

  // Single-sphere drag coefficient of Schiller & Naumann (1933) as used by
  // Gidaspow (1994), Multiphase Flow and Fluidization, Academic Press,
  // p. 37 / Ding & Gidaspow (1990), AIChE J. 36:523:
  //   C_d = 24/Re (1 + 0.15 Re^0.687) for Re <= 1000, else 0.44   [-].
  // Singular at Re = 0; use drag_coefficient_times_reynolds() there.
  inline double
  drag_coefficient(const double Re)
  {
    return (Re <= 1000.) ? 24. / Re * (1. + 0.15 * std::pow(Re, 0.687)) : 0.44;
  }

  // C_d Re [-], finite at Re = 0 (= 24): 24 (1 + 0.15 Re^0.687) for
  // Re <= 1000, else 0.44 Re.
  inline double
  drag_coefficient_times_reynolds(const double Re)
  {
    return (Re <= 1000.) ? 24. * (1. + 0.15 * std::pow(Re, 0.687)) : 0.44 * Re;
  }

  // Ergun branch of Gidaspow (1994) divided by the phase fraction eps_s of
  // the solid phase it acts on [kg/(m^3 s)]:
  //   beta/eps_s = 150 (1 - eps_g) mu_g / (eps_g d^2) + 1.75 rho_g w / d.
  // (1 - eps_g) is the total solids fraction (medium + particles).
  inline double
  ergun_drag_per_solid_volume(const double         eps_g,
                              const double         slip,
                              const double         d,
                              const GasProperties &gas)
  {
    return 150. * (1. - eps_g) * gas.viscosity / (eps_g * d * d) +
           1.75 * gas.density * slip / d;
  }

  // Wen & Yu (1966) branch of Gidaspow (1994) divided by eps_s
  // [kg/(m^3 s)]:
  //   beta/eps_s = (3/4) C_d eps_g rho_g w eps_g^-2.65 / d
  //              = (3/4) (C_d Re) mu_g eps_g^-2.65 / d^2,
  // the second form (used here) being finite at zero slip.
  inline double
  wen_yu_drag_per_solid_volume(const double         eps_g,
                               const double         slip,
                               const double         d,
                               const GasProperties &gas)
  {
    const double Re = particle_reynolds_number(eps_g, slip, d, gas);
    return 0.75 * drag_coefficient_times_reynolds(Re) * gas.viscosity *
           std::pow(eps_g, -2.65) / (d * d);
  }

  // Blending weight of the Ergun branch, Huilin & Gidaspow (2003) [-]:
  // phi = 1/2 + atan(262.5 (eps_s - 0.2))/pi with eps_s = 1 - eps_g.
  inline double
  huilin_gidaspow_blend_weight(const double eps_g)
  {
    return 0.5 + std::atan(262.5 * ((1. - eps_g) - 0.2)) / M_PI;
  }

  // Gidaspow drag per unit volume of the solid phase it acts on,
  // D = beta / eps_s [kg/(m^3 s)], computed without dividing by eps_s
  // (doc/theory/model.md section 5: every term of beta_Gidaspow carries one
  // factor of eps_s, which cancels). For a DEM particle this is D_gp of M12,
  // with d its own diameter, eps_g the total gas fraction and w = |u_g - v_i|.
  inline double
  gidaspow_drag_per_solid_volume(const double         eps_g,
                                 const double         slip,
                                 const double         d,
                                 const GasProperties &gas,
                                 const DragSwitch     mode = DragSwitch::sharp)
  {
    if (mode == DragSwitch::sharp)
      return (eps_g <= 0.8) ? ergun_drag_per_solid_volume(eps_g, slip, d, gas) :
                              wen_yu_drag_per_solid_volume(eps_g, slip, d, gas);
    const double phi = huilin_gidaspow_blend_weight(eps_g);
    return (1. - phi) * wen_yu_drag_per_solid_volume(eps_g, slip, d, gas) +
           phi * ergun_drag_per_solid_volume(eps_g, slip, d, gas);
  }

  // Gidaspow (1994) gas-solid momentum exchange coefficient (M8)
  // [kg/(m^3 s)], for the solid phase of fraction eps_s and diameter d:
  //   eps_g <= 0.8: beta = 150 eps_s (1 - eps_g) mu_g / (eps_g d^2)
  //                        + 1.75 rho_g eps_s w / d
  //   eps_g >  0.8: beta = (3/4) C_d eps_s eps_g rho_g w eps_g^-2.65 / d
  // beta_gm: eps_s = eps_m, d = d_m; beta_gp: eps_s = eps_p, d = d_i.
  inline double
  gidaspow_beta(const double         eps_g,
                const double         eps_s,
                const double         slip,
                const double         d,
                const GasProperties &gas,
                const DragSwitch     mode = DragSwitch::sharp)
  {
    return eps_s * gidaspow_drag_per_solid_volume(eps_g, slip, d, gas, mode);
  }

  // Lebowitz (1964) radial distribution function at contact of a binary
  // hard-sphere mixture (medium m, particle class p), as used by MFIX
  // (Syamlal, Rogers & O'Brien 1993) [-]:
  //   g0_mp = 1/eps_g + 3 d_m d_p (eps_m/d_m + eps_p/d_p) / (eps_g^2 (d_m + d_p))
  inline double
  lebowitz_g0(const double eps_g,
              const double eps_m,
              const double eps_p,
              const double d_m,
              const double d_p)
  {
    return 1. / eps_g + 3. * d_m * d_p * (eps_m / d_m + eps_p / d_p) /
                          (eps_g * eps_g * (d_m + d_p));
  }

  struct SolidSolidDragParameters
  {
    double restitution          = 0.9; // e_mp [-]
    double friction_coefficient = 0.1; // C_f [-]
    // Gera et al. (2004) hindrance coefficient C1 [s/m^2] (SI; MFIX's
    // recommended 0.3 in CGS is 3000 s/m^2). Default 0 as in
    // doc/theory/model.md.
    double hindrance_coefficient = 0.;
  };

  // Syamlal (1987) solid-solid momentum exchange per unit particle volume,
  // D_mp of M13 [kg/(m^3 s)] (the Syamlal F_ml divided by eps_p, which
  // cancels exactly), plus the Gera et al. (2004), Int. J. Multiphase Flow
  // 30:419, hindrance term C1 P* [s/m^2 * Pa = kg/(m^3 s)]:
  //   D_mp = 3 (1 + e_mp)(pi/2 + C_f pi^2/8) eps_m rho_m rho_p (d_m + d_p)^2
  //          g0_mp |u_m - v_p| / (2 pi (rho_m d_m^3 + rho_p d_p^3)) + C1 P*
  // with g0_mp of Lebowitz (lebowitz_g0). Syamlal (1987), DOE/MC/21353-2373.
  inline double
  syamlal_drag_per_particle_volume(const double                    eps_g,
                                   const double                    eps_m,
                                   const double                    eps_p,
                                   const double                    slip,
                                   const double                    d_m,
                                   const double                    rho_m,
                                   const double                    d_p,
                                   const double                    rho_p,
                                   const double                    p_star,
                                   const SolidSolidDragParameters &par = {})
  {
    const double g0_mp = lebowitz_g0(eps_g, eps_m, eps_p, d_m, d_p);
    const double sum_d = d_m + d_p;
    return 3. * (1. + par.restitution) *
             (0.5 * M_PI + par.friction_coefficient * M_PI * M_PI / 8.) *
             eps_m * rho_m * rho_p * sum_d * sum_d * g0_mp * slip /
             (2. * M_PI * (rho_m * d_m * d_m * d_m + rho_p * d_p * d_p * d_p)) +
           par.hindrance_coefficient * p_star;
  }
} // namespace flotsam::closures

#endif

#ifndef flotsam_continuum_granular_temperature_h
#define flotsam_continuum_granular_temperature_h

#include <flotsam/closures/kinetic_theory.h>

#include <memory>
#include <string>

namespace dealii
{
  class ParameterHandler;
}

namespace flotsam::continuum
{
  // The medium's kinetic stress at a point: Theta, the kinetic pressure
  // P_kin, the shear viscosity mu and the bulk coefficient lambda of the
  // kinetic theory (no friction).
  struct KineticStress
  {
    double theta = 0., p_kin = 0., mu = 0., lambda = 0.;
  };

  // What a model reads at the point: eps_m (in [0, 1], at least the
  // kinetic theory's dilute limit), g0 of it, Theta interpolated from the
  // nodes at the point (the granular energy equation's state; the closures
  // ignore it),
  // beta_gm / eps_m (Lun's mu* takes it), and tr D and D : D of the
  // medium's strain rate D = sym grad u_m.
  struct KineticState
  {
    double eps_m, g0, interpolated_theta, beta_over_eps_m, trace_D, D_colon_D;
  };

  // How the medium's granular temperature Theta is found, and the kinetic
  // stress that follows from it (doc/theory/kinetic_theory.md). The
  // parameter 'granular temperature model' of section medium selects one;
  // each declares its own entries there.
  class GranularTemperatureModel
  {
  public:
    virtual ~GranularTemperatureModel() = default;

    // The selection and the entries of every model (section medium
    // entered).
    static void
    declare_parameters(dealii::ParameterHandler &prm);
    // The selected model with its parameters (section medium entered).
    static std::shared_ptr<const GranularTemperatureModel>
    create(dealii::ParameterHandler &prm);

    // The value of the selection: algebraic, constant or pde.
    virtual std::string
    name() const = 0;
    // How Theta is found, for the log.
    virtual std::string
    description() const = 0;
    // Theta is a state of its own equation, solved, stored and restored
    // with eps_m and the velocities; otherwise it is a closure of the
    // local state at t^n.
    virtual bool
    transported() const
    {
      return false;
    }
    virtual KineticStress
    kinetic_stress(const KineticState &s, const closures::MediumProperties &m) const = 0;
  };

  // MFIX's local equilibrium of production and dissipation: Theta from the
  // strain rate, with the stresses of the K1-K4 coefficients.
  class AlgebraicGranularTemperature final : public GranularTemperatureModel
  {
  public:
    std::string
    name() const override;
    std::string
    description() const override;
    KineticStress
    kinetic_stress(const KineticState &s, const closures::MediumProperties &m) const override;
  };

  // One Theta everywhere, with Lun et al.'s stresses: a model for tests
  // with manufactured solutions, where Theta must be known.
  class ConstantGranularTemperature final : public GranularTemperatureModel
  {
  public:
    explicit ConstantGranularTemperature(double theta);
    static void
    declare_parameters(dealii::ParameterHandler &prm);
    static std::shared_ptr<const ConstantGranularTemperature>
    parse_parameters(dealii::ParameterHandler &prm);

    std::string
    name() const override;
    std::string
    description() const override;
    KineticStress
    kinetic_stress(const KineticState &s, const closures::MediumProperties &m) const override;

    const double theta; // [m^2/s^2]
  };

  // The granular energy equation (M7) with Lun et al.'s stresses: the
  // reference model. The solver integrates it (granular_energy.cc); the
  // stress reads its Theta interpolated at the point.
  class GranularEnergyEquation final : public GranularTemperatureModel
  {
  public:
    GranularEnergyEquation(double initial_theta, double theta_floor);
    static void
    declare_parameters(dealii::ParameterHandler &prm);
    static std::shared_ptr<const GranularEnergyEquation>
    parse_parameters(dealii::ParameterHandler &prm);

    std::string
    name() const override;
    std::string
    description() const override;
    bool
    transported() const override
    {
      return true;
    }
    KineticStress
    kinetic_stress(const KineticState &s, const closures::MediumProperties &m) const override;

    const double initial_theta; // everywhere at the start [m^2/s^2]
    const double theta_floor;   // the solution is kept at or above it [m^2/s^2]
  };
} // namespace flotsam::continuum

#endif

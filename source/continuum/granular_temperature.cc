#include <deal.II/base/parameter_handler.h>

#include <flotsam/continuum/granular_temperature.h>

#include <algorithm>

namespace flotsam::continuum
{
  using namespace dealii;

  namespace
  {
    // Lun et al.'s pressure and transport coefficients at a given Theta.
    KineticStress
    lun_stress(const double theta, const KineticState &s, const closures::MediumProperties &m)
    {
      KineticStress k;
      k.theta      = theta;
      k.p_kin      = closures::lun_granular_pressure(s.eps_m, theta, s.g0, m);
      const auto c = closures::lun_transport_coefficients(s.eps_m, theta, s.g0,
                                                          s.beta_over_eps_m, m);
      k.mu         = c.mu;
      k.lambda     = c.lambda;
      return k;
    }
  } // namespace

  void
  GranularTemperatureModel::declare_parameters(ParameterHandler &prm)
  {
    prm.declare_entry("granular temperature model", "algebraic",
                      Patterns::Selection("algebraic|constant|pde"),
                      "pde: the granular energy equation (M7) with Lun et "
                      "al.'s stresses (the reference model); algebraic: "
                      "MFIX's local-equilibrium Theta "
                      "(doc/theory/model.md 3.1); "
                      "constant: Theta = 'constant granular temperature' "
                      "everywhere, with Lun et al.'s stresses [-].");
    GranularEnergyEquation::declare_parameters(prm);
    ConstantGranularTemperature::declare_parameters(prm);
  }

  std::shared_ptr<const GranularTemperatureModel>
  GranularTemperatureModel::create(ParameterHandler &prm)
  {
    const std::string model = prm.get("granular temperature model");
    if (model == "pde")
      return GranularEnergyEquation::parse_parameters(prm);
    if (model == "constant")
      return ConstantGranularTemperature::parse_parameters(prm);
    return std::make_shared<const AlgebraicGranularTemperature>();
  }

  std::string
  AlgebraicGranularTemperature::name() const
  {
    return "algebraic";
  }

  std::string
  AlgebraicGranularTemperature::description() const
  {
    return "algebraic (local equilibrium)";
  }

  KineticStress
  AlgebraicGranularTemperature::kinetic_stress(const KineticState               &s,
                                               const closures::MediumProperties &m) const
  {
    const auto a =
      closures::algebraic_granular_temperature(s.eps_m, s.g0, s.trace_D, s.D_colon_D, m);
    return {a.theta, a.p_kin, a.mu, a.lambda};
  }

  ConstantGranularTemperature::ConstantGranularTemperature(const double theta)
    : theta(theta)
  {}

  void
  ConstantGranularTemperature::declare_parameters(ParameterHandler &prm)
  {
    prm.declare_entry("constant granular temperature", "1e-4", Patterns::Double(0.),
                      "Theta of the 'constant' model [m^2/s^2].");
  }

  std::shared_ptr<const ConstantGranularTemperature>
  ConstantGranularTemperature::parse_parameters(ParameterHandler &prm)
  {
    return std::make_shared<const ConstantGranularTemperature>(
      prm.get_double("constant granular temperature"));
  }

  std::string
  ConstantGranularTemperature::name() const
  {
    return "constant";
  }

  std::string
  ConstantGranularTemperature::description() const
  {
    return "constant";
  }

  KineticStress
  ConstantGranularTemperature::kinetic_stress(const KineticState               &s,
                                              const closures::MediumProperties &m) const
  {
    return lun_stress(theta, s, m);
  }

  GranularEnergyEquation::GranularEnergyEquation(const double initial_theta,
                                                 const double theta_floor)
    : initial_theta(initial_theta)
    , theta_floor(theta_floor)
  {}

  void
  GranularEnergyEquation::declare_parameters(ParameterHandler &prm)
  {
    prm.declare_entry("initial granular temperature", "1e-6", Patterns::Double(0.),
                      "Theta everywhere at the start, for the pde model "
                      "[m^2/s^2].");
    prm.declare_entry("granular temperature floor", "1e-10", Patterns::Double(0.),
                      "The pde model keeps Theta at or above this value; "
                      "the discrete equation is already positive, the floor "
                      "only bounds round-off and empty regions [m^2/s^2].");
  }

  std::shared_ptr<const GranularEnergyEquation>
  GranularEnergyEquation::parse_parameters(ParameterHandler &prm)
  {
    return std::make_shared<const GranularEnergyEquation>(
      prm.get_double("initial granular temperature"),
      prm.get_double("granular temperature floor"));
  }

  std::string
  GranularEnergyEquation::name() const
  {
    return "pde";
  }

  std::string
  GranularEnergyEquation::description() const
  {
    return "from the granular energy PDE";
  }

  KineticStress
  GranularEnergyEquation::kinetic_stress(const KineticState               &s,
                                         const closures::MediumProperties &m) const
  {
    // sqrt(Theta) enters Lun's coefficients: a negative nodal value (one
    // not yet floored) counts as zero.
    return lun_stress(std::max(s.interpolated_theta, 0.), s, m);
  }
} // namespace flotsam::continuum

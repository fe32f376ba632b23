#include <flotsam/continuum/two_fluid_parameters.h>
#include <flotsam/core/input_error.h>

#include <cmath>

namespace flotsam::continuum
{
  using namespace dealii;

  void
  TwoFluidParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("gas");
    prm.declare_entry("density", "1.205", Patterns::Double(0.),
                      "Gas density rho_g [kg/m^3].");
    prm.declare_entry("viscosity", "1.8e-5", Patterns::Double(0.),
                      "Gas dynamic viscosity mu_g [Pa s].");
    prm.declare_entry("inlet superficial velocity", "0.1", Patterns::Double(0.),
                      "Superficial gas velocity eps_g u_g through the bottom "
                      "inlet, uniform over it [m/s].");
    prm.declare_entry("outlet pressure", "0", Patterns::Double(),
                      "Gauge pressure at the top outlet [Pa].");
    prm.declare_entry("wall model", "no slip",
                      Patterns::Selection("no slip|free slip"),
                      "Gas velocity condition on the side walls. No slip is "
                      "the reference; it is imposed at the wall nodes, so in "
                      "a bed only a few cells wide it blocks a cell layer "
                      "(the Darcy flow of a packed bed has no boundary "
                      "layer of that size); free slip avoids that [-].");
    prm.leave_subsection();

    prm.enter_subsection("medium");
    prm.declare_entry("diameter", "2e-4", Patterns::Double(0.),
                      "Medium (magnetite) particle diameter d_m [m].");
    prm.declare_entry("density", "4200", Patterns::Double(0.),
                      "Medium material density rho_m [kg/m^3].");
    prm.declare_entry("initial volume fraction", "0.6", Patterns::Double(0., 1.),
                      "Medium volume fraction of the static bed at the start, "
                      "below 'initial bed height' (zero above) [-].");
    prm.declare_entry("initial perturbation", "0.05", Patterns::Double(0., 0.5),
                      "Relative amplitude a of a pseudo-random lowering of "
                      "the initial eps_m, eps_m = eps_0 (1 - a r) with r in "
                      "[0, 1) a function of the node position (the same on "
                      "any number of ranks). A perfectly uniform bed on a "
                      "uniform inlet stays symmetric far longer than a real "
                      "one, which has a distributor and packing that are not "
                      "uniform [-].");
    prm.declare_entry("packed volume fraction", "0.6", Patterns::Double(0., 1.),
                      "eps_m,max = 1 - eps_g*: above it the frictional "
                      "pressure P* = 1e24 (eps_g* - eps_g)^10 Pa acts [-].");
    prm.declare_entry("restitution coefficient", "0.9", Patterns::Double(0., 1.),
                      "Medium particle-particle restitution e of the kinetic "
                      "theory [-].");
    prm.declare_entry("angle of internal friction", "30", Patterns::Double(0., 90.),
                      "Angle phi of the Schaeffer frictional viscosity [deg].");
    GranularTemperatureModel::declare_parameters(prm);
    prm.declare_entry("drag model", "gidaspow",
                      Patterns::Selection("gidaspow|gidaspow blended"),
                      "Gas-medium drag (M8): gidaspow switches sharply from "
                      "Ergun to Wen-Yu at eps_g = 0.8; gidaspow blended uses "
                      "the arctan blend of Huilin & Gidaspow (2003) [-].");
    prm.declare_entry("wall model", "free slip",
                      Patterns::Selection("free slip|no slip|johnson jackson"),
                      "Medium velocity condition on the side walls: johnson "
                      "jackson is the partial slip of Johnson & Jackson "
                      "(1987) with its granular energy flux "
                      "(doc/theory/model.md 3.3; "
                      "with the algebraic or constant Theta only the slip "
                      "acts); free slip and no slip are adiabatic for Theta. "
                      "The distributor has its own condition [-].");
    prm.declare_entry("distributor model", "no slip",
                      Patterns::Selection("no slip|free slip|johnson jackson"),
                      "Medium velocity condition on the distributor (the "
                      "bottom, where the gas enters and the medium does not): "
                      "no slip holds both components at zero; free slip and "
                      "johnson jackson hold only the vertical one, johnson "
                      "jackson with the side walls' friction and granular "
                      "energy flux (doc/theory/model.md 3.3). The choice "
                      "does not free heavy particles lying on the plate: "
                      "there the medium's vertical drag is missing whatever "
                      "it does along it (doc/validation.md, the "
                      "distributor) [-].");
    prm.declare_entry("specularity coefficient", "0.05", Patterns::Double(0., 1.),
                      "Johnson-Jackson specularity phi': the fraction of "
                      "wall collisions that transfer tangential momentum "
                      "[-].");
    prm.declare_entry("wall restitution coefficient", "0.2", Patterns::Double(0., 1.),
                      "Johnson-Jackson particle-wall restitution e_w [-].");
    prm.leave_subsection();

    prm.enter_subsection("continuum");
    prm.declare_entry("enabled", "true", Patterns::Bool(),
                      "Solve the gas and medium continua; false gives a "
                      "DEM-only run in an empty box [-].");
    prm.declare_entry("maximum nonlinear iterations", "10", Patterns::Integer(1),
                      "Outer (momentum, pressure, eps_m) iterations per time "
                      "step before the step is retried with half the time "
                      "step [-].");
    prm.declare_entry("volume fraction tolerance", "1e-4", Patterns::Double(0.),
                      "An outer iteration has converged when eps_m changes "
                      "by less than this (at every node, or in the rms norm: "
                      "convergence norm) [-] ...");
    prm.declare_entry("velocity tolerance", "1e-2", Patterns::Double(0.),
                      "... and the velocities by less than this times the "
                      "largest of their magnitude and the inlet velocity "
                      "(the medium's only where eps_m >= 1e-4: elsewhere it "
                      "transports nothing), "
                      "and (pde model) Theta by less than this times its "
                      "largest value [-].");
    prm.declare_entry("convergence norm", "max", Patterns::Selection("max|rms"),
                      "How the changes above are measured: max, the largest "
                      "change at any node; rms, the root mean square over the "
                      "nodes weighted by their volume (eps_m and the medium "
                      "velocity over the nodes holding medium, eps_m >= 1e-4 "
                      "before or after the iteration), so that one node at a "
                      "bubble's edge does not hold back the whole step "
                      "(doc/theory/two_fluid.md, One time step) [-].");
    prm.declare_entry("linear solver tolerance", "1e-10", Patterns::Double(0.),
                      "Relative residual reduction of every linear solve [-]; "
                      "the mass error of the eps_m step is of this order.");
    prm.declare_entry("packing tolerance", "0.03", Patterns::Double(0., 0.4),
                      "A step whose eps_m exceeds the packed volume fraction "
                      "by more than this is retried with half the time step "
                      "[-].");
    prm.declare_entry("dilute limit", "1e-6", Patterns::Double(0., 0.1),
                      "Medium fraction below which the medium momentum "
                      "coefficients use this value, so that the medium "
                      "velocity stays defined where there is no medium [-].");
    prm.declare_entry("medium continuity correction", "true", Patterns::Bool(),
                      "Subtract u_m times the defect between the medium's "
                      "transport and the continuity implied by its momentum "
                      "convection, so that the medium momentum is conserved "
                      "and the pressure drop carries the bed weight; false "
                      "only to measure what the correction does "
                      "(doc/theory/momentum_budget.md) [-].");
    prm.declare_entry("granular temperature once per step", "true", Patterns::Bool(),
                      "With the granular energy PDE: solve it once per step, "
                      "with the converged velocities and eps_m, instead of "
                      "in every outer iteration; inside the iterations the "
                      "kinetic pressure follows eps_m with Theta of t^n "
                      "(doc/theory/two_fluid.md) [-].");
    prm.leave_subsection();
  }

  void
  TwoFluidParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("gas");
    gas.density                = prm.get_double("density");
    gas.viscosity              = prm.get_double("viscosity");
    inlet_superficial_velocity = prm.get_double("inlet superficial velocity");
    outlet_pressure            = prm.get_double("outlet pressure");
    gas_wall_slip              = prm.get("wall model") == "free slip";
    prm.leave_subsection();

    prm.enter_subsection("medium");
    medium.diameter         = prm.get_double("diameter");
    medium.density          = prm.get_double("density");
    medium.restitution      = prm.get_double("restitution coefficient");
    medium.packing_fraction = prm.get_double("packed volume fraction");
    initial_volume_fraction = prm.get_double("initial volume fraction");
    initial_perturbation    = prm.get_double("initial perturbation");
    static_bed_height       = prm.get_double("initial bed height");
    friction_angle = prm.get_double("angle of internal friction") * M_PI / 180.;
    granular_temperature = GranularTemperatureModel::create(prm);
    drag_switch = prm.get("drag model") == "gidaspow" ?
                    closures::DragSwitch::sharp :
                    closures::DragSwitch::arctan_blend;
    const auto wall_model_of = [](const std::string &name) {
      return name == "free slip" ? MediumWallModel::free_slip :
             name == "no slip"   ? MediumWallModel::no_slip :
                                   MediumWallModel::johnson_jackson;
    };
    wall_model        = wall_model_of(prm.get("wall model"));
    distributor_model = wall_model_of(prm.get("distributor model"));
    specularity      = prm.get_double("specularity coefficient");
    wall_restitution = prm.get_double("wall restitution coefficient");
    prm.leave_subsection();

    prm.enter_subsection("continuum");
    enabled                   = prm.get_bool("enabled");
    max_nonlinear_iterations  = prm.get_integer("maximum nonlinear iterations");
    volume_fraction_tolerance = prm.get_double("volume fraction tolerance");
    velocity_tolerance        = prm.get_double("velocity tolerance");
    convergence_norm          = prm.get("convergence norm") == "rms" ? ConvergenceNorm::rms :
                                                                       ConvergenceNorm::max;
    linear_tolerance          = prm.get_double("linear solver tolerance");
    packing_tolerance         = prm.get_double("packing tolerance");
    dilute_limit              = prm.get_double("dilute limit");
    medium_continuity_defect  = prm.get_bool("medium continuity correction");
    theta_once_per_step       = prm.get_bool("granular temperature once per step");
    prm.leave_subsection();

    if (gas.density <= 0.)
      throw InputError("gas/density", "must be > 0");
    // Beyond Mach 0.3 (about 100 m/s in air) the gas is not incompressible,
    // which the model assumes; fluidized beds run at well below 10 m/s.
    if (inlet_superficial_velocity > 100.)
      throw InputError("gas/inlet superficial velocity",
                       "must be at most 100 m/s (the gas is modelled as "
                       "incompressible); fluidized beds run below 10 m/s");
    if (medium.density <= 0.)
      throw InputError("medium/density", "must be > 0");
    if (initial_volume_fraction > medium.packing_fraction + 1e-12)
      throw InputError("medium/initial volume fraction",
                       "is above the packed volume fraction");
    if (medium.packing_fraction <= 0.)
      throw InputError("medium/packed volume fraction", "must be positive");
  }
} // namespace flotsam::continuum

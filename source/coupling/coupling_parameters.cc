#include <flotsam/coupling/coupling_parameters.h>

namespace flotsam::coupling
{
  using namespace dealii;

  void
  CouplingParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("coupling");
    prm.declare_entry("enabled", "true", Patterns::Bool(),
                      "Whether the particles and the continua exchange drag and "
                      "volume (doc/theory/model.md section 5). Without it "
                      "the particles feel only gravity, contacts and walls "
                      "[-].");
    prm.declare_entry("kernel radius", "2.5", Patterns::Double(0.5),
                      "Support radius of the kernel that spreads a particle's "
                      "volume and drag onto the mesh nodes, in particle "
                      "diameters, but at least the largest cell diagonal of "
                      "the mesh, or, with adaptive refinement/refine around "
                      "particles, of the cells that hold particles (a narrower "
                      "kernel could miss every node; doc/theory/coupling.md, "
                      "\"The kernel's width\"); it is "
                      "normalised on the mesh, so the deposited volume and "
                      "momentum are exact for any radius [-].");
    prm.declare_entry("restitution coefficient", "0.9", Patterns::Double(0., 1.),
                      "Medium-particle restitution coefficient e_mp of the "
                      "Syamlal drag (M13) [-].");
    prm.declare_entry("friction coefficient", "0.1", Patterns::Double(0.),
                      "Medium-particle friction coefficient C_f of the Syamlal "
                      "drag (M13) [-].");
    prm.declare_entry("segregation slope coefficient", "0", Patterns::Double(0.),
                      "Gera et al. (2004) hindrance coefficient C1 of the term "
                      "C1 P* in the medium-particle drag (M13), in SI units "
                      "(MFIX's 0.3 in CGS is 3000) [s/m^2].");
    prm.declare_entry("particle courant number", "0.25", Patterns::Double(0., 1.),
                      "Largest distance a particle moves in one continuum step, "
                      "as a fraction of the smallest cell: the fields are frozen "
                      "over the DEM sub-cycle [-].");
    prm.declare_entry("medium reaction kernel", "medium fraction",
                      Patterns::Selection("volume|medium fraction"),
                      "How the medium's share of a particle's drag (its implicit "
                      "coefficient and its reaction) is spread onto the mesh nodes. "
                      "medium fraction: with the kernel of the particle's volume "
                      "weighted by each node's eps_m and normalised again, so that "
                      "the total is the same and nodes without medium receive none. "
                      "volume: with the kernel of the particle's volume (the only "
                      "kernel before 2026-12-24); the trace of medium at nodes among "
                      "the particles, which has no inertia, is then not damped and "
                      "can run away where particles land on the bed "
                      "(doc/theory/coupling.md, \"Where there is almost no "
                      "medium\") [-].");
    prm.leave_subsection();
  }

  void
  CouplingParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("coupling");
    enabled                              = prm.get_bool("enabled");
    kernel_radius                        = prm.get_double("kernel radius");
    medium_particle.restitution          = prm.get_double("restitution coefficient");
    medium_particle.friction_coefficient = prm.get_double("friction coefficient");
    medium_particle.hindrance_coefficient =
      prm.get_double("segregation slope coefficient");
    particle_courant = prm.get_double("particle courant number");
    medium_reaction_kernel = prm.get("medium reaction kernel") == "medium fraction" ?
                               MediumReactionKernel::medium_fraction :
                               MediumReactionKernel::volume;
    prm.leave_subsection();
  }
} // namespace flotsam::coupling

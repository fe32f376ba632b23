#include <deal.II/base/utilities.h>

#include <flotsam/core/input_error.h>
#include <flotsam/dem/dem_parameters.h>

namespace flotsam::dem
{
  using namespace dealii;

  void
  DEMParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("particles");
    prm.declare_entry("diameter", "6.7e-3", Patterns::Double(0.),
                      "Diameter of the coal particles [m].");
    prm.declare_entry("densities", "1400, 1700, 2000, 2300, 2700",
                      Patterns::List(Patterns::Double(0.), 0),
                      "Material density of each density class [kg/m^3]; "
                      "columns of the output are named by these values.");
    prm.declare_entry("number per density", "100", Patterns::Integer(0),
                      "Number of particles inserted per density class [-].");
    prm.declare_entry("random seed", "1", Patterns::Integer(0),
                      "Seed of the random insertion positions [-].");
    prm.declare_entry("slab thickness", "0", Patterns::Double(0.),
                      "2D only: thickness of the slab the particles live in "
                      "[m]; 0 = one particle diameter.");
    prm.declare_entry("insertion volume fraction", "0.3",
                      Patterns::Double(0., 0.5),
                      "Solid (area) fraction of the layer above the static "
                      "bed in which particles are placed at random; sets "
                      "the layer height [-].");
    prm.declare_entry("verlet skin", "0.1", Patterns::Double(0., 10.),
                      "Extra distance of the contact neighbour lists, in "
                      "particle diameters; the lists are rebuilt when a "
                      "particle has moved half of it [-].");
    prm.declare_entry("allow removal", "false", Patterns::Bool(),
                      "Remove particles leaving through the open top (and "
                      "count them) instead of stopping the run [-].");
    prm.declare_entry("normal stiffness", "1e5", Patterns::Double(0.),
                      "Normal spring stiffness k_n [N/m].");
    prm.declare_entry("tangential stiffness ratio", "0.2857142857",
                      Patterns::Double(0.),
                      "Tangential spring stiffness k_t / k_n [-].");
    prm.declare_entry("restitution coefficient", "0.9",
                      Patterns::Double(0., 1.),
                      "Normal restitution coefficient e_n of particle-"
                      "particle and particle-wall contacts [-].");
    prm.declare_entry("tangential damping ratio", "0.5", Patterns::Double(0.),
                      "Tangential damping eta_t / eta_n [-].");
    prm.declare_entry("friction coefficient", "0", Patterns::Double(0.),
                      "Coulomb sliding friction coefficient [-].");
    prm.leave_subsection();
  }

  void
  DEMParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("particles");
    diameter = prm.get_double("diameter");
    densities =
      Utilities::string_to_double(Utilities::split_string_list(prm.get("densities")));
    number_per_density        = prm.get_integer("number per density");
    random_seed               = prm.get_integer("random seed");
    slab_thickness            = prm.get_double("slab thickness");
    insertion_volume_fraction = prm.get_double("insertion volume fraction");
    verlet_skin               = prm.get_double("verlet skin");
    allow_removal             = prm.get_bool("allow removal");
    contact_law.normal_stiffness = prm.get_double("normal stiffness");
    contact_law.tangential_stiffness =
      prm.get_double("tangential stiffness ratio") * contact_law.normal_stiffness;
    contact_law.restitution = prm.get_double("restitution coefficient");
    contact_law.tangential_damping_ratio =
      prm.get_double("tangential damping ratio");
    contact_law.friction_coefficient = prm.get_double("friction coefficient");
    prm.leave_subsection();

    if (diameter <= 0.)
      throw InputError("particles/diameter", "must be > 0");
    if (contact_law.restitution <= 0.)
      throw InputError("particles/restitution coefficient",
                       "must be in (0, 1]");
    if (contact_law.normal_stiffness <= 0.)
      throw InputError("particles/normal stiffness", "must be > 0");
    if (densities.empty())
      throw InputError("particles/densities",
                       "give at least one density (with 'number per density = 0' "
                       "for a run without particles)");
    for (unsigned int a = 0; a < densities.size(); ++a)
      if (densities[a] <= 0.)
        throw InputError("particles/densities", "every density must be > 0");
    for (unsigned int a = 0; a < densities.size(); ++a)
      for (unsigned int b = 0; b < a; ++b)
        if (static_cast<int>(densities[a]) == static_cast<int>(densities[b]))
          throw InputError("particles/densities",
                           "two classes share the integer density " +
                             std::to_string(static_cast<int>(densities[a])) +
                             " kg/m^3, which names their output columns");
    if (slab_thickness == 0.)
      slab_thickness = diameter;
  }
} // namespace flotsam::dem

#ifndef flotsam_simulation_mesh_adaptation_h
#define flotsam_simulation_mesh_adaptation_h

#include <deal.II/base/parameter_handler.h>

#include <flotsam/continuum/two_fluid_solver.h>
#include <flotsam/dem/dem_solver.h>

namespace flotsam
{
  struct MeshAdaptationParameters
  {
    bool         enabled;
    unsigned int interval;
    unsigned int maximum_level;
    double       refine_fraction;
    double       coarsen_fraction;

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(dealii::ParameterHandler &prm);
  };

  // Adapts the mesh and carries particles and fields through the change.
  // With the continuum the eps_m-gradient indicator (bed surface, bubble
  // edges) decides; without it the cells holding particles are refined and
  // the others coarsened. continuum may be null.
  template <int dim>
  void
  adapt_mesh(dealii::parallel::distributed::Triangulation<dim, dim> &tria,
             dem::DEMSolver<dim>                                    &dem,
             continuum::TwoFluidSolver<dim>                         *continuum,
             const MeshAdaptationParameters                         &prm);
} // namespace flotsam

#endif

#ifndef flotsam_simulation_mesh_adaptation_h
#define flotsam_simulation_mesh_adaptation_h

#include <deal.II/base/parameter_handler.h>

#include <flotsam/dem/dem_solver.h>

namespace flotsam
{
  struct MeshAdaptationParameters
  {
    bool         enabled;
    unsigned int interval;
    unsigned int maximum_level;

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(dealii::ParameterHandler &prm);
  };

  // Refines the cells that hold particles (up to the maximum level) and
  // coarsens the others, carrying the particles through the mesh change.
  // The continuum indicator (bed surface, bubble edges) joins it with the
  // two-fluid model.
  template <int dim>
  void
  refine_around_particles(
    dealii::parallel::distributed::Triangulation<dim, dim> &tria,
    dem::DEMSolver<dim>                                    &dem,
    const MeshAdaptationParameters                         &prm);
} // namespace flotsam

#endif

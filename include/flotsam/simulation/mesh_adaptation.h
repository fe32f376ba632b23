#ifndef flotsam_simulation_mesh_adaptation_h
#define flotsam_simulation_mesh_adaptation_h

#include <deal.II/lac/vector.h>

#include <flotsam/continuum/two_fluid_solver.h>
#include <flotsam/dem/dem_solver.h>
#include <flotsam/simulation/mesh_adaptation_parameters.h>

namespace flotsam
{
  // Refine and coarsen flags from the cell-wise jump of eps_m (max minus
  // min over the cell's vertices; by active cell index, locally owned cells)
  // and the absolute thresholds, within the level bounds; cells below the
  // minimum level are refined whatever their jump. has_particles, if not
  // empty, marks the cells to refine to the maximum level with particles
  // in them.
  template <int dim>
  void
  flag_cells_by_thresholds(dealii::Triangulation<dim, dim>  &tria,
                           const dealii::Vector<float>      &jump,
                           const std::vector<bool>          &has_particles,
                           const MeshAdaptationParameters   &prm);

  // Before the run (not on a resume): the cells whose vertical extent
  // reaches the bed surface at height h, and those below the minimum level,
  // refined to the maximum level, so that the initial state is filled on
  // the fine cells, with the medium inventory of a uniform mesh of that
  // size, instead of interpolated from the coarse ones.
  template <int dim>
  void
  refine_initial_mesh_at_bed_surface(dealii::parallel::distributed::Triangulation<dim, dim> &tria,
                                     double                          h,
                                     const MeshAdaptationParameters &prm);

  // By active cell index, the locally owned cells that hold a particle or
  // come within margin of a particle's centre (of any rank's particles).
  template <int dim>
  std::vector<bool>
  cells_near_particles(const dealii::parallel::distributed::Triangulation<dim, dim> &tria,
                       const dem::DEMSolver<dim>                                    &dem,
                       double                                                        margin);

  // With 'refine around particles', before the run (not on a resume): the
  // cells near the inserted particles refined to the maximum level, the
  // fields carried (a refinement leaves a Q1 field unchanged), so that no
  // particle's kernel starts on cells that later adaptations refine.
  template <int dim>
  void
  refine_around_particles_before_run(
    dealii::parallel::distributed::Triangulation<dim, dim> &tria,
    dem::DEMSolver<dim>                                    &dem,
    continuum::TwoFluidSolver<dim>                         &continuum,
    const MeshAdaptationParameters                         &prm);

  struct MeshChange
  {
    unsigned int refined   = 0; // cells split, over all ranks
    unsigned int coarsened = 0; // cells merged into their parents
  };

  // Adapts the mesh and carries particles and fields through the change.
  // With the continuum the eps_m indicator (bed surface, bubble edges)
  // decides; without it the cells holding particles are refined and the
  // others coarsened. continuum may be null.
  template <int dim>
  MeshChange
  adapt_mesh(dealii::parallel::distributed::Triangulation<dim, dim> &tria,
             dem::DEMSolver<dim>                                    &dem,
             continuum::TwoFluidSolver<dim>                         *continuum,
             const MeshAdaptationParameters                         &prm);
} // namespace flotsam

#endif

#include <deal.II/distributed/tria.h>

#include <deal.II/particles/particle_handler.h>

#include <flotsam/simulation/mesh_adaptation.h>

namespace flotsam
{
  using namespace dealii;

  void
  MeshAdaptationParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("adaptive refinement");
    prm.declare_entry("enabled", "false", Patterns::Bool(),
                      "Adapt the mesh during the run [-].");
    prm.declare_entry("interval", "20", Patterns::Integer(1),
                      "Number of (outer) time steps between mesh "
                      "adaptations [-].");
    prm.declare_entry("maximum level", "2", Patterns::Integer(0, 10),
                      "Largest number of refinements of a cell of the "
                      "initial mesh [-].");
    prm.leave_subsection();
  }

  void
  MeshAdaptationParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("adaptive refinement");
    enabled       = prm.get_bool("enabled");
    interval      = prm.get_integer("interval");
    maximum_level = prm.get_integer("maximum level");
    prm.leave_subsection();
  }

  template <int dim>
  void
  refine_around_particles(parallel::distributed::Triangulation<dim, dim> &tria,
                          dem::DEMSolver<dim>                            &dem,
                          const MeshAdaptationParameters                 &prm)
  {
    dem.prepare_for_mesh_change();
    auto &handler = dem.particle_handler();
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          if (handler.n_particles_in_cell(cell) > 0)
            {
              if (static_cast<unsigned int>(cell->level()) < prm.maximum_level)
                cell->set_refine_flag();
            }
          else if (cell->level() > 0)
            cell->set_coarsen_flag();
        }
    tria.prepare_coarsening_and_refinement();
    handler.prepare_for_coarsening_and_refinement();
    tria.execute_coarsening_and_refinement();
    handler.unpack_after_coarsening_and_refinement();
    dem.reinit_after_mesh_change();
  }

  template void
  refine_around_particles<2>(parallel::distributed::Triangulation<2, 2> &,
                             dem::DEMSolver<2> &,
                             const MeshAdaptationParameters &);
  template void
  refine_around_particles<3>(parallel::distributed::Triangulation<3, 3> &,
                             dem::DEMSolver<3> &,
                             const MeshAdaptationParameters &);
} // namespace flotsam

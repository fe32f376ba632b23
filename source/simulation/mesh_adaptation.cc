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
    prm.declare_entry("refine fraction", "0.2", Patterns::Double(0., 1.),
                      "Share of the total eps_m-jump indicator whose cells "
                      "are refined (fixed-fraction strategy) [-].");
    prm.declare_entry("coarsen fraction", "0.3", Patterns::Double(0., 1.),
                      "Share of the total indicator whose cells are "
                      "coarsened [-].");
    prm.leave_subsection();
  }

  void
  MeshAdaptationParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("adaptive refinement");
    enabled       = prm.get_bool("enabled");
    interval      = prm.get_integer("interval");
    maximum_level = prm.get_integer("maximum level");
    refine_fraction  = prm.get_double("refine fraction");
    coarsen_fraction = prm.get_double("coarsen fraction");
    prm.leave_subsection();
  }

  template <int dim>
  void
  adapt_mesh(parallel::distributed::Triangulation<dim, dim> &tria,
             dem::DEMSolver<dim>                            &dem,
             continuum::TwoFluidSolver<dim>                 *continuum,
             const MeshAdaptationParameters                 &prm)
  {
    dem.prepare_for_mesh_change();
    auto &handler = dem.particle_handler();
    if (continuum)
      continuum->flag_cells_by_volume_fraction_gradient(prm.refine_fraction,
                                                        prm.coarsen_fraction,
                                                        prm.maximum_level);
    else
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
    if (continuum)
      continuum->prepare_for_mesh_change();
    tria.execute_coarsening_and_refinement();
    handler.unpack_after_coarsening_and_refinement();
    dem.reinit_after_mesh_change();
    if (continuum)
      continuum->reinit_after_mesh_change();
  }

  template void
  adapt_mesh<2>(parallel::distributed::Triangulation<2, 2> &,
                dem::DEMSolver<2> &,
                continuum::TwoFluidSolver<2> *,
                const MeshAdaptationParameters &);
  template void
  adapt_mesh<3>(parallel::distributed::Triangulation<3, 3> &,
                dem::DEMSolver<3> &,
                continuum::TwoFluidSolver<3> *,
                const MeshAdaptationParameters &);
} // namespace flotsam

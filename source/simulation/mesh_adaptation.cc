#include <deal.II/base/bounding_box.h>
#include <deal.II/base/mpi.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/particles/particle_handler.h>

#include <flotsam/core/input_error.h>
#include <flotsam/simulation/mesh_adaptation.h>

#include <algorithm>
#include <limits>

namespace flotsam
{
  using namespace dealii;

  void
  MeshAdaptationParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("adaptive refinement");
    prm.declare_entry("enabled", "false", Patterns::Bool(),
                      "Adapt the mesh during the run to the bubbles and the bed "
                      "surface (doc/theory/adaptivity.md) [-].");
    prm.declare_entry("strategy", "eps_m jump", Patterns::Selection("eps_m jump|fixed fraction|kelly"),
                      "eps_m jump: refine a cell where eps_m changes across it (largest "
                      "minus smallest value at its vertices) by more than the refine "
                      "threshold, coarsen it where by less than the coarsen threshold; "
                      "fixed fraction: refine and coarsen the cells that hold the given "
                      "shares of the summed indicator h^(1+dim/2) |grad eps_m|; kelly: "
                      "the same shares of the summed Kelly indicator of eps_m (the jump "
                      "of its normal derivative across the faces, Kelly et al. 1983) [-].");
    prm.declare_entry("refine threshold", "0.03", Patterns::Double(0., 1.),
                      "eps_m jump strategy: change of eps_m across a cell above which it "
                      "is refined; a bubble edge changes eps_m by about the packed "
                      "fraction, and on 20 mm cells a void must be caught while it "
                      "changes eps_m by a few hundredths, or it never forms "
                      "(doc/theory/adaptivity.md) [-].");
    prm.declare_entry("coarsen threshold", "0.01", Patterns::Double(0., 1.),
                      "eps_m jump strategy: change of eps_m across a cell below which it "
                      "is coarsened (all its siblings must be too) [-].");
    prm.declare_entry("refine fraction", "0.2", Patterns::Double(0., 1.),
                      "fixed fraction and kelly strategies: share of the summed indicator "
                      "whose cells are refined [-].");
    prm.declare_entry("coarsen fraction", "0.3", Patterns::Double(0., 1.),
                      "fixed fraction and kelly strategies: share of the summed indicator "
                      "whose cells are coarsened [-].");
    prm.declare_entry("minimum level", "0", Patterns::Integer(0, 10),
                      "Fewest refinements of a cell of the initial mesh; cells below "
                      "it are refined at the first adaptation [-].");
    prm.declare_entry("maximum level", "2", Patterns::Integer(0, 10),
                      "Most refinements of a cell of the initial mesh [-].");
    prm.declare_entry("interval", "20", Patterns::Integer(1),
                      "Number of (outer) time steps between mesh adaptations, unless "
                      "a time interval is given [-].");
    prm.declare_entry("time interval", "0", Patterns::Double(0.),
                      "Simulated time between mesh adaptations; 0: every 'interval' "
                      "steps [s].");
    prm.declare_entry("refine around particles", "false", Patterns::Bool(),
                      "Refine the cells holding particles, and those within "
                      "'particle margin' of one, to the maximum level too, "
                      "from the start of the run; they are not coarsened "
                      "while a particle is that near [-].");
    prm.declare_entry("particle margin", "0", Patterns::Double(0.),
                      "With 'refine around particles': the distance from a "
                      "particle's centre within which cells are refined. The "
                      "kernel's reach (coupling/kernel radius diameters) plus "
                      "the distance a particle travels between adaptations "
                      "keeps every particle and its kernel on cells of the "
                      "maximum level, and the kernel as narrow as on a uniform "
                      "mesh of them (doc/theory/adaptivity.md, \"Refinement "
                      "around particles\"); 0: the cells holding particles "
                      "only [m].");
    prm.declare_entry("particle weight", "0", Patterns::Double(0.),
                      "Work of one particle in the partition of the mesh among MPI "
                      "ranks, in cells (each cell weighs 1); 0: cells only. Applied "
                      "when the mesh is adapted [-].");
    prm.leave_subsection();
  }

  void
  MeshAdaptationParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("adaptive refinement");
    enabled  = prm.get_bool("enabled");
    const std::string name = prm.get("strategy");
    strategy = name == "eps_m jump" ? Strategy::eps_m_jump :
               name == "kelly"      ? Strategy::kelly :
                                      Strategy::fixed_fraction;
    refine_threshold  = prm.get_double("refine threshold");
    coarsen_threshold = prm.get_double("coarsen threshold");
    refine_fraction   = prm.get_double("refine fraction");
    coarsen_fraction  = prm.get_double("coarsen fraction");
    minimum_level     = prm.get_integer("minimum level");
    maximum_level     = prm.get_integer("maximum level");
    interval          = prm.get_integer("interval");
    time_interval     = prm.get_double("time interval");
    refine_around_particles = prm.get_bool("refine around particles");
    particle_margin         = prm.get_double("particle margin");
    particle_weight         = prm.get_double("particle weight");
    prm.leave_subsection();
    if (minimum_level > maximum_level)
      throw InputError("adaptive refinement/minimum level",
                       "must not exceed the maximum level");
    if (strategy == Strategy::eps_m_jump && coarsen_threshold >= refine_threshold)
      throw InputError("adaptive refinement/coarsen threshold",
                       "must be below the refine threshold (a cell would be flagged "
                       "both ways)");
  }

  template <int dim>
  void
  flag_cells_by_thresholds(Triangulation<dim, dim>        &tria,
                           const dealii::Vector<float>    &jump,
                           const std::vector<bool>        &has_particles,
                           const MeshAdaptationParameters &prm)
  {
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const unsigned int level = cell->level();
          const unsigned int index = cell->active_cell_index();
          const bool         holds_particles = !has_particles.empty() && has_particles[index];
          const bool         refine = level < prm.minimum_level ||
                              jump[index] > prm.refine_threshold || holds_particles;
          if (refine && level < prm.maximum_level)
            cell->set_refine_flag();
          else if (!refine && jump[index] < prm.coarsen_threshold &&
                   level > prm.minimum_level)
            cell->set_coarsen_flag();
        }
  }

  template <int dim>
  void
  refine_initial_mesh_at_bed_surface(parallel::distributed::Triangulation<dim, dim> &tria,
                                     const double                                    h,
                                     const MeshAdaptationParameters                 &prm)
  {
    for (unsigned int level = 0; level < prm.maximum_level; ++level)
      {
        for (const auto &cell : tria.active_cell_iterators())
          if (cell->is_locally_owned() && static_cast<unsigned int>(cell->level()) == level)
            {
              double bottom = std::numeric_limits<double>::max(), top = -bottom;
              for (const unsigned int v : cell->vertex_indices())
                {
                  bottom = std::min(bottom, cell->vertex(v)[dim - 1]);
                  top    = std::max(top, cell->vertex(v)[dim - 1]);
                }
              // The nodes at or below h are filled, so the fraction falls to 0
              // in the cell from the last filled row up: the one with h in
              // [bottom, top).
              const double margin = 1e-9 * (top - bottom);
              if (level < prm.minimum_level || (bottom <= h + margin && top > h + margin))
                cell->set_refine_flag();
            }
        tria.execute_coarsening_and_refinement();
      }
  }

  template <int dim>
  std::vector<bool>
  cells_near_particles(const parallel::distributed::Triangulation<dim, dim> &tria,
                       const dem::DEMSolver<dim>                            &dem,
                       const double                                          margin)
  {
    std::vector<bool> near(tria.n_active_cells(), false);
    const auto       &handler = dem.particle_handler();
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->is_locally_owned())
        near[cell->active_cell_index()] = handler.n_particles_in_cell(cell) > 0;
    if (margin <= 0.)
      return near;
    // Every rank needs every particle: a particle a few cells beyond the
    // partition boundary is no ghost, and there are at most a few thousand.
    std::vector<Point<dim>> local(dem.positions().begin(),
                                  dem.positions().begin() + dem.n_local());
    std::vector<Point<dim>> all;
    for (const auto &part : Utilities::MPI::all_gather(tria.get_communicator(), local))
      all.insert(all.end(), part.begin(), part.end());
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->is_locally_owned() && !near[cell->active_cell_index()])
        {
          const BoundingBox<dim> box = cell->bounding_box();
          for (const Point<dim> &x : all)
            {
              // Distance from x to the box: zero inside it.
              double d2 = 0.;
              for (unsigned int k = 0; k < dim; ++k)
                {
                  const double gap = std::max({box.lower_bound(k) - x[k], 0., x[k] - box.upper_bound(k)});
                  d2 += gap * gap;
                }
              if (d2 <= margin * margin)
                {
                  near[cell->active_cell_index()] = true;
                  break;
                }
            }
        }
    return near;
  }

  namespace
  {
    // Executes the flags set on tria, carrying the particles and the fields.
    template <int dim>
    MeshChange
    execute_with_transfer(parallel::distributed::Triangulation<dim, dim> &tria,
                          dem::DEMSolver<dim>                            &dem,
                          continuum::TwoFluidSolver<dim>                 *continuum)
    {
      tria.prepare_coarsening_and_refinement();
      MeshChange change;
      for (const auto &cell : tria.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            change.refined += cell->refine_flag_set() ? 1 : 0;
            change.coarsened += cell->coarsen_flag_set() ? 1 : 0;
          }
      change.refined   = Utilities::MPI::sum(change.refined, tria.get_communicator());
      change.coarsened = Utilities::MPI::sum(change.coarsened, tria.get_communicator());
      auto &handler = dem.particle_handler();
      handler.prepare_for_coarsening_and_refinement();
      if (continuum)
        continuum->prepare_for_mesh_change();
      tria.execute_coarsening_and_refinement();
      handler.unpack_after_coarsening_and_refinement();
      dem.reinit_after_mesh_change();
      if (continuum)
        continuum->reinit_after_mesh_change();
      return change;
    }
  } // namespace

  template <int dim>
  void
  refine_around_particles_before_run(parallel::distributed::Triangulation<dim, dim> &tria,
                                     dem::DEMSolver<dim>                            &dem,
                                     continuum::TwoFluidSolver<dim>                 &continuum,
                                     const MeshAdaptationParameters                 &prm)
  {
    for (unsigned int pass = 0; pass < prm.maximum_level; ++pass)
      {
        dem.prepare_for_mesh_change();
        const std::vector<bool> near = cells_near_particles(tria, dem, prm.particle_margin);
        unsigned int            flagged = 0;
        for (const auto &cell : tria.active_cell_iterators())
          if (cell->is_locally_owned() && near[cell->active_cell_index()] &&
              static_cast<unsigned int>(cell->level()) < prm.maximum_level)
            {
              cell->set_refine_flag();
              ++flagged;
            }
        if (Utilities::MPI::sum(flagged, tria.get_communicator()) == 0)
          {
            // Nothing to refine: the DEM's state is rebuilt as after a change.
            dem.reinit_after_mesh_change();
            return;
          }
        execute_with_transfer(tria, dem, &continuum);
      }
  }

  template <int dim>
  MeshChange
  adapt_mesh(parallel::distributed::Triangulation<dim, dim> &tria,
             dem::DEMSolver<dim>                            &dem,
             continuum::TwoFluidSolver<dim>                 *continuum,
             const MeshAdaptationParameters                 &prm)
  {
    dem.prepare_for_mesh_change();
    std::vector<bool> has_particles;
    if (!continuum || prm.refine_around_particles)
      has_particles = cells_near_particles(tria, dem, continuum ? prm.particle_margin : 0.);
    if (!continuum)
      {
        // The particles alone: refined where they are, coarse elsewhere.
        MeshAdaptationParameters particles_only = prm;
        particles_only.minimum_level     = 0;
        particles_only.refine_threshold  = 1.;
        particles_only.coarsen_threshold = 1.;
        flag_cells_by_thresholds(tria, dealii::Vector<float>(tria.n_active_cells()),
                                 has_particles, particles_only);
      }
    else if (prm.strategy == MeshAdaptationParameters::Strategy::eps_m_jump)
      flag_cells_by_thresholds(tria, continuum->cell_volume_fraction_jumps(),
                               has_particles, prm);
    else
      {
        using Indicator = typename continuum::TwoFluidSolver<dim>::VolumeFractionIndicator;
        continuum->flag_cells_by_volume_fraction_indicator(
          prm.strategy == MeshAdaptationParameters::Strategy::kelly ? Indicator::kelly :
                                                                      Indicator::gradient,
          prm.refine_fraction, prm.coarsen_fraction, prm.maximum_level);
        for (const auto &cell : tria.active_cell_iterators())
          if (cell->is_locally_owned())
            {
              const unsigned int level = cell->level();
              if (level <= prm.minimum_level)
                cell->clear_coarsen_flag();
              if ((level < prm.minimum_level ||
                   (!has_particles.empty() && has_particles[cell->active_cell_index()])) &&
                  level < prm.maximum_level)
                {
                  cell->clear_coarsen_flag();
                  cell->set_refine_flag();
                }
            }
      }
    return execute_with_transfer(tria, dem, continuum);
  }

  template void
  refine_initial_mesh_at_bed_surface<2>(parallel::distributed::Triangulation<2, 2> &, double,
                                        const MeshAdaptationParameters &);
  template void
  refine_initial_mesh_at_bed_surface<3>(parallel::distributed::Triangulation<3, 3> &, double,
                                        const MeshAdaptationParameters &);
  template void
  flag_cells_by_thresholds<2>(Triangulation<2, 2> &, const dealii::Vector<float> &,
                              const std::vector<bool> &, const MeshAdaptationParameters &);
  template void
  flag_cells_by_thresholds<3>(Triangulation<3, 3> &, const dealii::Vector<float> &,
                              const std::vector<bool> &, const MeshAdaptationParameters &);
  template std::vector<bool>
  cells_near_particles<2>(const parallel::distributed::Triangulation<2, 2> &,
                          const dem::DEMSolver<2> &, double);
  template std::vector<bool>
  cells_near_particles<3>(const parallel::distributed::Triangulation<3, 3> &,
                          const dem::DEMSolver<3> &, double);
  template void
  refine_around_particles_before_run<2>(parallel::distributed::Triangulation<2, 2> &,
                                        dem::DEMSolver<2> &, continuum::TwoFluidSolver<2> &,
                                        const MeshAdaptationParameters &);
  template void
  refine_around_particles_before_run<3>(parallel::distributed::Triangulation<3, 3> &,
                                        dem::DEMSolver<3> &, continuum::TwoFluidSolver<3> &,
                                        const MeshAdaptationParameters &);
  template MeshChange
  adapt_mesh<2>(parallel::distributed::Triangulation<2, 2> &,
                dem::DEMSolver<2> &,
                continuum::TwoFluidSolver<2> *,
                const MeshAdaptationParameters &);
  template MeshChange
  adapt_mesh<3>(parallel::distributed::Triangulation<3, 3> &,
                dem::DEMSolver<3> &,
                continuum::TwoFluidSolver<3> *,
                const MeshAdaptationParameters &);
} // namespace flotsam

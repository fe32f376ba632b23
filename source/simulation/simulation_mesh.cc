#include <flotsam/core/root_rank.h>
#include <flotsam/simulation/mesh_adaptation.h>
#include <flotsam/simulation/simulation.h>

#include <algorithm>
#include <cmath>

// The mesh adaptation of a run and its record (adaptation.csv).
namespace flotsam
{
  using namespace dealii;

  template <int dim>
  void
  Simulation<dim>::adapt_mesh_if_due()
  {
    const auto &a = prm.adaptation;
    if (!a.enabled)
      return;
    // By the time interval: when the step crossed a multiple of it (so a
    // resumed run adapts where the uninterrupted one did).
    const bool due =
      a.time_interval > 0. ?
        std::floor(time / a.time_interval * (1. + 1e-12)) >
          std::floor((time - last_dt) / a.time_interval * (1. + 1e-12)) :
        step_number % a.interval == 0;
    if (!due)
      return;
    TimerOutput::Scope t(timer, "mesh adaptation");
    const unsigned int cells_before     = tria.n_global_active_cells();
    const unsigned int particles_before = dem->n_particles();
    const double mass_before   = continuum ? continuum->diagnostics().medium_mass : 0.;
    const double volume_before = coupling ? continuum->particle_volume() : 0.;
    const auto   transit_before =
      coupling ? continuum->vertical_drag_in_transit() : std::array<double, 2>{};
    const MeshChange change = adapt_mesh(p4est_mesh(), *dem, continuum.get(), a);
    if (coupling)
      coupling->redeposit_after_mesh_change(*dem, continuum->particle_sources());

    const unsigned int cells     = tria.n_global_active_cells();
    const unsigned int particles = dem->n_particles();
    const auto relative_change = [](const double before, const double after) {
      return before != 0. ? (after - before) / before : after;
    };
    const double mass_change =
      continuum ? relative_change(mass_before, continuum->diagnostics().medium_mass) : 0.;
    const double volume_change =
      coupling ? relative_change(volume_before, continuum->particle_volume()) : 0.;
    const auto transit =
      coupling ? continuum->vertical_drag_in_transit() : std::array<double, 2>{};
    fewest_cells = n_adaptations == 0 ? std::min(cells_before, cells) :
                                        std::min({fewest_cells, cells_before, cells});
    most_cells   = std::max({most_cells, cells_before, cells});
    ++n_adaptations;
    largest_medium_mass_change =
      std::max(largest_medium_mass_change, std::abs(mass_change));
    largest_particle_volume_change =
      std::max(largest_particle_volume_change, std::abs(volume_change));
    particles_changed_by_adaptation +=
      std::abs(static_cast<int>(particles) - static_cast<int>(particles_before));
    on_root_rank(comm, [&] {
      adaptation_log->write_row(
        {{"time", time},
         {"step", step_number},
         {"cells_before", cells_before},
         {"cells", cells},
         {"cells_refined", change.refined},
         {"cells_coarsened", change.coarsened},
         {"medium_mass_change", mass_change},
         {"particle_volume_change", volume_change},
         {"particles_before", particles_before},
         {"particles", particles},
         {"gas_drag_in_transit_before", transit_before[0]},
         {"gas_drag_in_transit", transit[0]},
         {"medium_drag_in_transit_before", transit_before[1]},
         {"medium_drag_in_transit", transit[1]},
         {"kernel_radius", coupling ? coupling->kernel_radius() : 0.}});
    });
  }

  template <int dim>
  parallel::distributed::Triangulation<dim, dim> &
  Simulation<dim>::p4est_mesh()
  {
    // Parameters::parse_parameters() refuses adaptation with strips.
    return dynamic_cast<parallel::distributed::Triangulation<dim, dim> &>(tria);
  }

  template class Simulation<2>;
  template class Simulation<3>;
} // namespace flotsam

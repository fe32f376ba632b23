#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <deal.II/particles/particle_handler.h>

#include <boost/archive/text_iarchive.hpp>
#include <boost/archive/text_oarchive.hpp>
#include <boost/serialization/map.hpp>
#include <boost/serialization/string.hpp>
#include <boost/serialization/utility.hpp>
#include <boost/serialization/vector.hpp>

#include <flotsam/core/input_error.h>
#include <flotsam/io/cell_records.h>
#include <flotsam/simulation/simulation.h>

#include "run_helpers.h"

#include <filesystem>
#include <fstream>

// Checkpoints, resuming and the record of the run's parts
// (doc/running.md "Checkpoints and resuming").
namespace flotsam
{
  using namespace dealii;
  using namespace simulation_internal;

  // Every 'checkpoint interval' of simulated time, every 'checkpoint wall
  // interval' of wall time (as rank 0 sees it), and at the end of a run
  // that writes checkpoints.
  template <int dim>
  void
  Simulation<dim>::write_checkpoint_if_due(const bool run_ends)
  {
    const double interval = prm.control.checkpoint_interval;
    const double wall_interval = prm.control.checkpoint_interval_wall;
    if ((interval <= 0. && wall_interval <= 0.) || time == time_of_last_checkpoint)
      return;
    bool due = run_ends;
    if (interval > 0. && time >= event_time(n_checkpoints + 1, interval) * (1. - 1e-12))
      {
        due           = true;
        n_checkpoints = static_cast<unsigned int>(std::floor(time / interval + 1e-9));
      }
    if (wall_interval > 0.)
      due = due || Utilities::MPI::broadcast(
                     comm, wall_seconds() - wall_last_checkpoint >= wall_interval, 0);
    if (due)
      write_checkpoint();
  }

  template <int dim>
  void
  Simulation<dim>::write_checkpoint()
  {
    TimerOutput::Scope t(timer, "checkpoint");
    namespace fs    = std::filesystem;
    const bool root = Utilities::MPI::this_mpi_process(comm) == 0;
    const fs::path kept  = checkpoint_directory(prm.control.output_directory);
    const fs::path fresh = kept.string() + ".new";
    if (root)
      {
        fs::remove_all(fresh);
        fs::create_directories(fresh);
      }
    MPI_Barrier(comm);

    // The order of the attached data is the order of resume_from_checkpoint().
    dem->prepare_for_checkpoint((fresh / "particles").string());
    if (continuum)
      continuum->prepare_for_checkpoint((fresh / "fields").string());
    if (io::mesh_carries_checkpoint_data(tria))
      tria.save((fresh / "mesh").string());
    if (continuum)
      continuum->checkpoint_written();
    dem->continue_after_checkpoint();

    update_run_part();
    const unsigned int n_particles = dem->n_particles();
    bool               written     = true;
    if (root)
      {
        std::ofstream out(fresh / "state");
        {
          boost::archive::text_oarchive archive(out);
          timeseries_bytes = timeseries->bytes_written();
          step_log_bytes   = step_log ? step_log->bytes_written() : 0;
          budget_bytes     = budget_log ? budget_log->bytes_written() : 0;
          adaptation_bytes = adaptation_log ? adaptation_log->bytes_written() : 0;
          serialize_run_state(archive);
        }
        out.close();
        // Beside the state, not in it: the state of a resumed run is the
        // uninterrupted run's to the bit (doc/running.md), its timings not.
        io::write_run_parts((fresh / "run_parts.csv").string(), run_parts);
        written = bool(out);
        if (written)
          {
            // Written last: it marks the new checkpoint complete.
            CheckpointSummary{dim, tria.n_global_coarse_cells(), checkpoint_format,
                              prm.geometry.mesh_file.empty() ?
                                prm.geometry.cells :
                                std::array<unsigned int, 3>{{0, 0, 0}},
                              prm.geometry.partition == BedGeometry::Partition::strips}
              .write(
              fresh / "summary.txt", time, step_number, n_particles,
              Utilities::MPI::n_mpi_processes(comm));
            fs::remove_all(kept);
            fs::rename(fresh, kept);
            write_run_parts();
          }
      }
    if (!Utilities::MPI::broadcast(comm, written, 0))
      throw RunError("could not write the checkpoint in '" + fresh.string() +
                     "' (disk full?)");
    wall_last_checkpoint    = wall_seconds();
    time_of_last_checkpoint = time;
    pcout << "flotsam: checkpoint at t = " << time << " s in " << kept.string()
          << std::endl;
  }

  // Everything of a checkpoint but the data attached to the mesh, both ways.
  template <int dim>
  template <class Archive>
  void
  Simulation<dim>::serialize_run_state(Archive &archive)
  {
    archive &time &last_dt &proposed_dt &step_number &n_diagnostics &n_snapshots
      &n_rejected_steps &rejections_by_kind &last_nonlinear_iterations &last_linear_iterations
        &n_checkpoints &timeseries_bytes &step_log_bytes &budget_bytes;
    archive &*dem &*snapshots &*layers &budget;
    if (Archive::is_saving::value || loaded_checkpoint_format >= 2)
      archive &*separation;
    if (continuum)
      archive &*continuum;
    if (coupling)
      archive &*coupling;
    if (Archive::is_saving::value || loaded_checkpoint_format >= 3)
      archive &adaptation_bytes &n_adaptations &fewest_cells &most_cells
        &largest_medium_mass_change &largest_particle_volume_change
          &particles_changed_by_adaptation;
    if (Archive::is_saving::value || loaded_checkpoint_format >= 4)
      archive &step_cap;
    else
      step_cap = prm.control.maximum_time_step;
    if (coupling)
      {
        if (Archive::is_saving::value || loaded_checkpoint_format >= 5)
          coupling->serialize_kernel_radius(archive);
        else
          coupling->use_widest_kernel();
      }
  }

  // The coarse mesh of the input, refined and partitioned as in the checkpoint.
  template <int dim>
  void
  Simulation<dim>::load_checkpoint_mesh()
  {
    const auto dir = checkpoint_to_resume(prm.control.output_directory);
    if (!std::filesystem::exists(dir / "summary.txt"))
      throw InputError("simulation/resume",
                       "there is no checkpoint in '" + dir.string() + "'");
    const auto saved = CheckpointSummary::read(dir / "summary.txt");
    if (saved.format > checkpoint_format ||
        saved.format < checkpoint_format_without_separation)
      throw InputError("simulation/resume",
                       "the checkpoint in '" + dir.string() + "' has format " +
                         std::to_string(saved.format) + "; this flotsam reads formats " +
                         std::to_string(checkpoint_format_without_separation) + " to " +
                         std::to_string(checkpoint_format) +
                         " only (it was written by another version; start the run "
                         "again or resume it with that version)");
    if (saved.dimension != dim || saved.coarse_cells != tria.n_global_coarse_cells())
      throw InputError("simulation/resume",
                       "the checkpoint in '" + dir.string() + "' is of a " +
                         std::to_string(saved.dimension) + "D mesh of " +
                         std::to_string(saved.coarse_cells) +
                         " coarse cells; this input makes a " + std::to_string(dim) +
                         "D one of " + std::to_string(tria.n_global_coarse_cells()));
    const bool recorded = saved.cells[0] > 0 && prm.geometry.mesh_file.empty();
    if (recorded && saved.cells != prm.geometry.cells)
      throw InputError("geometry/cells",
                       "the checkpoint in '" + dir.string() + "' is of a mesh of " +
                         std::to_string(saved.cells[0]) + " x " +
                         std::to_string(saved.cells[dim == 3 ? 2 : 1]) +
                         (dim == 3 ? " x " + std::to_string(saved.cells[1]) : "") +
                         " cells (width, height" + (dim == 3 ? ", depth" : "") +
                         "); this input makes another");
    const bool         strips  = prm.geometry.partition == BedGeometry::Partition::strips;
    const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(comm);
    if (saved.strips != strips)
      throw InputError("geometry/partition",
                       "the checkpoint in '" + dir.string() + "' was written with partition = " +
                         (saved.strips ? "strips" : "curve") + "; this input asks for " +
                         (strips ? "strips" : "curve"));
    // A strip mesh is built again from the input; its cell records are
    // those of the writer's strips.
    if (strips && saved.ranks != n_ranks)
      throw InputError("geometry/partition",
                       "the checkpoint in '" + dir.string() + "' was written on " +
                         std::to_string(saved.ranks) + " MPI rank(s) with partition = "
                         "strips, which resumes on as many only; this run has " +
                         std::to_string(n_ranks));
    if (!strips)
      tria.load((dir / "mesh").string());
    if (!prm.adaptation.enabled &&
        BedGeometry::distributor_level(tria) != prm.geometry.distributor_refinement)
      throw InputError("geometry/distributor refinement",
                       "the checkpoint in '" + dir.string() + "' is of a mesh refined " +
                         std::to_string(BedGeometry::distributor_level(tria)) +
                         " time(s) along the distributor; this input asks for " +
                         std::to_string(prm.geometry.distributor_refinement));
  }

  // Called by setup() on the mesh of the checkpoint, after the physics
  // objects were made for it.
  template <int dim>
  void
  Simulation<dim>::resume_from_checkpoint()
  {
    const auto    dir = checkpoint_to_resume(prm.control.output_directory);
    loaded_checkpoint_format = CheckpointSummary::read(dir / "summary.txt").format;
    std::ifstream in(dir / "state");
    boost::archive::text_iarchive archive(in);
    serialize_run_state(archive);
    if (const auto changed = separation->settings_changed_since_checkpoint();
        loaded_checkpoint_format >= 2 && !changed.empty())
      pcout << "flotsam: warning: separation.csv keeps the statistics of the checkpoint:"
            << changed << std::endl;
    if (loaded_checkpoint_format < 2 && time > prm.layers.averaging_start)
      pcout << "flotsam: warning: the checkpoint (format " << loaded_checkpoint_format
            << ") holds no separation statistics; separation.csv counts the samples "
               "from t = "
            << time << " s on only" << std::endl;
    // A checkpoint from before the record (2026-12-18) has none: the
    // record then starts at the resume.
    run_parts = io::read_run_parts((dir / "run_parts.csv").string());
    dem->resume_from_checkpoint((dir / "particles").string());
    if (continuum)
      continuum->resume_from_checkpoint((dir / "fields").string());
    if (time >= prm.control.end_time * (1. - 1e-12))
      throw InputError("simulation/end time",
                       "the checkpoint is at t = " + std::to_string(time) +
                         " s; a resumed run needs a later end time");
    time_of_last_checkpoint = time;
    pcout << "flotsam: resuming at t = " << time << " s (step " << step_number
          << ") from " << dir.string() << std::endl;
  }

  template <int dim>
  void
  Simulation<dim>::update_run_part()
  {
    auto &part        = run_parts.back();
    part.end_time     = time;
    part.steps        = step_number - step_at_part_start;
    part.wall_seconds = Utilities::MPI::broadcast(comm, wall_seconds() - wall_start, 0);
    part.cpu_seconds  = Utilities::MPI::sum(io::process_cpu_seconds() - cpu_at_part_start, comm);
  }

  template <int dim>
  void
  Simulation<dim>::write_run_parts() const
  {
    io::write_run_parts(prm.control.output_directory + "/run_parts.csv", run_parts);
  }

  template class Simulation<2>;
  template class Simulation<3>;
} // namespace flotsam

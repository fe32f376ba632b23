#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <deal.II/particles/particle_handler.h>

#include <deal.II/numerics/data_out.h>


#include <flotsam/core/input_error.h>
#include <flotsam/core/root_rank.h>
#include <flotsam/core/step_size.h>
#include <flotsam/core/version.h>
#include <flotsam/io/run_log.h>
#include <flotsam/simulation/mesh_adaptation.h>
#include <flotsam/simulation/simulation.h>

#include "run_helpers.h"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <numeric>
#include <sstream>

#include <unistd.h>

namespace flotsam
{
  using namespace dealii;
  using namespace simulation_internal;

  namespace
  {
    // adaptation.csv, a row per mesh adaptation: the cells split and the
    // cells merged into their parents; the changes are relative,
    // (after - before) / before; the drag in transit is the particles'
    // vertical impulse the continua have still to receive [N s per m of
    // depth in 2D]; the kernel radius is the coupling's on the new mesh [m].
    std::vector<std::string>
    adaptation_columns()
    {
      return {"time", "step", "cells_before", "cells", "cells_refined",
              "cells_coarsened", "medium_mass_change",
              "particle_volume_change", "particles_before", "particles",
              "gas_drag_in_transit_before", "gas_drag_in_transit",
              "medium_drag_in_transit_before", "medium_drag_in_transit",
              "kernel_radius"};
    }

    // The signal that asked the run to stop (SIGTERM, SIGINT), 0 if none:
    // the time loop checks it after every step.
    volatile std::sig_atomic_t stop_signal = 0;

    void
    request_stop(const int signal)
    {
      stop_signal = signal;
    }

    // SIGTERM and SIGINT stop the run at the end of the step while it
    // lives, as their default handlers did before and after.
    struct StopOnSignals
    {
      StopOnSignals()
        : term(std::signal(SIGTERM, request_stop))
        , interrupt(std::signal(SIGINT, request_stop))
      {
        stop_signal = 0;
      }
      ~StopOnSignals()
      {
        std::signal(SIGTERM, term);
        std::signal(SIGINT, interrupt);
      }
      void (*term)(int), (*interrupt)(int);
    };
  } // namespace

  template <int dim>
  Simulation<dim>::Simulation(const Parameters &parameters,
                              MPI_Comm          comm,
                              const RunRecord  &record)
    : prm(parameters)
    , record(record)
    , comm(comm)
    , pcout(std::cout, Utilities::MPI::this_mpi_process(comm) == 0)
    , timer(comm,
            pcout,
            prm.control.timer_summary ? TimerOutput::summary : TimerOutput::never,
            TimerOutput::wall_times)
    , mesh(prm.geometry.template make_triangulation<dim>(comm))
    , tria(*mesh)
    , mapping(1)
  {}

  template <int dim>
  void
  Simulation<dim>::setup()
  {
    TimerOutput::Scope t(timer, "setup");
    // The verification tests of the medium alone run without gas viscosity
    // (no drag); a bed with gas flow or coupled particles cannot.
    if (prm.fluid.enabled && prm.fluid.gas.viscosity <= 0. &&
        (prm.fluid.inlet_superficial_velocity > 0. ||
         (prm.coupling.enabled && prm.particles.number_per_density > 0)))
      throw InputError("gas/viscosity",
                       "must be > 0 with gas flowing in or coupled particles (the "
                       "drag laws divide by it)");
    if (prm.control.print_banner)
      {
        const std::time_t now = std::time(nullptr);
        char              date[32];
        std::strftime(date, sizeof(date), "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&now));
        pcout << "flotsam " << version() << " (commit " << commit() << "), deal.II "
              << DEAL_II_PACKAGE_VERSION << ", " << Utilities::MPI::n_mpi_processes(comm)
              << " MPI rank(s), " << date << std::endl;
      }
    if (prm.control.resume)
      load_checkpoint_mesh();
    else if (prm.adaptation.enabled && prm.fluid.enabled)
      refine_initial_mesh_at_bed_surface(p4est_mesh(), prm.fluid.static_bed_height,
                                         prm.adaptation);
    else if (prm.geometry.partition == BedGeometry::Partition::curve)
      prm.geometry.refine_along_distributor(tria);
    dem = std::make_unique<dem::DEMSolver<dim>>(
      tria, mapping, prm.geometry, prm.particles,
      prm.control.template gravity<dim>(), prm.control.dem_steps_per_collision);
    if (prm.adaptation.enabled && prm.adaptation.particle_weight > 0.)
      particle_weights = tria.signals.weight.connect(
        [this](const typename Triangulation<dim>::cell_iterator &cell,
               const typename Triangulation<dim>::CellStatus     status) -> unsigned int {
          // A cell weighs 1000 (deal.II's unit) plus its particles.
          const auto  &handler = dem->particle_handler();
          double       n       = 0.;
          if (status == Triangulation<dim>::CELL_COARSEN)
            for (const auto &child : cell->child_iterators())
              n += handler.n_particles_in_cell(child);
          else
            n = handler.n_particles_in_cell(cell);
          if (status == Triangulation<dim>::CELL_REFINE)
            n /= GeometryInfo<dim>::max_children_per_cell;
          return 1000 + static_cast<unsigned int>(
                          std::lround(1000. * prm.adaptation.particle_weight * n));
        });
    double clearance = 0.;
    if (prm.fluid.enabled)
      {
        continuum = std::make_unique<continuum::TwoFluidSolver<dim>>(
          tria, mapping, prm.fluid, prm.geometry,
          prm.control.template gravity<dim>(), timer);
        continuum->setup();
        if (prm.coupling.enabled && prm.particles.number_per_density > 0)
          {
            // Only particles kept on the finest cells keep a kernel sized by
            // their cells from jumping as they move (doc/theory/coupling.md).
            const bool on_finest_cells =
              prm.adaptation.enabled && prm.adaptation.refine_around_particles;
            coupling = std::make_unique<coupling::ParticleFluidCoupling<dim>>(
              prm.coupling, prm.fluid, prm.particles, *continuum,
              on_finest_cells ? coupling::KernelWidth::cells_with_particles :
                                coupling::KernelWidth::coarsest_cell);
            coupling->reinit(*dem);
            // The kernel of a particle resting on the packed medium would
            // put its volume into the bed's top nodes, where eps_g would
            // fall below the packed void fraction (P* of 1e11 Pa); before
            // the particles are there, the widest kernel stands for theirs.
            clearance = coupling->widest_kernel_radius();
          }
      }
    snapshots = std::make_unique<io::SnapshotWriter<dim>>(
      prm.control.output_directory, prm.particles.slab_thickness, prm.control.output_vtu,
      prm.control.output_hdf5);
    layers = std::make_unique<diagnostics::LayerStatistics<dim>>(prm.layers,
                                                                 prm.particles);
    separation = std::make_unique<diagnostics::SeparationStatistics<dim>>(
      prm.separation, prm.layers, prm.particles, prm.geometry.height);
    if (prm.control.resume)
      resume_from_checkpoint();
    else
      {
        dem->insert_random_particles(clearance);
        if (continuum && prm.adaptation.enabled && prm.adaptation.refine_around_particles)
          refine_around_particles_before_run(p4est_mesh(), *dem, *continuum, prm.adaptation);
        if (coupling)
          coupling->reinit(*dem);
      }
    if (coupling)
      {
        dem->set_fluid_force_model(coupling.get());
        if (!prm.control.resume)
          coupling->deposit_initial_volume(*dem, continuum->particle_sources());
      }
    if (!prm.control.resume)
      {
        proposed_dt = prm.control.initial_time_step;
        step_cap    = prm.control.maximum_time_step;
      }
    check_output_directory();
    print_setup();
  }

  template <int dim>
  void
  Simulation<dim>::print_setup() const
  {
    pcout << "flotsam: " << dim << "D bed " << prm.geometry.width << " m x ";
    if (dim == 3)
      pcout << prm.geometry.depth << " m x ";
    pcout << prm.geometry.height << " m (x, " << (dim == 3 ? "y, z" : "y")
          << "), " << tria.n_global_active_cells() << " cells";
    if (prm.geometry.distributor_refinement > 0)
      pcout << ", those along the distributor halved "
            << prm.geometry.distributor_refinement << " time(s)";
    pcout << "\n"
          << "flotsam: " << dem->n_particles() << " particles of "
          << prm.particles.diameter << " m in " << prm.particles.n_classes()
          << " density classes; smallest collision time "
          << dem->smallest_collision_time() << " s, DEM step "
          << dem->time_step() << " s" << std::endl;
    if (continuum)
      pcout << "flotsam: two-fluid continuum on "
            << continuum->scalar_dof_handler().n_dofs() << " nodes; static bed "
            << prm.fluid.static_bed_height << " m at eps_m = "
            << prm.fluid.initial_volume_fraction << ", inlet "
            << prm.fluid.inlet_superficial_velocity << " m/s" << std::endl;
    if (continuum)
      {
        using continuum::MediumWallModel;
        const auto &f  = prm.fluid;
        const bool  jj = f.wall_model == MediumWallModel::johnson_jackson;
        const auto  name = [](const MediumWallModel model) {
          return model == MediumWallModel::johnson_jackson ? "Johnson-Jackson" :
                 model == MediumWallModel::free_slip       ? "free slip" :
                                                             "no slip";
        };
        pcout << "flotsam: closures: Theta " << f.granular_temperature->description()
              << ", medium walls " << name(f.wall_model) << " (distributor "
              << name(f.distributor_model) << ")"
              << ", gas walls " << (f.gas_wall_slip ? "free slip" : "no slip")
              << ", gas-medium drag Gidaspow"
              << (f.drag_switch == closures::DragSwitch::arctan_blend ? " (blended)" : "")
              << (coupling ? "; particles coupled (gas drag Gidaspow, medium drag Syamlal, "
                             "kernel radius " :
                             "");
        if (coupling)
          {
            std::ostringstream radius;
            radius << std::setprecision(4) << 1e3 * coupling->kernel_radius();
            pcout << radius.str() << " mm)";
          }
        pcout << std::endl;
        if (!f.granular_temperature->transported() || !jj)
          pcout << "flotsam: note: the reference cases use the granular energy PDE and "
                   "Johnson-Jackson medium walls (medium/granular temperature model = pde, "
                   "medium/wall model = johnson jackson; doc/cases.md), this run does not"
                << std::endl;
      }
    if (coupling && prm.control.end_time < prm.layers.averaging_end)
      pcout << "flotsam: note: the run ends at " << prm.control.end_time
            << " s, "
            << (prm.control.end_time < prm.layers.averaging_start ? "before" :
                                                                     "inside")
            << " the averaging window " << prm.layers.averaging_start << "-"
            << prm.layers.averaging_end
            << " s (diagnostics/averaging start, end) of layers.csv and separation.csv"
            << (prm.control.end_time < prm.layers.averaging_start ?
                  ", which will hold no samples" :
                  "")
            << std::endl;
    const double aspect = prm.geometry.cell_aspect_ratio(dim);
    if (aspect > 2.)
      pcout << "flotsam: warning: the mesh cells are " << aspect
            << " times longer one way than another; the closures and the coupling "
               "kernel assume nearly square cells (geometry/cells: width, height"
            << (dim == 3 ? ", depth" : "") << ")" << std::endl;
  }

  template <int dim>
  void
  Simulation<dim>::suppress_timer_summary()
  {
    timer.disable_output();
  }

  template <int dim>
  void
  Simulation<dim>::print_cost_estimate()
  {
    namespace fs      = std::filesystem;
    const bool   root = Utilities::MPI::this_mpi_process(comm) == 0;
    const double left = prm.control.end_time - time;
    const double n_snapshots_left =
      prm.control.output_interval > 0. ?
        std::floor(left / prm.control.output_interval * (1. + 1e-12)) +
          (prm.control.resume ? 0. : 1.) :
        0.;
    // The scratch folder sits beside the output directory, on the file
    // system the run will write to (seen by every rank).
    double bytes = 0.;
    if (n_snapshots_left > 0.)
      {
        const fs::path folder =
          fs::path(prm.control.output_directory).lexically_normal().string() +
          ".dry-run-" + std::to_string(Utilities::MPI::broadcast(comm, ::getpid(), 0));
        on_root_rank(
          comm,
          [&] {
            fs::remove_all(folder);
            fs::create_directories(folder);
          },
          "--dry-run could not write a test snapshot: ");
        auto kept = std::move(snapshots);
        snapshots =
          std::make_unique<io::SnapshotWriter<dim>>(folder.string(), prm.particles.slab_thickness,
                                                    prm.control.output_vtu,
                                                    prm.control.output_hdf5);
        write_snapshot();
        --n_snapshots;
        snapshots = std::move(kept);
        MPI_Barrier(comm);
        if (root)
          {
            for (const auto &f : fs::recursive_directory_iterator(folder))
              if (f.is_regular_file())
                bytes += f.file_size();
            fs::remove_all(folder);
          }
        bytes = Utilities::MPI::broadcast(comm, bytes, 0);
      }

    const auto count = [](const double x) { return static_cast<unsigned long long>(x); };
    std::ostringstream line;
    line << std::setprecision(3) << "flotsam: dry run: " << count(n_snapshots_left)
         << " snapshots of " << bytes / 1e6 << " MB (" << n_snapshots_left * bytes / 1e9
         << " GB in all; as the initial state's, whose compressed HDF5 is smaller than a "
            "bubbling bed's, by 3 times in case 1), " << count(std::ceil(left / dem->time_step()))
         << " DEM steps of " << dem->time_step() << " s";
    if (continuum)
      line << ", at least " << count(std::ceil(left / prm.control.maximum_time_step))
           << " continuum steps (at the maximum time step)";
    pcout << line.str() << std::endl;
  }

  template <int dim>
  void
  Simulation<dim>::check_output_directory() const
  {
    const std::filesystem::path dir(prm.control.output_directory);
    const bool earlier_run = std::filesystem::exists(dir / "timeseries.csv");
    if (earlier_run && !prm.control.overwrite_output && !prm.control.resume)
      throw InputError("simulation/output directory",
                       "'" + dir.string() +
                         "' holds the results of an earlier run; choose "
                         "another directory or set 'overwrite output = true'");
  }

  template <int dim>
  void
  Simulation<dim>::write_run_record()
  {
    // A resumed run may come from another file (a later end time, say):
    // its files replace the first ones, its screen continues the log.
    on_root_rank(comm, [&] {
      const auto cannot_write = [](const std::filesystem::path &file) {
        return RunError("cannot write '" + file.string() + "' (disk full, or no permission?)");
      };
      const std::filesystem::path dir(prm.control.output_directory);
      for (const auto &[name, text] :
           {std::make_pair("original.prm", &record.input_text),
            std::make_pair("parameters.prm", &record.parameters_used)})
        if (!text->empty())
          {
            std::ofstream file(dir / name);
            file << *text;
            if (!file)
              throw cannot_write(dir / name);
          }
      if (record.log != nullptr &&
          !record.log->open((dir / "log.txt").string(), prm.control.resume))
        throw cannot_write(dir / "log.txt");
    });
  }

  template <int dim>
  void
  Simulation<dim>::prepare_output_directory()
  {
    const std::filesystem::path dir(prm.control.output_directory);
    check_output_directory();
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      std::filesystem::create_directories(dir);
    MPI_Barrier(comm);
    write_run_record();

    // A resumed run continues the files of the earlier one from where they
    // stood at the checkpoint. Only rank 0 writes them; its failure stops
    // every rank.
    const auto open = [&](const std::string &name, std::vector<std::string> columns,
                          const std::uintmax_t bytes_at_checkpoint) {
      const std::string file = (dir / name).string();
      // (a file the checkpoint did not know of starts anew)
      return prm.control.resume && bytes_at_checkpoint > 0 ?
               std::make_unique<io::CSVWriter>(file, columns, bytes_at_checkpoint) :
               std::make_unique<io::CSVWriter>(file, columns);
    };
    on_root_rank(comm, [&] {
      timeseries = open("timeseries.csv",
                        diagnostics::timeseries_columns(prm.particles.densities),
                        timeseries_bytes);
      if (continuum)
        budget_log = open("budget.csv",
                          diagnostics::MomentumBudgetRecorder<dim>::columns(),
                          budget_bytes);
      if (continuum)
        step_log = open("continuum_steps.csv",
                        {"time", "dt", "nonlinear_iterations", "linear_iterations",
                         "rejected_attempts", "clipped_mass_fraction"},
                        step_log_bytes);
      // Before format 5 the record had no kernel radius: it starts anew.
      if (prm.adaptation.enabled)
        adaptation_log =
          open("adaptation.csv", adaptation_columns(),
               prm.control.resume && loaded_checkpoint_format < 5 ? 0 : adaptation_bytes);
      if (prm.control.resume)
        snapshots->discard_snapshots_after_checkpoint();
    });
  }

  // The outer (continuum) step: the proposal of the last step, bounded by
  // the CFL limit of both phases, landing on the next event. Without the
  // continuum it only bounds the span of a DEM sub-cycle.
  template <int dim>
  double
  Simulation<dim>::next_time_step() const
  {
    double next_event = prm.control.end_time;
    next_event = std::min(next_event,
                          event_time(n_diagnostics, prm.control.diagnostics_interval));
    if (prm.control.output_interval > 0.)
      next_event =
        std::min(next_event, event_time(n_snapshots, prm.control.output_interval));
    double dt = prm.control.maximum_time_step;
    if (continuum)
      dt = std::min({dt, proposed_dt, continuum->stable_time_step(prm.control.cfl)});
    if (coupling)
      {
        // The fields are frozen over the sub-cycle: no particle may move
        // more than a fraction of a cell in it.
        double speed = 0.;
        for (unsigned int i = 0; i < dem->n_local(); ++i)
          speed = std::max(speed, dem->velocities()[i].norm());
        speed = Utilities::MPI::max(speed, comm);
        if (speed > 0.)
          dt = std::min(dt, prm.coupling.particle_courant * coupling->smallest_cell() / speed);
      }
    // Land on the event in one step if it is within reach, in two equal ones
    // if it is within two: a step of what is left over can be many orders
    // shorter than the others, and the pressure of a step of 1e-7 s (the
    // constraint's coefficients scale with it) is far off; one such landing
    // put a 44 % dip into a pressure-drop time series.
    // (The DEM lands its own sub-steps, so DEM-only runs keep plain landing.)
    // An event one step of the largest size ahead is reached in one step
    // although the time, a sum of steps, misses it by round-off: testing
    // gap <= dt split 16 % of the steps of a bed at the step limit in two.
    const double gap = next_event - time;
    if (continuum && gap <= dt * (1. + 1e-9))
      return gap;
    if (gap <= dt || !continuum)
      return std::min(gap, dt);
    return gap < 2. * dt ? 0.5 * gap : dt;
  }

  // doc/theory/numerics.md steps 3-7; a rejected step is retried with a
  // shorter one (core/step_size.h). Returns the step taken.
  template <int dim>
  double
  Simulation<dim>::advance_continuum(double dt)
  {
    if (!continuum)
      return dt;
    TimerOutput::Scope t(timer, "continuum");
    unsigned int rejected        = 0;
    double       first_failed_dt = 0.;
    while (true)
      {
        const auto report = continuum->advance(dt);
        if (report.accepted)
          {
            last_nonlinear_iterations = report.nonlinear_iterations;
            last_linear_iterations    = report.linear_iterations;
            const StepProposal next =
              propose_next_step(prm.control, {proposed_dt, step_cap}, dt,
                                report.nonlinear_iterations, rejected, first_failed_dt);
            proposed_dt = next.step;
            step_cap    = next.cap;
            n_rejected_steps += rejected;
            if (step_log)
              step_log->write_row({{"time", time + dt},
                                   {"dt", dt},
                                   {"nonlinear_iterations", double(report.nonlinear_iterations)},
                                   {"linear_iterations", double(report.linear_iterations)},
                                   {"rejected_attempts", double(rejected)},
                                   {"clipped_mass_fraction", report.clipped_mass_fraction}});
            return dt;
          }
        ++rejected;
        ++rejections_by_kind[report.failure_kind];
        if (rejected == 1)
          first_failed_dt = dt;
        const double failed_dt = dt;
        dt = retry_step(prm.control, failed_dt, rejected);
        if (dt < prm.control.minimum_time_step)
          throw RunError("the continuum step failed at t = " +
                         std::to_string(time) + " s even with dt = " +
                         std::to_string(failed_dt) + " s: " + report.failure);
        if (prm.control.report_rejected_steps)
          pcout << "flotsam: step rejected at t = " << time << " s ("
                << report.failure << "); retrying with dt = " << dt << " s"
                << std::endl;
      }
  }

  // doc/theory/numerics.md step 1, with the fields of the continuum step just
  // taken (the continuum goes first, so that a rejected continuum step never
  // has to undo a sub-cycle).
  template <int dim>
  void
  Simulation<dim>::advance_particles(const double t_end)
  {
    TimerOutput::Scope t(timer, "DEM");
    if (coupling)
      {
        coupling->begin_sub_cycle(*dem);
        dem->fluid_fields_changed();
      }
    dem->advance_to(t_end);
  }

  // doc/theory/numerics.md step 2: the sub-cycle's averaged particle volume
  // and drag for the next continuum step.
  template <int dim>
  void
  Simulation<dim>::deposit_particle_sources()
  {
    if (!coupling)
      return;
    TimerOutput::Scope t(timer, "coupling");
    coupling->end_sub_cycle(last_dt);
    coupling->deposit(*dem, continuum->particle_sources());
  }

  template <int dim>
  void
  Simulation<dim>::record_momentum_budget(
    const continuum::MomentumBudget &continuum_budget)
  {
    if (!continuum)
      return;
    TimerOutput::Scope t(timer, "diagnostics");
    budget.add_step(continuum_budget, *dem, coupling.get(),
                    continuum->vertical_drag_in_transit(),
                    prm.control.template gravity<dim>().norm(), last_dt, comm);
  }

  template <int dim>
  void
  Simulation<dim>::write_diagnostics()
  {
    TimerOutput::Scope t(timer, "diagnostics");
    auto row    = diagnostics::particle_timeseries_values(*dem);
    row["time"] = time;
    row["dt"]   = last_dt;
    if (continuum)
      {
        const auto d             = continuum->diagnostics();
        row["p_bottom_centre"]   = d.p_bottom_centre;
        row["pressure_drop"]     = d.pressure_drop;
        row["medium_mass"]       = d.medium_mass;
        row["mean_speed_medium"] = d.mean_speed_medium;
        row["bed_height"]        = d.bed_height;
        row["eps_m_min"]         = d.eps_m_min;
        row["eps_m_max"]         = d.eps_m_max;
      }
    if (coupling)
      for (const auto &[name, value] : diagnostics::particle_force_values(
             *dem, *coupling, prm.control.template gravity<dim>().norm()))
        row[name] = value;
    if (timeseries)
      timeseries->write_row(row);
    if (continuum)
      {
        const auto budget_row =
          budget.take_row(time, *dem, coupling ? coupling->slab_depth() : 1., comm);
        if (budget_log)
          budget_log->write_row(budget_row);
      }
    if (prm.control.echo_timeseries)
      {
        std::ostringstream line;
        line << "diagnostics: time " << time << " n_particles " << row["n_particles"]
             << std::setprecision(9);
        for (const double rho : prm.particles.densities)
          line << " mean_height_" << diagnostics::class_suffix(rho) << ' '
               << row["mean_height_" + diagnostics::class_suffix(rho)];
        line << " kinetic_energy " << row["kinetic_energy"];
        if (continuum)
          for (const char *name : {"pressure_drop", "medium_mass", "bed_height",
                                   "eps_m_min", "eps_m_max"})
            line << ' ' << name << ' ' << row[name];
        pcout << line.str() << std::endl;
      }
    layers->sample(time, *dem);
    separation->sample(time, *dem);
    ++n_diagnostics;
  }

  template <int dim>
  void
  Simulation<dim>::write_snapshot()
  {
    TimerOutput::Scope t(timer, "output");
    dem->update_cell_association();
    if (continuum)
      snapshots->write(
        time, tria, dem->particle_handler(),
        [this](DataOut<dim, dim> &out) { continuum->add_fields(out); },
        [this](const types::particle_index id, std::array<Tensor<1, dim>, 3> &f) {
          if (!coupling)
            return false;
          const auto it = coupling->particle_forces().find(id);
          if (it == coupling->particle_forces().end())
            return false;
          f = {{it->second.gas_drag, it->second.medium_drag, it->second.pressure}};
          return true;
        });
    else
      snapshots->write(time, tria, dem->particle_handler());
    ++n_snapshots;
  }

  template <int dim>
  std::string
  Simulation<dim>::stop_reason() const
  {
    // A signal may reach one rank only; the wall time is rank 0's.
    const int   signal = Utilities::MPI::max(static_cast<int>(stop_signal), comm);
    std::string reason;
    if (signal == SIGTERM)
      reason = "SIGTERM";
    else if (signal == SIGINT)
      reason = "SIGINT";
    else if (Utilities::MPI::broadcast(comm,
                                       prm.control.maximum_wall_time > 0. &&
                                         wall_seconds() - wall_start >=
                                           prm.control.maximum_wall_time,
                                       0))
      reason = "the maximum wall time of " +
               Utilities::to_string(prm.control.maximum_wall_time) + " s";
    return reason;
  }

  template <int dim>
  bool
  Simulation<dim>::run()
  {
    const StopOnSignals stop_on_signals;
    prepare_output_directory();
    wall_start = wall_last_progress = wall_last_checkpoint = wall_seconds();
    time_at_start = time;
    run_parts.push_back({time, time, 0, Utilities::MPI::n_mpi_processes(comm), 0., 0., commit()});
    cpu_at_part_start  = io::process_cpu_seconds();
    step_at_part_start = step_number;
    // At once: the record in the folder must not be an earlier run's.
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      write_run_parts();
    if (!prm.control.resume)
      {
        write_diagnostics();
        if (prm.control.output_interval > 0.)
          write_snapshot();
      }
    else
      {
        n_diagnostics = first_event_after(time, prm.control.diagnostics_interval);
        if (prm.control.output_interval > 0.)
          n_snapshots = first_event_after(time, prm.control.output_interval);
      }

    while (time < prm.control.end_time * (1. - 1e-12))
      {
        last_dt = advance_continuum(next_time_step());
        const auto continuum_budget =
          continuum ? continuum->momentum_budget() :
                      continuum::MomentumBudget();
        advance_particles(time + last_dt);
        deposit_particle_sources();
        record_momentum_budget(continuum_budget);
        time += last_dt;
        ++step_number;
        if (time >= event_time(n_diagnostics, prm.control.diagnostics_interval) *
                      (1. - 1e-12))
          write_diagnostics();
        if (prm.control.output_interval > 0. &&
            time >= event_time(n_snapshots, prm.control.output_interval) *
                      (1. - 1e-12))
          write_snapshot();
        // After the records of the step: the fields that only the next
        // step's assembly rebuilds on the new mesh (P_m, beta_gm) would be
        // written as zeros.
        adapt_mesh_if_due();
        write_checkpoint_if_due(false);
        report_progress(false);
        // Not after the last step: a checkpoint at the end time could not
        // be resumed.
        if (time < prm.control.end_time * (1. - 1e-12))
          stopped_by = stop_reason();
        if (!stopped_by.empty())
          break;
      }
    if (!stopped_by.empty())
      {
        if (time != time_of_last_checkpoint)
          write_checkpoint();
        pcout << "flotsam: stopped at t = " << time << " s of " << prm.control.end_time
              << " s by " << stopped_by << "; resume = true (or auto) continues it"
              << std::endl;
      }
    else
      write_checkpoint_if_due(true);

    if (prm.control.progress_interval_wall > 0.)
      report_progress(true);
    update_run_part();
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      write_run_parts();
    layers->write(prm.control.output_directory + "/layers.csv", comm);
    if (coupling && Utilities::MPI::this_mpi_process(comm) == 0)
      diagnostics::write_separation_csv(prm.control.output_directory + "/separation.csv",
                                        separation->result(), prm.particles.densities);
    // The summary comes last on screen, after the timings.
    if (prm.control.timer_summary)
      timer.print_summary();
    timer.disable_output();
    print_summary();
    return stopped_by.empty();
  }

  template <int dim>
  bool
  run_dimension(const Parameters &parameters, const bool dry_run, const RunRecord &record)
  {
    bool finished = true;
    // Errors are collective (every rank throws); they leave the simulation
    // only after it is destroyed, so that its timer does not report on a
    // run that never happened.
    std::exception_ptr failure;
    {
      Simulation<dim> simulation(parameters, MPI_COMM_WORLD, record);
      try
        {
          simulation.setup();
          if (dry_run)
            simulation.print_cost_estimate();
          else
            finished = simulation.run();
        }
      catch (...)
        {
          failure = std::current_exception();
          simulation.suppress_timer_summary();
        }
    }
    if (failure)
      std::rethrow_exception(failure);
    return finished;
  }

  bool
  run_simulation(const Parameters &parameters, const bool dry_run, const RunRecord &record)
  {
    Parameters resolved = parameters;
    if (resolved.control.resume_if_checkpoint)
      resolved.control.resume = Utilities::MPI::broadcast(
        MPI_COMM_WORLD,
        std::filesystem::exists(checkpoint_to_resume(resolved.control.output_directory) /
                                "summary.txt"),
        0);
    if (resolved.control.dimension == 2)
      return run_dimension<2>(resolved, dry_run, record);
    return run_dimension<3>(resolved, dry_run, record);
  }

  template class Simulation<2>;
  template class Simulation<3>;
} // namespace flotsam

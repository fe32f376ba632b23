#ifndef flotsam_simulation_simulation_h
#define flotsam_simulation_simulation_h

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/timer.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/fe/mapping_q.h>

#include <flotsam/continuum/two_fluid_solver.h>
#include <flotsam/simulation/parameters.h>
#include <flotsam/coupling/particle_fluid_coupling.h>
#include <flotsam/diagnostics/bed_diagnostics.h>
#include <flotsam/diagnostics/momentum_budget.h>
#include <flotsam/dem/dem_solver.h>
#include <flotsam/io/csv_writer.h>
#include <flotsam/io/run_parts.h>
#include <flotsam/io/snapshot_writer.h>

#include <cstdint>
#include <map>
#include <memory>
#include <string>

namespace flotsam
{
  namespace io
  {
    class RunLog;
  }

  // What a run records about itself in its output directory
  // (doc/running.md): the parameter file as given (original.prm), every
  // entry with the value used (parameters.prm) and the screen (log.txt).
  struct RunRecord
  {
    std::string input_text;
    std::string parameters_used;
    io::RunLog *log = nullptr; // on rank 0; null: no log.txt
  };

  // One run: owns the mesh and the physics, and the order of operations
  // (doc/theory/numerics.md "Reference time step").
  template <int dim>
  class Simulation
  {
  public:
    Simulation(const Parameters &parameters, MPI_Comm comm, const RunRecord &record = {});

    // Mesh, particles and every input check; writes nothing.
    void
    setup();
    // False if it stopped before the end time (a signal, the maximum wall
    // time), after writing a checkpoint.
    bool
    run();
    void
    suppress_timer_summary();
    // For --dry-run, after setup(): what the run will write and how many
    // steps it will take (one snapshot is written to a scratch folder and
    // measured, then removed).
    void
    print_cost_estimate();

  private:
    // Refuses a directory that holds an earlier run (unless overwriting or
    // resuming): part of the input check, so --dry-run does it too.
    void
    check_output_directory() const;
    void
    prepare_output_directory();
    void
    write_run_record();
    // Why the run must stop now (collective; empty: it need not).
    std::string
    stop_reason() const;
    // The set-up lines: mesh, particles, continuum, closures (the banner
    // comes first in setup()).
    void
    print_setup() const;
    double
    next_time_step() const;
    double
    advance_continuum(double dt);
    void
    advance_particles(double t_end);
    void
    deposit_particle_sources();
    // The momentum budget of the step just taken, continua and particles.
    void
    record_momentum_budget(
      const continuum::MomentumBudget &continuum_budget);
    void
    adapt_mesh_if_due();
    void
    write_diagnostics();
    void
    write_snapshot();
    // The mesh of an adaptive run, which only p4est can refine.
    dealii::parallel::distributed::Triangulation<dim, dim> &
    p4est_mesh();
    void
    write_checkpoint_if_due(bool run_ends);
    void
    write_checkpoint();
    void
    load_checkpoint_mesh();
    template <class Archive>
    void
    serialize_run_state(Archive &archive);
    void
    resume_from_checkpoint();
    void
    report_progress(bool force);
    void
    print_summary();
    // The running part's figures, up to now (collective), and run_parts.csv.
    void
    update_run_part();
    void
    write_run_parts() const;

    const Parameters                               prm;
    const RunRecord                                record;
    MPI_Comm                                       comm;
    dealii::ConditionalOStream                     pcout;
    dealii::TimerOutput                            timer;
    std::unique_ptr<dealii::parallel::DistributedTriangulationBase<dim, dim>> mesh;
    dealii::parallel::DistributedTriangulationBase<dim, dim> &tria; // *mesh
    dealii::MappingQ<dim>                          mapping;
    std::unique_ptr<dem::DEMSolver<dim>>           dem;
    std::unique_ptr<continuum::TwoFluidSolver<dim>> continuum;
    std::unique_ptr<coupling::ParticleFluidCoupling<dim>> coupling;
    // The particles' share of the partition weights (adaptive refinement/
    // particle weight); declared after dem, so that it is cut first.
    boost::signals2::scoped_connection particle_weights;
    std::unique_ptr<io::CSVWriter>                 timeseries, step_log, budget_log,
      adaptation_log;
    diagnostics::MomentumBudgetRecorder<dim>       budget;
    std::unique_ptr<io::SnapshotWriter<dim>>       snapshots;
    std::unique_ptr<diagnostics::LayerStatistics<dim>> layers;
    std::unique_ptr<diagnostics::SeparationStatistics<dim>> separation;
    // Of the checkpoint resumed from: older formats lack some state.
    unsigned int loaded_checkpoint_format = 0;

    double       time = 0., last_dt = 0., proposed_dt = 0.;
    double       step_cap = 0.; // core/step_size.h
    unsigned int last_nonlinear_iterations = 0, last_linear_iterations = 0,
                 n_rejected_steps = 0;
    unsigned int step_number = 0, n_diagnostics = 0, n_snapshots = 0;
    // Rejected attempts by the kind of failure (StepReport::failure_kind).
    std::map<std::string, unsigned int> rejections_by_kind;
    double       wall_start = 0., wall_last_progress = 0., time_at_start = 0.;
    double       wall_last_checkpoint = 0.;
    unsigned int n_checkpoints = 0; // at multiples of the checkpoint interval
    double       time_of_last_checkpoint = -1.;
    // Of a resumed run: the length of the CSV files at the checkpoint [bytes].
    std::uintmax_t timeseries_bytes = 0, step_log_bytes = 0, budget_bytes = 0,
                   adaptation_bytes = 0;
    // Over the mesh adaptations of the run (adaptation.csv): how many, the
    // cells, and the largest relative change across one of the medium mass
    // and the particle volume int eps_p dx (both conserved), and the
    // particles lost or gained (none).
    unsigned int n_adaptations = 0, fewest_cells = 0, most_cells = 0;
    double       largest_medium_mass_change = 0., largest_particle_volume_change = 0.;
    unsigned int particles_changed_by_adaptation = 0;
    std::string    stopped_by; // of a run that stopped before its end time
    // The parts of the run so far, the running one last (run_parts.csv).
    std::vector<io::RunPart> run_parts;
    double                   cpu_at_part_start  = 0.;
    unsigned int             step_at_part_start = 0;
  };

  // Run (or only set up, for --dry-run) in the dimension of the parameters.
  // Run (or only set up, for --dry-run); false if the run stopped before its
  // end time and can be resumed. resume = auto is resolved here.
  bool
  run_simulation(const Parameters &parameters, bool dry_run, const RunRecord &record = {});
} // namespace flotsam

#endif

#include <flotsam/core/input_error.h>
#include <flotsam/core/simulation_control.h>

namespace flotsam
{
  using dealii::Patterns::Bool;
  using dealii::Patterns::Double;
  using dealii::Patterns::Integer;
  using dealii::Patterns::Selection;

  void
  SimulationControl::declare_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("simulation");
    prm.declare_entry("dimension", "2", Integer(2, 3),
                      "Space dimension of the simulation (2 or 3). In 2D the "
                      "bed is a slice of width x height; particles are "
                      "spheres in a slab.");
    prm.declare_entry("end time", "1", Double(0.),
                      "Simulated time at which the run stops [s].");
    prm.declare_entry("output directory", "output",
                      dealii::Patterns::Anything(),
                      "Directory for all results (created if missing) [-].");
    prm.declare_entry("overwrite output", "false", Bool(),
                      "Allow writing into an output directory that already "
                      "holds a timeseries.csv of another run [-].");
    prm.declare_entry("output interval", "0.1", Double(0.),
                      "Simulated time between field and particle snapshots "
                      "[s]; 0 disables snapshots.");
    prm.declare_entry("output format", "both", Selection("both|vtu|hdf5"),
                      "Files of each snapshot: 'vtu' (solution.pvd and "
                      "particles.pvd over compressed .vtu, for ParaView), "
                      "'hdf5' (solution.xdmf and particles.xdmf over "
                      "solution_*.h5 and particles.h5, for ParaView and the "
                      "scripts: plot-results, validation, flotsam "
                      "--separation), or both [-].");
    prm.declare_entry("diagnostics interval", "0.01", Double(0.),
                      "Simulated time between rows of timeseries.csv [s].");
    prm.declare_entry("progress interval", "5", Double(0.),
                      "Wall time between progress lines on screen [s].");
    prm.declare_entry("print run banner", "true", Bool(),
                      "Start the screen output with the flotsam version and "
                      "commit, the deal.II version, the number of ranks and the "
                      "date; false keeps the screen the same from run to run, "
                      "as the regression tests need [-].");
    prm.declare_entry("timer summary", "true", Bool(),
                      "Print the wall time spent per part of the algorithm "
                      "at the end of the run [-].");
    prm.declare_entry("echo diagnostics", "false", Bool(),
                      "Also print the particle columns of each "
                      "timeseries.csv row on screen [-].");
    prm.declare_entry("report rejected steps", "false", Bool(),
                      "Print a line for every rejected continuum step, with "
                      "its reason and the shorter step it is retried with. "
                      "Otherwise rejections are counted in the progress "
                      "lines and the final summary, which names the most "
                      "common reason [-].");
    prm.declare_entry("gravity", "9.81", Double(0.),
                      "Magnitude of gravity, acting in -y (2D) or -z (3D) "
                      "[m/s^2].");
    prm.declare_entry("checkpoint interval", "0", Double(0.),
                      "Simulated time between checkpoints in "
                      "<output directory>/checkpoint [s]; 0: none on this "
                      "account. A run that writes checkpoints also writes "
                      "one at its end.");
    prm.declare_entry("checkpoint wall interval", "0", Double(0.),
                      "Wall time between checkpoints [s]; 0: none on this "
                      "account. Only the latest checkpoint is kept.");
    prm.declare_entry("resume", "false", Selection("false|true|auto"),
                      "Continue the run whose checkpoint is in the output "
                      "directory, up to 'end time': the results of the "
                      "earlier run are kept up to the checkpoint and "
                      "continued. Everything but the times, intervals and "
                      "output settings must be as in the earlier run. auto: "
                      "resume if there is a checkpoint, else start [-].");
    prm.declare_entry("maximum wall time", "0", Double(0.),
                      "Wall time after which the run writes a checkpoint and "
                      "stops (exit status 4), to be continued with 'resume'; "
                      "for queue limits. SIGTERM and SIGINT do the same at "
                      "the end of the current step. 0: no limit [s].");
    prm.leave_subsection();

    prm.enter_subsection("time stepping");
    prm.declare_entry("initial time step", "1e-4", Double(0.),
                      "First continuum (outer) time step [s].");
    prm.declare_entry("minimum time step", "1e-7", Double(0.),
                      "Smallest continuum time step before the run gives up "
                      "[s].");
    prm.declare_entry("maximum time step", "1e-3", Double(0.),
                      "Largest continuum (outer) time step [s]. Without a "
                      "continuum, the DEM is advanced in outer steps of this "
                      "length.");
    prm.declare_entry("cfl", "0.3", Double(0., 10.),
                      "Courant number bounding the continuum time step [-].");
    prm.declare_entry("target outer iterations", "6", Integer(1),
                      "The continuum step grows by 1.2 after a step that "
                      "needed fewer outer iterations than this and shrinks "
                      "by 0.8 after one that needed more; a step that does "
                      "not converge within 'continuum/maximum nonlinear "
                      "iterations' is retried with 'retry fraction' of it "
                      "[-].");
    prm.declare_entry("retry fraction", "0.5", Double(0.01, 0.99),
                      "A step whose attempt fails (the outer iterations do "
                      "not converge, or eps_m leaves [0, packed + "
                      "tolerance]) is retried with this fraction of its "
                      "length; every further failure of the same step "
                      "halves it [-].");
    prm.declare_entry("step cap after rejection", "0", Double(0., 1.),
                      "After a rejected attempt the steps stay below this "
                      "fraction of the step that failed, the bound rising "
                      "by 'step cap rise' per accepted step until it "
                      "reaches the maximum time step; 0: no bound, the "
                      "step grows back by 1.2 a step into the length that "
                      "failed (doc/theory/numerics.md, \"The step size\") "
                      "[-].");
    prm.declare_entry("step cap rise", "1.02", Double(1.),
                      "Factor by which the bound of 'step cap after "
                      "rejection' rises per accepted step [-].");
    prm.declare_entry("dem steps per collision", "20", Double(1.),
                      "DEM step = smallest collision time t_c / this [-].");
    prm.leave_subsection();
  }

  void
  SimulationControl::parse_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("simulation");
    dimension              = prm.get_integer("dimension");
    end_time               = prm.get_double("end time");
    output_directory       = prm.get("output directory");
    overwrite_output       = prm.get_bool("overwrite output");
    output_interval        = prm.get_double("output interval");
    output_vtu             = prm.get("output format") != "hdf5";
    output_hdf5            = prm.get("output format") != "vtu";
    diagnostics_interval   = prm.get_double("diagnostics interval");
    progress_interval_wall = prm.get_double("progress interval");
    timer_summary          = prm.get_bool("timer summary");
    print_banner           = prm.get_bool("print run banner");
    report_rejected_steps  = prm.get_bool("report rejected steps");
    echo_timeseries        = prm.get_bool("echo diagnostics");
    gravity_magnitude      = prm.get_double("gravity");
    checkpoint_interval      = prm.get_double("checkpoint interval");
    checkpoint_interval_wall = prm.get_double("checkpoint wall interval");
    resume                   = prm.get("resume") == "true";
    resume_if_checkpoint     = prm.get("resume") == "auto";
    maximum_wall_time        = prm.get_double("maximum wall time");
    prm.leave_subsection();

    prm.enter_subsection("time stepping");
    initial_time_step       = prm.get_double("initial time step");
    minimum_time_step       = prm.get_double("minimum time step");
    maximum_time_step       = prm.get_double("maximum time step");
    cfl                     = prm.get_double("cfl");
    target_outer_iterations = prm.get_integer("target outer iterations");
    retry_fraction           = prm.get_double("retry fraction");
    step_cap_after_rejection = prm.get_double("step cap after rejection");
    step_cap_rise            = prm.get_double("step cap rise");
    dem_steps_per_collision = prm.get_double("dem steps per collision");
    prm.leave_subsection();

    if (output_directory.empty())
      throw InputError("simulation/output directory", "must not be empty");
    if (diagnostics_interval <= 0.)
      throw InputError("simulation/diagnostics interval", "must be > 0");
    if (minimum_time_step > maximum_time_step)
      throw InputError("time stepping/minimum time step",
                       "larger than 'maximum time step'");
    if (initial_time_step < minimum_time_step ||
        initial_time_step > maximum_time_step)
      throw InputError("time stepping/initial time step",
                       "outside [minimum time step, maximum time step]");
  }
} // namespace flotsam

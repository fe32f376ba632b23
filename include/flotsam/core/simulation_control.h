#ifndef flotsam_core_simulation_control_h
#define flotsam_core_simulation_control_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/tensor.h>

#include <string>

namespace flotsam
{
  // Entries of "simulation" and "time stepping": what to run, for how long,
  // where to write, and the bounds on the time steps.
  struct SimulationControl
  {
    unsigned int dimension;
    double       end_time;
    std::string  output_directory;
    bool         overwrite_output;
    double       output_interval;
    bool         output_vtu;  // output format: vtu or both
    bool         output_hdf5; // output format: hdf5 or both
    double       diagnostics_interval;
    double       progress_interval_wall;
    bool         timer_summary;
    bool         print_banner;
    bool         echo_timeseries;
    bool         report_rejected_steps;
    double       gravity_magnitude;
    double       checkpoint_interval;
    double       checkpoint_interval_wall;
    bool         resume;
    bool         resume_if_checkpoint; // resume = auto
    double       maximum_wall_time;    // [s], 0: none

    double       initial_time_step;
    double       minimum_time_step;
    double       maximum_time_step;
    double       cfl;
    unsigned int target_outer_iterations;
    double       retry_fraction;
    double       step_cap_after_rejection; // 0: none
    double       step_cap_rise;
    double       dem_steps_per_collision;

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(dealii::ParameterHandler &prm);

    template <int dim>
    dealii::Tensor<1, dim>
    gravity() const
    {
      dealii::Tensor<1, dim> g;
      g[dim - 1] = -gravity_magnitude;
      return g;
    }
  };
} // namespace flotsam

#endif

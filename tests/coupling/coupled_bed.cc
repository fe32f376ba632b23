// A whole coupled run through the application (run_simulation: random
// insertion above the bed, time-step control, sub-cycles, deposits,
// diagnostics) on a small fluidized bed, serially and on 2 ranks
// (coupled_bed.mpirun=2.output), where the particles fall across the
// partition. 10 light (1400 kg/m^3) and 10 heavy (3500 kg/m^3) particles of
// 6.7 mm land on a bed of 4200 kg/m^3 medium at eps_m = 0.5 fluidized at
// 0.08 m/s, an emulsion of about 2100-2500 kg/m^3. Checked after 1 s:
//  - no particle lost, and the medium mass unchanged to 1e-9 relative;
//  - the light class floats at least 1 cm above the heavy one, and the
//    heavy class sits inside the bed (the Archimedes test's rise and sink,
//    now for a landed, mixed batch);
//  - averaged over 0.5-1 s, the pressure force (buoyancy, (M12)) exceeds
//    the weight of the light class and is below that of the heavy one.

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <flotsam/simulation/simulation.h>

#include "coupling_test_tools.h"

int
main(int argc, char **argv)
{
  using namespace dealii;
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ParameterHandler                 handler;
  flotsam::Parameters::declare_parameters(handler);
  handler.parse_input_from_string(test::gently_fluidized_column +
                                  test::light_and_heavy_particles + R"(
    subsection simulation
      set end time             = 1
      set output directory     = coupled-bed-results
      set overwrite output     = true
      set output interval      = 1
      set diagnostics interval = 0.05
      set progress interval    = 0
      set timer summary        = false
    end
    subsection diagnostics
      set averaging start = 0.5
      set averaging end   = 1
    end)");
  flotsam::Parameters prm;
  prm.parse_parameters(handler);
  {
    // The run's own log (retried steps with their numbers) is not part of
    // what is compared; the checks below are.
    std::ostringstream log;
    auto              *terminal = std::cout.rdbuf(log.rdbuf());
    flotsam::run_simulation(prm, false);
    std::cout.rdbuf(terminal);
  }

  const auto  rows = test::read_rows("coupled-bed-results/timeseries.csv");
  const auto &last = rows.back();
  double      buoyancy_light = 0., buoyancy_heavy = 0.;
  unsigned    n_window       = 0;
  for (const auto &row : rows)
    if (row.at("time") >= 0.5 - 1e-9)
      {
        buoyancy_light += row.at("fz_p_1400");
        buoyancy_heavy += row.at("fz_p_3500");
        ++n_window;
      }
  test::out() << std::setprecision(2) << "t = " << last.at("time")
              << " s: mean heights [m] 1400 kg/m^3 " << last.at("mean_height_1400")
              << ", 3500 kg/m^3 " << last.at("mean_height_3500") << ", bed height "
              << last.at("bed_height") << std::endl;
  test::check_relative("particles in the bed", last.at("n_particles"), 20., 1e-12);
  test::check_relative("medium mass [kg]", last.at("medium_mass"),
                       rows.front().at("medium_mass"), 1e-9);
  test::check_above("mean height 1400 - mean height 3500 [m]",
                    last.at("mean_height_1400") - last.at("mean_height_3500"), 0.01, 1);
  test::check_below("mean height 3500 - bed height [m]",
                    last.at("mean_height_3500") - last.at("bed_height"), 0.);
  test::check_above("pressure force / weight, 1400 kg/m^3, mean over 0.5-1 s",
                    buoyancy_light / n_window, 1., 2);
  test::check_below("pressure force / weight, 3500 kg/m^3, mean over 0.5-1 s",
                    buoyancy_heavy / n_window, 1.);
  return test::exit_code();
}

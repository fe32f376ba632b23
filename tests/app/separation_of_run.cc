// The separation figures of a run (doc/theory/separation.md), both ways: a
// coupled column of 10 light (1400 kg/m^3) and 10 heavy (3500 kg/m^3)
// particles dropped onto a gently fluidized emulsion of about
// 2100 kg/m^3 writes separation.csv at its end from its diagnostics rows;
// 'flotsam --separation' reads the same instants from particles.h5 (a
// snapshot with every diagnostics row) and must give the same figures to
// round-off. Physically, the light class floats on the emulsion and the
// heavy one sinks into it: most of the heavy class lies below the median
// cut and most of the light class above it.

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <flotsam/app/separation_of_run.h>
#include <flotsam/simulation/simulation.h>

#include "../coupling/coupling_test_tools.h"

#include <filesystem>

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  namespace fs = std::filesystem;
  const std::string directory = "separation-run";
  {
    dealii::ParameterHandler handler;
    flotsam::Parameters::declare_parameters(handler);
    handler.parse_input_from_string(
      test::gently_fluidized_column + test::light_and_heavy_particles + R"(
      subsection simulation
        set output directory     = )" +
      directory + R"(
        set end time             = 0.25
        set overwrite output     = true
        set output interval      = 0.01
        set diagnostics interval = 0.01
        set progress interval    = 0
        set timer summary        = false
      end
      subsection diagnostics
        set averaging start   = 0.15
        set averaging end     = 0.25
        set separation blocks = 4
      end)");
    flotsam::Parameters prm;
    prm.parse_parameters(handler);
    // parameters.prm, as the application writes it: what --separation reads
    flotsam::RunRecord record;
    std::ostringstream used;
    handler.print_parameters(used, dealii::ParameterHandler::ShortPRM);
    record.parameters_used = used.str();
    std::ostringstream log;
    auto              *terminal = std::cout.rdbuf(log.rdbuf());
    flotsam::run_simulation(prm, false, record);
    std::cout.rdbuf(terminal);
  }
  if (test::root())
    {
      const auto in_run = test::read_rows(directory + "/separation.csv");
      fs::rename(directory + "/separation.csv", directory + "/separation-in-run.csv");
      std::ostringstream log;
      auto              *terminal = std::cout.rdbuf(log.rdbuf());
      flotsam::separation_of_run({directory, {}, {}, ""});
      std::cout.rdbuf(terminal);
      const auto from_file = test::read_rows(directory + "/separation.csv");
      test::check_relative("samples in the window (0.15, 0.16, ..., 0.25 s)",
                           in_run.at(0).at("samples"), 11, 0.);
      test::check_relative("samples read from particles.h5", from_file.at(0).at("samples"),
                           11, 0.);
      test::check_below("separation.csv from particles.h5 vs in the run: largest relative "
                        "difference",
                        test::largest_relative_difference(in_run, from_file), 1e-12);
      const auto &r = in_run.at(0);
      // Most of the heavy class below the cut, most of the light above it.
      test::check_above("heavy minus light fraction below the median cut",
                        r.at("sinks_3500") - r.at("sinks_1400"), 0.5);
      test::check_above("light class mean height minus heavy [m]",
                        r.at("mean_height_1400") - r.at("mean_height_3500"), 0.);
    }
  return test::exit_code();
}

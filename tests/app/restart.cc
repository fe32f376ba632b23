// Checkpoint and restart (doc/verification.md "Runs"): a coupled run stopped
// at 0.05 s and resumed from its checkpoint to 0.1 s continues as the same run
// does without the stop. In between, a resumed run that went on to 0.07 s
// and was "killed" (its own checkpoint thrown away) leaves rows and a
// snapshot after the checkpoint, which the final resume must replace. 10 light and 10 heavy particles of 6.7 mm fall onto
// a gently fluidized bed and land in it at about 0.07 s, after the restart,
// so the resumed part has contacts, rejected steps and the stiff landing.
//
// The uninterrupted run also writes a checkpoint at 0.05 s. On one rank
// the resumed run is the uninterrupted one to the last bit
// (app/restart_bitwise shows it on a bubbling bed); on two, the resumed
// mesh's partition orders the sums over the ranks differently, and
// round-off differences grow in the particles' motion. Checked, on every
// row of timeseries.csv, continuum_steps.csv, layers.csv and separation.csv
// (the last two averaged over 0.03-0.1 s, across the restart, so the
// statistics carried by the checkpoint are checked too): agreement to 1e-7
// relative (1e-12 absolute for values near zero); the same rows; the
// snapshot records continued, not restarted.

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <flotsam/simulation/simulation.h>

#include "../coupling/coupling_test_tools.h"

#include <filesystem>
#include <limits>

namespace
{
  flotsam::Parameters
  parameters(const std::string &directory, const double end_time, const bool resume)
  {
    dealii::ParameterHandler handler;
    flotsam::Parameters::declare_parameters(handler);
    handler.parse_input_from_string(
      test::gently_fluidized_column + test::light_and_heavy_particles + R"(
      subsection simulation
        set output directory     = )" +
      directory + R"(
        set end time             = )" +
      std::to_string(end_time) + R"(
        set resume               = )" +
      (resume ? "true" : "false") + R"(
        set checkpoint interval  = 0.05
        set overwrite output     = true
        set output interval      = 0.02
        set diagnostics interval = 0.01
        set progress interval    = 0
        set timer summary        = false
      end
      subsection diagnostics
        set averaging start = 0.03
        set averaging end   = 0.1
      end)");
    flotsam::Parameters prm;
    prm.parse_parameters(handler);
    return prm;
  }

  void
  run(const std::string &directory, const double end_time, const bool resume)
  {
    std::ostringstream log;
    auto              *terminal = std::cout.rdbuf(log.rdbuf());
    flotsam::run_simulation(parameters(directory, end_time, resume), false);
    std::cout.rdbuf(terminal);
  }

  unsigned int
  count(const std::string &file, const std::string &what)
  {
    std::ifstream in(file);
    unsigned int  n = 0;
    for (std::string line; std::getline(in, line);)
      n += line.find(what) != std::string::npos;
    return n;
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  namespace fs = std::filesystem;
  run("restart-whole", 0.1, false);
  run("restart-parts", 0.05, false);
  // A run that goes on from 0.05 s and is killed at 0.07 s before it writes
  // another checkpoint: its rows and snapshot after the checkpoint must go.
  if (test::root())
    {
      fs::remove_all("restart-saved");
      fs::copy("restart-parts/checkpoint", "restart-saved");
    }
  MPI_Barrier(MPI_COMM_WORLD);
  run("restart-parts", 0.07, true);
  if (test::root())
    {
      fs::remove_all("restart-parts/checkpoint");
      fs::rename("restart-saved", "restart-parts/checkpoint");
    }
  MPI_Barrier(MPI_COMM_WORLD);
  run("restart-parts", 0.1, true);

  for (const char *file :
       {"timeseries.csv", "layers.csv", "separation.csv", "continuum_steps.csv"})
    {
      const auto whole = test::read_rows(std::string("restart-whole/") + file);
      const auto parts = test::read_rows(std::string("restart-parts/") + file);
      test::check_relative(std::string(file) + ": rows, stopped and resumed vs uninterrupted",
                           parts.size(), whole.size(), 0., 6);
      test::check_below(std::string(file) + ": largest relative difference",
                        test::largest_relative_difference(whole, parts), 1e-7);
    }
  for (const char *record : {"solution.pvd", "particles.pvd"})
    test::check_relative(std::string(record) + ": snapshot records",
                         count(std::string("restart-parts/") + record, "<DataSet"),
                         count(std::string("restart-whole/") + record, "<DataSet"), 0.);
  test::check_relative("particle snapshots of the resumed run (0, 0.02, ..., 0.1 s)",
                       count("restart-parts/particles.pvd", "<DataSet"), 6, 0.);
  test::check_above("a checkpoint at the end of the resumed run",
                    std::filesystem::exists("restart-parts/checkpoint/state") ? 1 : 0, 1, 1);
  return test::exit_code();
}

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
// snapshot records continued, not restarted. The cost record
// run_parts.csv (doc/running.md) follows the checkpoint: two parts,
// 0-0.05 s and 0.05-0.1 s (the killed part, done again, not counted), whose
// steps add up to the uninterrupted run's, each with CPU and wall time.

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

  // The rows of run_parts.csv, the part's name first (1, 2, ..., all).
  std::vector<std::vector<std::string>>
  run_parts(const std::string &directory)
  {
    std::ifstream                         in(directory + "/run_parts.csv");
    std::vector<std::vector<std::string>> rows;
    std::string                           line;
    std::getline(in, line); // the header
    while (std::getline(in, line))
      {
        std::stringstream        s(line);
        std::vector<std::string> fields;
        for (std::string f; std::getline(s, f, ',');)
          fields.push_back(f);
        rows.push_back(fields);
      }
    return rows;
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
  {
    // Columns: part, start_time, end_time, steps, ranks, wall_seconds,
    // cpu_seconds, ...
    const auto whole = run_parts("restart-whole"), parts = run_parts("restart-parts");
    const auto value = [](const std::vector<std::string> &row, const unsigned int column) {
      return row.size() > column ? std::stod(row[column]) : -1.;
    };
    test::check_relative("run_parts.csv rows of the resumed run (2 parts and 'all')",
                         parts.size(), 3, 0.);
    if (parts.size() == 3 && whole.size() == 2)
      {
        test::check_relative("part 1 ends at [s]", value(parts[0], 2), 0.05, 1e-12);
        test::check_relative("part 2 starts at [s]", value(parts[1], 1), 0.05, 1e-12);
        test::check_relative("part 2 ends at [s]", value(parts[1], 2), 0.1, 1e-12);
        test::check_relative("steps of the two parts vs the uninterrupted run",
                             value(parts[0], 3) + value(parts[1], 3), value(whole[0], 3), 0.);
        test::check_relative("steps in 'all' vs the sum of the parts", value(parts[2], 3),
                             value(parts[0], 3) + value(parts[1], 3), 0.);
        test::check_relative("ranks of part 2", value(parts[1], 4),
                             dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD), 0.);
        unsigned int without_time = 0;
        for (unsigned int k = 0; k < 2; ++k)
          without_time += !(value(parts[k], 5) > 0. && value(parts[k], 6) > 0.);
        test::check_below("parts without wall or CPU time", without_time, 0.);
        // (a relative difference: the seconds themselves are no test output)
        const double cpu_sum = value(parts[0], 6) + value(parts[1], 6);
        test::check_below("|CPU seconds in 'all' - the sum of the parts| / the sum",
                          std::abs(value(parts[2], 6) - cpu_sum) / cpu_sum, 1e-5);
      }
  }
  test::check_above("a checkpoint at the end of the resumed run",
                    std::filesystem::exists("restart-parts/checkpoint/state") ? 1 : 0, 1, 1);
  return test::exit_code();
}

// Long runs that look after themselves (doc/running.md): a coupled run
// (the column of app/restart: 10 light and 10 heavy particles falling onto
// a gently fluidized bed) to 0.06 s is stopped twice and resumed with
// 'resume = auto', and must end as the uninterrupted run does:
// - by 'maximum wall time = 1e-9': it stops after its first step;
// - by SIGTERM, sent every 10 ms (where it stops depends on the machine's
//   speed; the result must not).
// Each stopped run writes a checkpoint and reports that it did not finish
// (run_simulation returns false; the application exits with status 4);
// the resumed one runs to the end.
// Checked: the stops and the finishes, and that timeseries.csv and
// continuum_steps.csv are the bytes of the uninterrupted run, which wrote
// no checkpoint: a checkpoint, written at whatever step the stop came,
// does not change a run (doc/running.md "Checkpoints and resuming").
// Last, a run to 0.03 s with a row every 0.02 s is continued to 0.06 s
// with a row every 0.01 s (a long run resumed with denser output): the
// rows must fall on 0 and 0.02 s and then on every 0.01 s after 0.03 s
// (counted on the first part's grid, the next row would be due at 0.02 s,
// behind the resumed time).

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <flotsam/simulation/simulation.h>

#include "../coupling/coupling_test_tools.h"

#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <thread>

namespace
{
  bool
  run(const std::string &directory, const std::string &extra)
  {
    dealii::ParameterHandler handler;
    flotsam::Parameters::declare_parameters(handler);
    handler.parse_input_from_string(
      test::gently_fluidized_column + test::light_and_heavy_particles + R"(
      subsection simulation
        set output directory     = )" +
      directory + R"(
        set end time             = 0.06
        set overwrite output     = true
        set output interval      = 0
        set diagnostics interval = 0.01
        set progress interval    = 0
        set timer summary        = false
        set print run banner     = false
        )" + extra + R"(
      end)");
    flotsam::Parameters prm;
    prm.parse_parameters(handler);
    std::ostringstream log;
    auto *const        terminal = std::cout.rdbuf(log.rdbuf());
    const bool         finished = flotsam::run_simulation(prm, false);
    std::cout.rdbuf(terminal);
    return finished;
  }

  void
  compare(const std::string &what, const std::string &directory)
  {
    const auto contents = [](const std::string &file) {
      std::ifstream in(file, std::ios::binary);
      return std::string(std::istreambuf_iterator<char>(in),
                         std::istreambuf_iterator<char>());
    };
    for (const std::string file : {"timeseries.csv", "continuum_steps.csv"})
      {
        const std::string whole = contents("stop-whole/" + file),
                          parts = contents(directory + "/" + file);
        test::check_relative(what + ", " + file +
                               ": the bytes of the uninterrupted run (1 = yes)",
                             !whole.empty() && whole == parts ? 1. : 0., 1., 0., 1);
      }
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  for (const char *d : {"stop-whole", "stop-wall", "stop-signal"})
    std::filesystem::remove_all(d);
  test::check_above("the uninterrupted run finished", run("stop-whole", ""), 1, 1);

  test::check_below("stopped by the maximum wall time: finished",
                    run("stop-wall", "set maximum wall time = 1e-9"), 0);
  test::check_above("a checkpoint after the stop",
                    std::filesystem::exists("stop-wall/checkpoint/summary.txt"), 1, 1);
  test::check_above("resumed with resume = auto: finished",
                    run("stop-wall", "set resume = auto"), 1, 1);
  compare("maximum wall time", "stop-wall");

  // SIGTERM every 10 ms while the run lives: ignored before its handler is
  // installed and after it is restored, so the run stops early in its
  // time loop, wherever that is on this machine.
  std::signal(SIGTERM, SIG_IGN);
  std::atomic<bool> running{true};
  std::thread       sender([&running] {
    while (running)
      {
        std::raise(SIGTERM);
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
  });
  const bool finished = run("stop-signal", "");
  running = false;
  sender.join();
  test::check_below("stopped by SIGTERM: finished", finished, 0);
  test::check_above("resumed with resume = auto: finished",
                    run("stop-signal", "set resume = auto"), 1, 1);
  compare("SIGTERM", "stop-signal");

  std::filesystem::remove_all("stop-interval");
  test::check_above("0-0.03 s, a row every 0.02 s: finished",
                    run("stop-interval",
                        "set end time = 0.03\n set diagnostics interval = 0.02\n"
                        " set checkpoint interval = 0.03"),
                    1, 1);
  test::check_above("resumed to 0.06 s with a row every 0.01 s: finished",
                    run("stop-interval", "set resume = true"), 1, 1);
  std::vector<double> times;
  for (const auto &row : test::read_rows("stop-interval/timeseries.csv"))
    times.push_back(row.at("time"));
  const std::vector<double> expected{0., 0.02, 0.04, 0.05, 0.06};
  double largest_offset = times.size() == expected.size() ? 0. : 1.;
  for (unsigned int i = 0; i < times.size() && i < expected.size(); ++i)
    largest_offset = std::max(largest_offset, std::abs(times[i] - expected[i]));
  test::check_below("rows at 0, 0.02, 0.04, 0.05, 0.06 s: largest offset [s]",
                    largest_offset, 1e-12);
  return test::exit_code();
}

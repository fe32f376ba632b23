// A resumed run is the same run, to the last bit, on one rank
// (doc/running.md "Checkpoints and resuming"): the demo's bubbling bed
// (20 mm cells, 500 particles of 6.7 mm in five density classes, Theta from
// the PDE, Johnson-Jackson walls; the step cap after a rejection of the
// 5 mm case files) from rest to 0.2 s with a checkpoint at 0.07 s, against
// the same run stopped at 0.07 s and resumed from that checkpoint. The bed is chaotic: before the coupling summed the particles
// in the order of their ids (it summed them in hash-table order, which a
// resumed run does not share), the first row after the resume already
// differed in the 8th digit, and the runs parted after a few tenths of a
// second.
//
// Checked: every CSV the run writes is the same file byte for byte (every
// column of every row), and so are the final checkpoints, whose mesh data
// hold every field and particle property in binary and whose state holds
// the counters, the time-step control and the statistics at full precision.
// The checkpoint falls a few steps after a rejected attempt, while the step
// cap is in force (checked from continuum_steps.csv), so that a resume that
// lost the cap would take other steps.
// And writing a checkpoint does not change a run (it re-sorts the
// particles, which once changed the order of the sums over them): the CSVs
// of the run equal those of one without the checkpoint at 0.07 s, as they
// must for a stop by SIGTERM or the wall-time limit, which the uninterrupted
// run does not share.
// That the bed is stirred (a mean medium speed above 1 cm/s at the end)
// makes the test one that the chaos could fail.

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <flotsam/simulation/simulation.h>

#include "../coupling/coupling_test_tools.h"
#include "app_test_tools.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace
{
  void
  run(const std::string &directory,
      const double       end_time,
      const bool         resume,
      const double       checkpoint_interval)
  {
    dealii::ParameterHandler handler;
    flotsam::Parameters::declare_parameters(handler);
    handler.parse_input_from_string(test::demo_bubbling_bed + R"(
      subsection simulation
        set output directory = )" + directory + R"(
        set end time         = )" + std::to_string(end_time) + R"(
        set resume           = )" + (resume ? "true" : "false") + R"(
        set checkpoint interval = )" + std::to_string(checkpoint_interval) + R"(
      end)");
    flotsam::Parameters prm;
    prm.parse_parameters(handler);
    std::ostringstream log;
    auto              *terminal = std::cout.rdbuf(log.rdbuf());
    flotsam::run_simulation(prm, false);
    std::cout.rdbuf(terminal);
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  run("bitwise-whole", 0.2, false, 0.07);
  run("bitwise-parts", 0.07, false, 0.07);
  run("bitwise-parts", 0.2, true, 0.07);
  run("bitwise-plain", 0.2, false, 0.);

  const std::filesystem::path whole("bitwise-whole"), parts("bitwise-parts"),
    plain("bitwise-plain");
  const auto same = [](const std::filesystem::path &a, const std::filesystem::path &b) {
    const std::string x = test::file_contents(a), y = test::file_contents(b);
    return !x.empty() && x == y ? 1. : 0.;
  };
  for (const std::string file :
       {"timeseries.csv", "continuum_steps.csv", "budget.csv", "layers.csv",
        "separation.csv", "checkpoint/state", "checkpoint/mesh_fixed.data",
        "checkpoint/mesh_variable.data"})
    test::check_relative(file + ": written, and the same bytes resumed and "
                                "uninterrupted (1 = yes)",
                         same(whole / file, parts / file), 1., 0., 1);
  for (const std::string file :
       {"timeseries.csv", "continuum_steps.csv", "budget.csv", "layers.csv",
        "separation.csv"})
    test::check_relative(file + ": the same bytes with and without the checkpoint "
                                "at 0.07 s (1 = yes)",
                         same(whole / file, plain / file), 1., 0., 1);
  {
    // The cap at the checkpoint: 0.8 of the first failed attempt of the
    // last step before it that had one (its accepted retry was 0.7 of that,
    // halved for every further failure), times 1.02 per accepted step since.
    double cap = 1e-3;
    for (const auto &step : test::read_rows("bitwise-whole/continuum_steps.csv"))
      if (step.at("time") <= 0.07 + 1e-12)
        {
          const double failures = step.at("rejected_attempts");
          cap = failures > 0. ? 0.8 * step.at("dt") / (0.7 * std::pow(0.5, failures - 1.)) :
                                std::min(1e-3, 1.02 * cap);
        }
    test::check_below("step cap at the checkpoint [s] (below the maximum step: "
                      "in force)",
                      cap, 0.99e-3);
  }
  const auto rows = test::read_rows("bitwise-whole/timeseries.csv");
  test::check_relative("timeseries.csv rows (0, 0.01, ..., 0.2 s)", rows.size(), 21, 0., 3);
  test::check_above("mean medium speed at 0.2 s [m/s] (the bed is stirred)",
                    rows.back().at("mean_speed_medium"), 0.01, 2);
  return test::exit_code();
}

// Checkpoint and restart of an adaptive coupled run (doc/running.md): the
// bubbling column of app/adaptive_bed (adapted every 0.01 s, 2 levels),
// run to 0.12 s with a checkpoint at 0.1 s, against the same run stopped at
// 0.1 s and resumed from its checkpoint. The checkpoint holds the adapted
// mesh, the fields on it, the particles and the record of the adaptations.
// The resumed run rebuilds the mesh in one pass, which numbers its cells
// and unknowns otherwise, so its sums are taken in another order: the two
// runs part by round-off, which the bubbling bed amplifies (from 1e-10
// after ten steps to 1e-6 or more within 0.03 s, depending on the
// trajectory). Checked: the rows of timeseries.csv over 0.1-0.104 s (every
// 0.002 s) within 1e-8 relative (1e-12 absolute near zero; the smallest
// eps_m, a round-off value of the freeboard near 1e-10, left out), so the
// resumed state is the saved one; the same rows of timeseries.csv and of
// adaptation.csv to 0.12 s, the rows of adaptation.csv before the
// checkpoint the same bytes, and the summary's count of adaptations
// continued across the restart.

#include <deal.II/base/mpi.h>

#include "../coupling/coupling_test_tools.h"
#include "app_test_tools.h"

namespace
{
  std::string
  run(const std::string &directory, const double end_time, const bool resume)
  {
    return test::run_application(test::adaptive_column + test::light_and_heavy_particles + R"(
      subsection simulation
        set end time             = )" +
                                 std::to_string(end_time) + R"(
        set output directory     = )" +
                                 directory + R"(
        set resume               = )" +
                                 (resume ? "true" : "false") + R"(
        set overwrite output     = true
        set checkpoint interval  = 0.1
        set output interval      = 0
        set diagnostics interval = 0.002
        set progress interval    = 0
        set timer summary        = false
      end)");
  }

  std::string
  summary_of_adaptations(const std::string &log)
  {
    const auto start = log.find("mesh adaptations");
    if (start == std::string::npos)
      return "none";
    const auto line_start = log.rfind("flotsam: ", start);
    return log.substr(line_start + 9, log.find(',', start) - line_start - 9);
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const std::string whole = run("adaptive-whole", 0.12, false);
  run("adaptive-parts", 0.1, false);
  const std::string resumed = run("adaptive-parts", 0.12, true);

  for (const char *file : {"timeseries.csv", "adaptation.csv"})
    test::check_relative(std::string(file) + ": rows, stopped and resumed vs uninterrupted",
                         test::read_rows(std::string("adaptive-parts/") + file).size(),
                         test::read_rows(std::string("adaptive-whole/") + file).size(), 0., 4);
  auto       a = test::read_rows("adaptive-whole/timeseries.csv");
  auto       b = test::read_rows("adaptive-parts/timeseries.csv");
  const auto first_steps = [](std::vector<std::map<std::string, double>> rows) {
    std::vector<std::map<std::string, double>> kept;
    for (auto &r : rows)
      if (r.at("time") > 0.1 - 1e-9 && r.at("time") < 0.104 + 1e-9)
        {
          r.erase("eps_m_min");
          kept.push_back(r);
        }
    return kept;
  };
  test::check_relative("timeseries.csv rows over 0.1-0.104 s", first_steps(b).size(), 3, 0., 3);
  test::check_below("timeseries.csv over 0.1-0.104 s: largest relative difference",
                    test::largest_relative_difference(first_steps(a), first_steps(b)), 1e-8);
  const auto lines_before_checkpoint = [](const std::string &file) {
    std::ifstream            in(file);
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);)
      if (lines.empty() || std::stod(line.substr(0, line.find(','))) < 0.1 + 1e-9)
        lines.push_back(line);
    return lines;
  };
  const auto kept = lines_before_checkpoint("adaptive-parts/adaptation.csv");
  test::check_relative("adaptation.csv lines up to the checkpoint (header, 0.01 ... 0.1 s)",
                       kept.size(), 11, 0., 3);
  test::check_below("adaptation.csv up to the checkpoint: lines that differ",
                    kept == lines_before_checkpoint("adaptive-whole/adaptation.csv") ? 0. : 1.,
                    0.);
  test::check_below("the summary's adaptations, resumed vs uninterrupted, differ",
                    summary_of_adaptations(whole) == summary_of_adaptations(resumed) ? 0. : 1.,
                    0.);
  test::out() << "uninterrupted: " << summary_of_adaptations(whole)
              << "; resumed: " << summary_of_adaptations(resumed) << std::endl;
  return test::exit_code();
}

// A run records itself (doc/running.md): a short DEM-only run through the
// application writes into its output directory
// - original.prm, byte for byte the parameter file given;
// - parameters.prm, every entry with the value used: read back, it gives
//   the values of the file and the defaults of the entries it left out;
// - log.txt, exactly what the screen showed, starting with the banner
//   (flotsam version and commit, deal.II version, ranks, date).
// Then --dry-run of the same file must refuse the output directory, which
// now holds a run (as the real run would), and pass with a fresh one,
// writing nothing there, and estimate the disk use of the snapshots (3 of
// them) within 25 % of what the run wrote.

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <flotsam/app/application.h>
#include <flotsam/simulation/parameters.h>

#include "../continuum/continuum_test_tools.h"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

namespace
{
  std::string
  read(const std::filesystem::path &file)
  {
    std::ifstream in(file);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }

  // run_application on the arguments, with the screen captured.
  int
  run(std::vector<std::string> args, std::string &screen)
  {
    args.insert(args.begin(), "flotsam");
    std::vector<char *> pointers;
    for (auto &a : args)
      pointers.push_back(a.data());
    std::ostringstream captured;
    auto *const        cout_buffer = std::cout.rdbuf(captured.rdbuf());
    auto *const        cerr_buffer = std::cerr.rdbuf(captured.rdbuf());
    const int          status      = flotsam::run_application(pointers.size(), pointers.data());
    std::cout.rdbuf(cout_buffer);
    std::cerr.rdbuf(cerr_buffer);
    screen = captured.str();
    return status;
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const std::string input = R"(# A short pour of two classes, no continuum.
subsection simulation
  set dimension        = 2
  set end time         = 0.02
  set output directory = run-record-results
  set output interval  = 0.01
  set overwrite output = true
  set timer summary    = false
end
subsection geometry
  set width  = 0.1
  set height = 0.2
  set cells  = 5, 10
end
subsection medium
  set initial bed height = 0.05
end
subsection continuum
  set enabled = false
end
subsection particles
  set diameter           = 6e-3
  set densities          = 1400, 2700
  set number per density = 5
end
)";
  std::ofstream("run_record.prm") << input;
  std::filesystem::remove_all("run-record-results");

  std::string screen;
  test::check_within("exit status of the run", run({"run_record.prm"}, screen), 0., 0.);
  const std::filesystem::path dir("run-record-results");
  test::check_below("original.prm differs from the file given",
                    read(dir / "original.prm") != input, 0.);

  dealii::ParameterHandler used;
  flotsam::Parameters::declare_parameters(used);
  used.parse_input(dir / "parameters.prm");
  used.enter_subsection("simulation");
  test::check_relative("parameters.prm: simulation/end time [s]", used.get_double("end time"),
                       0.02, 0.);
  used.leave_subsection();
  used.enter_subsection("particles");
  test::check_below("parameters.prm: particles/densities differ from the file",
                    used.get("densities") != "1400, 2700", 0.);
  used.leave_subsection();
  used.enter_subsection("medium");
  test::check_relative("parameters.prm: medium/density, a default [kg/m^3]",
                       used.get_double("density"), 4200., 0.);
  used.leave_subsection();

  const std::string log = read(dir / "log.txt");
  test::check_below("log.txt differs from the screen", log != screen, 0.);
  const std::string banner = log.substr(0, log.find('\n'));
  test::check_below("log.txt does not start with the banner",
                    banner.rfind("flotsam ", 0) != 0 ||
                      banner.find("(commit ") == std::string::npos ||
                      banner.find("deal.II 9.") == std::string::npos ||
                      banner.find("MPI rank(s)") == std::string::npos,
                    0.);
  test::check_below("the screen does not end with the run's summary",
                    screen.find("flotsam: results in run-record-results/") ==
                      std::string::npos,
                    0.);

  // The same file again, without overwriting: --dry-run checks the folder.
  std::string again = input;
  again.replace(again.find("set overwrite output = true"),
                std::string("set overwrite output = true").size(),
                "set overwrite output = false");
  std::ofstream("run_record_again.prm") << again;
  std::string refusal;
  test::check_within("exit status of --dry-run into the used folder",
                       run({"--dry-run", "run_record_again.prm"}, refusal), 1., 0.);
  test::out() << "  " << refusal.substr(refusal.find("flotsam: error"));
  again.replace(again.find("run-record-results"), std::string("run-record-results").size(),
                "run-record-fresh");
  std::ofstream("run_record_fresh.prm") << again;
  std::filesystem::remove_all("run-record-fresh");
  test::check_within("exit status of --dry-run into a fresh folder",
                       run({"--dry-run", "run_record_fresh.prm"}, refusal), 0., 0.);
  test::check_below("--dry-run wrote the fresh folder",
                    std::filesystem::exists("run-record-fresh"), 0.);
  const auto   at = refusal.find("flotsam: dry run: ");
  unsigned int n_snapshots = 0;
  double       megabytes   = 0.;
  std::istringstream(refusal.substr(at + 18)) >> n_snapshots;
  std::istringstream(refusal.substr(refusal.find("snapshots of ", at) + 13)) >> megabytes;
  test::check_within("--dry-run: snapshots expected", n_snapshots, 3., 0.);
  double written = 0.;
  for (const auto &f : std::filesystem::directory_iterator(dir))
    {
      const std::string name = f.path().filename().string();
      if (name.rfind("particles", 0) == 0 || name.rfind("solution", 0) == 0)
        written += f.file_size();
    }
  test::check_relative("--dry-run: disk use of the snapshots [MB] vs written", n_snapshots * megabytes,
                       written / 1e6, 0.25, 2);
  return test::exit_code();
}

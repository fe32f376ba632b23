// A checkpoint resumes only onto the mesh it was written on: a run of the
// coupled column of app/restart with the cells along the distributor halved
// once stops at 0.02 s with a checkpoint; resumed with another distributor
// refinement or another number of cells, it must stop with a message
// naming the entry (and nothing else said); resumed with the same input, it
// must go on to 0.03 s on the refined mesh (the same cell count as before
// the stop, which the uniform 10 x 30 mesh does not have).

#include <deal.II/base/mpi.h>

#include <flotsam/core/input_error.h>

#include "../coupling/coupling_test_tools.h"
#include "app_test_tools.h"

namespace
{
  // The run's log, or the input error's message.
  std::string
  run(const double end_time, const bool resume, const std::string &geometry)
  {
    try
      {
        return test::run_application(
          test::gently_fluidized_column + test::light_and_heavy_particles + R"(
          subsection simulation
            set output directory     = resume-other-mesh
            set end time             = )" +
          std::to_string(end_time) + R"(
            set resume               = )" +
          (resume ? "true" : "false") + R"(
            set checkpoint interval  = 0.02
            set overwrite output     = true
            set output interval      = 0
            set diagnostics interval = 0.01
            set progress interval    = 0
            set timer summary        = false
          end
          subsection geometry)" +
          geometry + R"(
          end)");
      }
    catch (const flotsam::InputError &e)
      {
        return std::string("error: ") + e.what();
      }
  }

  std::string
  line_with(const std::string &text, const std::string &what)
  {
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
      if (line.find(what) != std::string::npos)
        return line;
    return "(no line with '" + what + "')";
  }
} // namespace

// 1 if 'text' starts with 'prefix', else 0.
double
starts_with(const std::string &text, const std::string &prefix)
{
  return text.rfind(prefix, 0) == 0 ? 1. : 0.;
}

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const std::string refined = "\n  set distributor refinement = 1";
  const std::string first   = run(0.02, false, refined);
  test::out() << "first part: " << line_with(first, " cells") << std::endl;

  const std::string unrefined = run(0.03, true, "\n  set distributor refinement = 0");
  test::out() << "resumed unrefined: " << unrefined << std::endl;
  test::check_above("resumed unrefined: stopped by an input error on the entry",
                    starts_with(unrefined, "error: entry 'geometry/distributor refinement'"), 1.);
  // The same number of cells (300) in another layout.
  const std::string other_cells = run(0.03, true, refined + "\n  set cells = 15, 20");
  test::out() << "resumed on 15 x 20 cells: " << other_cells << std::endl;
  test::check_above("resumed on other cells: stopped by an input error on the entry",
                    starts_with(other_cells, "error: entry 'geometry/cells'"), 1.);

  const std::string resumed = run(0.03, true, refined);
  for (const std::string what : {"resuming at", " cells", "particles in the bed"})
    test::out() << "resumed: " << line_with(resumed, what) << std::endl;
  return test::exit_code();
}

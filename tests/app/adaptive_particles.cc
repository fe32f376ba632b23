// Refinement around particles (doc/theory/adaptivity.md, "Refinement
// around particles"): the adaptive column of app/adaptive_bed (20 mm
// cells, 2 levels) with 20 particles of 3 mm dropped onto it, with
// 'refine around particles' and a particle margin of 0.02 m, to 0.05 s
// (5 adaptations). The mesh is refined around the inserted particles
// before the first step, and at every adaptation, so every particle sits
// on a 5 mm cell (diagonal 7.07 mm) and the kernel radius, at least the
// largest diagonal of the cells holding particles, is 2.5 d = 7.5 mm.
// Checked: that radius in the setup and in every row of adaptation.csv
// (to 1e-12), no kernel widened (no warning in the log), the medium mass
// and int eps_p dx across every adaptation within 1e-12, no particle lost.
// And the same run without refinement around particles has the kernel of
// the coarsest cells, 28.28 mm (the rule that threw landing particles up
// in adaptive case 1 runs).

#include <deal.II/base/mpi.h>

#include "../coupling/coupling_test_tools.h"
#include "app_test_tools.h"

#include <algorithm>

namespace
{
  std::string
  run(const std::string &directory, const bool around_particles)
  {
    return test::run_application(test::adaptive_column + test::small_particles + R"(
      subsection simulation
        set end time             = 0.05
        set output directory     = )" + directory + R"(
        set overwrite output     = true
        set output interval      = 0
        set diagnostics interval = 0.01
        set progress interval    = 0
        set timer summary        = false
      end
      subsection adaptive refinement
        set refine around particles = )" +
                                 std::string(around_particles ? "true" : "false") + R"(
        set particle margin         = 0.02
      end)");
  }

  // The radius the setup line reports [m].
  double
  reported_kernel_radius(const std::string &log)
  {
    const auto at = log.find("kernel radius ");
    return at == std::string::npos ? 0. : 1e-3 * std::stod(log.substr(at + 14));
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const double d = 3e-3;
  const std::string log = run("adaptive-particles", true);
  test::check_relative("refined around particles: kernel radius at the start [m] vs 2.5 d",
                       reported_kernel_radius(log), 2.5 * d, 1e-3);
  const auto rows = test::read_rows("adaptive-particles/adaptation.csv");
  double     largest_deviation = 0., mass = 0., volume = 0., particles_changed = 0.;
  for (const auto &r : rows)
    {
      largest_deviation =
        std::max(largest_deviation, std::abs(r.at("kernel_radius") - 2.5 * d) / (2.5 * d));
      mass   = std::max(mass, std::abs(r.at("medium_mass_change")));
      volume = std::max(volume, std::abs(r.at("particle_volume_change")));
      particles_changed += std::abs(r.at("particles") - 20.);
    }
  test::check_relative("adaptations", rows.size(), 5, 0.);
  test::check_below("kernel radius after each adaptation, largest relative deviation from 2.5 d",
                    largest_deviation, 1e-12);
  test::check_below("kernels widened (warnings in the log)",
                    log.find("kernel widens") == std::string::npos ? 0. : 1., 0.);
  test::check_below("largest relative change of the medium mass across an adaptation",
                    mass, 1e-12);
  test::check_below("largest relative change of int eps_p dx across an adaptation", volume,
                    1e-12);
  test::check_below("particles lost or gained", particles_changed, 0.);

  const std::string coarse = run("adaptive-particles-coarse", false);
  test::check_relative("not refined around particles: kernel radius [m] vs the 20 mm cells' "
                       "diagonal",
                       reported_kernel_radius(coarse), std::sqrt(2.) * 0.02, 1e-3);
  return test::exit_code();
}

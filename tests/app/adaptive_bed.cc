// The coupled hybrid under mesh adaptation (doc/theory/adaptivity.md,
// doc/verification.md "Runs"): a bubbling column of 5 x 15 cells of 20 mm
// with 20 particles of 3 mm (1400 and 3500 kg/m^3; on several ranks the DEM
// contact range must fit in the finest cells) dropped onto it,
// adapted every 0.01 s by the eps_m jump (refine above 0.1, coarsen below
// 0.05, up to 2 levels: 5 mm cells at the bed surface and the bubble
// edges), the partition weighted by the particles (2 cells each; on two
// ranks the weights move cells between them). Checked, from the run's own
// adaptation.csv, for every adaptation: the medium mass and the particle
// volume int eps_p dx the same before and after to 1e-12 relative (the
// eps_m transfer is corrected for its coarsening defect; eps_p is deposited
// again from the particles), no particle lost or gained; each component of
// the particles' drag impulse still in transit the same to 1e-12, both
// where only cells were refined (the Q1 field refined is the same field)
// and where cells were coarsened (interpolation lost 1.5 % of it here
// before the defect was put back). And that the mesh did change both ways,
// that eps_m stayed in [0, packed + 0.02] and that the medium mass of the
// whole run is conserved to 1e-10. The snapshots, each at an adaptation,
// hold the solid pressure and the gas-medium drag of the step.

#include <deal.II/base/mpi.h>

#include "../coupling/coupling_test_tools.h"
#include "app_test_tools.h"

#include <algorithm>

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  test::run_application(test::adaptive_column + test::small_particles + R"(
    subsection simulation
      set end time             = 0.3
      set output directory     = adaptive-bed
      set overwrite output     = true
      set output interval      = 0.05
      set output format        = hdf5
      set diagnostics interval = 0.01
      set progress interval    = 0
      set timer summary        = false
    end
    subsection adaptive refinement
      set particle weight = 2
    end)");

  const auto   rows = test::read_rows("adaptive-bed/adaptation.csv");
  unsigned int refining = 0, coarsening = 0, most_cells = 0;
  double       mass = 0., volume = 0., transit_refined = 0., transit_coarsened = 0.;
  double       particles_changed = 0.;
  const auto   relative = [](const double a, const double b) {
    return std::max(std::abs(a), std::abs(b)) > 0. ?
             std::abs(a - b) / std::max(std::abs(a), std::abs(b)) :
             0.;
  };
  for (const auto &r : rows)
    {
      refining += r.at("cells_refined") > 0 ? 1 : 0;
      coarsening += r.at("cells_coarsened") > 0 ? 1 : 0;
      most_cells = std::max(most_cells, static_cast<unsigned int>(r.at("cells")));
      mass       = std::max(mass, std::abs(r.at("medium_mass_change")));
      volume     = std::max(volume, std::abs(r.at("particle_volume_change")));
      particles_changed += std::abs(r.at("particles") - r.at("particles_before")) +
                           std::abs(r.at("particles") - 20.);
      const double transit =
        std::max(relative(r.at("gas_drag_in_transit"), r.at("gas_drag_in_transit_before")),
                 relative(r.at("medium_drag_in_transit"),
                          r.at("medium_drag_in_transit_before")));
      (r.at("cells_coarsened") > 0 ? transit_coarsened : transit_refined) =
        std::max(r.at("cells_coarsened") > 0 ? transit_coarsened : transit_refined, transit);
    }
  // (counts of a bubbling bed: only whether they reach the bound is printed)
  const auto at_least = [](const std::string &what, const double measured, const double bound) {
    test::check_below(what + ", negated", -measured, -bound);
  };
  test::check_relative("adaptations (every 0.01 s over 0.3 s)", rows.size(), 30, 0., 3);
  at_least("adaptations that refined cells", refining, 5);
  at_least("adaptations that coarsened cells", coarsening, 1);
  at_least("most cells (75 coarse cells)", most_cells, 150);
  test::check_below("most cells - 75 x 16 (two levels at most)", most_cells, 75. * 16.);
  test::check_below("largest relative change of the medium mass across an adaptation",
                    mass, 1e-12);
  test::check_below("largest relative change of int eps_p dx across an adaptation",
                    volume, 1e-12);
  test::check_below("particles lost or gained across the adaptations", particles_changed,
                    0.);
  test::check_below("drag in transit, largest relative change where nothing was coarsened",
                    transit_refined, 1e-12);
  test::check_below("drag in transit, largest relative change where cells were coarsened",
                    transit_coarsened, 1e-12);

  const auto series = test::read_rows("adaptive-bed/timeseries.csv");
  double     eps_min = 1., eps_max = 0.;
  for (const auto &r : series)
    {
      eps_min = std::min(eps_min, r.at("eps_m_min"));
      eps_max = std::max(eps_max, r.at("eps_m_max"));
    }
  test::check_below("-(smallest eps_m)", -eps_min, 0.);
  test::check_below("largest eps_m - packed fraction", eps_max - 0.6, 0.02);
  test::check_below("medium mass change over the run (relative)",
                    std::abs(series.back().at("medium_mass") - series.front().at("medium_mass")) /
                      series.front().at("medium_mass"),
                    1e-10);
  test::check_relative("particles at the end", series.back().at("n_particles"), 20, 0., 3);

  // Every snapshot falls on an adaptation (0.05 s apart, adapted every
  // 0.01 s): its closure fields must be those of the step, not zeros of the
  // new mesh, which only the next step's assembly fills.
  unsigned int with_closures = 0;
  for (unsigned int n = 1; n <= 6; ++n)
    {
      const std::string file = "adaptive-bed/solution_0000" + std::to_string(n) + ".h5";
      const auto        solid_pressure = test::read_dataset(file, "/P_m");
      const auto        drag           = test::read_dataset(file, "/beta_gm");
      with_closures += *std::max_element(solid_pressure.begin(), solid_pressure.end()) > 0. &&
                       *std::max_element(drag.begin(), drag.end()) > 0.;
    }
  test::check_relative("snapshots at adaptations with P_m > 0 and beta_gm > 0 in the bed",
                       with_closures, 6, 0.);
  return test::exit_code();
}

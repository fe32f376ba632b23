// A gently fluidized emulsion (doc/verification.md): a narrow column at
// 1.1 U_mf with free-slip walls for both phases, so that no wall strip and
// no bubble carries any of the bed. The time-mean pressure drop over
// 0.5-1 s must equal the weight of the medium plus the gas column within
// 0.5 %, on 20 mm and on 10 mm cells: a boundary or discretisation
// artefact shows as an excess that grows with the cell size. Once more on
// 10 mm cells with those along the distributor halved twice
// (geometry/distributor refinement = 2: 2.5 mm cells on the plate, two
// rows of hanging nodes above them), where a wrong force at the hanging
// nodes or in the small cells would show in the same balance. (Before the
// medium's continuity defect was subtracted from its momentum, the excess
// was 2.2 % on 20 mm and 8.8 % on 10 mm cells; doc/theory/momentum_budget.md.)
// The momentum budget of both continua must close in every step.

#include "continuum_test_tools.h"

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  for (const auto [cells_across, refinement] :
       std::vector<std::pair<unsigned int, unsigned int>>{{5, 0}, {10, 0}, {10, 2}})
    {
      test::ContinuumBed<2> bed(test::gently_fluidized_emulsion(cells_across) + R"(
        subsection geometry
          set distributor refinement = )" + std::to_string(refinement) + R"(
        end
      )");
      const double      width = bed.prm.geometry.width;
      const double      g     = 9.81;
      const double      h_mm  = 1e3 * width / cells_across;
      const std::string mesh =
        std::to_string(int(h_mm)) + " mm cells" +
        (refinement > 0 ? ", halved " + std::to_string(refinement) + " times along the distributor" :
                          "");

      double dp_sum = 0., gas_weight_sum = 0., duration = 0., worst_imbalance = 0.;
      double last = bed.time;
      bed.run_to(1.0, [&] {
        const double dt = bed.time - last;
        last            = bed.time;
        const auto  &b  = bed.solver->momentum_budget();
        const double weight = -(b.medium_weight + b.weight[0]);
        worst_imbalance =
          std::max({worst_imbalance, std::abs(b.phase_sum(0)) / weight,
                    std::abs(b.phase_sum(1)) / weight});
        if (bed.time > 0.5)
          {
            dp_sum += bed.solver->diagnostics().pressure_drop * dt;
            gas_weight_sum -= b.weight[0] / width * dt;
            duration += dt;
          }
      });
      const double medium_weight = bed.solver->diagnostics().medium_mass * g / width;
      const double reference     = medium_weight + gas_weight_sum / duration;
      test::out() << mesh << ": " << bed.tria.n_global_active_cells()
                  << " cells, medium weight " << std::setprecision(5) << medium_weight
                  << " Pa, gas column " << gas_weight_sum / duration << " Pa" << std::endl;
      test::check_relative(mesh + ": time-mean pressure drop [Pa] vs weight",
                           dp_sum / duration, reference, 0.005, 5);
      test::check_below(mesh + ": largest budget imbalance of a step / weight",
                        worst_imbalance, 1e-4);
    }
  return test::exit_code();
}

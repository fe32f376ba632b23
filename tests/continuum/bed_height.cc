// The bed surface of the diagnostics (doc/cases.md: where the
// width-averaged eps_m crosses half the packed fraction, searched from the
// top), on eps_m profiles with a known surface, 1 cm cells in a 0.4 m
// column:
//   - a packed bed to 0.2 m: the surface at 0.2 m within one cell;
//   - the same with the bottom 3 cm at eps_m = 0.1, as when the heaviest
//     particles pile on the distributor (case 1 at 24.8 s): still 0.2 m,
//     where a search from the bottom gave 0;
//   - the same with a dilute suspension (eps_m = 0.1) above the bed: 0.2 m;
//   - medium at 0.5 everywhere: the column's top;
//   - no medium: 0.

#include <deal.II/base/function.h>

#include "continuum_test_tools.h"

int
main(int argc, char **argv)
{
  using namespace dealii;
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  test::ContinuumBed<2> bed(R"(
    subsection geometry
      set width  = 0.1
      set height = 0.4
      set cells  = 10, 40
    end
  )");
  const double cell = 0.01, surface = 0.2;
  const Functions::ZeroFunction<2> still(2);
  const auto bed_height = [&](const std::function<double(double)> &profile) {
    const ScalarFunctionFromFunctionObject<2> fraction(
      [&](const Point<2> &x) { return profile(x[1]); });
    bed.solver->transport_through_velocity_field(fraction, still, 1e-3, 0);
    return bed.solver->diagnostics().bed_height;
  };

  test::check_within("packed to 0.2 m: bed height [m]",
                     bed_height([&](double y) { return y <= surface ? 0.6 : 0.; }),
                     surface, cell);
  test::check_within("packed to 0.2 m over 3 cm at 0.1: bed height [m]",
                     bed_height([&](double y) {
                       return y <= 0.03 ? 0.1 : y <= surface ? 0.6 : 0.;
                     }),
                     surface, cell);
  test::check_within("packed to 0.2 m under a suspension at 0.1: bed height [m]",
                     bed_height([&](double y) { return y <= surface ? 0.6 : 0.1; }),
                     surface, cell);
  test::check_within("0.5 everywhere: bed height [m]",
                     bed_height([](double) { return 0.5; }), 0.4, 1e-12);
  test::check_within("no medium: bed height [m]", bed_height([](double) { return 0.; }),
                     0., 1e-12);
  return test::exit_code();
}

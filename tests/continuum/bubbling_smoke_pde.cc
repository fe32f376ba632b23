// Short bubbling run with the granular energy PDE (issue 4;
// bubbling_smoke_tools.h). Starting from Theta = 1e-6 m^2/s^2 the bed
// first lifts more stiffly than with the algebraic Theta: over 0.3-0.6 s
// its pressure drop is 10 % above the weight (3.8 % over 0.6-0.9 s, and
// 3.6-3.8 % up to 1.5 s), so the pressure is checked over 0.6-0.9 s.

#include "bubbling_smoke_tools.h"

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  return test::run_bubbling_smoke("pde", 0.9, 0.6);
}

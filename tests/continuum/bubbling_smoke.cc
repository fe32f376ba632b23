// Short bubbling run with the algebraic granular temperature
// (bubbling_smoke_tools.h), 0.6 s, pressure checked over 0.3-0.6 s.

#include "bubbling_smoke_tools.h"

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  return test::run_bubbling_smoke("algebraic", 0.6, 0.3);
}

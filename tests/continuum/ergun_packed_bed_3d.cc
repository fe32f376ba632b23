// Packed bed against Ergun in 3D, 4 x 40 x 2 cells (width, height, depth; ergun_tools.h).

#include "ergun_tools.h"

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  test::check_packed_bed_against_ergun<3>(R"(
    subsection geometry
      set width  = 0.02
      set depth  = 0.01
      set height = 0.2
      set cells  = 4, 40, 2
    end
  )");
  return test::exit_code();
}

// Packed bed against Ergun in 2D (ergun_tools.h) on a mesh whose cells
// along the distributor are halved twice (geometry/distributor refinement):
// hanging nodes in the packed bed must not change the drag it feels.

#include "ergun_tools.h"

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  test::check_packed_bed_against_ergun<2>(R"(
    subsection geometry
      set width  = 0.02
      set height = 0.2
      set cells  = 4, 40
      set distributor refinement = 2
    end
  )");
  return test::exit_code();
}

#include <deal.II/base/mpi.h>

#include <flotsam/app/application.h>

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  return flotsam::run_application(argc, argv);
}

// Runs flotsam on a parameter file that must be rejected. The file is copied
// into the run folder first, so that the message names it the same way on
// every machine. Passes (exit 0) only if flotsam failed.
#include <deal.II/base/mpi.h>

#include <flotsam/app/application.h>

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  if (argc != 2)
    return 1;
  const std::filesystem::path source(argv[1]);
  const std::string           local = source.filename().string();
  std::filesystem::copy_file(source, local,
                             std::filesystem::copy_options::overwrite_existing);

  std::vector<std::string> args = {"flotsam", local};
  std::vector<char *>      arg_pointers;
  for (auto &a : args)
    arg_pointers.push_back(a.data());
  const int status = flotsam::run_application(arg_pointers.size(), arg_pointers.data());
  std::cerr.flush();
  std::cout << "exit status " << status << " (expected: non-zero) "
            << (status != 0 ? "PASS" : "FAIL") << std::endl;
  return status != 0 ? 0 : 1;
}

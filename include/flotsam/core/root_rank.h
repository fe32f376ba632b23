#ifndef flotsam_core_root_rank_h
#define flotsam_core_root_rank_h

#include <mpi.h>

#include <functional>
#include <string>

namespace flotsam
{
  // Runs work (files that rank 0 writes alone) on rank 0 and makes its
  // failure every rank's: a RunError with the message of what work threw
  // (a RunError or another std::exception, after 'context'), on all ranks,
  // so that none waits in the next collective call for a rank that has
  // thrown. Collective.
  void
  on_root_rank(MPI_Comm comm, const std::function<void()> &work, const std::string &context = "");
} // namespace flotsam

#endif

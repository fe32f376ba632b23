// Work of rank 0 with its failure shared (include/flotsam/core/root_rank.h).

#include <deal.II/base/mpi.h>

#include <flotsam/core/input_error.h>
#include <flotsam/core/root_rank.h>

namespace flotsam
{
  void
  on_root_rank(const MPI_Comm comm, const std::function<void()> &work, const std::string &context)
  {
    std::string failure;
    if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
      try
        {
          work();
        }
      catch (const RunError &e)
        {
          failure = std::string(e.what()).empty() ? "a run error without a message" : e.what();
        }
      catch (const std::exception &e)
        {
          failure = context + e.what();
        }
    failure = dealii::Utilities::MPI::broadcast(comm, failure, 0);
    if (!failure.empty())
      throw RunError(failure);
  }
} // namespace flotsam

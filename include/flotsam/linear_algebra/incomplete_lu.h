#ifndef flotsam_linear_algebra_incomplete_lu_h
#define flotsam_linear_algebra_incomplete_lu_h

#include <deal.II/base/config.h>

#include <vector>

DEAL_II_NAMESPACE_OPEN
namespace TrilinosWrappers
{
  class SparseMatrix;
  namespace MPI
  {
    class Vector;
  }
} // namespace TrilinosWrappers
DEAL_II_NAMESPACE_CLOSE

namespace flotsam::linear_algebra
{
  /**
   * ILU(0) of each rank's diagonal block of a Trilinos matrix (block Jacobi
   * between ranks), the factors and the application the same to the last
   * bit as deal.II's TrilinosWrappers::PreconditionILU with its defaults
   * (Ifpack's ILU, no fill, no thresholds, no overlap): the same
   * operations in the same order, on the factors' own flat arrays.
   *
   * Why not Ifpack: at every set-up it rebuilds the factors' graphs and
   * fills them entry by entry through searched insertions. With one set-up
   * per step for the momentum matrix and one per outer iteration for eps_m
   * that was 22 % of a bubbling bed's run, the factorisation's arithmetic
   * 2.7 % of it (doc/performance.md, "ILU(0) on flat arrays").
   *
   * The local column numbering must begin with the rows in their local
   * order (as Epetra's column maps of square matrices do, and as Ifpack
   * assumes); initialize() checks it.
   */
  class IncompleteLU
  {
  public:
    using Vector = dealii::TrilinosWrappers::MPI::Vector;

    /// Factorises the rank's diagonal block of @p matrix (its pattern may
    /// change between calls).
    void
    initialize(const dealii::TrilinosWrappers::SparseMatrix &matrix);

    /// dst = (LU)^{-1} src on each rank's rows.
    void
    vmult(Vector &dst, const Vector &src) const;

  private:
    // Strictly lower and strictly upper parts of each row, columns
    // ascending; U is scaled by the row's inverse pivot.
    std::vector<int>    lower_start, lower_column, upper_start, upper_column;
    std::vector<double> lower_value, upper_value;
    std::vector<double> inverse_pivot;
    // Scratch of the factorisation: position of a column in the row being
    // eliminated, or -1.
    std::vector<int>    column_position;
    std::vector<double> row_values;
    std::vector<int>    row_columns;
  };
} // namespace flotsam::linear_algebra

#endif

#ifndef flotsam_linear_algebra_diagonal_entries_h
#define flotsam_linear_algebra_diagonal_entries_h

#include <deal.II/lac/trilinos_sparse_matrix.h>

#include <vector>

namespace flotsam::linear_algebra
{
  /**
   * The diagonal entries of a compressed Trilinos matrix, found once per
   * pattern, in the order of its owned rows. The continuum adds lumped
   * masses and defect terms to diagonals after the assembly;
   * Epetra_CrsMatrix::ReplaceDiagonalValues looks up each row's diagonal
   * column anew (2 % of case 4, doc/performance.md, "Diagonals found
   * once"). The entries stay in place while the pattern does; a new
   * pattern needs initialize() again.
   */
  class DiagonalEntries
  {
  public:
    /// @p matrix must be compressed and hold every owned row's diagonal.
    void
    initialize(const dealii::TrilinosWrappers::SparseMatrix &matrix);

    /// The diagonal entry of the owned row with this local index.
    double &
    operator[](const unsigned int local_row) const
    {
      return *entries[local_row];
    }

    unsigned int
    size() const
    {
      return entries.size();
    }

  private:
    std::vector<double *> entries;
  };
} // namespace flotsam::linear_algebra

#endif

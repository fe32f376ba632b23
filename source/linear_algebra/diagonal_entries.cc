// The diagonal entries of a Trilinos matrix, found once per pattern
// (include/flotsam/linear_algebra/diagonal_entries.h).

#include <flotsam/linear_algebra/diagonal_entries.h>

#include <Epetra_CrsMatrix.h>

#include <stdexcept>
#include <string>

namespace flotsam::linear_algebra
{
  void
  DiagonalEntries::initialize(const dealii::TrilinosWrappers::SparseMatrix &matrix)
  {
    const Epetra_CrsMatrix &a = matrix.trilinos_matrix();
    if (!a.Filled())
      throw std::logic_error("DiagonalEntries::initialize needs a compressed matrix");
    entries.assign(a.NumMyRows(), nullptr);
    for (int r = 0; r < a.NumMyRows(); ++r)
      {
        const int column = a.ColMap().LID(a.RowMap().GID64(r));
        int       length;
        double   *values;
        int      *indices;
        a.ExtractMyRowView(r, length, values, indices);
        for (int p = 0; p < length; ++p)
          if (indices[p] == column)
            entries[r] = values + p;
        if (entries[r] == nullptr)
          throw std::logic_error("DiagonalEntries: the pattern has no diagonal in local row " +
                                 std::to_string(r));
      }
  }
} // namespace flotsam::linear_algebra

// ILU(0) of each rank's diagonal block
// (include/flotsam/linear_algebra/incomplete_lu.h). The order of every
// operation follows Ifpack's ILU (Ifpack_ILU::Compute, Epetra's triangular
// solves: row by row, each sum from zero in ascending columns), so that
// replacing deal.II's PreconditionILU changes no result.

#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <flotsam/linear_algebra/incomplete_lu.h>

#include <Epetra_ConfigDefs.h>
#include <Epetra_CrsMatrix.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace flotsam::linear_algebra
{
  void
  IncompleteLU::initialize(const dealii::TrilinosWrappers::SparseMatrix &matrix)
  {
    const Epetra_CrsMatrix &a = matrix.trilinos_matrix();
    if (!a.Filled())
      throw std::logic_error("IncompleteLU::initialize needs a compressed matrix");
    const int n = a.NumMyRows();
    for (int i = 0; i < n; ++i)
      if (a.ColMap().GID64(i) != a.RowMap().GID64(i))
        throw std::logic_error("IncompleteLU: the local columns do not begin with the "
                               "local rows in their order");

    lower_start.assign(1, 0);
    upper_start.assign(1, 0);
    lower_column.clear();
    upper_column.clear();
    lower_value.clear();
    upper_value.clear();
    inverse_pivot.assign(n, 0.);
    std::vector<std::pair<int, double>> lower, upper;
    for (int i = 0; i < n; ++i)
      {
        int     n_entries = 0;
        double *values    = nullptr;
        int    *columns   = nullptr;
        a.ExtractMyRowView(i, n_entries, values, columns);
        lower.clear();
        upper.clear();
        bool has_diagonal = false;
        for (int j = 0; j < n_entries; ++j)
          if (columns[j] == i)
            {
              inverse_pivot[i] = values[j];
              has_diagonal     = true;
            }
          else if (columns[j] < i)
            lower.emplace_back(columns[j], values[j]);
          else if (columns[j] < n) // columns of other ranks: block Jacobi
            upper.emplace_back(columns[j], values[j]);
        if (!has_diagonal)
          throw std::runtime_error("IncompleteLU: row " + std::to_string(i) +
                                   " has no diagonal entry");
        std::sort(lower.begin(), lower.end());
        std::sort(upper.begin(), upper.end());
        for (const auto &[c, v] : lower)
          {
            lower_column.push_back(c);
            lower_value.push_back(v);
          }
        for (const auto &[c, v] : upper)
          {
            upper_column.push_back(c);
            upper_value.push_back(v);
          }
        lower_start.push_back(lower_column.size());
        upper_start.push_back(upper_column.size());
      }

    // Row by row (IKJ): eliminate with the finished rows above, keeping
    // only the entries of the pattern; the pivots are stored inverted and U
    // scaled by them, as Ifpack does.
    column_position.assign(n, -1);
    for (int i = 0; i < n; ++i)
      {
        const int n_lower = lower_start[i + 1] - lower_start[i];
        const int n_upper = upper_start[i + 1] - upper_start[i];
        row_values.resize(n_lower + 1 + n_upper);
        row_columns.resize(n_lower + 1 + n_upper);
        for (int j = 0; j < n_lower; ++j)
          {
            row_columns[j] = lower_column[lower_start[i] + j];
            row_values[j]  = lower_value[lower_start[i] + j];
          }
        row_columns[n_lower] = i;
        row_values[n_lower]  = inverse_pivot[i];
        for (int j = 0; j < n_upper; ++j)
          {
            row_columns[n_lower + 1 + j] = upper_column[upper_start[i] + j];
            row_values[n_lower + 1 + j]  = upper_value[upper_start[i] + j];
          }
        for (unsigned int j = 0; j < row_columns.size(); ++j)
          column_position[row_columns[j]] = j;

        for (int jj = 0; jj < n_lower; ++jj)
          {
            const int    j          = row_columns[jj];
            const double multiplier = row_values[jj];
            row_values[jj] *= inverse_pivot[j];
            for (int k = upper_start[j]; k < upper_start[j + 1]; ++k)
              {
                const int kk = column_position[upper_column[k]];
                if (kk > -1)
                  row_values[kk] -= multiplier * upper_value[k];
              }
          }
        for (int j = 0; j < n_lower; ++j)
          lower_value[lower_start[i] + j] = row_values[j];

        // Ifpack's guard against an overflowing pivot.
        const double pivot = row_values[n_lower];
        if (std::fabs(pivot) > 1. / Epetra_MinDouble)
          inverse_pivot[i] = pivot < 0 ? -Epetra_MinDouble : Epetra_MinDouble;
        else
          inverse_pivot[i] = 1. / pivot;
        for (int j = 0; j < n_upper; ++j)
          upper_value[upper_start[i] + j] = row_values[n_lower + 1 + j] * inverse_pivot[i];

        for (const int c : row_columns)
          column_position[c] = -1;
      }
  }

  void
  IncompleteLU::vmult(Vector &dst, const Vector &src) const
  {
    const int n = inverse_pivot.size();
    if (static_cast<int>(src.locally_owned_size()) != n ||
        static_cast<int>(dst.locally_owned_size()) != n)
      throw std::logic_error("IncompleteLU::vmult: the vectors do not match the matrix");
    const double *x = src.trilinos_vector()[0];
    double       *y = dst.trilinos_vector()[0];
    for (int j = 0; j < n; ++j)
      {
        double sum = 0.;
        for (int k = lower_start[j]; k < lower_start[j + 1]; ++k)
          sum = sum + lower_value[k] * y[lower_column[k]];
        y[j] = x[j] - sum;
      }
    for (int j = 0; j < n; ++j)
      y[j] = inverse_pivot[j] * y[j];
    for (int j = n - 1; j >= 0; --j)
      {
        double sum = 0.;
        for (int k = upper_start[j]; k < upper_start[j + 1]; ++k)
          sum = sum + upper_value[k] * y[upper_column[k]];
        y[j] = y[j] - sum;
      }
  }
} // namespace flotsam::linear_algebra

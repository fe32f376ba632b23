// Cell matrices summed straight into a Trilinos matrix's storage
// (include/flotsam/linear_algebra/cell_matrix_scatter.h).

#include <deal.II/base/exceptions.h>

#include <flotsam/linear_algebra/cell_matrix_scatter.h>

#include <Epetra_CrsMatrix.h>

#include <stdexcept>

namespace flotsam::linear_algebra
{
  template <int dim>
  void
  CellMatrixScatter::initialize(const dealii::TrilinosWrappers::SparseMatrix &matrix,
                                const dealii::DoFHandler<dim>                &dof_handler,
                                const dealii::AffineConstraints<double>      &constraints)
  {
    const Epetra_CrsMatrix &a = matrix.trilinos_matrix();
    if (!a.Filled())
      throw std::logic_error("CellMatrixScatter::initialize needs a compressed matrix");
    dofs_per_cell = dof_handler.get_fe().n_dofs_per_cell();
    const unsigned int n = dofs_per_cell;
    slot_of_cell.assign(dof_handler.get_triangulation().n_active_cells(), -1);
    row_values.clear();
    row_index.clear();
    position_in_row.clear();
    std::vector<dealii::types::global_dof_index> dofs(n);
    std::vector<int>                             rows(n), columns(n);
    int                                          n_slots = 0;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          cell->get_dof_indices(dofs);
          bool qualifies = true;
          for (unsigned int i = 0; i < n && qualifies; ++i)
            {
              rows[i]    = a.RowMap().LID(static_cast<long long>(dofs[i]));
              columns[i] = a.ColMap().LID(static_cast<long long>(dofs[i]));
              qualifies  = rows[i] >= 0 && columns[i] >= 0 &&
                          !constraints.is_constrained(dofs[i]);
            }
          if (!qualifies)
            continue;
          slot_of_cell[cell->active_cell_index()] = n_slots++;
          for (unsigned int i = 0; i < n; ++i)
            {
              int     length;
              double *values;
              int    *indices;
              a.ExtractMyRowView(rows[i], length, values, indices);
              if (length >= absent)
                throw std::logic_error("CellMatrixScatter: a row longer than 254 entries");
              row_values.push_back(values);
              row_index.push_back(rows[i]);
              for (unsigned int j = 0; j < n; ++j)
                {
                  std::uint8_t position = absent;
                  for (int p = 0; p < length; ++p)
                    if (indices[p] == columns[j])
                      position = p;
                  position_in_row.push_back(position);
                }
            }
        }
    initialized_matrix = &a;
  }

  bool
  CellMatrixScatter::add(const unsigned int                      active_cell_index,
                         const dealii::FullMatrix<double>       &cell_matrix,
                         const dealii::Vector<double>           &cell_rhs,
                         dealii::TrilinosWrappers::SparseMatrix &matrix,
                         dealii::TrilinosWrappers::MPI::Vector  &rhs) const
  {
    if (add(active_cell_index, cell_matrix, matrix))
      {
        double *own = rhs.trilinos_vector()[0];
        const unsigned int first = slot_of_cell[active_cell_index] * dofs_per_cell;
        for (unsigned int i = 0; i < dofs_per_cell; ++i)
          own[row_index[first + i]] += cell_rhs(i);
        return true;
      }
    return false;
  }

  bool
  CellMatrixScatter::add(const unsigned int                      active_cell_index,
                         const dealii::FullMatrix<double>       &cell_matrix,
                         dealii::TrilinosWrappers::SparseMatrix &matrix) const
  {
    Assert(&matrix.trilinos_matrix() == initialized_matrix,
           dealii::ExcMessage("CellMatrixScatter: not the matrix it was set up for"));
    (void)matrix;
    const int slot = slot_of_cell[active_cell_index];
    if (slot < 0)
      return false;
    const unsigned int  n        = dofs_per_cell;
    double *const      *rows     = &row_values[slot * n];
    const std::uint8_t *position = &position_in_row[slot * n * n];
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = 0; j < n; ++j, ++position)
        if (*position != absent)
          rows[i][*position] += cell_matrix(i, j);
        else
          Assert(cell_matrix(i, j) == 0.,
                 dealii::ExcMessage("CellMatrixScatter: a nonzero outside the pattern"));
    return true;
  }

  template void
  CellMatrixScatter::initialize(const dealii::TrilinosWrappers::SparseMatrix &,
                                const dealii::DoFHandler<2> &,
                                const dealii::AffineConstraints<double> &);
  template void
  CellMatrixScatter::initialize(const dealii::TrilinosWrappers::SparseMatrix &,
                                const dealii::DoFHandler<3> &,
                                const dealii::AffineConstraints<double> &);
} // namespace flotsam::linear_algebra

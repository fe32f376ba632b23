#ifndef flotsam_linear_algebra_cell_matrix_scatter_h
#define flotsam_linear_algebra_cell_matrix_scatter_h

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/lac/vector.h>

#include <cstdint>
#include <vector>

namespace flotsam::linear_algebra
{
  /**
   * Adds cell matrices into a compressed Trilinos matrix at positions found
   * once per mesh. AffineConstraints::distribute_local_to_global looks every
   * entry up through Epetra's maps (binary searches, global-to-local
   * lookups, temporary lists): 13 % of a bed run (doc/performance.md). A
   * cell qualifies when it owns the rows of all its dofs and none is
   * constrained; add() then sums its entries straight into the matrix's
   * storage, in the same order as distribute_local_to_global would, so the
   * matrix is the same to the last bit. Other cells (boundary, hanging
   * nodes, the edge of a rank's part) return false and go the usual way.
   */
  class CellMatrixScatter
  {
  public:
    /// @p matrix must have its final pattern (compressed). Local entries
    /// that the pattern leaves out (the momentum matrix couples the phases
    /// only through the drag) must be zero in every cell matrix.
    template <int dim>
    void
    initialize(const dealii::TrilinosWrappers::SparseMatrix &matrix,
               const dealii::DoFHandler<dim>                &dof_handler,
               const dealii::AffineConstraints<double>      &constraints);

    /// Adds @p cell_matrix of the cell with this active index to @p matrix
    /// (the one given to initialize()), if the cell qualifies; returns
    /// whether it did.
    bool
    add(const unsigned int                      active_cell_index,
        const dealii::FullMatrix<double>       &cell_matrix,
        dealii::TrilinosWrappers::SparseMatrix &matrix) const;

    /// The same, and @p cell_rhs to @p rhs (laid out like the matrix rows).
    bool
    add(const unsigned int                      active_cell_index,
        const dealii::FullMatrix<double>       &cell_matrix,
        const dealii::Vector<double>           &cell_rhs,
        dealii::TrilinosWrappers::SparseMatrix &matrix,
        dealii::TrilinosWrappers::MPI::Vector  &rhs) const;

  private:
    static constexpr std::uint8_t absent = 255;
    unsigned int                  dofs_per_cell = 0;
    // Per qualifying cell: its slot; -1 for the others.
    std::vector<int> slot_of_cell;
    // Per slot and local row: the row's values in the matrix's storage,
    // which stays in place while the pattern does.
    std::vector<double *> row_values;
    // Per slot and local row: the row's index in the owned part.
    std::vector<int> row_index;
    // Per slot, row and column: the position within the row, or absent.
    std::vector<std::uint8_t> position_in_row;
    const void               *initialized_matrix = nullptr;
  };
} // namespace flotsam::linear_algebra

#endif

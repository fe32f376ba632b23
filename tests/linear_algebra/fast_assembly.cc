// The fast assembly path of the continuum (doc/performance.md) against
// deal.II's: on a Q1 mesh with hanging nodes, a non-symmetric
// advection-diffusion matrix with a mass term summed with CellMatrixScatter
// where cells qualify, and with AffineConstraints::distribute_local_to_global
// elsewhere, must equal the matrix summed with distribute_local_to_global
// alone to the last bit (the same additions in the same order), right side
// included, on one rank and on two; most cells, but not all, qualify.
// DiagonalEntries then adds to the diagonal and nothing else.

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>

#include <deal.II/grid/grid_generator.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include "linear_algebra_test_tools.h"

#include <flotsam/linear_algebra/cell_matrix_scatter.h>
#include <flotsam/linear_algebra/diagonal_entries.h>

#include <cmath>
#include <string>
#include <iostream>

using namespace dealii;

namespace
{
  using test::check;

  template <int dim>
  void
  run(MPI_Comm comm)
  {
    test::HangingNodeQ1<dim> q1(comm);
    const auto              &fe          = q1.fe;
    const auto              &dof         = q1.dof;
    const auto              &owned       = q1.owned;
    const auto              &constraints = q1.constraints;
    const auto              &dsp         = q1.pattern;
    TrilinosWrappers::SparseMatrix fast, reference;
    fast.reinit(owned, owned, dsp, comm);
    reference.reinit(owned, owned, dsp, comm);
    TrilinosWrappers::MPI::Vector fast_rhs(owned, comm), reference_rhs(owned, comm);

    flotsam::linear_algebra::CellMatrixScatter scatter;
    scatter.initialize(fast, dof, constraints);

    const QGauss<dim>  quad(2);
    FEValues<dim>      fv(fe, quad, update_values | update_gradients | update_JxW_values |
                                   update_quadrature_points);
    const unsigned int n = fe.n_dofs_per_cell();
    FullMatrix<double> cell_matrix(n, n);
    Vector<double>     cell_rhs(n);
    std::vector<types::global_dof_index> dofs(n);
    // Twice: the second assembly checks that the positions found before the
    // first compress() still point into the matrix's storage.
    for (unsigned int pass = 0; pass < 2; ++pass)
      {
        fast          = 0.;
        reference     = 0.;
        fast_rhs      = 0.;
        reference_rhs = 0.;
        unsigned int n_fast = 0, n_cells = 0;
        for (const auto &cell : dof.active_cell_iterators())
          if (cell->is_locally_owned())
            {
              fv.reinit(cell);
              cell->get_dof_indices(dofs);
              cell_matrix = 0.;
              cell_rhs    = 0.;
              for (unsigned int q = 0; q < quad.size(); ++q)
                {
                  const Point<dim> x = fv.quadrature_point(q);
                  Tensor<1, dim>   velocity;
                  velocity[0] = 1. + x[1];
                  velocity[1] = -0.5 + std::sin(3. * x[0]);
                  const double diffusion = 0.01 * (1. + x[0] * x[1]);
                  for (unsigned int i = 0; i < n; ++i)
                    {
                      cell_rhs(i) += fv.shape_value(i, q) * (1. + x[0]) * fv.JxW(q);
                      for (unsigned int j = 0; j < n; ++j)
                        cell_matrix(i, j) +=
                          (fv.shape_value(i, q) * fv.shape_value(j, q) * 10. +
                           fv.shape_value(i, q) * (velocity * fv.shape_grad(j, q)) +
                           diffusion * (fv.shape_grad(i, q) * fv.shape_grad(j, q))) *
                          fv.JxW(q);
                    }
                }
              ++n_cells;
              constraints.distribute_local_to_global(cell_matrix, cell_rhs, dofs, reference,
                                                     reference_rhs);
              if (scatter.add(cell->active_cell_index(), cell_matrix, cell_rhs, fast, fast_rhs))
                ++n_fast;
              else
                constraints.distribute_local_to_global(cell_matrix, cell_rhs, dofs, fast,
                                                       fast_rhs);
            }
        fast.compress(VectorOperation::add);
        reference.compress(VectorOperation::add);
        fast_rhs.compress(VectorOperation::add);
        reference_rhs.compress(VectorOperation::add);

        const unsigned int total_fast  = Utilities::MPI::sum(n_fast, comm);
        const unsigned int total_cells = Utilities::MPI::sum(n_cells, comm);
        if (pass == 0 && Utilities::MPI::this_mpi_process(comm) == 0)
          std::cout << dim << "D: " << total_cells << " cells, " << dof.n_dofs() << " dofs, "
                    << constraints.n_constraints() << " hanging-node constraints here" << std::endl;
        check(total_fast > total_cells / 2 && total_fast < total_cells,
              "most cells but not all take the fast path (assembly " + std::to_string(pass + 1) + ")", comm);

        double max_difference = 0., max_entry = 0.;
        for (const auto row : owned)
          {
            auto r = reference.begin(row);
            for (auto f = fast.begin(row); f != fast.end(row); ++f, ++r)
              {
                max_difference = std::max(max_difference, std::abs(f->value() - r->value()));
                max_entry      = std::max(max_entry, std::abs(r->value()));
              }
            max_difference =
              std::max(max_difference, std::abs(fast_rhs(row) - reference_rhs(row)));
          }
        max_difference = Utilities::MPI::max(max_difference, comm);
        check(max_difference == 0. && Utilities::MPI::max(max_entry, comm) > 0.,
              "matrix and right side equal to the last bit (assembly " + std::to_string(pass + 1) + ")", comm);
      }

    // Adding to the diagonal through DiagonalEntries: the diagonal moves by
    // exactly what was added, every other entry stays as it was.
    flotsam::linear_algebra::DiagonalEntries diagonal;
    diagonal.initialize(fast);
    unsigned int k = 0;
    for (const auto row : owned)
      diagonal[k++] += 1. + 0.001 * row;
    bool diagonal_moved = k == diagonal.size(), others_kept = true;
    for (const auto row : owned)
      {
        auto r = reference.begin(row);
        for (auto f = fast.begin(row); f != fast.end(row); ++f, ++r)
          if (f->column() == row)
            diagonal_moved = diagonal_moved && f->value() == r->value() + (1. + 0.001 * row);
          else
            others_kept = others_kept && f->value() == r->value();
      }
    check(Utilities::MPI::min(diagonal_moved && others_kept ? 1 : 0, comm) == 1,
          "DiagonalEntries adds to the diagonal only, to the last bit", comm);
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  run<2>(MPI_COMM_WORLD);
  run<3>(MPI_COMM_WORLD);
  return test::finish(MPI_COMM_WORLD);
}

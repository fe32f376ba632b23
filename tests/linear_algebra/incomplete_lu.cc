// The continuum's ILU(0) (flotsam::linear_algebra::IncompleteLU) against
// deal.II's PreconditionILU, which it replaces: on a Q1 mesh with hanging
// nodes, a non-symmetric advection-diffusion matrix with a mass term, the
// preconditioner applied to three vectors must give the same result to the
// last bit, on one rank and on two, also after the matrix changed its
// values and the same object was initialised again. And on its own: for a
// tridiagonal matrix (a 1D mesh) ILU(0) has no fill to drop and is the
// exact LU, so A (LU)^{-1} b = b to round-off (1e-12 relative).

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/tria.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include "linear_algebra_test_tools.h"

#include <flotsam/linear_algebra/incomplete_lu.h>

#include <cmath>
#include <iostream>
#include <string>

using namespace dealii;

namespace
{
  using test::check;

  // Advection-diffusion with a mass term of weight @p mass; the advection
  // turns with @p turn, so that two calls give matrices that differ in
  // every entry.
  template <int dim>
  void
  assemble(const DoFHandler<dim>           &dof,
           const AffineConstraints<double> &constraints,
           const double                     mass,
           const double                     turn,
           TrilinosWrappers::SparseMatrix  &matrix)
  {
    matrix = 0.;
    const auto        &fe = dof.get_fe();
    const QGauss<dim>  quad(2);
    FEValues<dim>      fv(fe, quad, update_values | update_gradients | update_JxW_values |
                                   update_quadrature_points);
    const unsigned int n = fe.n_dofs_per_cell();
    FullMatrix<double> cell_matrix(n, n);
    std::vector<types::global_dof_index> dofs(n);
    for (const auto &cell : dof.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fv.reinit(cell);
          cell->get_dof_indices(dofs);
          cell_matrix = 0.;
          for (unsigned int q = 0; q < quad.size(); ++q)
            {
              const Point<dim> x = fv.quadrature_point(q);
              Tensor<1, dim>   velocity;
              velocity[0] = std::cos(turn) * (1. + x[dim - 1]);
              if (dim > 1)
                velocity[1] = std::sin(turn) - 0.5 + std::sin(3. * x[0]);
              const double diffusion = 0.01 * (1. + x[0] * x[dim - 1]);
              for (unsigned int i = 0; i < n; ++i)
                for (unsigned int j = 0; j < n; ++j)
                  cell_matrix(i, j) +=
                    (mass * fv.shape_value(i, q) * fv.shape_value(j, q) +
                     fv.shape_value(i, q) * (velocity * fv.shape_grad(j, q)) +
                     diffusion * (fv.shape_grad(i, q) * fv.shape_grad(j, q))) *
                    fv.JxW(q);
            }
          constraints.distribute_local_to_global(cell_matrix, dofs, matrix);
        }
    matrix.compress(VectorOperation::add);
  }

  template <int dim>
  void
  compare_with_ifpack(MPI_Comm comm)
  {
    const test::HangingNodeQ1<dim> q1(comm);
    const auto                    &dof   = q1.dof;
    const auto                    &owned = q1.owned;
    TrilinosWrappers::SparseMatrix matrix;
    matrix.reinit(owned, owned, q1.pattern, comm);
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      std::cout << dim << "D: " << dof.n_dofs() << " dofs, "
                << Utilities::MPI::n_mpi_processes(comm) << " rank(s)" << std::endl;

    flotsam::linear_algebra::IncompleteLU ours;
    for (unsigned int pass = 0; pass < 2; ++pass)
      {
        assemble(dof, q1.constraints, pass == 0 ? 10. : 3., pass == 0 ? 0. : 0.7, matrix);
        TrilinosWrappers::PreconditionILU ifpack;
        ifpack.initialize(matrix);
        ours.initialize(matrix);
        double max_difference = 0., max_value = 0.;
        for (unsigned int v = 0; v < 3; ++v)
          {
            TrilinosWrappers::MPI::Vector src(owned, comm), a(owned, comm), b(owned, comm);
            for (const auto i : owned)
              src(i) = std::sin(0.37 * (v + 1) * i) + 0.1 * v;
            src.compress(VectorOperation::insert);
            ifpack.vmult(a, src);
            ours.vmult(b, src);
            for (const auto i : owned)
              {
                max_difference = std::max(max_difference, std::abs(a(i) - b(i)));
                max_value      = std::max(max_value, std::abs(a(i)));
              }
          }
        max_difference = Utilities::MPI::max(max_difference, comm);
        max_value      = Utilities::MPI::max(max_value, comm);
        check(max_difference == 0. && max_value > 0.,
              "the same as Ifpack's ILU to the last bit (matrix " + std::to_string(pass + 1) +
                ")",
              comm);
      }
  }

  // Each rank alone: a 1D mesh, whose Q1 matrix is tridiagonal.
  void
  exact_for_a_tridiagonal_matrix()
  {
    const MPI_Comm comm = MPI_COMM_SELF;
    Triangulation<1> tria;
    GridGenerator::hyper_cube(tria);
    tria.refine_global(7);
    FE_Q<1>       fe(1);
    DoFHandler<1> dof(tria);
    dof.distribute_dofs(fe);
    const IndexSet            all = complete_index_set(dof.n_dofs());
    AffineConstraints<double> none;
    none.close();
    DynamicSparsityPattern dsp(dof.n_dofs());
    DoFTools::make_sparsity_pattern(dof, dsp);
    TrilinosWrappers::SparseMatrix matrix;
    matrix.reinit(all, all, dsp, comm);
    assemble(dof, none, 1., 0.3, matrix);

    flotsam::linear_algebra::IncompleteLU lu;
    lu.initialize(matrix);
    TrilinosWrappers::MPI::Vector b(all, comm), x(all, comm), r(all, comm);
    for (const auto i : all)
      b(i) = 1. + std::cos(0.2 * i);
    lu.vmult(x, b);
    matrix.vmult(r, x);
    r -= b;
    const bool exact = r.l2_norm() < 1e-12 * b.l2_norm();
    check(Utilities::MPI::min(exact ? 1 : 0, MPI_COMM_WORLD) == 1,
          "exact LU of a tridiagonal matrix: |A x - b| < 1e-12 |b|", MPI_COMM_WORLD);
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  compare_with_ifpack<2>(MPI_COMM_WORLD);
  compare_with_ifpack<3>(MPI_COMM_WORLD);
  exact_for_a_tridiagonal_matrix();
  return test::finish(MPI_COMM_WORLD);
}

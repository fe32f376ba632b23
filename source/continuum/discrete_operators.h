// Helpers shared by the translation units of the two-fluid time step.
// Private to source/continuum: it pulls in deal.II's solver headers.
#ifndef flotsam_source_continuum_discrete_operators_h
#define flotsam_source_continuum_discrete_operators_h

#include <deal.II/base/tensor.h>

#include <deal.II/fe/fe_values.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>

#include <flotsam/linear_algebra/vector_layout.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace flotsam::continuum::internal
{
  // Discrete upwinding (Kuzmin & Turek 2002): add the smallest symmetric
  // graph Laplacian that makes every off-diagonal entry non-positive, so
  // the local operator is a Z-matrix with its row and column sums unchanged.
  inline void
  add_graph_viscosity(dealii::FullMatrix<double> &a)
  {
    for (unsigned int v = 0; v < a.m(); ++v)
      for (unsigned int w = v + 1; w < a.n(); ++w)
        {
          const double d = std::max({0., a(v, w), a(w, v)});
          a(v, w) -= d;
          a(w, v) -= d;
          a(v, v) += d;
          a(w, w) += d;
        }
  }

  // A vector summed cell by cell in the local storage order of the ghosted
  // layout (the positions of cell_scalar_lids and node_velocity_lids) and
  // added to its owned vector in one pass: distribute_local_to_global into
  // an Epetra vector searches the map for every entry, which took about a
  // tenth of a bed run.
  class LocalSum
  {
  public:
    explicit LocalSum(const linear_algebra::VectorLayout &layout)
      : layout(layout)
      , values(layout.relevant().n_elements(), 0.)
    {}

    double &
    operator[](const unsigned int k)
    {
      return values[k];
    }

    // target (owned entries) += the sum, each constrained entry moved to
    // the dofs it depends on (hanging nodes) or dropped (prescribed values),
    // as AffineConstraints::distribute_local_to_global does. Collective.
    void
    add_to(dealii::TrilinosWrappers::MPI::Vector   &target,
           const dealii::AffineConstraints<double> &constraints)
    {
      const dealii::IndexSet                      &relevant = layout.relevant();
      std::vector<dealii::types::global_dof_index> beyond_index;
      std::vector<double>                          beyond_value;
      for (const auto &line : constraints.get_lines())
        {
          if (!relevant.is_element(line.index))
            continue;
          double &v = values[relevant.index_within_set(line.index)];
          for (const auto &[j, w] : line.entries)
            if (relevant.is_element(j))
              values[relevant.index_within_set(j)] += w * v;
            else
              {
                beyond_index.push_back(j);
                beyond_value.push_back(w * v);
              }
          v = 0.;
        }
      layout.add_relevant_sums(target, values);
      // A hanging node of a ghost cell whose coarse neighbour is not a
      // ghost depends on a dof this rank does not see: sent to its owner
      // the way deal.II does (rare: only across rank boundaries in
      // adapted meshes).
      const MPI_Comm comm = target.get_mpi_communicator();
      if (dealii::Utilities::MPI::max(beyond_index.empty() ? 0u : 1u, comm) > 0)
        {
          dealii::TrilinosWrappers::MPI::Vector beyond;
          beyond.reinit(layout.owned(), relevant, comm, /*vector_writable=*/true);
          beyond.add(beyond_index, beyond_value);
          beyond.compress(dealii::VectorOperation::add);
          target += beyond;
        }
    }

  private:
    const linear_algebra::VectorLayout &layout;
    std::vector<double>                 values;
  };

  template <typename MatrixType, typename PreconditionerType>
  inline unsigned int
  solve_gmres(const MatrixType                            &matrix,
              dealii::TrilinosWrappers::MPI::Vector       &x,
              const dealii::TrilinosWrappers::MPI::Vector &b,
              const PreconditionerType                    &preconditioner,
              const double                                 tolerance)
  {
    using Vector = dealii::TrilinosWrappers::MPI::Vector;
    // A diverging outer iteration shows up here first; it is a rejected
    // step, not a breakdown inside GMRES (which asserts in debug mode).
    const double b_norm = b.l2_norm();
    if (!std::isfinite(b_norm))
      throw std::runtime_error("the right side is not finite (diverging iteration)");
    dealii::SolverControl control(1000, std::max(tolerance * b_norm, 1e-300));
    dealii::SolverGMRES<Vector> solver(
      control,
      // Right preconditioning: the stopping test sees the true residual.
      typename dealii::SolverGMRES<Vector>::AdditionalData(50, true));
    solver.solve(matrix, x, b, preconditioner);
    return control.last_step();
  }

  // base + sum_a G_a^T diag(lambda_a) G_a diag(p): the transport and mass
  // matrix plus the compaction operator as the momentum equation and the
  // transport actually compose it (doc/theory/two_fluid.md, (TF1)).
  struct CompactionNewtonOperator
  {
    using Vector = dealii::TrilinosWrappers::MPI::Vector;
    CompactionNewtonOperator(
      const dealii::TrilinosWrappers::SparseMatrix              &base,
      const std::vector<dealii::TrilinosWrappers::SparseMatrix> &gradient,
      const Vector                                              &stiffness,
      const std::vector<Vector>                                 &mobility)
      : base(base)
      , gradient(gradient)
      , stiffness(stiffness)
      , mobility(mobility)
    {}

    const dealii::TrilinosWrappers::SparseMatrix              &base;
    const std::vector<dealii::TrilinosWrappers::SparseMatrix> &gradient;
    const Vector                                              &stiffness;
    const std::vector<Vector>                                 &mobility;

    void
    vmult(Vector &dst, const Vector &src) const
    {
      base.vmult(dst, src);
      add_compaction(dst, src);
    }

    void
    add_compaction(Vector &dst, const Vector &src) const
    {
      scaled.reinit(src, /*omit_zeroing_entries=*/true);
      scaled = src;
      scaled.scale(stiffness);
      for (unsigned int a = 0; a < gradient.size(); ++a)
        {
          flux.reinit(mobility[a], true);
          gradient[a].vmult(flux, scaled);
          flux.scale(mobility[a]);
          gradient[a].Tvmult_add(dst, flux);
        }
    }

  private:
    mutable Vector scaled, flux;
  };

  // Interpolation of nodal values x (vertex order, Q1) at quadrature point q.
  template <int dim, std::size_t n>
  inline double
  value_at(const dealii::FEValues<dim> &fv, const std::array<double, n> &x, const unsigned int q)
  {
    double r = 0.;
    for (unsigned int v = 0; v < n; ++v)
      r += x[v] * fv.shape_value(v, q);
    return r;
  }

  template <int dim, std::size_t n>
  inline dealii::Tensor<1, dim>
  gradient_at(const dealii::FEValues<dim>   &fv,
              const std::array<double, n>   &x,
              const unsigned int             q)
  {
    dealii::Tensor<1, dim> r;
    for (unsigned int v = 0; v < n; ++v)
      r += x[v] * fv.shape_grad(v, q);
    return r;
  }

  template <int dim, std::size_t n>
  inline dealii::Tensor<1, dim>
  value_at(const dealii::FEValues<dim>                   &fv,
           const std::array<dealii::Tensor<1, dim>, n>   &x,
           const unsigned int                             q)
  {
    dealii::Tensor<1, dim> r;
    for (unsigned int v = 0; v < n; ++v)
      r += fv.shape_value(v, q) * x[v];
    return r;
  }

  // grad u = sum_v u_v (x) grad phi_v.
  template <int dim, std::size_t n>
  inline dealii::Tensor<2, dim>
  gradient_at(const dealii::FEValues<dim>                 &fv,
              const std::array<dealii::Tensor<1, dim>, n> &x,
              const unsigned int                           q)
  {
    dealii::Tensor<2, dim> r;
    for (unsigned int v = 0; v < n; ++v)
      r += dealii::outer_product(x[v], fv.shape_grad(v, q));
    return r;
  }

  // A cell's vertices in the local (ghosted) storage: lid, the positions of
  // its scalar dofs (cell_scalar_lids), and for each position the velocity
  // layout's positions of its 2 dim components (node_velocity_lids, the
  // gas components first). Every cell loop of the continuum reads its
  // nodal values through it, once per cell, for value_at and gradient_at.
  template <int dim>
  class CellNodes
  {
  public:
    static constexpr unsigned int n = 1u << dim;

    CellNodes(const std::array<unsigned int, n>                      &lid,
              const std::vector<std::array<unsigned int, 2 * dim>> &velocity_lids)
      : lid(lid)
      , velocity_lids(velocity_lids)
    {}
    // It keeps references: no temporaries.
    CellNodes(std::array<unsigned int, n> &&, const std::vector<std::array<unsigned int, 2 * dim>> &) =
      delete;

    // A scalar field, from its local array.
    std::array<double, n>
    scalar(const double *local) const
    {
      std::array<double, n> x;
      for (unsigned int v = 0; v < n; ++v)
        x[v] = local[lid[v]];
      return x;
    }

    // The dim components from first_component on of a field in the
    // velocity layout: 0 the gas velocity (or a nodal gradient, which is
    // stored there), dim the medium's.
    std::array<dealii::Tensor<1, dim>, n>
    vector(const double *local, const unsigned int first_component) const
    {
      std::array<dealii::Tensor<1, dim>, n> x;
      for (unsigned int v = 0; v < n; ++v)
        {
          const auto &vl = velocity_lids[lid[v]];
          for (unsigned int a = 0; a < dim; ++a)
            x[v][a] = local[vl[first_component + a]];
        }
      return x;
    }

  private:
    const std::array<unsigned int, n>                      &lid;
    const std::vector<std::array<unsigned int, 2 * dim>> &velocity_lids;
  };

  // Below this medium fraction the kinetic-theory stress is zero: the
  // algebraic Theta grows like 1/eps_m as eps_m -> 0 while the stress it
  // gives vanishes, so the empty freeboard gets neither infinite Theta nor
  // viscosity.
  constexpr double kinetic_theory_dilute_limit = 1e-4;

  // Below this medium fraction the medium velocity transports nothing that
  // matters: it bounds neither the CFL step nor the outer iterations. It is
  // defined there only through the dilute-limit regularisation of its
  // momentum equation, and in the freeboard it swung by 0.5 m/s between
  // outer iterations where eps_m was 1e-13: in a trace of case 4 such nodes
  // held the largest change in 428 of the 761 iterations that failed the
  // velocity test (doc/performance.md).
  constexpr double medium_presence_limit = 1e-4;
} // namespace flotsam::continuum::internal

#endif

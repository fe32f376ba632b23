// The medium-fraction transport of one outer iteration of the two-fluid
// time step (doc/theory/numerics.md step 5; doc/theory/two_fluid.md).

#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_values.h>

#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/trilinos_precondition.h>

#include <flotsam/closures/kinetic_theory.h>
#include <flotsam/continuum/two_fluid_solver.h>

#include "discrete_operators.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace flotsam::continuum
{
  using namespace dealii;

  using internal::add_graph_viscosity;
  using internal::CompactionNewtonOperator;
  using internal::solve_gmres;
  using internal::value_at;

  template <int dim>
  unsigned int
  TwoFluidSolver<dim>::transport_medium_fraction(const double dt)
  {
    if (manufactured)
      return 0; // the manufactured eps_m is held
    TimerOutput::Scope t(timer, "continuum: eps_m transport");
    // Implicit low-order transport, with the frictional pressure implicit
    // in Newton form (MFIX's solids volume fraction correction, in FE
    // form): the medium velocity of the new iterate is taken as
    //   u_m - G(dP*/d eps (eps^{k+1} - eps^k)) / a_mm,
    // with G the lumped nodal gradient and a_mm the lumped medium diagonal,
    // i.e. the response the next momentum solve will give; the transport's
    // flux divergence of that increment makes the operator
    // sum_a G_a^T diag(eps_m / (a_mm m)) G_a diag(dP*/d eps)
    // (CompactionNewtonOperator; doc/theory/two_fluid.md). A compact
    // Laplacian in its place overstates the response to a bump at one node
    // 5.3-fold in 2D, and the outer iterations then crept at 0.75 per
    // iteration wherever the medium was packed; it serves as the
    // preconditioner, scaled to the consistent operator's diagonal. The
    // increment vanishes at convergence, so the stiffness cap and the
    // preconditioner only change the path, not the result. Convection is
    // upwinded (graph viscosity): that matrix is a Z-matrix with column
    // sums m_i/dt. No medium crosses the boundary (the outlet included:
    // the freeboard of doc/cases.md is tall enough that none should reach
    // it), and the compaction operator's column sums vanish, so the medium
    // mass is conserved to the solver tolerance.
    matrix_e = 0.;
    matrix_e_preconditioner = 0.;
    // The consistent operator's diagonal over the compact one's on uniform
    // Q1 cells (1/4 in 1D, 3/16 in 2D, 9/64 in 3D).
    const double compact_compaction_share = 0.25 * std::pow(0.75, dim - 1);
    Vector rhs(layout_s->owned_vector());
    const QGauss<dim>     quad(2);
    FEValues<dim>         fv_s(mapping, fe_scalar, quad,
                       update_values | update_gradients | update_JxW_values);
    const unsigned int n_s = fe_scalar.n_dofs_per_cell(), n_q = quad.size();
    FullMatrix<double>     cell_matrix(n_s, n_s);
    std::vector<types::global_dof_index> dofs_s(n_s);
    FullMatrix<double>     compaction(n_s, n_s);
    dealii::Vector<double> stiffness(n_s);
    std::vector<double> e_q(n_q);
    const double *e_l = local_values(eps_m), *ep_l = local_values(sources.eps_p),
                 *a_mm_l = local_values(medium_diagonal), *u_l = local_values(u);
    const double eps_g_star = prm.packed_void_fraction();
    // Largest compaction stiffness (dP*/d eps)/a_mm, in h^2/dt.
    constexpr double compaction_stiffness_cap = 1e3;

    for (const auto &cell : dof_scalar.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fv_s.reinit(cell);
          cell->get_dof_indices(dofs_s);
          cell_matrix = 0.;
          compaction  = 0.;
          const double stiffness_cap =
            compaction_stiffness_cap * cell_diameter[cell->active_cell_index()] *
            cell_diameter[cell->active_cell_index()] / dt;
          const auto &lid = cell_scalar_lids[cell->active_cell_index()];
          for (unsigned int j = 0; j < n_s; ++j)
            {
              const unsigned int k = lid[j];
              stiffness[j] = std::min(
                closures::frictional_pressure_derivative(1. - e_l[k] - ep_l[k],
                                                         eps_g_star) /
                  a_mm_l[k],
                stiffness_cap);
            }
          const internal::CellNodes<dim> nodes(lid, node_velocity_lids);
          const auto e_v    = nodes.scalar(e_l);
          const auto u_node = nodes.vector(u_l, dim);
          for (unsigned int q = 0; q < n_q; ++q)
            e_q[q] = value_at(fv_s, e_v, q);
          for (unsigned int q = 0; q < n_q; ++q)
            {
              const double em  = std::max(e_q[q], 0.);
              const double JxW = fv_s.JxW(q);
              for (unsigned int i = 0; i < n_s; ++i)
                {
                  const Tensor<1, dim> gi = fv_s.shape_grad(i, q);
                  for (unsigned int j = 0; j < n_s; ++j)
                    {
                      // Group FE (Fletcher 1983): the flux eps_m u_m is
                      // interpolated from its nodal values, so a node
                      // without medium carries none, whatever its u_m.
                      cell_matrix(i, j) -=
                        (gi * u_node[j]) * fv_s.shape_value(j, q) * JxW;
                      compaction(i, j) +=
                        em * stiffness[j] * (gi * fv_s.shape_grad(j, q)) * JxW;
                    }
                }
            }
          add_graph_viscosity(cell_matrix);
          add_graph_viscosity(compaction);
          // (constraints_s has no inhomogeneities: the matrix and the right
          // side can be condensed apart)
          if (!scatter_e.add(cell->active_cell_index(), cell_matrix, matrix_e))
            constraints_s.distribute_local_to_global(cell_matrix, dofs_s, matrix_e);
          cell_matrix.add(compact_compaction_share, compaction);
          if (!scatter_e_preconditioner.add(cell->active_cell_index(), cell_matrix,
                                            matrix_e_preconditioner))
            constraints_s.distribute_local_to_global(cell_matrix, dofs_s,
                                                     matrix_e_preconditioner);
        }
    matrix_e.compress(VectorOperation::add);
    matrix_e_preconditioner.compress(VectorOperation::add);
    // The lumped mass goes in after the hanging-node condensation: condensed
    // per cell it would couple the two parents of a hanging node with a
    // positive entry and break the M-matrix property.
    // (Constrained rows get a positive diagonal too; their value is
    // overwritten by the constraint afterwards.)
    const auto volumes = owned_nodes.scalar(lumped_volume),
               e_old   = owned_nodes.scalar(eps_m_old);
    {
      double *r = owned_nodes.writable_scalar(rhs);
      for (unsigned int k = 0; k < owned_nodes.size(); ++k)
        {
          const double m_i = volumes[k] / dt;
          diagonal_e[k] += m_i;
          diagonal_e_preconditioner[k] += m_i;
          if (!owned_nodes.hanging(k))
            r[k] += m_i * e_old[k];
        }
    }
    rhs.compress(VectorOperation::add);

    // Compaction stiffness dP*/d eps per node and mobility eps_m/(a_mm m)
    // per node and direction, zero where the medium velocity is prescribed.
    Vector              node_stiffness(layout_s->owned_vector());
    std::vector<Vector> mobility(dim, layout_s->owned_vector());
    {
      const auto e = owned_nodes.scalar(eps_m), ep = owned_nodes.scalar(sources.eps_p),
                 diagonal = owned_nodes.scalar(medium_diagonal);
      double *stiffness = owned_nodes.writable_scalar(node_stiffness);
      std::array<double *, dim> mob;
      for (unsigned int a = 0; a < dim; ++a)
        mob[a] = owned_nodes.writable_scalar(mobility[a]);
      for (unsigned int k = 0; k < owned_nodes.size(); ++k)
        if (!owned_nodes.hanging(k))
          {
            const double volume = volumes[k];
            const double a_mm   = diagonal[k];
            const double h      = std::pow(volume, 1. / dim);
            stiffness[k] =
              std::min(closures::frictional_pressure_derivative(1. - e[k] - ep[k], eps_g_star),
                       compaction_stiffness_cap * a_mm * h * h / dt);
            for (unsigned int a = 0; a < dim; ++a)
              if (!constraints_v.is_constrained(owned_nodes.velocity_dof(k, dim + a)))
                mob[a][k] = std::max(e[k], 0.) / (a_mm * volume);
          }
    }
    node_stiffness.compress(VectorOperation::insert);
    for (auto &m : mobility)
      m.compress(VectorOperation::insert);
    const CompactionNewtonOperator newton_matrix{matrix_e, scalar_gradient,
                                                 node_stiffness, mobility};
    {
      Vector eps_now(layout_s->owned_vector());
      assign(eps_now, eps_m);
      newton_matrix.add_compaction(rhs, eps_now);
    }

    linear_algebra::IncompleteLU ilu;
    ilu.initialize(matrix_e_preconditioner);
    Vector solution(layout_s->owned_vector());
    assign(solution, eps_m);
    // The mass error of the step is the sum of the residual: solve tightly.
    const unsigned int its =
      solve_gmres(newton_matrix, solution, rhs, ilu, std::min(prm.linear_tolerance, 1e-13));
    clipped_mass_fraction = std::max(clipped_mass_fraction, clip_and_rescale(solution));
    constraints_s.distribute(solution);
    assign(eps_m, solution);
    return its;
  }

  template <int dim>
  void
  TwoFluidSolver<dim>::assemble_scalar_gradient()
  {
    const QGauss<dim>  quad(2);
    FEValues<dim>      fv_s(mapping, fe_scalar, quad,
                       update_values | update_gradients | update_JxW_values);
    const unsigned int n_s = fe_scalar.n_dofs_per_cell();
    FullMatrix<double> cell_matrix(n_s, n_s);
    std::vector<types::global_dof_index> dofs_s(n_s);
    for (const auto &cell : dof_scalar.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fv_s.reinit(cell);
          cell->get_dof_indices(dofs_s);
          for (unsigned int a = 0; a < dim; ++a)
            {
              cell_matrix = 0.;
              for (unsigned int q = 0; q < quad.size(); ++q)
                for (unsigned int i = 0; i < n_s; ++i)
                  for (unsigned int j = 0; j < n_s; ++j)
                    cell_matrix(i, j) += fv_s.shape_value(i, q) *
                                         fv_s.shape_grad(j, q)[a] * fv_s.JxW(q);
              constraints_s.distribute_local_to_global(cell_matrix, dofs_s,
                                                       scalar_gradient[a]);
            }
        }
    for (auto &g : scalar_gradient)
      g.compress(VectorOperation::add);
  }

  template <int dim>
  double
  TwoFluidSolver<dim>::transport_through_velocity_field(
    const Function<dim> &initial_fraction,
    const Function<dim> &medium_velocity,
    const double         dt,
    const unsigned int   n_steps)
  {
    std::map<types::global_dof_index, Point<dim>> points;
    DoFTools::map_dofs_to_support_points(mapping, dof_scalar, points);
    Vector owned_eps(layout_s->owned_vector()), owned_u(layout_v->owned_vector()),
      owned_diagonal(layout_s->owned_vector());
    dealii::Vector<double> velocity(dim);
    for (const auto i : owned_s)
      {
        owned_eps(i) = initial_fraction.value(points.at(i));
        medium_velocity.vector_value(points.at(i), velocity);
        const auto &vd = node_velocity_dofs[relevant_s.index_within_set(i)];
        for (unsigned int a = 0; a < dim; ++a)
          owned_u(vd[dim + a]) = velocity(a);
        // Only divides the compaction stiffness, which is zero here.
        owned_diagonal(i) = 1.;
      }
    owned_eps.compress(VectorOperation::insert);
    owned_u.compress(VectorOperation::insert);
    owned_diagonal.compress(VectorOperation::insert);
    constraints_s.distribute(owned_eps);
    assign(eps_m, owned_eps);
    assign(u, owned_u);
    // (for the lumped volumes)
    update_nodal_closures();
    // (Theta and P_kin do not enter the transport.)
    (void)assemble_momentum_matrix(dt);
    assign(medium_diagonal, owned_diagonal);
    double clipped  = 0.;
    for (unsigned int n = 0; n < n_steps; ++n)
      {
        assign(eps_m_old, eps_m);
        clipped_mass_fraction = 0.;
        transport_medium_fraction(dt);
        clipped = std::max(clipped, clipped_mass_fraction);
      }
    return clipped;
  }

  // The Newton compaction increment can undershoot zero next to the bed
  // surface (by ~1e-5); those values are set to zero and the positive ones
  // scaled to restore the lumped mass sum_i m_i eps_i exactly. Returns the
  // clipped mass relative to the total.
  template <int dim>
  double
  TwoFluidSolver<dim>::clip_and_rescale(Vector &eps) const
  {
    double       total = 0., negative = 0.;
    const auto   volumes = owned_nodes.scalar(lumped_volume);
    double      *e       = owned_nodes.writable_scalar(eps);
    for (unsigned int k = 0; k < owned_nodes.size(); ++k)
      if (!owned_nodes.hanging(k))
        {
          const double m = volumes[k] * e[k];
          total += m;
          negative += std::min(m, 0.);
        }
    total    = Utilities::MPI::sum(total, comm);
    negative = Utilities::MPI::sum(negative, comm);
    if (negative == 0. || total <= 0.)
      return 0.;
    const double scale = total / (total - negative);
    for (unsigned int k = 0; k < owned_nodes.size(); ++k)
      e[k] = std::max(e[k], 0.) * scale;
    eps.compress(VectorOperation::insert);
    return -negative / total;
  }

  template class TwoFluidSolver<2>;
  template class TwoFluidSolver<3>;
} // namespace flotsam::continuum

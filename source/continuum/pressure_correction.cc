// The pressure correction of one outer iteration of the two-fluid time
// step (doc/theory/numerics.md step 4, appendix; doc/theory/two_fluid.md).

#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/fe_values.h>

#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/trilinos_precondition.h>

#include <Epetra_CrsMatrix.h>
#include <Epetra_Vector.h>

#include <flotsam/continuum/manufactured_solution.h>
#include <flotsam/continuum/two_fluid_solver.h>

#include "discrete_operators.h"

#include <algorithm>
#include <cmath>

namespace flotsam::continuum
{
  using namespace dealii;

  using internal::gradient_at;
  using internal::LocalSum;
  using internal::value_at;

  template <int dim>
  void
  TwoFluidSolver<dim>::assemble_pressure_matrix()
  {
    TimerOutput::Scope t(timer, "continuum: pressure matrix");
    // Partial elimination of the drag per node (doc/theory/numerics.md
    // appendix).
    Vector n_dg(layout_s->owned_vector()), n_dm(layout_s->owned_vector()),
      n_amm(layout_s->owned_vector());
    {
      const auto e = owned_nodes.scalar(eps_m), ep = owned_nodes.scalar(sources.eps_p),
                 b = owned_nodes.scalar(beta_gm), ig = owned_nodes.scalar(inertia_gas),
                 im = owned_nodes.scalar(inertia_medium),
                 kg = owned_nodes.scalar(sources.drag_coefficient_gas),
                 km = owned_nodes.scalar(sources.drag_coefficient_medium);
      double *dg = owned_nodes.writable_scalar(n_dg), *dm = owned_nodes.writable_scalar(n_dm),
             *amm = owned_nodes.writable_scalar(n_amm);
      for (unsigned int k = 0; k < owned_nodes.size(); ++k)
        if (!owned_nodes.hanging(k))
          {
            const double em   = std::max(e[k], prm.dilute_limit);
            const double eg   = 1. - e[k] - ep[k];
            const double beta = b[k];
            const double a_gg = ig[k] + beta + kg[k];
            const double a_mm = im[k] + beta + km[k];
            const double det  = a_gg * a_mm - beta * beta;
            // A phase whose velocity is prescribed at the node (inlet, walls)
            // does not respond to the pressure there.
            const auto fixed = [&](const unsigned int first) {
              for (unsigned int a = 0; a < dim; ++a)
                {
                  const auto dof = owned_nodes.velocity_dof(k, first + a);
                  if (!constraints_v.is_constrained(dof) || constraints_vh.is_constrained(dof))
                    return false;
                }
              return true;
            };
            dg[k]  = fixed(0) ? 0. : (a_mm * eg + beta * em) / det;
            dm[k]  = fixed(dim) ? 0. : (beta * eg + a_gg * em) / det;
            amm[k] = a_mm;
          }
    }
    for (Vector *v : {&n_dg, &n_dm, &n_amm})
      {
        v->compress(VectorOperation::insert);
        constraints_s.distribute(*v);
      }
    assign(correction_gas, n_dg);
    assign(correction_medium, n_dm);
    assign(medium_diagonal, n_amm);

    matrix_p = 0.;
    const QGauss<dim> quad(2);
    FEValues<dim>     fv_s(mapping, fe_scalar, quad,
                       update_values | update_gradients | update_JxW_values);
    const unsigned int n_s = fe_scalar.n_dofs_per_cell(), n_q = quad.size();
    FullMatrix<double> cell_matrix(n_s, n_s);
    std::vector<types::global_dof_index> dofs_s(n_s);
    std::vector<double> e_q(n_q), ep_q(n_q), dg_q(n_q), dm_q(n_q);
    const double *e_l = local_values(eps_m), *ep_l = local_values(sources.eps_p),
                 *dg_l = local_values(correction_gas),
                 *dm_l = local_values(correction_medium);
    for (const auto &cell : dof_scalar.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fv_s.reinit(cell);
          cell->get_dof_indices(dofs_s);
          const internal::CellNodes<dim> nodes(cell_scalar_lids[cell->active_cell_index()],
                                               node_velocity_lids);
          const auto e_v  = nodes.scalar(e_l);
          const auto ep_v = nodes.scalar(ep_l);
          const auto dg_v = nodes.scalar(dg_l);
          const auto dm_v = nodes.scalar(dm_l);
          for (unsigned int q = 0; q < n_q; ++q)
            {
              e_q[q]  = value_at(fv_s, e_v, q);
              ep_q[q] = value_at(fv_s, ep_v, q);
              dg_q[q] = value_at(fv_s, dg_v, q);
              dm_q[q] = value_at(fv_s, dm_v, q);
            }
          cell_matrix = 0.;
          for (unsigned int q = 0; q < n_q; ++q)
            {
              const double K = (1. - e_q[q] - ep_q[q]) * dg_q[q] + e_q[q] * dm_q[q];
              for (unsigned int i = 0; i < n_s; ++i)
                for (unsigned int j = 0; j < n_s; ++j)
                  cell_matrix(i, j) += K * (fv_s.shape_grad(i, q) * fv_s.shape_grad(j, q)) *
                                       fv_s.JxW(q);
            }
          if (!scatter_p.add(cell->active_cell_index(), cell_matrix, matrix_p))
            constraints_p.distribute_local_to_global(cell_matrix, dofs_s, matrix_p);
        }
    matrix_p.compress(VectorOperation::add);
    TrilinosWrappers::PreconditionAMG::AdditionalData amg_data;
    amg_data.elliptic = true;
    pressure_preconditioner.initialize(matrix_p, amg_data);
  }

  template <int dim>
  unsigned int
  TwoFluidSolver<dim>::solve_pressure_correction(const double dt)
  {
    TimerOutput::Scope t(timer, "continuum: pressure");
    Vector rhs(layout_s->owned_vector());
    LocalSum rhs_sum(*layout_s);
    const QGauss<dim>     quad(2);
    const QGauss<dim - 1> face_quad(2);
    FEValues<dim>         fv_s(mapping, fe_scalar, quad,
                       update_values | update_gradients | update_JxW_values);
    FEFaceValues<dim>     ffv(mapping, fe_scalar, face_quad,
                          update_values | update_JxW_values | update_quadrature_points |
                            update_normal_vectors);
    dealii::Vector<double> u_exact(n_velocity_components);
    const unsigned int n_s = fe_scalar.n_dofs_per_cell(), n_q = quad.size();
    dealii::Vector<double> cell_rhs(n_s);
    std::vector<double> e_q(n_q), ep_q(n_q), dg_q(n_q), dm_q(n_q), ep_old_q(n_q);
    std::vector<Tensor<1, dim>> ug_q(n_q), um_q(n_q), gp_q(n_q), Gp_q(n_q);
    // The flux of the constraint is eps_g u_g + eps_m u_m + K (G p - grad p)
    // with G p the nodal (lumped) gradient: the velocities respond to G p,
    // the constraint to grad p, and their difference, of order h^2 grad^3 p,
    // removes the checkerboard modes of equal-order pressure (a projection
    // stabilisation in the spirit of Rhie & Chow 1983 and Codina 2000).
    const Vector  nodal_grad_p = nodal_gradient(p);
    const double  eps_p_interval = source_interval(dt);
    const double *p_l = local_values(p), *e_l = local_values(eps_m),
                 *ep_l = local_values(sources.eps_p),
                 *ep_old_l = local_values(sources.eps_p_old),
                 *dg_l = local_values(correction_gas),
                 *dm_l = local_values(correction_medium), *u_l = local_values(u),
                 *Gp_l = local_values(nodal_grad_p);

    for (const auto &cell : dof_scalar.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fv_s.reinit(cell);
          const auto                    &lid = cell_scalar_lids[cell->active_cell_index()];
          const internal::CellNodes<dim> nodes(lid, node_velocity_lids);
          const auto p_v      = nodes.scalar(p_l);
          const auto e_v      = nodes.scalar(e_l);
          const auto ep_v     = nodes.scalar(ep_l);
          const auto ep_old_v = nodes.scalar(ep_old_l);
          const auto dg_v     = nodes.scalar(dg_l);
          const auto dm_v     = nodes.scalar(dm_l);
          const auto ug_v     = nodes.vector(u_l, 0);
          const auto um_v     = nodes.vector(u_l, dim);
          const auto Gp_v     = nodes.vector(Gp_l, 0);
          for (unsigned int q = 0; q < n_q; ++q)
            {
              e_q[q]      = value_at(fv_s, e_v, q);
              ep_q[q]     = value_at(fv_s, ep_v, q);
              ep_old_q[q] = value_at(fv_s, ep_old_v, q);
              dg_q[q]     = value_at(fv_s, dg_v, q);
              dm_q[q]     = value_at(fv_s, dm_v, q);
              ug_q[q]     = value_at(fv_s, ug_v, q);
              um_q[q]     = value_at(fv_s, um_v, q);
              Gp_q[q]     = value_at(fv_s, Gp_v, q);
              gp_q[q]     = gradient_at(fv_s, p_v, q);
            }
          cell_rhs = 0.;
          for (unsigned int q = 0; q < n_q; ++q)
            {
              const double em = e_q[q], eg = 1. - e_q[q] - ep_q[q];
              const double K  = eg * dg_q[q] + em * dm_q[q];
              const Tensor<1, dim> flux =
                eg * ug_q[q] + em * um_q[q] + K * (Gp_q[q] - gp_q[q]);
              // Particles arriving displace gas and medium: summing the three
              // continuity equations, div(eps_g u_g + eps_m u_m) =
              // -div(eps_p u_p) = d eps_p/dt, the constraint (M6) of
              // doc/theory/model.md (tests/continuum/particle_displacement).
              const double         source =
                (ep_q[q] - ep_old_q[q]) / eps_p_interval +
                (manufactured ? manufactured_source(cell, q)[n_velocity_components] : 0.);
              const double         JxW    = fv_s.JxW(q);
              for (unsigned int i = 0; i < n_s; ++i)
                cell_rhs(i) += (flux * fv_s.shape_grad(i, q) +
                                source * fv_s.shape_value(i, q)) *
                               JxW;
            }
          // The corrected mixture flux through the boundary is the
          // prescribed one: the inlet gas, or a manufactured solution's.
          for (const unsigned int f : cell->face_indices())
            if (cell->face(f)->at_boundary() &&
                (manufactured ? cell->face(f)->boundary_id() != boundary_id::outlet :
                                cell->face(f)->boundary_id() == boundary_id::inlet))
              {
                ffv.reinit(cell, f);
                for (unsigned int q = 0; q < face_quad.size(); ++q)
                  {
                    double inflow = prm.inlet_superficial_velocity;
                    if (manufactured)
                      {
                        const Point<dim> &x = ffv.quadrature_point(q);
                        manufactured->velocity->vector_value(x, u_exact);
                        const double em = manufactured->medium_fraction->value(x);
                        inflow          = 0.;
                        for (unsigned int a = 0; a < dim; ++a)
                          inflow -= ((1. - em) * u_exact(a) + em * u_exact(dim + a)) *
                                    ffv.normal_vector(q)[a];
                      }
                    for (unsigned int i = 0; i < n_s; ++i)
                      cell_rhs(i) += inflow * ffv.shape_value(i, q) * ffv.JxW(q);
                  }
              }
          for (unsigned int i = 0; i < n_s; ++i)
            rhs_sum[lid[i]] += cell_rhs(i);
        }
    rhs_sum.add_to(rhs, constraints_p);

    Vector        solution(layout_s->owned_vector());
    SolverControl control(1000, std::max(prm.linear_tolerance * rhs.l2_norm(), 1e-300));
    SolverCG<Vector> cg(control);
    cg.solve(matrix_p, solution, rhs, pressure_preconditioner);
    constraints_p.distribute(solution);
    assign(pressure_correction, solution);

    Vector new_p(layout_s->owned_vector());
    assign(new_p, p);
    new_p += solution;
    assign(p, new_p);
    return control.last_step();
  }

  template <int dim>
  typename TwoFluidSolver<dim>::Vector
  TwoFluidSolver<dim>::nodal_gradient(const Vector &f) const
  {
    Vector grad;
    grad = layout_v->owned_vector();
    LocalSum grad_sum(*layout_v);
    const QGauss<dim> quad(2);
    FEValues<dim>     fv_s(mapping, fe_scalar, quad,
                       update_values | update_gradients | update_JxW_values);
    const unsigned int n_v = fe_velocity.n_dofs_per_cell(), n_q = quad.size();
    std::vector<Tensor<1, dim>>          gf_q(n_q);
    dealii::Vector<double>               local(n_v);
    const double                        *f_l = local_values(f);
    for (const auto &cell : dof_scalar.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fv_s.reinit(cell);
          const auto &lid = cell_scalar_lids[cell->active_cell_index()];
          const auto  f_v = internal::CellNodes<dim>(lid, node_velocity_lids).scalar(f_l);
          for (unsigned int q = 0; q < n_q; ++q)
            gf_q[q] = gradient_at(fv_s, f_v, q);
          local = 0.;
          for (unsigned int i = 0; i < n_v; ++i)
            {
              const auto ci = fe_velocity.system_to_component_index(i);
              if (ci.first >= dim)
                continue;
              for (unsigned int q = 0; q < n_q; ++q)
                local(i) += fv_s.shape_value(ci.second, q) * gf_q[q][ci.first] *
                            fv_s.JxW(q);
            }
          for (unsigned int i = 0; i < n_v; ++i)
            {
              const auto [c, v] = fe_velocity.system_to_component_index(i);
              if (c < dim)
                grad_sum[node_velocity_lids[lid[v]][c]] += local(i);
            }
        }
    grad_sum.add_to(grad, constraints_vh);

    Vector nodal(layout_v->owned_vector());
    {
      const auto g      = owned_nodes.velocity(grad);
      const auto volume = owned_nodes.scalar(lumped_volume);
      const auto out    = owned_nodes.writable_velocity(nodal);
      for (unsigned int k = 0; k < owned_nodes.size(); ++k)
        if (!owned_nodes.hanging(k))
          for (unsigned int a = 0; a < dim; ++a)
            out(k, a) = g(k, a) / volume[k];
    }
    nodal.compress(VectorOperation::insert);
    constraints_vh.distribute(nodal);
    Vector result(layout_v->ghosted_vector());
    assign(result, nodal);
    return result;
  }

  template <int dim>
  void
  TwoFluidSolver<dim>::correct_velocities()
  {
    TimerOutput::Scope t(timer, "continuum: pressure");
    const Vector grad = nodal_gradient(pressure_correction);
    Vector corrected(layout_v->owned_vector());
    assign(corrected, u);
    {
      const auto g = owned_nodes.velocity(grad), u_n = owned_nodes.velocity(u);
      const auto cg = owned_nodes.scalar(correction_gas), cm = owned_nodes.scalar(correction_medium);
      const auto out = owned_nodes.writable_velocity(corrected);
      for (unsigned int k = 0; k < owned_nodes.size(); ++k)
        if (!owned_nodes.hanging(k))
          for (unsigned int a = 0; a < dim; ++a)
            {
              out(k, a)       = u_n(k, a) - cg[k] * g(k, a);
              out(k, dim + a) = u_n(k, dim + a) - cm[k] * g(k, a);
            }
    }
    corrected.compress(VectorOperation::insert);
    constraints_v.distribute(corrected);
    assign(u, corrected);
  }

  template class TwoFluidSolver<2>;
  template class TwoFluidSolver<3>;
} // namespace flotsam::continuum

// The granular energy step of the two-fluid time step (doc/theory/numerics.md
// step 6, doc/theory/model.md M7; doc/theory/kinetic_theory.md).

#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/fe_values.h>

#include <flotsam/closures/kinetic_theory.h>
#include <flotsam/continuum/two_fluid_solver.h>
#include <flotsam/core/bed_geometry.h>

#include "discrete_operators.h"

#include <algorithm>
#include <cmath>

namespace flotsam::continuum
{
  using namespace dealii;

  // (M7) in the form that continuity of the medium gives it,
  //   (3/2) rho_m eps_m (dTheta/dt + u_m . grad Theta)
  //     = div(kappa_m grad Theta) + 2 mu_m D:D + lambda_m (div u_m)^2
  //       - P_kin div u_m - gamma_m - 3 beta_gm Theta,
  // backward Euler, with the coefficients of the current outer iterate.
  // Every term is arranged so that the matrix is an M-matrix and the right
  // side non-negative, which keeps Theta >= 0 whatever the step:
  // - convection and conduction are upwinded by graph viscosity (their rows
  //   sum to zero, so constants are kept);
  // - the sinks are implicit and linear in the new Theta: gamma_m/Theta
  //   (proportional to sqrt(Theta)), 3 beta_gm, and P_kin/Theta div u_m
  //   where the medium expands (P_kin/Theta does not depend on Theta);
  // - the sources are the viscous production, which is >= 0 for every
  //   strain (D:D >= (div u)^2/dim), and -P_kin div u_m where it compresses;
  // - time derivative, sinks and sources are lumped to the nodes.
  // Free-slip and no-slip walls are adiabatic (zero flux); Johnson-Jackson
  // walls add their flux as a lumped boundary source and implicit sink.
  template <int dim>
  unsigned int
  TwoFluidSolver<dim>::solve_granular_temperature(const double dt)
  {
    Assert(granular_energy != nullptr,
           ExcMessage("Theta is a closure: there is no equation to solve"));
    TimerOutput::Scope t(timer, "continuum: granular temperature");
    const auto &m   = prm.medium;
    const double eta = 0.5 * (1. + m.restitution);

    matrix_t = 0.;
    Vector lumped_diagonal, lumped_rhs;
    for (Vector *v : {&lumped_diagonal, &lumped_rhs})
      *v = layout_s->owned_vector();
    internal::LocalSum diagonal_sum(*layout_s), rhs_sum(*layout_s);

    const QGauss<dim> quad(2);
    FEValues<dim>     fv_s(mapping, fe_scalar, quad,
                       update_values | update_gradients | update_JxW_values);
    const unsigned int n_s = fe_scalar.n_dofs_per_cell(), n_q = quad.size();
    FullMatrix<double>     cell_matrix(n_s, n_s);
    dealii::Vector<double> l_diag(n_s), l_rhs(n_s);
    std::vector<types::global_dof_index> dofs_s(n_s);
    std::vector<double> e_q(n_q), th_q(n_q), th_old_q(n_q), beta_q(n_q);
    const double *e_l = local_values(eps_m), *th_l = local_values(theta),
                 *th_old_l = local_values(theta_old), *beta_l = local_values(beta_gm),
                 *u_l = local_values(u);
    // Johnson-Jackson walls: slip heating is a source, the inelastic wall
    // collisions a sink proportional to Theta^{3/2}, taken implicitly.
    const bool johnson_jackson = prm.any_johnson_jackson();
    const QGauss<dim - 1> face_quad(2);
    FEFaceValues<dim>     ffv(mapping, fe_scalar, face_quad,
                          update_values | update_normal_vectors | update_JxW_values);
    std::vector<double>   e_face(face_quad.size()), th_face(face_quad.size());

    for (const auto &cell : dof_scalar.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fv_s.reinit(cell);
          cell->get_dof_indices(dofs_s);
          const auto &lid = cell_scalar_lids[cell->active_cell_index()];
          const internal::CellNodes<dim> nodes(lid, node_velocity_lids);
          const auto e_v      = nodes.scalar(e_l);
          const auto th_v     = nodes.scalar(th_l);
          const auto th_old_v = nodes.scalar(th_old_l);
          const auto beta_v   = nodes.scalar(beta_l);
          const auto u_node   = nodes.vector(u_l, dim);
          for (unsigned int q = 0; q < n_q; ++q)
            {
              e_q[q]      = internal::value_at(fv_s, e_v, q);
              th_q[q]     = internal::value_at(fv_s, th_v, q);
              th_old_q[q] = internal::value_at(fv_s, th_old_v, q);
              beta_q[q]   = internal::value_at(fv_s, beta_v, q);
            }
          cell_matrix = 0.;
          l_diag      = 0.;
          l_rhs       = 0.;
          for (unsigned int q = 0; q < n_q; ++q)
            {
              const double em    = std::clamp(e_q[q], 0., 1.);
              const double e_eff = std::max(em, prm.dilute_limit);
              const double th    = std::max(th_q[q], granular_energy->theta_floor);
              const double JxW   = fv_s.JxW(q);
              const Tensor<1, dim> u_q    = internal::value_at(fv_s, u_node, q);
              const Tensor<2, dim> grad_u = internal::gradient_at(fv_s, u_node, q);
              const double capacity = 1.5 * m.density * e_eff;

              double kappa = 0., source = 0., sink = 3. * std::max(beta_q[q], 0.);
              if (em >= internal::kinetic_theory_dilute_limit)
                {
                  const double g0 = closures::radial_distribution_function(em, m);
                  const auto   c  = closures::lun_transport_coefficients(
                    em, th, g0, std::max(beta_q[q], 0.) / e_eff, m);
                  double div = 0., DD = 0.;
                  for (unsigned int a = 0; a < dim; ++a)
                    {
                      div += grad_u[a][a];
                      for (unsigned int b = 0; b < dim; ++b)
                        {
                          const double d = 0.5 * (grad_u[a][b] + grad_u[b][a]);
                          DD += d * d;
                        }
                    }
                  // P_kin / Theta and gamma_m / Theta: linear in the new Theta.
                  const double p_per_theta = m.density * em * (1. + 4. * eta * em * g0);
                  const double gamma_per_theta =
                    closures::lun_collisional_dissipation(em, th, g0, m) / th;
                  kappa  = c.kappa;
                  source = std::max(2. * c.mu * DD + c.lambda * div * div, 0.) +
                           p_per_theta * th * std::max(-div, 0.);
                  sink += gamma_per_theta + p_per_theta * std::max(div, 0.);
                }

              for (unsigned int i = 0; i < n_s; ++i)
                {
                  const double phi = fv_s.shape_value(i, q);
                  l_diag[i] += (capacity / dt + sink) * phi * JxW;
                  l_rhs[i] += (capacity / dt * std::max(th_old_q[q], 0.) + source) * phi * JxW;
                  for (unsigned int j = 0; j < n_s; ++j)
                    cell_matrix(i, j) +=
                      (phi * capacity * (u_q * fv_s.shape_grad(j, q)) +
                       kappa * (fv_s.shape_grad(i, q) * fv_s.shape_grad(j, q))) *
                      JxW;
                }
            }
          if (johnson_jackson && cell->at_boundary())
            for (const unsigned int f : cell->face_indices())
              if (cell->face(f)->at_boundary() &&
                  prm.johnson_jackson_on(cell->face(f)->boundary_id()))
                {
                  ffv.reinit(cell, f);
                  ffv.get_function_values(eps_m, e_face);
                  ffv.get_function_values(theta, th_face);
                  for (unsigned int q = 0; q < face_quad.size(); ++q)
                    {
                      Tensor<1, dim> u_q;
                      for (unsigned int j = 0; j < n_s; ++j)
                        u_q += ffv.shape_value(j, q) * u_node[j];
                      const Tensor<1, dim> &n    = ffv.normal_vector(q);
                      const Tensor<1, dim>  slip = u_q - (u_q * n) * n;
                      const double em = std::clamp(e_face[q], 0., 1.);
                      const double th =
                        std::max(th_face[q], granular_energy->theta_floor);
                      const auto flux = closures::johnson_jackson_energy_flux(
                        em, th, closures::radial_distribution_function(em, m),
                        slip.norm(), prm.specularity, prm.wall_restitution, m);
                      for (unsigned int i = 0; i < n_s; ++i)
                        {
                          const double phi = ffv.shape_value(i, q) * ffv.JxW(q);
                          l_rhs[i] += flux.production * phi;
                          l_diag[i] += flux.dissipation / th * phi;
                        }
                    }
                }
          internal::add_graph_viscosity(cell_matrix);
          if (!scatter_t.add(cell->active_cell_index(), cell_matrix, matrix_t))
            constraints_s.distribute_local_to_global(cell_matrix, dofs_s, matrix_t);
          for (unsigned int i = 0; i < n_s; ++i)
            {
              diagonal_sum[lid[i]] += l_diag[i];
              rhs_sum[lid[i]] += l_rhs[i];
            }
        }
    matrix_t.compress(VectorOperation::add);
    diagonal_sum.add_to(lumped_diagonal, constraints_s);
    rhs_sum.add_to(lumped_rhs, constraints_s);

    // The lumped terms go in after the hanging-node condensation, as in
    // the eps_m transport, so that the M-matrix property survives it.
    Vector rhs(layout_s->owned_vector());
    {
      const auto diagonal = owned_nodes.scalar(lumped_diagonal),
                 lumped   = owned_nodes.scalar(lumped_rhs);
      double *r = owned_nodes.writable_scalar(rhs);
      for (unsigned int k = 0; k < owned_nodes.size(); ++k)
        {
          diagonal_t[k] += diagonal[k];
          if (!owned_nodes.hanging(k))
            r[k] = lumped[k];
        }
    }
    rhs.compress(VectorOperation::insert);

    linear_algebra::IncompleteLU ilu;
    ilu.initialize(matrix_t);
    Vector solution(layout_s->owned_vector());
    assign(solution, theta);
    const unsigned int its =
      internal::solve_gmres(matrix_t, solution, rhs, ilu, prm.linear_tolerance);
    {
      double *t = owned_nodes.writable_scalar(solution);
      for (unsigned int k = 0; k < owned_nodes.size(); ++k)
        t[k] = std::max(t[k], granular_energy->theta_floor);
    }
    solution.compress(VectorOperation::insert);
    constraints_s.distribute(solution);
    assign(theta, solution);
    update_kinetic_pressure();
    return its;
  }

  template <int dim>
  void
  TwoFluidSolver<dim>::update_kinetic_pressure()
  {
    Vector owned(layout_s->owned_vector());
    {
      const auto e = owned_nodes.scalar(eps_m), th = owned_nodes.scalar(theta);
      double    *out = owned_nodes.writable_scalar(owned);
      for (unsigned int k = 0; k < owned_nodes.size(); ++k)
        {
          const double em = std::clamp(e[k], 0., 1.);
          out[k]          = em < internal::kinetic_theory_dilute_limit ?
                              0. :
                              closures::lun_granular_pressure(
                                em, th[k], closures::radial_distribution_function(em, prm.medium),
                                prm.medium);
        }
    }
    owned.compress(VectorOperation::insert);
    constraints_s.distribute(owned);
    assign(p_kinetic, owned);
  }

  template class TwoFluidSolver<2>;
  template class TwoFluidSolver<3>;
} // namespace flotsam::continuum

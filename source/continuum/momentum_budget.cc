// The vertical momentum budget of the continua over the last accepted step
// (doc/theory/momentum_budget.md).

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/fe_values.h>

#include <flotsam/closures/kinetic_theory.h>
#include <flotsam/continuum/two_fluid_solver.h>

#include "discrete_operators.h"

namespace flotsam::continuum
{
  using namespace dealii;

  using internal::gradient_at;
  using internal::value_at;

  // Every term is evaluated as the discrete momentum equations of the step
  // hold it: inertia, convection, drag and wall shear with the coefficients
  // of t^n (the matrix is assembled once per step), the pressure, solid
  // pressure and gravity with the final iterate, the velocities at t^{n+1}.
  // The terms are computed here from the fields, not read from the
  // assembled system, except the forces of the constrained rows, which only
  // the residual of the rows as assembled can give.
  template <int dim>
  MomentumBudget
  TwoFluidSolver<dim>::evaluate_momentum_budget(const double dt) const
  {
    TimerOutput::Scope t(timer, "continuum: momentum budget");
    MomentumBudget     b;
    constexpr unsigned int n_nodes = 1u << dim;
    const unsigned int     y       = dim - 1;
    const QGauss<dim>      quad(2);
    FEValues<dim>          fv_s(mapping, fe_scalar, quad,
                       update_values | update_gradients | update_JxW_values);
    const unsigned int     n_q = quad.size();
    const double *e_l = local_values(eps_m), *e_old_l = local_values(eps_m_old),
                 *ep_l = local_values(sources.eps_p), *p_l = local_values(p),
                 *pm_l = local_values(solid_pressure), *u_l = local_values(u),
                 *u_old_l = local_values(u_old);

    for (const auto &cell : dof_scalar.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fv_s.reinit(cell);
          const internal::CellNodes<dim> nodes(cell_scalar_lids[cell->active_cell_index()],
                                               node_velocity_lids);
          const auto e_v      = nodes.scalar(e_l);
          const auto e_old_v  = nodes.scalar(e_old_l);
          const auto ep_v     = nodes.scalar(ep_l);
          const auto p_v      = nodes.scalar(p_l);
          const auto pm_v     = nodes.scalar(pm_l);
          const auto ug_v     = nodes.vector(u_l, 0);
          const auto um_v     = nodes.vector(u_l, dim);
          const auto ug_old_v = nodes.vector(u_old_l, 0);
          const auto um_old_v = nodes.vector(u_old_l, dim);
          for (unsigned int q = 0; q < n_q; ++q)
            {
              const double JxW = fv_s.JxW(q);
              const double ep  = value_at(fv_s, ep_v, q);
              const auto   f   = phase_fractions(value_at(fv_s, e_v, q), ep);
              const auto   f_old = phase_fractions(value_at(fv_s, e_old_v, q), ep);
              const double gp  = gradient_at(fv_s, p_v, q)[y];
              b.weight[0] += f.gas * prm.gas.density * gravity[y] * JxW;
              b.weight[1] += f.medium_momentum * prm.medium.density * gravity[y] * JxW;
              b.medium_weight += f.medium * prm.medium.density * gravity[y] * JxW;
              b.pressure[0] -= f.gas * gp * JxW;
              b.pressure[1] -= f.medium_momentum * gp * JxW;
              b.solid_pressure -= gradient_at(fv_s, pm_v, q)[y] * JxW;
              b.boundary_pressure -= gp * JxW;
              b.particle_pressure_share -= f.particles * gp * JxW;
              b.fraction_defect -=
                (1. - f.gas - f.medium_momentum - f.particles) * gp * JxW;
              // The matrix convects u^{n+1} with u^n (Picard, graph
              // viscosity, whose row and column sums vanish).
              const Tensor<2, dim> gug = gradient_at(fv_s, ug_v, q);
              const Tensor<2, dim> gum = gradient_at(fv_s, um_v, q);
              b.convection[0] -= f_old.gas * prm.gas.density *
                                 (value_at(fv_s, ug_old_v, q) * gug[y]) * JxW;
              b.convection[1] -= f_old.medium_momentum * prm.medium.density *
                                 (value_at(fv_s, um_old_v, q) * gum[y]) * JxW;
              // With the continuity defect subtracted, the medium's
              // convection becomes the change of mass times u
              // (add_medium_continuity_defect).
              if (prm.medium_continuity_defect && !manufactured)
                b.convection[1] -=
                  prm.medium.density *
                    (value_at(fv_s, um_v, q)[y] * (f.medium_momentum - f_old.medium_momentum) / dt -
                     f_old.medium_momentum * (value_at(fv_s, um_old_v, q) * gum[y])) *
                    JxW;
            }
        }

    // Lumped terms, node by node (hanging nodes carry none of their own).
    {
      const auto volumes = owned_nodes.scalar(lumped_volume), ig = owned_nodes.scalar(inertia_gas),
                 im = owned_nodes.scalar(inertia_medium), beta = owned_nodes.scalar(beta_gm),
                 kg = owned_nodes.scalar(sources.drag_coefficient_gas),
                 km = owned_nodes.scalar(sources.drag_coefficient_medium);
      const auto u_n = owned_nodes.velocity(u), u_previous = owned_nodes.velocity(u_old),
                 force = owned_nodes.velocity(particle_drag_force);
      for (unsigned int k = 0; k < owned_nodes.size(); ++k)
        if (!owned_nodes.hanging(k))
          {
            const double V   = volumes[k];
            const double ug  = u_n(k, y), um = u_n(k, dim + y);
            const double ug0 = u_previous(k, y), um0 = u_previous(k, dim + y);
            b.momentum_change[0] -= ig[k] * V * (ug - ug0);
            b.momentum_change[1] -= im[k] * V * (um - um0);
            b.interphase_drag[0] += beta[k] * V * (um - ug);
            b.interphase_drag[1] += beta[k] * V * (ug - um);
            b.particle_drag[0] += V * (force(k, y) + kg[k] * (ug0 - ug));
            b.particle_drag[1] += V * (force(k, dim + y) + km[k] * (um0 - um));
          }
    }

    // Johnson-Jackson shear, lumped onto the wall nodes with c_w of t^n
    // (add_johnson_jackson_friction). On the distributor it acts along the
    // plate only, so it has no share in this vertical budget.
    if (prm.wall_model == MediumWallModel::johnson_jackson)
      {
        const QGauss<dim - 1> face_quad(2);
        FEFaceValues<dim>     ffv(mapping, fe_scalar, face_quad,
                              update_values | update_JxW_values);
        std::vector<double>   e_q(face_quad.size()), th_q(face_quad.size());
        for (const auto &cell : dof_scalar.active_cell_iterators())
          if (cell->is_locally_owned() && cell->at_boundary())
            for (const unsigned int f : cell->face_indices())
              if (cell->face(f)->at_boundary() &&
                  cell->face(f)->boundary_id() == boundary_id::wall)
                {
                  ffv.reinit(cell, f);
                  ffv.get_function_values(eps_m_old, e_q);
                  ffv.get_function_values(theta_old, th_q);
                  const auto &lid = cell_scalar_lids[cell->active_cell_index()];
                  for (unsigned int q = 0; q < face_quad.size(); ++q)
                    {
                      const double em  = std::clamp(e_q[q], 0., 1.);
                      const double c_w = closures::johnson_jackson_slip_coefficient(
                        em, th_q[q],
                        closures::radial_distribution_function(em, prm.medium),
                        prm.specularity, prm.medium);
                      for (unsigned int v = 0; v < n_nodes; ++v)
                        b.wall_shear -= c_w * ffv.shape_value(v, q) * ffv.JxW(q) *
                                        u_l[node_velocity_lids[lid[v]][dim + y]];
                    }
                }
      }

    // The constrained rows: residual = the force the boundary applies.
    const unsigned int     n_v = fe_velocity.n_dofs_per_cell();
    dealii::Vector<double> pressure_gravity(n_v);
    std::vector<double>    u_local(n_v);
    for (const auto &kept : constrained_rows)
      {
        fv_s.reinit(kept.cell);
        const auto &lid = cell_scalar_lids[kept.cell->active_cell_index()];
        pressure_gravity = 0.;
        add_pressure_and_gravity(fv_s, lid, pressure_gravity);
        for (unsigned int j = 0; j < n_v; ++j)
          {
            const auto [c, v] = fe_velocity.system_to_component_index(j);
            u_local[j]        = u_l[node_velocity_lids[lid[v]][c]];
          }
        for (unsigned int r = 0; r < kept.rows.size(); ++r)
          {
            const unsigned int i = kept.rows[r];
            const unsigned int c = fe_velocity.system_to_component_index(i).first;
            if (c % dim != y)
              continue;
            double residual = -kept.rhs[r] - pressure_gravity(i);
            for (unsigned int j = 0; j < n_v; ++j)
              residual += kept.matrix[r * n_v + j] * u_local[j];
            (kept.at_inlet[r] ? b.inlet_force : b.wall_force)[c < dim ? 0 : 1] +=
              residual;
          }
      }

    std::vector<double *> all = {&b.solid_pressure, &b.wall_shear,
                                 &b.boundary_pressure, &b.particle_pressure_share,
                                 &b.fraction_defect, &b.medium_weight};
    for (auto *a : {&b.weight, &b.pressure, &b.interphase_drag, &b.particle_drag,
                    &b.inlet_force, &b.wall_force, &b.momentum_change, &b.convection})
      for (double &x : *a)
        all.push_back(&x);
    std::vector<double> values(all.size());
    for (unsigned int k = 0; k < all.size(); ++k)
      values[k] = *all[k];
    Utilities::MPI::sum(ArrayView<const double>(values), comm, ArrayView<double>(values));
    for (unsigned int k = 0; k < all.size(); ++k)
      *all[k] = values[k];
    return b;
  }

  template class TwoFluidSolver<2>;
  template class TwoFluidSolver<3>;
} // namespace flotsam::continuum

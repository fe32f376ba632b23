// The momentum step of one outer iteration of the two-fluid time step
// (doc/theory/numerics.md step 3; doc/theory/two_fluid.md).

#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/fe_values.h>

#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/trilinos_precondition.h>

#include <Epetra_CrsMatrix.h>

#include <flotsam/closures/drag.h>
#include <flotsam/closures/kinetic_theory.h>
#include <flotsam/continuum/manufactured_solution.h>
#include <flotsam/continuum/two_fluid_solver.h>

#include "discrete_operators.h"
#include "momentum_terms.h"

#include <algorithm>
#include <cmath>

namespace flotsam::continuum
{
  using namespace dealii;

  using internal::add_graph_viscosity;
  using internal::gradient_at;
  using internal::LocalSum;
  using internal::solve_gmres;
  using internal::value_at;

  template <int dim>
  const double *
  TwoFluidSolver<dim>::manufactured_source(
    const typename DoFHandler<dim>::active_cell_iterator &cell,
    const unsigned int                                    q)
  {
    const unsigned int n   = n_velocity_components + 1;
    const unsigned int n_q = 1u << dim; // QGauss<dim>(2), as in the assembly
    if (manufactured_sources.empty())
      {
        const QGauss<dim> quad(2);
        manufactured_sources.resize(tria.n_active_cells() * quad.size() * n);
        FEValues<dim> fv(mapping, fe_scalar, quad, update_quadrature_points);
        dealii::Vector<double> f(n_velocity_components);
        for (const auto &c : dof_scalar.active_cell_iterators())
          if (c->is_locally_owned())
            {
              fv.reinit(c);
              for (unsigned int k = 0; k < quad.size(); ++k)
                {
                  double *entry =
                    &manufactured_sources[(c->active_cell_index() * quad.size() + k) * n];
                  manufactured->momentum_source->vector_value(fv.quadrature_point(k), f);
                  std::copy(f.begin(), f.end(), entry);
                  entry[n_velocity_components] =
                    manufactured->volume_source->value(fv.quadrature_point(k));
                }
            }
      }
    return &manufactured_sources[(cell->active_cell_index() * n_q + q) * n];
  }

  template <int dim>
  void
  TwoFluidSolver<dim>::update_nodal_closures()
  {
    TimerOutput::Scope t(timer, "continuum: closures");
    Vector owned(layout_s->owned_vector());
    const double eps_g_star = prm.packed_void_fraction();
    {
      const auto pk = owned_nodes.scalar(p_kinetic), e = owned_nodes.scalar(eps_m),
                 ep = owned_nodes.scalar(sources.eps_p);
      double *out = owned_nodes.writable_scalar(owned);
      for (unsigned int k = 0; k < owned_nodes.size(); ++k)
        out[k] = pk[k] + closures::frictional_pressure(1. - e[k] - ep[k], eps_g_star);
    }
    owned.compress(VectorOperation::insert);
    constraints_s.distribute(owned);
    assign(solid_pressure, owned);
  }

  template <int dim>
  typename TwoFluidSolver<dim>::LumpedClosureValues
  TwoFluidSolver<dim>::assemble_momentum_matrix(const double dt)
  {
    TimerOutput::Scope t(timer, "continuum: momentum matrix");
    build_velocity_constraints();
    matrix_v = 0.;
    constrained_rows.clear();
    Vector rhs(layout_v->owned_vector());
    // Lumped integrals of the nodes, assembled over ghost boundaries.
    Vector vol, a_g, a_m, drag, th, pk;
    for (Vector *v : {&vol, &a_g, &a_m, &drag, &th, &pk})
      *v = layout_s->owned_vector();
    LocalSum sum_vol(*layout_s), sum_ag(*layout_s), sum_am(*layout_s),
      sum_drag(*layout_s), sum_th(*layout_s), sum_pk(*layout_s);

    const QGauss<dim> quad(2);
    FEValues<dim>     fv_s(mapping, fe_scalar, quad,
                       update_values | update_gradients | update_JxW_values);
    const unsigned int n_s = fe_scalar.n_dofs_per_cell();
    const unsigned int n_v = fe_velocity.n_dofs_per_cell();
    const unsigned int n_q = quad.size();

    FullMatrix<double> cell_matrix(n_v, n_v), conv_g(n_s, n_s), conv_m(n_s, n_s);
    dealii::Vector<double> cell_rhs(n_v), l_vol(n_s), l_ag(n_s), l_am(n_s),
      l_drag(n_s), l_th(n_s), l_pk(n_s);
    std::vector<types::global_dof_index> dofs_s(n_s), dofs_v(n_v);
    internal::MomentumCellFields<dim>    fields(n_q);
    const double *e_l = local_values(eps_m), *ep_l = local_values(sources.eps_p),
                 *th_l = local_values(theta), *u_l = local_values(u),
                 *u_old_l = local_values(u_old),
                 *f_l = local_values(particle_drag_force),
                 *kg_l = local_values(sources.drag_coefficient_gas),
                 *km_l = local_values(sources.drag_coefficient_medium);
    // Local velocity dof of (component, vertex), and the reverse.
    std::vector<unsigned int> comp(n_v), vertex(n_v);
    std::vector<std::array<unsigned int, 2 * dim>> local_dof(n_s);
    for (unsigned int i = 0; i < n_v; ++i)
      {
        comp[i]   = fe_velocity.system_to_component_index(i).first;
        vertex[i] = fe_velocity.system_to_component_index(i).second;
        local_dof[vertex[i]][comp[i]] = i;
      }

    const auto  &m         = prm.medium;
    const bool johnson_jackson = prm.any_johnson_jackson();
    const QGauss<dim - 1> face_quad(2);
    FEFaceValues<dim>     wall_face_values(mapping, fe_scalar, face_quad,
                                       update_values | update_JxW_values);

    for (const auto &cell : dof_scalar.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const typename DoFHandler<dim>::active_cell_iterator vcell(
            &tria, cell->level(), cell->index(), &dof_velocity);
          fv_s.reinit(cell);
          cell->get_dof_indices(dofs_s);
          vcell->get_dof_indices(dofs_v);
          const auto &lid = cell_scalar_lids[cell->active_cell_index()];
          fields.gather(internal::CellNodes<dim>(lid, node_velocity_lids), e_l, ep_l, th_l, u_l);
          fields.evaluate(fv_s);

          cell_matrix = 0.;
          conv_g      = 0.;
          conv_m      = 0.;
          cell_rhs    = 0.;
          for (auto *l : {&l_vol, &l_ag, &l_am, &l_drag, &l_th, &l_pk})
            *l = 0.;

          for (unsigned int q = 0; q < n_q; ++q)
            {
              const double JxW   = fv_s.JxW(q);
              // (eps_p >= 0 at the quadrature points: the deposit weights
              // and Q1's shape values there are positive.)
              const PhaseFractions f     = phase_fractions(fields.eps_m[q], fields.eps_p[q]);
              const double         em    = f.medium;
              const double         e_eff = f.medium_momentum;
              const double         eg    = f.gas;
              const double beta  = closures::gidaspow_beta(
                eg, e_eff, (fields.u_g[q] - fields.u_m[q]).norm(), m.diameter, prm.gas,
                prm.drag_switch);
              const internal::MediumStress medium = internal::medium_stress<dim>(
                prm, em, e_eff, f.particles, fields.theta[q], beta, fields.grad_u_m[q]);
              const double mu_g     = eg * prm.gas.viscosity;
              const double lambda_g = -2. / 3. * mu_g;

              // Lumped nodal integrals: volume, inertia, drag, Theta, P_kin.
              for (unsigned int v = 0; v < n_s; ++v)
                {
                  const double phi = fv_s.shape_value(v, q);
                  l_vol[v] += phi * JxW;
                  l_ag[v] += eg * prm.gas.density * phi * JxW / dt;
                  l_am[v] += e_eff * m.density * phi * JxW / dt;
                  l_drag[v] += beta * phi * JxW;
                  l_th[v] += medium.theta * phi * JxW;
                  l_pk[v] += medium.p_kin * phi * JxW;
                }
              internal::add_convection(conv_g, fv_s, q, eg, prm.gas.density,
                                       fields.u_g[q], JxW);
              internal::add_convection(conv_m, fv_s, q, e_eff, m.density,
                                       fields.u_m[q], JxW);
              internal::add_viscous_stress(cell_matrix, fv_s, q, comp, vertex, mu_g,
                                           lambda_g, medium.mu, medium.lambda, JxW);
            }

          add_graph_viscosity(conv_g);
          add_graph_viscosity(conv_m);
          for (unsigned int i = 0; i < n_v; ++i)
            {
              const bool         is_gas = comp[i] < dim;
              const unsigned int v      = vertex[i];
              for (unsigned int w = 0; w < n_s; ++w)
                cell_matrix(i, local_dof[w][comp[i]]) +=
                  is_gas ? conv_g(v, w) : conv_m(v, w);
              const unsigned int k_v = node_velocity_lids[lid[v]][comp[i]];
              internal::add_lumped_node_terms(cell_matrix, cell_rhs, i,
                                              local_dof[v][(comp[i] + dim) % (2 * dim)],
                                              is_gas, {l_vol[v], l_ag[v], l_am[v], l_drag[v]},
                                              is_gas ? kg_l[lid[v]] : km_l[lid[v]],
                                              u_old_l[k_v], f_l[k_v]);
            }
          if (johnson_jackson && cell->at_boundary())
            add_johnson_jackson_friction(cell, local_dof, wall_face_values, cell_matrix);
          if (cell->at_boundary())
            keep_constrained_rows(cell, dofs_v, cell_matrix, cell_rhs);
          if (!scatter_v.add(cell->active_cell_index(), cell_matrix, cell_rhs,
                             matrix_v, rhs))
            constraints_v.distribute_local_to_global(cell_matrix, cell_rhs, dofs_v,
                                                     matrix_v, rhs);
          for (unsigned int v = 0; v < n_s; ++v)
            {
              sum_vol[lid[v]] += l_vol[v];
              sum_ag[lid[v]] += l_ag[v];
              sum_am[lid[v]] += l_am[v];
              sum_drag[lid[v]] += l_drag[v];
              sum_th[lid[v]] += l_th[v];
              sum_pk[lid[v]] += l_pk[v];
            }
        }
    matrix_v.compress(VectorOperation::add);
    rhs.compress(VectorOperation::add);
    sum_vol.add_to(vol, constraints_s);
    sum_ag.add_to(a_g, constraints_s);
    sum_am.add_to(a_m, constraints_s);
    sum_drag.add_to(drag, constraints_s);
    sum_th.add_to(th, constraints_s);
    sum_pk.add_to(pk, constraints_s);

    // Nodal values per unit volume (hanging nodes interpolated).
    Vector n_ag(layout_s->owned_vector()), n_am(layout_s->owned_vector()),
      n_beta(layout_s->owned_vector()), n_th(layout_s->owned_vector()),
      n_pk(layout_s->owned_vector()), n_vol(layout_s->owned_vector());
    {
      const auto vol_k = owned_nodes.scalar(vol), ag_k = owned_nodes.scalar(a_g),
                 am_k = owned_nodes.scalar(a_m), drag_k = owned_nodes.scalar(drag),
                 th_k = owned_nodes.scalar(th), pk_k = owned_nodes.scalar(pk);
      double *out_vol = owned_nodes.writable_scalar(n_vol),
             *out_ag = owned_nodes.writable_scalar(n_ag),
             *out_am = owned_nodes.writable_scalar(n_am),
             *out_beta = owned_nodes.writable_scalar(n_beta),
             *out_th = owned_nodes.writable_scalar(n_th),
             *out_pk = owned_nodes.writable_scalar(n_pk);
      for (unsigned int k = 0; k < owned_nodes.size(); ++k)
        if (!owned_nodes.hanging(k))
          {
            const double V = vol_k[k];
            out_vol[k]     = V;
            out_ag[k]      = ag_k[k] / V;
            out_am[k]      = am_k[k] / V;
            out_beta[k]    = drag_k[k] / V;
            out_th[k]      = th_k[k] / V;
            out_pk[k]      = pk_k[k] / V;
          }
    }
    for (Vector *v : {&n_ag, &n_am, &n_beta, &n_th, &n_pk, &n_vol})
      {
        v->compress(VectorOperation::insert);
        constraints_s.distribute(*v);
      }
    assign(lumped_volume, n_vol);
    assign(inertia_gas, n_ag);
    assign(inertia_medium, n_am);
    assign(beta_gm, n_beta);

    assign(momentum_rhs_fixed, rhs);
    momentum_preconditioner.initialize(matrix_v);
    momentum_diagonal.resize(diagonal_v.size());
    for (unsigned int r = 0; r < diagonal_v.size(); ++r)
      momentum_diagonal[r] = diagonal_v[r];
    return {std::move(n_th), std::move(n_pk)};
  }

  template <int dim>
  void
  TwoFluidSolver<dim>::take_closure_granular_temperature(const LumpedClosureValues &kinetic)
  {
    Assert(granular_energy == nullptr,
           ExcMessage("with the granular energy equation Theta is a state, not a closure"));
    assign(theta, kinetic.theta);
    assign(p_kinetic, kinetic.p_kinetic);
  }

  // Johnson & Jackson (1987) wall shear: the traction -c_w u_slip on the
  // medium at the faces with that condition (side walls, distributor),
  // lumped onto their nodes (implicit, with c_w of eps_m and Theta at t^n).
  // It is added to every medium component: the normal one is constrained to
  // zero, so only the slip feels it.
  template <int dim>
  void
  TwoFluidSolver<dim>::add_johnson_jackson_friction(
    const typename DoFHandler<dim>::active_cell_iterator &cell,
    const std::vector<std::array<unsigned int, 2 * dim>> &local_dof,
    FEFaceValues<dim>                                    &ffv,
    FullMatrix<double>                                   &cell_matrix) const
  {
    const auto         &face_quad = ffv.get_quadrature();
    std::vector<double> e_q(face_quad.size()), th_q(face_quad.size());
    for (const unsigned int f : cell->face_indices())
      if (cell->face(f)->at_boundary() &&
          prm.johnson_jackson_on(cell->face(f)->boundary_id()))
        {
          ffv.reinit(cell, f);
          ffv.get_function_values(eps_m, e_q);
          ffv.get_function_values(theta, th_q);
          for (unsigned int q = 0; q < face_quad.size(); ++q)
            {
              const double em = std::clamp(e_q[q], 0., 1.);
              const double c_w = closures::johnson_jackson_slip_coefficient(
                em, th_q[q], closures::radial_distribution_function(em, prm.medium),
                prm.specularity, prm.medium);
              for (unsigned int v = 0; v < fe_scalar.n_dofs_per_cell(); ++v)
                for (unsigned int a = 0; a < dim; ++a)
                  {
                    const unsigned int i = local_dof[v][dim + a];
                    cell_matrix(i, i) += c_w * ffv.shape_value(v, q) * ffv.JxW(q);
                  }
            }
        }
  }

  template <int dim>
  void
  TwoFluidSolver<dim>::keep_constrained_rows(
    const typename DoFHandler<dim>::active_cell_iterator &cell,
    const std::vector<types::global_dof_index>           &dofs_v,
    const FullMatrix<double>                             &cell_matrix,
    const dealii::Vector<double>                         &cell_rhs)
  {
    ConstrainedRows kept;
    kept.cell              = cell;
    const double tol       = 1e-9 * geometry.height;
    for (unsigned int i = 0; i < dofs_v.size(); ++i)
      if (constraints_v.is_constrained(dofs_v[i]) &&
          !constraints_vh.is_constrained(dofs_v[i]))
        {
          const unsigned int v = fe_velocity.system_to_component_index(i).second;
          kept.rows.push_back(i);
          kept.at_inlet.push_back(std::abs(cell->vertex(v)[dim - 1]) < tol);
          for (unsigned int j = 0; j < dofs_v.size(); ++j)
            kept.matrix.push_back(cell_matrix(i, j));
          kept.rhs.push_back(cell_rhs(i));
        }
    if (!kept.rows.empty())
      constrained_rows.push_back(std::move(kept));
  }

  template <int dim>
  void
  TwoFluidSolver<dim>::add_pressure_and_gravity(
    const FEValues<dim>                         &fv_s,
    const std::array<unsigned int, (1u << dim)> &lid,
    dealii::Vector<double>                      &cell_rhs) const
  {
    const unsigned int             n_q = fv_s.n_quadrature_points;
    const internal::CellNodes<dim> nodes(lid, node_velocity_lids);
    const auto e_v  = nodes.scalar(local_values(eps_m));
    const auto ep_v = nodes.scalar(local_values(sources.eps_p));
    const auto p_v  = nodes.scalar(local_values(p));
    const auto pm_v = nodes.scalar(local_values(solid_pressure));
    for (unsigned int q = 0; q < n_q; ++q)
      {
        const PhaseFractions f  = phase_fractions(value_at(fv_s, e_v, q),
                                                  value_at(fv_s, ep_v, q));
        const Tensor<1, dim> gp  = gradient_at(fv_s, p_v, q);
        const Tensor<1, dim> gpm = gradient_at(fv_s, pm_v, q);
        for (unsigned int i = 0; i < cell_rhs.size(); ++i)
          {
            const auto [c, v] = fe_velocity.system_to_component_index(i);
            const unsigned int a   = c % dim;
            const double       phi = fv_s.shape_value(v, q) * fv_s.JxW(q);
            cell_rhs(i) += phi * (c < dim ? f.gas * (prm.gas.density * gravity[a] - gp[a]) :
                                            f.medium_momentum *
                                                (prm.medium.density * gravity[a] - gp[a]) -
                                              gpm[a]);
          }
      }
  }

  // The medium momentum is solved in non-conservative form, eps rho Du/Dt,
  // with the inertia and convection of t^n. Summed over the nodes, its
  // convection is -sum_v u_v int phi_v div(eps rho u), the continuity of
  // the interpolated flux, while the medium mass actually moves by the
  // bounded transport (upwinded, with the implicit compaction). The
  // difference is a net force on the medium: 7 % of the bed weight on
  // 20 mm cells, and with it a pressure drop 8 % above the bed weight
  // (doc/theory/momentum_budget.md). Subtracting u times the continuity
  // defect (as OpenFOAM's multiphase solvers do, Rusche 2002) makes the
  // inertia and convection add up to the change of the medium momentum
  // carried by the transport's eps_m. For node v the defect is
  //   delta_v = rho/dt int phi_v (eps^k - eps^n) - int eps^n rho u^n . grad phi_v,
  // with eps^k of the current iterate, so that at convergence it holds with
  // eps^{n+1}. Where delta_v > 0 (medium arriving) the term delta_v u_v is
  // implicit, on the diagonal of the momentum matrix (the preconditioner of
  // the step's first iteration serves); where it is negative it is lagged
  // on the right side, which is stable since then |delta_v| is below the
  // node's inertia. (Lagged everywhere, a node filling from the dilute
  // limit diverged: its delta is many times its inertia.)
  template <int dim>
  void
  TwoFluidSolver<dim>::add_medium_continuity_defect(const double dt,
                                                    LocalSum    &rhs_sum)
  {
    constexpr unsigned int n_nodes = 1u << dim;
    Vector defect;
    defect = layout_s->owned_vector();
    LocalSum defect_sum(*layout_s);
    const QGauss<dim> quad(2);
    FEValues<dim>     fv_s(mapping, fe_scalar, quad,
                       update_values | update_gradients | update_JxW_values);
    const double *e_l = local_values(eps_m), *e_old_l = local_values(eps_m_old),
                 *ep_l = local_values(sources.eps_p), *u_l = local_values(u),
                 *u_old_l = local_values(u_old);
    const double rho = prm.medium.density;
    for (const auto &cell : dof_scalar.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fv_s.reinit(cell);
          const auto &lid = cell_scalar_lids[cell->active_cell_index()];
          const internal::CellNodes<dim> nodes(lid, node_velocity_lids);
          const auto e_v      = nodes.scalar(e_l);
          const auto e_old_v  = nodes.scalar(e_old_l);
          const auto ep_v     = nodes.scalar(ep_l);
          const auto um_old_v = nodes.vector(u_old_l, dim);
          for (unsigned int q = 0; q < quad.size(); ++q)
            {
              const double ep = value_at(fv_s, ep_v, q);
              const double e_new =
                phase_fractions(value_at(fv_s, e_v, q), ep).medium_momentum;
              const double e_old =
                phase_fractions(value_at(fv_s, e_old_v, q), ep).medium_momentum;
              const Tensor<1, dim> mass_flux = e_old * rho * value_at(fv_s, um_old_v, q);
              for (unsigned int v = 0; v < n_nodes; ++v)
                defect_sum[lid[v]] +=
                  (rho / dt * (e_new - e_old) * fv_s.shape_value(v, q) -
                   mass_flux * fv_s.shape_grad(v, q)) *
                  fv_s.JxW(q);
            }
        }
    defect_sum.add_to(defect, constraints_s);

    // From the diagonal the assembly left (each outer iteration anew).
    for (unsigned int r = 0; r < diagonal_v.size(); ++r)
      diagonal_v[r] = momentum_diagonal[r];
    const auto delta_k = owned_nodes.scalar(defect);
    for (unsigned int k = 0; k < owned_nodes.size(); ++k)
      if (!owned_nodes.hanging(k))
        {
          const double delta = delta_k[k];
          const auto  &lids  = node_velocity_lids[owned_nodes.ghosted(k)];
          for (unsigned int a = 0; a < dim; ++a)
            {
              if (constraints_v.is_constrained(owned_nodes.velocity_dof(k, dim + a)))
                continue;
              if (delta > 0.)
                diagonal_v[owned_nodes.owned_velocity_position(k, dim + a)] += delta;
              else
                rhs_sum[lids[dim + a]] -= delta * u_l[lids[dim + a]];
            }
        }
  }

  // Right side of the momentum predictor: the fixed part plus the pressure,
  // solid-pressure and gravity forces of the current iterate.
  template <int dim>
  unsigned int
  TwoFluidSolver<dim>::solve_momentum_predictor(const double dt)
  {
    TimerOutput::Scope t(timer, "continuum: momentum");
    Vector rhs(momentum_rhs_fixed);
    LocalSum rhs_sum(*layout_v);
    const QGauss<dim> quad(2);
    FEValues<dim>     fv_s(mapping, fe_scalar, quad,
                       update_values | update_gradients | update_JxW_values);
    const unsigned int n_v = fe_velocity.n_dofs_per_cell();
    const unsigned int n_q = quad.size();
    dealii::Vector<double> cell_rhs(n_v);
    for (const auto &cell : dof_scalar.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fv_s.reinit(cell);
          const auto &lid = cell_scalar_lids[cell->active_cell_index()];
          cell_rhs = 0.;
          add_pressure_and_gravity(fv_s, lid, cell_rhs);
          if (manufactured)
            for (unsigned int q = 0; q < n_q; ++q)
              for (unsigned int i = 0; i < n_v; ++i)
                {
                  const unsigned int c = fe_velocity.system_to_component_index(i).first;
                  const unsigned int v = fe_velocity.system_to_component_index(i).second;
                  cell_rhs(i) += fv_s.shape_value(v, q) * fv_s.JxW(q) *
                                 manufactured_source(cell, q)[c];
                }
          for (unsigned int i = 0; i < n_v; ++i)
            {
              const auto [c, v] = fe_velocity.system_to_component_index(i);
              rhs_sum[node_velocity_lids[lid[v]][c]] += cell_rhs(i);
            }
        }
    // A manufactured solution holds eps_m instead of transporting it: there
    // is no transport for the momentum to agree with.
    if (prm.medium_continuity_defect && !manufactured)
      add_medium_continuity_defect(dt, rhs_sum);
    rhs_sum.add_to(rhs, constraints_v);

    Vector solution(layout_v->owned_vector());
    assign(solution, u);
    const unsigned int its = solve_gmres(matrix_v, solution, rhs,
                                         momentum_preconditioner,
                                         prm.linear_tolerance);
    constraints_v.distribute(solution);
    assign(u, solution);
    return its;
  }

  template class TwoFluidSolver<2>;
  template class TwoFluidSolver<3>;
} // namespace flotsam::continuum

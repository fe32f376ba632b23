// The two-fluid state across mesh adaptation and checkpoints: the
// refinement indicators, the transfer and the resume (doc/theory/adaptivity.md).

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/distributed/grid_refinement.h>
#include <deal.II/distributed/solution_transfer.h>

#include <deal.II/fe/fe_values.h>

#include <deal.II/lac/vector.h>

#include <deal.II/numerics/error_estimator.h>

#include <flotsam/closures/kinetic_theory.h>
#include <flotsam/continuum/manufactured_solution.h>
#include <flotsam/continuum/two_fluid_solver.h>
#include <flotsam/core/input_error.h>
#include <flotsam/io/cell_records.h>

#include "discrete_operators.h"

#include <algorithm>
#include <cstdint>
#include <cmath>

namespace flotsam::continuum
{
  using namespace dealii;

  template <int dim>
  void
  TwoFluidSolver<dim>::flag_cells_by_volume_fraction_indicator(
    const VolumeFractionIndicator kind,
    const double                  refine_fraction,
    const double                  coarsen_fraction,
    const unsigned int            maximum_level) const
  {
    dealii::Vector<float> indicator(tria.n_active_cells());
    if (kind == VolumeFractionIndicator::kelly)
      // The walls carry no flux of the medium: their faces add nothing.
      KellyErrorEstimator<dim>::estimate(mapping, dof_scalar, QGauss<dim - 1>(2), {}, eps_m,
                                         indicator);
    else
      {
        // The gradient times h^(1+dim/2): the jump of eps_m across the cell
        // weighted by the square root of its volume; it marks the bed
        // surface and bubble edges.
        const QMidpoint<dim>        quad;
        FEValues<dim>               fv(mapping, fe_scalar, quad, update_gradients);
        std::vector<Tensor<1, dim>> grad(1);
        for (const auto &cell : dof_scalar.active_cell_iterators())
          if (cell->is_locally_owned())
            {
              fv.reinit(cell);
              fv.get_function_gradients(eps_m, grad);
              indicator[cell->active_cell_index()] =
                grad[0].norm() * std::pow(cell->diameter(), 1. + 0.5 * dim);
            }
      }
    // Adaptive runs are on p4est's meshes (geometry/partition = curve).
    auto &t = dynamic_cast<parallel::distributed::Triangulation<dim, dim> &>(
      const_cast<parallel::DistributedTriangulationBase<dim, dim> &>(tria));
    parallel::distributed::GridRefinement::refine_and_coarsen_fixed_fraction(
      t, indicator, refine_fraction, coarsen_fraction);
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->is_locally_owned() &&
          static_cast<unsigned int>(cell->level()) >= maximum_level)
        cell->clear_refine_flag();
  }

  template <int dim>
  dealii::Vector<float>
  TwoFluidSolver<dim>::cell_volume_fraction_jumps() const
  {
    dealii::Vector<float> jump(tria.n_active_cells());
    dealii::Vector<double> values(fe_scalar.n_dofs_per_cell());
    for (const auto &cell : dof_scalar.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          // (hanging vertices take their constrained values: eps_m is
          // distributed)
          cell->get_dof_values(eps_m, values);
          jump[cell->active_cell_index()] =
            *std::max_element(values.begin(), values.end()) -
            *std::min_element(values.begin(), values.end());
        }
    return jump;
  }

  template <int dim>
  void
  TwoFluidSolver<dim>::prepare_for_mesh_change()
  {
    mass_before_transfer    = diagnostics().medium_mass;
    impulse_before_transfer = drag_impulse_integrals();
    transfer_s = std::make_unique<Transfer>(dof_scalar);
    transfer_v = std::make_unique<Transfer>(dof_velocity);
    transfer_s->prepare_for_coarsening_and_refinement(
      std::vector<const Vector *>{&eps_m, &p, &theta, &p_kinetic});
    transfer_v->prepare_for_coarsening_and_refinement(
      std::vector<const Vector *>{&u, &sources.drag_impulse});
  }

  template <int dim>
  double
  TwoFluidSolver<dim>::reinit_after_mesh_change()
  {
    setup_dofs();
    Vector e(layout_s->owned_vector()), pp(layout_s->owned_vector()),
      th(layout_s->owned_vector()), pk(layout_s->owned_vector());
    Vector uu(layout_v->owned_vector()), impulse(layout_v->owned_vector());
    std::vector<Vector *> scalars{&e, &pp, &th, &pk};
    transfer_s->interpolate(scalars);
    std::vector<Vector *> velocities{&uu, &impulse};
    transfer_v->interpolate(velocities);
    for (Vector *v : scalars)
      constraints_s.distribute(*v);
    assign(eps_m, e);
    build_velocity_constraints();
    constraints_v.distribute(uu);
    assign(p, pp);
    assign(theta, th);
    assign(p_kinetic, pk);
    assign(u, uu);
    // A nodal density of a Q1 field: refinement keeps it, and so its
    // integral, exactly; coarsening interpolates, which loses about 1 % of
    // the impulse where particles sit in the merged cells. That defect is
    // put back per component in proportion to |I| m, so that the continua
    // still receive all the particles gave, where they gave it.
    constraints_vh.distribute(impulse);
    assign(sources.drag_impulse, impulse);
    {
      const auto                  after = drag_impulse_integrals();
      std::array<double, 2 * dim> weight{};
      for (const auto i : owned_s)
        if (!constraints_s.is_constrained(i))
          {
            const auto &vd = node_velocity_dofs[relevant_s.index_within_set(i)];
            for (unsigned int c = 0; c < 2 * dim; ++c)
              weight[c] += lumped_volume(i) * std::abs(impulse(vd[c]));
          }
      Utilities::MPI::sum(ArrayView<const double>(weight.data(), 2 * dim), comm,
                          ArrayView<double>(weight.data(), 2 * dim));
      for (const auto i : owned_s)
        if (!constraints_s.is_constrained(i))
          {
            const auto &vd = node_velocity_dofs[relevant_s.index_within_set(i)];
            for (unsigned int c = 0; c < 2 * dim; ++c)
              if (weight[c] > 0.)
                impulse(vd[c]) += (impulse_before_transfer[c] - after[c]) *
                                  std::abs(impulse(vd[c])) / weight[c];
          }
      impulse.compress(VectorOperation::add);
      constraints_vh.distribute(impulse);
      assign(sources.drag_impulse, impulse);
    }
    transfer_s.reset();
    transfer_v.reset();

    const double mass_after = diagnostics().medium_mass;
    const double defect =
      mass_before_transfer > 0. ?
        (mass_after - mass_before_transfer) / mass_before_transfer :
        0.;
    if (mass_after > 0.)
      {
        e *= mass_before_transfer / mass_after;
        assign(eps_m, e);
      }
    if (granular_energy)
      update_kinetic_pressure();
    accept_new_state();
    return defect;
  }

  // The state and the sources a checkpoint holds, in the order
  // resume_from_checkpoint() reads them.
  template <int dim>
  std::pair<std::vector<typename TwoFluidSolver<dim>::Vector *>,
            std::vector<typename TwoFluidSolver<dim>::Vector *>>
  TwoFluidSolver<dim>::checkpointed_vectors()
  {
    return {{&eps_m, &p, &theta, &p_kinetic, &sources.eps_p, &sources.eps_p_old,
             &sources.drag_coefficient_gas, &sources.drag_coefficient_medium},
            {&u, &sources.drag_impulse}};
  }

  template <int dim>
  void
  TwoFluidSolver<dim>::prepare_for_checkpoint(const std::string &records)
  {
    const auto [scalars, velocities] = checkpointed_vectors();
    if (io::mesh_carries_checkpoint_data(tria))
      {
        transfer_s = std::make_unique<Transfer>(dof_scalar);
        transfer_v = std::make_unique<Transfer>(dof_velocity);
        transfer_s->prepare_for_serialization(
          std::vector<const Vector *>(scalars.begin(), scalars.end()));
        transfer_v->prepare_for_serialization(
          std::vector<const Vector *>(velocities.begin(), velocities.end()));
        return;
      }
    // A cell's nodal values of each vector, scalars first, as a
    // SolutionTransfer would pack them.
    dealii::Vector<double> values_s(fe_scalar.n_dofs_per_cell());
    dealii::Vector<double> values_v(fe_velocity.n_dofs_per_cell());
    io::write_cell_records<dim>(records, tria, [&](const auto &cell) {
      const typename DoFHandler<dim>::active_cell_iterator scell(&tria, cell->level(),
                                                                 cell->index(), &dof_scalar);
      const typename DoFHandler<dim>::active_cell_iterator vcell(&tria, cell->level(),
                                                                 cell->index(), &dof_velocity);
      std::vector<double> packed;
      for (const Vector *x : scalars)
        {
          scell->get_dof_values(*x, values_s);
          packed.insert(packed.end(), values_s.begin(), values_s.end());
        }
      for (const Vector *x : velocities)
        {
          vcell->get_dof_values(*x, values_v);
          packed.insert(packed.end(), values_v.begin(), values_v.end());
        }
      const char *bytes = reinterpret_cast<const char *>(packed.data());
      return std::vector<char>(bytes, bytes + packed.size() * sizeof(double));
    });
  }

  template <int dim>
  void
  TwoFluidSolver<dim>::checkpoint_written()
  {
    transfer_s.reset();
    transfer_v.reset();
  }

  template <int dim>
  void
  TwoFluidSolver<dim>::resume_from_checkpoint(const std::string &records)
  {
    std::vector<Vector> s(8, layout_s->owned_vector());
    std::vector<Vector> v(2, layout_v->owned_vector());
    if (io::mesh_carries_checkpoint_data(tria))
      {
        std::vector<Vector *> scalars, velocities;
        for (auto &x : s)
          scalars.push_back(&x);
        for (auto &x : v)
          velocities.push_back(&x);
        // In the order of prepare_for_checkpoint(), after the DEM's particles.
        Transfer(dof_scalar).deserialize(scalars);
        Transfer(dof_velocity).deserialize(velocities);
      }
    else
      {
        const unsigned int n_s = fe_scalar.n_dofs_per_cell();
        const unsigned int n_v = fe_velocity.n_dofs_per_cell();
        std::vector<types::global_dof_index> dofs_s(n_s), dofs_v(n_v);
        io::read_cell_records<dim>(records, tria, [&](const auto &cell, const auto &bytes) {
          if (bytes.size() != (s.size() * n_s + v.size() * n_v) * sizeof(double))
            throw RunError("the checkpoint's fields are of another finite element");
          const typename DoFHandler<dim>::active_cell_iterator scell(
            &tria, cell->level(), cell->index(), &dof_scalar);
          const typename DoFHandler<dim>::active_cell_iterator vcell(
            &tria, cell->level(), cell->index(), &dof_velocity);
          scell->get_dof_indices(dofs_s);
          vcell->get_dof_indices(dofs_v);
          const double *value = reinterpret_cast<const double *>(bytes.data());
          // Nodes shared with other ranks' cells: their owner sets them.
          for (auto &x : s)
            for (unsigned int i = 0; i < n_s; ++i, ++value)
              if (x.in_local_range(dofs_s[i]))
                x[dofs_s[i]] = *value;
          for (auto &x : v)
            for (unsigned int i = 0; i < n_v; ++i, ++value)
              if (x.in_local_range(dofs_v[i]))
                x[dofs_v[i]] = *value;
        });
        for (auto &x : s)
          x.compress(VectorOperation::insert);
        for (auto &x : v)
          x.compress(VectorOperation::insert);
      }
    // The values come back as they were saved, constrained nodes included:
    // the inlet's gas velocity, say, is a constraint of the step to come,
    // not of the state that was saved.
    eps_m     = s[0];
    p         = s[1];
    theta     = s[2];
    p_kinetic = s[3];
    u         = v[0];
    accept_new_state();
    // The sources as the coupling left them.
    sources.eps_p                   = s[4];
    sources.eps_p_old               = s[5];
    sources.drag_coefficient_gas    = s[6];
    sources.drag_coefficient_medium = s[7];
    sources.drag_impulse            = v[1];
  }

  template class TwoFluidSolver<2>;
  template class TwoFluidSolver<3>;
} // namespace flotsam::continuum

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/table.h>

#include <deal.II/distributed/solution_transfer.h>

#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_values.h>

#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/vector.h>
#include <deal.II/lac/sparsity_tools.h>

#include <deal.II/numerics/vector_tools.h>

#include <flotsam/closures/kinetic_theory.h>
#include <flotsam/continuum/manufactured_solution.h>
#include <flotsam/continuum/two_fluid_solver.h>
#include <flotsam/core/input_error.h>

#include "discrete_operators.h"

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace flotsam::continuum
{
  using namespace dealii;

  template <int dim>
  TwoFluidSolver<dim>::TwoFluidSolver(
    const parallel::DistributedTriangulationBase<dim, dim> &tria,
    const Mapping<dim>                                   &mapping,
    const TwoFluidParameters                             &parameters,
    const BedGeometry                                    &geometry,
    const Tensor<1, dim>                                 &gravity,
    TimerOutput                                          &timer)
    : tria(tria)
    , mapping(mapping)
    , prm(parameters)
    , granular_energy(
        dynamic_cast<const GranularEnergyEquation *>(prm.granular_temperature.get()))
    , geometry(geometry)
    , gravity(gravity)
    , timer(timer)
    , comm(tria.get_communicator())
    , fe_scalar(1)
    , fe_velocity(FE_Q<dim>(1), 2 * dim)
    , dof_scalar(tria)
    , dof_velocity(tria)
  {
    AssertThrow(prm.granular_temperature &&
                  prm.granular_temperature->transported() == (granular_energy != nullptr),
                ExcMessage("the only granular temperature model with a state of its own "
                           "is the granular energy equation"));
  }

  template <int dim>
  TwoFluidSolver<dim>::~TwoFluidSolver() = default;

  template <int dim>
  void
  TwoFluidSolver<dim>::set_manufactured_solution(
    std::shared_ptr<const ManufacturedSolution<dim>> solution)
  {
    manufactured = std::move(solution);
  }

  template <int dim>
  void
  TwoFluidSolver<dim>::setup()
  {
    setup_dofs();
    set_initial_state();
  }

  namespace
  {
    template <int dim>
    void
    reinit_matrix(TrilinosWrappers::SparseMatrix  &matrix,
                  const DoFHandler<dim>           &dof,
                  const AffineConstraints<double> &constraints,
                  const IndexSet                  &owned,
                  const IndexSet                  &relevant,
                  MPI_Comm                         comm)
    {
      DynamicSparsityPattern dsp(relevant);
      DoFTools::make_sparsity_pattern(dof, dsp, constraints, false);
      SparsityTools::distribute_sparsity_pattern(dsp, owned, comm, relevant);
      matrix.reinit(owned, owned, dsp, comm);
    }

    // The phases couple only through the lumped drag, i.e. a velocity
    // component only with the same component of the other phase at the same
    // node. Leaving the other cross-phase entries out halves the pattern of
    // the momentum matrix, and with it its assembly, ILU and products.
    template <int dim>
    void
    reinit_momentum_matrix(TrilinosWrappers::SparseMatrix  &matrix,
                           const DoFHandler<dim>           &dof,
                           const AffineConstraints<double> &constraints,
                           const IndexSet                  &owned,
                           const IndexSet                  &relevant,
                           MPI_Comm                         comm)
    {
      const FiniteElement<dim> &fe = dof.get_fe();
      const unsigned int        n  = fe.n_dofs_per_cell();
      Table<2, bool>            coupled(n, n);
      for (unsigned int i = 0; i < n; ++i)
        for (unsigned int j = 0; j < n; ++j)
          {
            const auto [ci, vi] = fe.system_to_component_index(i);
            const auto [cj, vj] = fe.system_to_component_index(j);
            coupled(i, j) = (ci < dim) == (cj < dim) ||
                            (vi == vj && ci % dim == cj % dim);
          }
      DynamicSparsityPattern               dsp(relevant);
      std::vector<types::global_dof_index> dofs(n);
      for (const auto &cell : dof.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            cell->get_dof_indices(dofs);
            constraints.add_entries_local_to_global(dofs, dsp, false, coupled);
          }
      SparsityTools::distribute_sparsity_pattern(dsp, owned, comm, relevant);
      matrix.reinit(owned, owned, dsp, comm);
    }
  } // namespace

  template <int dim>
  void
  TwoFluidSolver<dim>::setup_dofs()
  {
    manufactured_sources.clear();
    dof_scalar.distribute_dofs(fe_scalar);
    dof_velocity.distribute_dofs(fe_velocity);
    owned_s = dof_scalar.locally_owned_dofs();
    owned_v = dof_velocity.locally_owned_dofs();
    DoFTools::extract_locally_relevant_dofs(dof_scalar, relevant_s);
    DoFTools::extract_locally_relevant_dofs(dof_velocity, relevant_v);
    layout_s = std::make_unique<linear_algebra::VectorLayout>(owned_s, relevant_s, comm);
    layout_v = std::make_unique<linear_algebra::VectorLayout>(owned_v, relevant_v, comm);

    node_velocity_dofs.assign(relevant_s.n_elements(), {});
    for (const auto &cell : dof_scalar.active_cell_iterators())
      if (!cell->is_artificial())
        {
          const typename DoFHandler<dim>::active_cell_iterator vcell(
            &tria, cell->level(), cell->index(), &dof_velocity);
          for (const unsigned int v : cell->vertex_indices())
            {
              auto &dofs =
                node_velocity_dofs[relevant_s.index_within_set(cell->vertex_dof_index(v, 0))];
              for (unsigned int c = 0; c < n_velocity_components; ++c)
                dofs[c] = vcell->vertex_dof_index(v, c);
            }
        }
    node_velocity_lids.resize(node_velocity_dofs.size());
    for (unsigned int k = 0; k < node_velocity_dofs.size(); ++k)
      for (unsigned int c = 0; c < n_velocity_components; ++c)
        node_velocity_lids[k][c] = relevant_v.index_within_set(node_velocity_dofs[k][c]);
    cell_scalar_lids.assign(tria.n_active_cells(), {});
    cell_diameter.assign(tria.n_active_cells(), 0.);
    for (const auto &cell : dof_scalar.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          for (const unsigned int v : cell->vertex_indices())
            cell_scalar_lids[cell->active_cell_index()][v] =
              relevant_s.index_within_set(cell->vertex_dof_index(v, 0));
          cell_diameter[cell->active_cell_index()] = cell->diameter();
        }

    constraints_s.clear();
    constraints_s.reinit(relevant_s);
    DoFTools::make_hanging_node_constraints(dof_scalar, constraints_s);
    constraints_s.close();
    owned_nodes.reinit(*layout_s, *layout_v, node_velocity_dofs, constraints_s);

    constraints_vh.clear();
    constraints_vh.reinit(relevant_v);
    DoFTools::make_hanging_node_constraints(dof_velocity, constraints_vh);
    constraints_vh.close();

    constraints_p.clear();
    constraints_p.reinit(relevant_s);
    DoFTools::make_hanging_node_constraints(dof_scalar, constraints_p);
    VectorTools::interpolate_boundary_values(mapping, dof_scalar,
                                             boundary_id::outlet,
                                             Functions::ZeroFunction<dim>(),
                                             constraints_p);
    constraints_p.close();

    for (Vector *v : {&eps_m, &eps_m_old, &p, &p_old, &theta, &theta_old, &p_kinetic,
                      &solid_pressure, &beta_gm, &lumped_volume, &inertia_gas,
                      &inertia_medium, &correction_gas, &correction_medium,
                      &medium_diagonal, &pressure_correction, &sources.eps_p,
                      &sources.eps_p_old, &sources.drag_coefficient_gas,
                      &sources.drag_coefficient_medium})
      *v = layout_s->ghosted_vector();
    for (Vector *v : {&u, &u_old, &sources.drag_impulse, &particle_drag_force})
      *v = layout_v->ghosted_vector();
    // Owned, and on this mesh's partition: an assignment of equal global
    // size keeps the map of its target, which after a repartition that
    // kept the number of dofs would be the old one.
    momentum_rhs_fixed = layout_v->owned_vector();

    // The velocity BCs fix the same dofs every step (only the inlet value
    // changes), so one sparsity pattern serves the whole mesh lifetime.
    build_velocity_constraints();
    reinit_momentum_matrix(matrix_v, dof_velocity, constraints_v, owned_v,
                           relevant_v, comm);
    reinit_matrix(matrix_p, dof_scalar, constraints_p, owned_s, relevant_s, comm);
    reinit_matrix(matrix_e, dof_scalar, constraints_s, owned_s, relevant_s, comm);
    if (granular_energy)
      reinit_matrix(matrix_t, dof_scalar, constraints_s, owned_s, relevant_s, comm);
    scatter_v.initialize(matrix_v, dof_velocity, constraints_v);
    scatter_p.initialize(matrix_p, dof_scalar, constraints_p);
    scatter_e.initialize(matrix_e, dof_scalar, constraints_s);
    reinit_matrix(matrix_e_preconditioner, dof_scalar, constraints_s, owned_s, relevant_s, comm);
    scatter_e_preconditioner.initialize(matrix_e_preconditioner, dof_scalar, constraints_s);
    diagonal_v.initialize(matrix_v);
    diagonal_e.initialize(matrix_e);
    diagonal_e_preconditioner.initialize(matrix_e_preconditioner);
    scalar_gradient.resize(dim);
    for (auto &g : scalar_gradient)
      reinit_matrix(g, dof_scalar, constraints_s, owned_s, relevant_s, comm);
    assemble_scalar_gradient();
    if (granular_energy)
      {
        scatter_t.initialize(matrix_t, dof_scalar, constraints_s);
        diagonal_t.initialize(matrix_t);
      }

    // The lumped volumes int phi_i dx of the new mesh, so that the integrals
    // over nodal fields hold before the first step on it (the momentum
    // assembly recomputes them with its other lumped terms).
    Vector             volume(layout_s->owned_vector());
    const QGauss<dim>  quad(2);
    FEValues<dim>      fv(mapping, fe_scalar, quad, update_values | update_JxW_values);
    dealii::Vector<double> cell_volume(fe_scalar.n_dofs_per_cell());
    std::vector<types::global_dof_index> dofs(fe_scalar.n_dofs_per_cell());
    for (const auto &cell : dof_scalar.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fv.reinit(cell);
          cell->get_dof_indices(dofs);
          cell_volume = 0.;
          for (unsigned int q = 0; q < quad.size(); ++q)
            for (unsigned int i = 0; i < dofs.size(); ++i)
              cell_volume(i) += fv.shape_value(i, q) * fv.JxW(q);
          constraints_s.distribute_local_to_global(cell_volume, dofs, volume);
        }
    volume.compress(VectorOperation::add);
    constraints_s.distribute(volume);
    assign(lumped_volume, volume);
  }

  template <int dim>
  void
  TwoFluidSolver<dim>::build_velocity_constraints()
  {
    constraints_v.clear();
    constraints_v.reinit(relevant_v);
    DoFTools::make_hanging_node_constraints(dof_velocity, constraints_v);
    if (manufactured)
      {
        VectorTools::interpolate_boundary_values(mapping, dof_velocity, boundary_id::outlet,
                                                 *manufactured->velocity, constraints_v);
        const auto imposed = [&](const bool medium_follows_model) {
          std::vector<bool> components(n_velocity_components, true);
          if (medium_follows_model)
            std::fill(components.begin() + dim, components.end(), false);
          return ComponentMask(components);
        };
        VectorTools::interpolate_boundary_values(
          mapping, dof_velocity, boundary_id::wall, *manufactured->velocity, constraints_v,
          imposed(manufactured->medium_walls_follow_wall_model));
        VectorTools::interpolate_boundary_values(
          mapping, dof_velocity, boundary_id::inlet, *manufactured->velocity, constraints_v,
          imposed(manufactured->medium_distributor_follows_model));
        if (!manufactured->medium_walls_follow_wall_model &&
            !manufactured->medium_distributor_follows_model)
          {
            constraints_v.close();
            return;
          }
        // The loop below then constrains only the medium where it follows
        // its model: every other boundary dof already is.
      }

    const double tol = 1e-9 * geometry.height;
    // Walls first: on the nodes shared with the inlet, the wall condition
    // holds (the inlet flux itself is imposed weakly by the pressure step).
    for (const bool inlet_pass : {false, true})
    for (const auto &cell : dof_velocity.active_cell_iterators())
      if (!cell->is_artificial() && cell->at_boundary())
        {
          const typename DoFHandler<dim>::active_cell_iterator scell(
            &tria, cell->level(), cell->index(), &dof_scalar);
          for (const unsigned int f : cell->face_indices())
            {
              const auto face = cell->face(f);
              if (!face->at_boundary() || face->boundary_id() == boundary_id::outlet ||
                  face->boundary_id() == boundary_id::ghost_layer_edge)
                continue;
              const bool inlet = face->boundary_id() == boundary_id::inlet;
              if (inlet != inlet_pass)
                continue;
              // Walls are planes of the box; the normal is the axis on
              // whose bounding plane the face lies.
              unsigned int normal_axis = dim - 1;
              if (inlet && std::abs(face->center()[dim - 1]) > tol)
                {
                  std::ostringstream height;
                  height << std::setprecision(6) << face->center()[dim - 1];
                  throw RunError("an inlet face at height " + height.str() +
                                 " m is not on the bottom of the box; the "
                                 "distributor must be the bottom plane");
                }
              if (!inlet)
                {
                  normal_axis = numbers::invalid_unsigned_int;
                  for (unsigned int a = 0; a + 1 < dim; ++a)
                    if (std::abs(face->center()[a]) < tol ||
                        std::abs(face->center()[a] - geometry.extent<dim>(a)) < tol)
                      normal_axis = a;
                  if (normal_axis == numbers::invalid_unsigned_int)
                    throw RunError("a wall face at " +
                                   Utilities::to_string(face->center()[0]) +
                                   " is not on a side plane of the box; walls "
                                   "must be planes of the box");
                }
              for (const unsigned int fv : face->vertex_indices())
                {
                  const unsigned int v = GeometryInfo<dim>::face_to_cell_vertices(
                    f, fv, cell->face_orientation(f), cell->face_flip(f),
                    cell->face_rotation(f));
                  const types::global_dof_index sdof = scell->vertex_dof_index(v, 0);
                  const double eps_g =
                    std::max(1. - eps_m(sdof) - sources.eps_p(sdof),
                             1. - prm.medium.packing_fraction - prm.packing_tolerance);
                  for (unsigned int c = 0; c < n_velocity_components; ++c)
                    {
                      const bool   gas_component = c < dim;
                      const unsigned int axis    = c % dim;
                      bool         fixed         = true;
                      double       value         = 0.;
                      if (gas_component && inlet && axis == dim - 1)
                        value = prm.inlet_superficial_velocity / eps_g;
                      // The gas enters through the distributor with no
                      // slip; the medium follows its own condition there.
                      const bool slip =
                        gas_component ?
                          !inlet && prm.gas_wall_slip :
                          prm.medium_condition(face->boundary_id()) !=
                            MediumWallModel::no_slip;
                      if (slip)
                        fixed = (axis == normal_axis);
                      const types::global_dof_index dof = cell->vertex_dof_index(v, c);
                      if (fixed && !constraints_v.is_constrained(dof))
                        {
                          constraints_v.add_line(dof);
                          constraints_v.set_inhomogeneity(dof, value);
                        }
                    }
                }
            }
        }
    constraints_v.close();
  }

  namespace
  {
    // A number in [0, 1) from a point: the same for the same node on any
    // partition (a 64-bit mix of the coordinates in units of 1 um).
    template <int dim>
    double
    position_hash(const Point<dim> &x)
    {
      std::uint64_t h = 0x9E3779B97F4A7C15ull;
      for (unsigned int d = 0; d < dim; ++d)
        {
          h ^= static_cast<std::uint64_t>(std::llround(x[d] * 1e6)) +
               0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
          h ^= h >> 33;
          h *= 0xff51afd7ed558ccdull;
          h ^= h >> 33;
        }
      return (h >> 11) * 0x1.0p-53;
    }
  } // namespace

  template <int dim>
  void
  TwoFluidSolver<dim>::set_initial_state()
  {
    Vector owned_eps(layout_s->owned_vector()), owned_p(layout_s->owned_vector());
    Vector owned_u(layout_v->owned_vector());
    sources.eps_p     = 0.;
    sources.eps_p_old = 0.;
    theta             = 0.;
    p_kinetic         = 0.;
    if (manufactured)
      {
        // The velocity starts at rest inside: the steady state has to be
        // found, not inherited from an interpolant.
        VectorTools::interpolate(mapping, dof_scalar, *manufactured->medium_fraction,
                                 owned_eps);
        VectorTools::interpolate(mapping, dof_scalar, *manufactured->pressure, owned_p);
        constraints_s.distribute(owned_eps);
        constraints_s.distribute(owned_p);
        build_velocity_constraints();
        constraints_v.distribute(owned_u);
        assign(u, owned_u);
        assign(p, owned_p);
        assign(eps_m, owned_eps);
        accept_new_state();
        return;
      }
    const double g      = gravity.norm();
    const double eps0   = prm.initial_volume_fraction;
    const double H      = prm.static_bed_height;
    const double L      = geometry.height;
    std::map<types::global_dof_index, Point<dim>> points;
    DoFTools::map_dofs_to_support_points(mapping, dof_scalar, points);
    for (const auto i : owned_s)
      {
        const double y   = points.at(i)[dim - 1];
        const double e   = (y <= H + 1e-9 * L) ?
                             eps0 * (1. - prm.initial_perturbation *
                                            position_hash(points.at(i))) :
                             0.;
        owned_eps(i)     = e;
        // Static bed carried by the gas (fluidized state).
        owned_p(i) = prm.outlet_pressure +
                     (prm.medium.density - prm.gas.density) * eps0 * g *
                       std::max(H - y, 0.) +
                     prm.gas.density * g * (L - y);
        const auto &vd = node_velocity_dofs[relevant_s.index_within_set(i)];
        owned_u(vd[dim - 1]) = prm.inlet_superficial_velocity / (1. - e);
      }
    owned_eps.compress(VectorOperation::insert);
    owned_p.compress(VectorOperation::insert);
    owned_u.compress(VectorOperation::insert);
    constraints_s.distribute(owned_eps);
    assign(eps_m, owned_eps);
    build_velocity_constraints();
    constraints_v.distribute(owned_u);
    constraints_s.distribute(owned_p);
    assign(u, owned_u);
    assign(p, owned_p);
    if (granular_energy)
      {
        theta = granular_energy->initial_theta;
        update_kinetic_pressure();
      }
    accept_new_state();
  }

  template <int dim>
  void
  TwoFluidSolver<dim>::accept_new_state(const double displaced_share)
  {
    assign(eps_m_old, eps_m);
    assign(p_old, p);
    assign(u_old, u);
    assign(theta_old, theta);
    // eps_p_old is the particle volume the continua have made room for:
    // a step displaces the share dt / max(interval, dt) of what is left, so
    // that a shorter (retried) step displaces less, a longer one never
    // more than the particles brought, and over the steps exactly what
    // they brought (doc/theory/momentum_budget.md).
    if (displaced_share >= 1.)
      assign(sources.eps_p_old, sources.eps_p);
    else
      {
        Vector owned(layout_s->owned_vector());
        assign(owned, sources.eps_p_old);
        Vector change(layout_s->owned_vector());
        assign(change, sources.eps_p);
        change -= owned;
        owned.add(displaced_share, change);
        assign(sources.eps_p_old, owned);
      }
  }

  template <int dim>
  double
  TwoFluidSolver<dim>::displaced_volume(const double dt) const
  {
    // int (eps_p - eps_p_old) dx with Q1 fields is the lumped sum.
    double     change  = 0.;
    const auto volumes = owned_nodes.scalar(lumped_volume), ep = owned_nodes.scalar(sources.eps_p),
               ep_old  = owned_nodes.scalar(sources.eps_p_old);
    for (unsigned int k = 0; k < owned_nodes.size(); ++k)
      if (!owned_nodes.hanging(k))
        change += volumes[k] * (ep[k] - ep_old[k]);
    return Utilities::MPI::sum(change, comm) * dt / source_interval(dt);
  }

  template <int dim>
  double
  TwoFluidSolver<dim>::particle_volume() const
  {
    double     volume  = 0.;
    const auto volumes = owned_nodes.scalar(lumped_volume), ep = owned_nodes.scalar(sources.eps_p);
    for (unsigned int k = 0; k < owned_nodes.size(); ++k)
      if (!owned_nodes.hanging(k))
        volume += volumes[k] * ep[k];
    return Utilities::MPI::sum(volume, comm);
  }

  template <int dim>
  double
  TwoFluidSolver<dim>::source_interval(const double dt) const
  {
    return std::max(sources.interval > 0. ? sources.interval : dt, dt);
  }

  template <int dim>
  void
  TwoFluidSolver<dim>::deliver_particle_drag(const double dt)
  {
    // What the step received, f + A (u^n - u^{n+1}) per unit volume, as the
    // momentum budget counts it: at the unconstrained nodes, with the
    // hanging ones interpolated.
    Vector impulse(layout_v->owned_vector());
    {
      const auto kg = owned_nodes.scalar(sources.drag_coefficient_gas),
                 km = owned_nodes.scalar(sources.drag_coefficient_medium);
      const auto received = owned_nodes.velocity(sources.drag_impulse),
                 force = owned_nodes.velocity(particle_drag_force),
                 u_n = owned_nodes.velocity(u), u_previous = owned_nodes.velocity(u_old);
      const auto out = owned_nodes.writable_velocity(impulse);
      for (unsigned int k = 0; k < owned_nodes.size(); ++k)
        if (!owned_nodes.hanging(k))
          for (unsigned int a = 0; a < 2 * dim; ++a)
            {
              const double A = a < dim ? kg[k] : km[k];
              out(k, a)      = received(k, a) -
                          dt * (force(k, a) + A * (u_previous(k, a) - u_n(k, a)));
            }
    }
    impulse.compress(VectorOperation::insert);
    constraints_vh.distribute(impulse);
    assign(sources.drag_impulse, impulse);
  }

  template <int dim>
  std::array<double, 2 * dim>
  TwoFluidSolver<dim>::drag_impulse_integrals() const
  {
    std::array<double, 2 * dim> sum{};
    const auto volumes = owned_nodes.scalar(lumped_volume);
    const auto impulse = owned_nodes.velocity(sources.drag_impulse);
    for (unsigned int k = 0; k < owned_nodes.size(); ++k)
      if (!owned_nodes.hanging(k))
        for (unsigned int c = 0; c < 2 * dim; ++c)
          sum[c] += volumes[k] * impulse(k, c);
    Utilities::MPI::sum(ArrayView<const double>(sum.data(), 2 * dim), comm,
                        ArrayView<double>(sum.data(), 2 * dim));
    return sum;
  }

  template <int dim>
  void
  TwoFluidSolver<dim>::assign(Vector &to, const Vector &from) const
  {
    if (to.size() != from.size())
      to = from;
    else if (from.size() == dof_scalar.n_dofs())
      layout_s->assign(to, from);
    else
      layout_v->assign(to, from);
  }

  template <int dim>
  void
  TwoFluidSolver<dim>::restore_old_state()
  {
    assign(eps_m, eps_m_old);
    assign(p, p_old);
    assign(u, u_old);
    if (granular_energy)
      {
        assign(theta, theta_old);
        update_kinetic_pressure();
      }
  }

  template <int dim>
  typename TwoFluidSolver<dim>::ParticleSources &
  TwoFluidSolver<dim>::particle_sources()
  {
    return sources;
  }

  template <int dim>
  double
  TwoFluidSolver<dim>::stable_time_step(const double cfl) const
  {
    double        dt  = std::numeric_limits<double>::max();
    const double *e_l = local_values(eps_m), *u_l = local_values(u);
    for (const auto &cell : dof_scalar.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          double speed = 0.;
          for (const unsigned int node : cell_scalar_lids[cell->active_cell_index()])
            {
              const auto &lids = node_velocity_lids[node];
              // Where there is no medium, its velocity transports nothing.
              const bool medium_present = e_l[node] > internal::medium_presence_limit;
              for (unsigned int phase = 0; phase < (medium_present ? 2u : 1u); ++phase)
                {
                  double s2 = 0.;
                  for (unsigned int a = 0; a < dim; ++a)
                    s2 += u_l[lids[phase * dim + a]] * u_l[lids[phase * dim + a]];
                  speed = std::max(speed, std::sqrt(s2));
                }
            }
          if (speed > 0.)
            dt = std::min(dt, cfl * cell->minimum_vertex_distance() / speed);
        }
    return Utilities::MPI::min(dt, comm);
  }

  template <int dim>
  StepReport
  TwoFluidSolver<dim>::advance(const double dt)
  {
    StepReport report;
    {
      Vector force(layout_v->owned_vector());
      assign(force, sources.drag_impulse);
      force *= 1. / source_interval(dt);
      assign(particle_drag_force, force);
    }
    Vector     previous_eps(eps_m), previous_u(u), previous_theta(theta);
    clipped_mass_fraction = 0.;
    const bool theta_in_iterations = granular_energy && !prm.theta_once_per_step;
    for (unsigned int k = 1; k <= prm.max_nonlinear_iterations; ++k)
      {
        report.nonlinear_iterations = k;
        assign(previous_eps, eps_m);
        assign(previous_u, u);
        assign(previous_theta, theta);
        try
          {
            if (k == 1)
              {
                update_nodal_closures();
                const LumpedClosureValues kinetic = assemble_momentum_matrix(dt);
                if (!granular_energy)
                  take_closure_granular_temperature(kinetic);
                assemble_pressure_matrix();
              }
            update_nodal_closures();
            report.linear_iterations += solve_momentum_predictor(dt);
            report.linear_iterations += solve_pressure_correction(dt);
            correct_velocities();
            report.linear_iterations += transport_medium_fraction(dt);
            if (theta_in_iterations)
              report.linear_iterations += solve_granular_temperature(dt);
            else if (granular_energy)
              update_kinetic_pressure();
          }
        catch (const SolverControl::NoConvergence &e)
          {
            report.failure_kind = "a linear solver did not converge";
            report.failure = "a linear solver did not converge (" +
                             std::to_string(e.last_step) + " iterations)";
            break;
          }
        catch (const std::exception &e)
          {
            report.failure_kind = "a linear solver failed";
            report.failure = std::string("a linear solver failed: ") + e.what();
            break;
          }

        const IterationChange change =
          measure_iteration_change(previous_eps, previous_u, previous_theta);
        if (!change.finite)
          {
            report.failure_kind = report.failure = "the solution is not finite";
            break;
          }
        if (change.eps_min < -1e3 * prm.linear_tolerance ||
            change.eps_max > prm.medium.packing_fraction + prm.packing_tolerance)
          {
            report.failure_kind = "eps_m left [0, packed + tolerance]";
            report.failure = "eps_m left [0, packed + tolerance]: " +
                             std::to_string(change.eps_min) + " .. " +
                             std::to_string(change.eps_max);
            break;
          }
        // The algebraic and constant Theta are closures: they do not move
        // between iterations, and this test passes for them.
        if (change.d_eps < prm.volume_fraction_tolerance &&
            change.d_u < prm.velocity_tolerance *
                           std::max(change.u_max, prm.inlet_superficial_velocity) &&
            (!theta_in_iterations ||
             change.d_theta <= prm.velocity_tolerance * change.theta_max))
          {
            // Theta once per step: after the budget, which sees the solid
            // pressure the momentum equations used.
            const MomentumBudget budget = evaluate_momentum_budget(dt);
            if (granular_energy && !theta_in_iterations)
              {
                try
                  {
                    report.linear_iterations += solve_granular_temperature(dt);
                  }
                catch (const std::exception &e)
                  {
                    report.failure_kind = "the granular temperature solve failed";
                    report.failure      = report.failure_kind + ": " + e.what();
                    break;
                  }
                bool       theta_finite = true;
                const auto th           = owned_nodes.scalar(theta);
                for (unsigned int k = 0; k < owned_nodes.size(); ++k)
                  theta_finite = theta_finite && std::isfinite(th[k]);
                if (Utilities::MPI::min(theta_finite ? 1 : 0, comm) == 0)
                  {
                    report.failure_kind = report.failure = "Theta is not finite";
                    break;
                  }
              }
            report.accepted              = true;
            report.clipped_mass_fraction = clipped_mass_fraction;
            last_budget                  = budget;
            report.displaced_volume      = displaced_volume(dt);
            deliver_particle_drag(dt);
            accept_new_state(dt / source_interval(dt));
            return report;
          }
        if (k == prm.max_nonlinear_iterations)
          {
            report.failure_kind = "the outer iterations did not converge";
            report.failure = "no convergence in " + std::to_string(k) +
                             " outer iterations (max change of eps_m " +
                             std::to_string(change.d_eps) + ", of velocity " +
                             std::to_string(change.d_u) + " m/s" +
                             (theta_in_iterations ?
                                ", of Theta " + std::to_string(change.d_theta) + " m^2/s^2" :
                                std::string()) +
                             ")";
          }
      }
    restore_old_state();
    return report;
  }

  template class TwoFluidSolver<2>;
  template class TwoFluidSolver<3>;
} // namespace flotsam::continuum

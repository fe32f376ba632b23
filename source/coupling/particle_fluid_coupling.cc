// Field -> particle forces and particle -> field sources
// (doc/theory/model.md section 5, doc/theory/numerics.md "Coupling
// details"; doc/theory/coupling.md).

#include <deal.II/base/mpi.h>

#include <deal.II/dofs/dof_accessor.h>

#include <deal.II/fe/mapping_q.h>

#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/grid_tools_cache.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/vector.h>

#include <deal.II/particles/particle_handler.h>

#include <deal.II/dofs/dof_tools.h>

#include <flotsam/closures/drag.h>
#include <flotsam/closures/kinetic_theory.h>
#include <flotsam/continuum/phase_fractions.h>
#include <flotsam/core/input_error.h>
#include <flotsam/coupling/particle_fluid_coupling.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>

namespace flotsam::coupling
{
  using namespace dealii;

  namespace
  {
    // Biweight kernel of the distance in units of the radius; normalised on
    // the mesh by the caller.
    double
    kernel_shape(const double s)
    {
      return s < 1. ? (1. - s * s) * (1. - s * s) : 0.;
    }
  } // namespace

  template <int dim>
  ParticleFluidCoupling<dim>::ParticleFluidCoupling(
    const CouplingParameters             &parameters,
    const continuum::TwoFluidParameters  &fluid,
    const dem::DEMParameters             &particles,
    const continuum::TwoFluidSolver<dim> &continuum,
    const KernelWidth                     width)
    : prm(parameters)
    , fluid(fluid)
    , particles(particles)
    , continuum(continuum)
    , particle_volume(M_PI * std::pow(particles.diameter, 3) / 6.)
    , depth(dim == 2 ? particles.slab_thickness : 1.)
    , width(width)
    , radius(parameters.kernel_radius * particles.diameter)
  {}

  template <int dim>
  ParticleFluidCoupling<dim>::~ParticleFluidCoupling() = default;

  template <int dim>
  void
  ParticleFluidCoupling<dim>::reinit(const dem::DEMSolver<dim> &dem)
  {
    const auto &dof_s = continuum.scalar_dof_handler();
    const auto &dof_v = continuum.velocity_dof_handler();
    const auto &tria  = dof_s.get_triangulation();
    const MPI_Comm comm = tria.get_communicator();
    grid_cache = std::make_unique<GridTools::Cache<dim, dim>>(tria);
    ids_of_entries.clear();
    for (auto &r : records)
      r.second.cache.valid = false;

    // Lumped volumes m_j = int phi_j with the hanging nodes condensed, as
    // the continuum's lumped terms are.
    hanging_s = std::make_unique<AffineConstraints<double>>(
      DoFTools::extract_locally_relevant_dofs(dof_s));
    DoFTools::make_hanging_node_constraints(dof_s, *hanging_s);
    hanging_s->close();
    hanging_v = std::make_unique<AffineConstraints<double>>(
      DoFTools::extract_locally_relevant_dofs(dof_v));
    DoFTools::make_hanging_node_constraints(dof_v, *hanging_v);
    hanging_v->close();
    const auto &hanging = *hanging_s;
    TrilinosWrappers::MPI::Vector volume(dof_s.locally_owned_dofs(), comm);
    std::vector<types::global_dof_index> dofs(n_vertices);
    Vector<double>                       local(n_vertices);
    const auto &handler = dem.particle_handler();
    double largest = 0., largest_holding_particles = 0.,
           smallest = std::numeric_limits<double>::max();
    for (const auto &cell : dof_s.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          cell->get_dof_indices(dofs);
          // Q1 on a box: int phi_v = |cell| / 2^dim for every vertex.
          local = cell->measure() / n_vertices;
          hanging.distribute_local_to_global(local, dofs, volume);
          largest  = std::max(largest, cell->diameter());
          smallest = std::min(smallest, cell->minimum_vertex_distance());
          if (handler.n_particles_in_cell(cell) > 0)
            largest_holding_particles = std::max(largest_holding_particles, cell->diameter());
        }
    volume.compress(VectorOperation::add);
    largest_cell       = Utilities::MPI::max(largest, comm);
    smallest_cell_size = Utilities::MPI::min(smallest, comm);
    // A kernel narrower than its particle's cell could miss every node; one
    // as wide as the coarsest cell of an adaptive mesh spreads the particles
    // over its 20 mm cells even where they sit in 5 mm ones
    // (doc/theory/coupling.md, "The kernel's width").
    radius = std::max(prm.kernel_radius * particles.diameter,
                      width == KernelWidth::coarsest_cell ?
                        largest_cell :
                        Utilities::MPI::max(largest_holding_particles, comm));

    // The table of the locally owned unconstrained nodes, then of all.
    std::vector<Node> mine;
    std::vector<bool> listed(dof_s.n_locally_owned_dofs(), false);
    const auto        owned = dof_s.locally_owned_dofs();
    for (const auto &cell : dof_s.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const typename DoFHandler<dim>::active_cell_iterator vcell(
            &tria, cell->level(), cell->index(), &dof_v);
          for (const unsigned int v : cell->vertex_indices())
            {
              const auto g = cell->vertex_dof_index(v, 0);
              if (!owned.is_element(g) || hanging.is_constrained(g))
                continue;
              const auto k = owned.index_within_set(g);
              if (listed[k])
                continue;
              listed[k] = true;
              Node n;
              n.position   = cell->vertex(v);
              n.volume     = volume(g);
              n.scalar_dof = g;
              for (unsigned int c = 0; c < 2 * dim; ++c)
                n.velocity_dofs[c] = vcell->vertex_dof_index(v, c);
              mine.push_back(n);
            }
        }
    // Flattened to doubles for the exchange (dof indices below 2^53 are
    // exact).
    constexpr unsigned int width = dim + 2 + 2 * dim;
    std::vector<double>    flat;
    for (const auto &n : mine)
      {
        for (unsigned int d = 0; d < dim; ++d)
          flat.push_back(n.position[d]);
        flat.push_back(n.volume);
        flat.push_back(n.scalar_dof);
        for (const auto g : n.velocity_dofs)
          flat.push_back(g);
      }
    nodes.clear();
    for (const auto &part : Utilities::MPI::all_gather(comm, flat))
      for (std::size_t k = 0; k + width <= part.size(); k += width)
        {
          Node n;
          for (unsigned int d = 0; d < dim; ++d)
            n.position[d] = part[k + d];
          n.volume     = part[k + dim];
          n.scalar_dof = static_cast<types::global_dof_index>(part[k + dim + 1]);
          for (unsigned int c = 0; c < 2 * dim; ++c)
            n.velocity_dofs[c] = static_cast<types::global_dof_index>(part[k + dim + 2 + c]);
          nodes.push_back(n);
        }

    sort_nodes_into_buckets();
  }

  template <int dim>
  void
  ParticleFluidCoupling<dim>::use_widest_kernel()
  {
    radius = widest_kernel_radius();
    sort_nodes_into_buckets();
  }

  template <int dim>
  void
  ParticleFluidCoupling<dim>::sort_nodes_into_buckets()
  {
    Point<dim> upper = nodes.front().position;
    origin           = upper;
    for (const auto &n : nodes)
      for (unsigned int d = 0; d < dim; ++d)
        {
          origin[d] = std::min(origin[d], n.position[d]);
          upper[d]  = std::max(upper[d], n.position[d]);
        }
    unsigned int n_total = 1;
    for (unsigned int d = 0; d < dim; ++d)
      {
        n_buckets[d] = static_cast<unsigned int>((upper[d] - origin[d]) / radius) + 1;
        n_total *= n_buckets[d];
      }
    buckets.assign(n_total, {});
    for (unsigned int j = 0; j < nodes.size(); ++j)
      {
        std::array<int, dim> b;
        for (unsigned int d = 0; d < dim; ++d)
          b[d] = static_cast<int>((nodes[j].position[d] - origin[d]) / radius);
        buckets[bucket_of(b)].push_back(j);
      }
  }

  template <int dim>
  unsigned int
  ParticleFluidCoupling<dim>::bucket_of(const std::array<int, dim> &b) const
  {
    unsigned int k = 0;
    for (int d = dim - 1; d >= 0; --d)
      k = k * n_buckets[d] + b[d];
    return k;
  }

  template <int dim>
  void
  ParticleFluidCoupling<dim>::load_cell(
    const typename DoFHandler<dim>::active_cell_iterator &cell,
    CellCache                                            &cache) const
  {
    const auto &dof_v = continuum.velocity_dof_handler();
    const typename DoFHandler<dim>::active_cell_iterator vcell(
      &cell->get_triangulation(), cell->level(), cell->index(), &dof_v);
    const auto &eps_m = continuum.medium_fraction();
    const auto &eps_p = continuum.particle_sources().eps_p;
    const auto &u     = continuum.velocities();
    cache.cell  = cell;
    cache.lower = cell->vertex(0);
    cache.upper = cell->vertex(n_vertices - 1);
    for (const unsigned int v : cell->vertex_indices())
      {
        // Vertex v sits at the corner whose coordinate d is the upper one
        // if bit d of v is set (deal.II's lexicographic vertex order).
        for (unsigned int d = 0; d < dim; ++d)
          {
            const double expected = (v >> d) & 1 ? cache.upper[d] : cache.lower[d];
            if (std::abs(cell->vertex(v)[d] - expected) > 1e-9 * cell->diameter())
              throw RunError("the particle coupling needs cells that are "
                             "axis-aligned boxes; the cell at " +
                             Utilities::to_string(cell->center()[0]) + ", " +
                             Utilities::to_string(cell->center()[1]) + " is not");
          }
        const auto g = cell->vertex_dof_index(v, 0);
        cache.eps_m[v] = eps_m(g);
        cache.eps_p[v] = eps_p(g);
        for (unsigned int d = 0; d < dim; ++d)
          {
            cache.u_g[v][d] = u(vcell->vertex_dof_index(v, d));
            cache.u_m[v][d] = u(vcell->vertex_dof_index(v, dim + d));
          }
      }
    cache.valid = true;
  }

  template <int dim>
  bool
  ParticleFluidCoupling<dim>::fields_at(const Point<dim> &x, CellCache &cache) const
  {
    if (cache.valid)
      {
        bool inside = true;
        for (unsigned int d = 0; d < dim; ++d)
          inside = inside && x[d] >= cache.lower[d] && x[d] <= cache.upper[d];
        if (inside)
          return true;
      }
    const auto &dof_s = continuum.scalar_dof_handler();
    typename Triangulation<dim>::active_cell_iterator hint =
      cache.valid ? typename Triangulation<dim>::active_cell_iterator(cache.cell) :
                    typename Triangulation<dim>::active_cell_iterator();
    typename Triangulation<dim>::active_cell_iterator found;
    try
      {
        found = GridTools::find_active_cell_around_point(*grid_cache, x, hint).first;
      }
    catch (...)
      {
        found = typename Triangulation<dim>::active_cell_iterator();
      }
    if (found.state() != IteratorState::valid || found->is_artificial())
      {
        cache.valid = false;
        return false;
      }
    load_cell(typename DoFHandler<dim>::active_cell_iterator(&found->get_triangulation(),
                                                               found->level(),
                                                               found->index(), &dof_s),
              cache);
    return true;
  }

  template <int dim>
  typename ParticleFluidCoupling<dim>::Fields
  ParticleFluidCoupling<dim>::interpolate(const Point<dim> &x, const CellCache &c) const
  {
    std::array<double, dim> xi, h;
    for (unsigned int d = 0; d < dim; ++d)
      {
        h[d]  = c.upper[d] - c.lower[d];
        xi[d] = std::clamp((x[d] - c.lower[d]) / h[d], 0., 1.);
      }
    Fields f{0., 0., 0., {}, {}};
    for (unsigned int v = 0; v < n_vertices; ++v)
      {
        double phi = 1.;
        for (unsigned int d = 0; d < dim; ++d)
          {
            const bool upper = (v >> d) & 1;
            phi *= upper ? xi[d] : 1. - xi[d];
          }
        f.eps_m += phi * c.eps_m[v];
        f.eps_p += phi * c.eps_p[v];
        f.u_g += phi * c.u_g[v];
        f.u_m += phi * c.u_m[v];
      }
    // The continuum's definition: the gas fraction stays above the packed
    // one.
    const continuum::PhaseFractions fractions = continuum::phase_fractions(
      f.eps_m, f.eps_p, fluid.packed_void_fraction() - fluid.packing_tolerance,
      fluid.dilute_limit);
    f.eps_m = fractions.medium;
    f.eps_p = fractions.particles;
    f.eps_g = fractions.gas;
    return f;
  }

  template <int dim>
  void
  ParticleFluidCoupling<dim>::begin_sub_cycle(const dem::DEMSolver<dim> &dem)
  {
    for (auto &r : records)
      {
        r.second.sums = Accumulator();
        // The continuum advanced: the cell stays, its values are reloaded.
        if (r.second.cache.valid)
          load_cell(r.second.cache.cell, r.second.cache);
      }
    // The kernel reaches nodes of other ranks: every rank holds the whole
    // nodal gradient, and the forces of all particles, since a particle
    // may change rank within the sub-cycle.
    const dealii::Vector<double> grad_p(continuum.nodal_pressure_gradient());
    ids_of_entries.clear();
    pressure_force.clear();
    std::vector<double> mine;
    for (unsigned int i = 0; i < dem.n_local(); ++i)
      {
        const Tensor<1, dim> F = adjoint_pressure_force(dem.positions()[i], grad_p);
        pressure_force[dem.ids()[i]] = F;
        mine.push_back(dem.ids()[i]);
        for (unsigned int d = 0; d < dim; ++d)
          mine.push_back(F[d]);
      }
    const MPI_Comm comm = continuum.scalar_dof_handler().get_triangulation().get_communicator();
    if (Utilities::MPI::n_mpi_processes(comm) > 1)
      for (const auto &part : Utilities::MPI::all_gather(comm, mine))
        for (std::size_t k = 0; k + dim + 1 <= part.size(); k += dim + 1)
          {
            Tensor<1, dim> F;
            for (unsigned int d = 0; d < dim; ++d)
              F[d] = part[k + 1 + d];
            pressure_force[static_cast<unsigned long long>(part[k])] = F;
          }
  }

  template <int dim>
  Tensor<1, dim>
  ParticleFluidCoupling<dim>::adjoint_pressure_force(const Point<dim>             &x,
                                                     const dealii::Vector<double> &grad_p) const
  {
    // The continua's pressure force gives up -int eps_p grad p, and with
    // eps_p = sum_i K_i V_i / t that is sum_i V_i sum_j K_i(x_j) m_j g_j per
    // unit depth (g_j the lumped nodal gradient): particle i's share.
    std::vector<unsigned int> near;
    std::vector<double>       weights;
    kernel_weights(x, near, weights);
    Tensor<1, dim> F;
    for (unsigned int k = 0; k < near.size(); ++k)
      {
        const Node &n = nodes[near[k]];
        for (unsigned int d = 0; d < dim; ++d)
          F[d] -= particle_volume * weights[k] * n.volume * grad_p(n.velocity_dofs[d]);
      }
    return F;
  }

  template <int dim>
  void
  ParticleFluidCoupling<dim>::evaluate(const dem::ParticleState<dim> &state,
                                       dem::FluidForces<dim>         &forces)
  {
    const double d_p = particles.diameter, V = particle_volume;
    const double eps_g_star = fluid.packed_void_fraction();
    const unsigned int n_local = forces.coefficient.size();
    drag_of_local_particle.assign(n_local, Drag());
    // The state holds the ghost particles after the local ones.
    if (ids_of_entries.size() != n_local ||
        !std::equal(ids_of_entries.begin(), ids_of_entries.end(), state.id.begin()))
      look_up_entries(state.id, n_local);
    for (unsigned int i = 0; i < n_local; ++i)
      {
        Record     &r = *entries[i].record;
        const auto &x = state.position[i];
        const auto &v = state.velocity[i];
        if (!fields_at(x, r.cache))
          continue; // outside the fields of this rank: no fluid force
        const Fields f     = interpolate(x, r.cache);
        const double rho_p = particles.densities[state.density_class[i]];
        // (M12) with D_gp of the particle's own diameter, (M13).
        const double D_g = closures::gidaspow_drag_per_solid_volume(
          f.eps_g, (f.u_g - v).norm(), d_p, fluid.gas, fluid.drag_switch);
        const double D_m = closures::syamlal_drag_per_particle_volume(
          f.eps_g, f.eps_m, f.eps_p, (f.u_m - v).norm(), fluid.medium.diameter,
          fluid.medium.density, d_p, rho_p,
          closures::frictional_pressure(f.eps_g, eps_g_star), prm.medium_particle);
        AssertThrow(entries[i].pressure != nullptr,
                    ExcMessage("a particle without a pressure force: it was not "
                               "present when the sub-cycle began"));
        const Tensor<1, dim> pressure = *entries[i].pressure;
        forces.explicit_part[i] = pressure;
        forces.coefficient[i]   = V * (D_g + D_m);
        if (D_g + D_m > 0.)
          forces.fluid_velocity[i] = (D_g * f.u_g + D_m * f.u_m) / (D_g + D_m);

        auto &s = r.sums;
        ++s.n_samples;
        s.density_class = state.density_class[i];
        for (unsigned int d = 0; d < dim; ++d)
          s.position[d] += x[d];
        s.coefficient_gas += V * D_g;
        s.coefficient_medium += V * D_m;
        drag_of_local_particle[i] = {&s, V * D_g, V * D_m, f.u_g, f.u_m, pressure};
      }
  }

  template <int dim>
  void
  ParticleFluidCoupling<dim>::look_up_entries(const std::vector<unsigned long long> &ids,
                                              const unsigned int                     n)
  {
    ids_of_entries.assign(ids.begin(), ids.begin() + n);
    entries.resize(n);
    for (unsigned int i = 0; i < n; ++i)
      {
        const auto known = pressure_force.find(ids[i]);
        entries[i]       = {&records[ids[i]],
                            known == pressure_force.end() ? nullptr : &known->second};
      }
  }

  template <int dim>
  void
  ParticleFluidCoupling<dim>::record_kick(const std::vector<Tensor<1, dim>> &velocity,
                                          const double                       duration)
  {
    // The kick solved m (v_new - v) = duration (F_other + pressure
    // + sum_k c_k (u_k - v_new)): these are its fluid parts.
    for (unsigned int i = 0; i < drag_of_local_particle.size(); ++i)
      {
        const Drag &d = drag_of_local_particle[i];
        if (d.sums == nullptr)
          continue;
        d.sums->gas_impulse += duration * d.coefficient_gas * (d.u_g - velocity[i]);
        d.sums->medium_impulse += duration * d.coefficient_medium * (d.u_m - velocity[i]);
        d.sums->pressure_impulse += duration * d.pressure;
        d.sums->time += duration;
      }
  }

  template <int dim>
  void
  ParticleFluidCoupling<dim>::end_sub_cycle(const double span)
  {
    span_of_last_cycle = span;
    ids_of_entries.clear();
    averages.clear();
    forces_of_last_cycle.clear();
    // In the order of the ids, not of the hash table: the deposit sums the
    // averages in this order, and a resumed run must sum as the
    // uninterrupted one did.
    ids_in_order.clear();
    for (const auto &r : records)
      ids_in_order.push_back(r.first);
    std::sort(ids_in_order.begin(), ids_in_order.end());
    for (const auto id : ids_in_order)
      {
        const auto  it = records.find(id);
        const auto &s  = it->second.sums;
        if (s.n_samples == 0 || s.time == 0.) // the particle left this rank
          {
            records.erase(it);
            continue;
          }
        // The coefficients are means over the samples on this rank, with
        // the rank's share of the cycle; the forces are the impulses over
        // the time on this rank.
        const double w        = 1. / s.n_samples;
        const double presence = std::min(1., s.time / span);
        averages.push_back({Point<dim>(w * s.position),
                            presence * w * s.coefficient_gas,
                            presence * w * s.coefficient_medium, s.gas_impulse,
                            s.medium_impulse});
        forces_of_last_cycle[id] = {s.density_class, s.gas_impulse / s.time,
                                    s.medium_impulse / s.time,
                                    s.pressure_impulse / s.time, presence};
      }
    drag_of_local_particle.clear();
  }

  template <int dim>
  double
  ParticleFluidCoupling<dim>::gather_nodes(const Point<dim>          &x,
                                           const double               r,
                                           std::vector<unsigned int> &near,
                                           std::vector<double>       &weights) const
  {
    near.clear();
    weights.clear();
    // The buckets are 'radius' wide: a wider r searches more of them.
    const int            reach = static_cast<int>(std::ceil(r / radius - 1e-12));
    std::array<int, dim> lo, hi;
    for (unsigned int d = 0; d < dim; ++d)
      {
        const int b = static_cast<int>(std::floor((x[d] - origin[d]) / radius));
        lo[d]       = std::max(b - reach, 0);
        hi[d]       = std::min(b + reach, static_cast<int>(n_buckets[d]) - 1);
      }
    double               sum = 0.;
    std::array<int, dim> b   = lo;
    while (true)
      {
        for (const unsigned int j : buckets[bucket_of(b)])
          {
            const double w = kernel_shape(x.distance(nodes[j].position) / r);
            if (w > 0.)
              {
                near.push_back(j);
                weights.push_back(w);
                sum += w * nodes[j].volume;
              }
          }
        unsigned int d = 0;
        while (d < dim && ++b[d] > hi[d])
          {
            b[d] = lo[d];
            ++d;
          }
        if (d == dim)
          break;
      }
    return sum;
  }

  template <int dim>
  void
  ParticleFluidCoupling<dim>::kernel_weights(const Point<dim>          &x,
                                             std::vector<unsigned int> &near,
                                             std::vector<double>       &weights) const
  {
    double sum = gather_nodes(x, radius, near, weights);
    if (sum == 0. && widest_kernel_radius() > radius)
      {
        if (!widened)
          std::cout << "flotsam: warning: a particle at " << x
                    << " m is in a cell wider than the kernel radius " << radius
                    << " m; its kernel widens to " << widest_kernel_radius()
                    << " m (refine around particles with a larger particle margin; "
                       "shown once)"
                    << std::endl;
        widened = true;
        sum     = gather_nodes(x, widest_kernel_radius(), near, weights);
      }
    AssertThrow(sum > 0., ExcMessage("a particle has no mesh node within the kernel radius"));
    for (double &w : weights)
      w /= sum;
  }

  template <int dim>
  void
  ParticleFluidCoupling<dim>::deposit(
    const dem::DEMSolver<dim>                                &dem,
    typename continuum::TwoFluidSolver<dim>::ParticleSources &sources,
    const bool                                                with_impulse) const
  {
    const auto &dof_s = continuum.scalar_dof_handler();
    const auto &dof_v = continuum.velocity_dof_handler();
    const MPI_Comm comm = dof_s.get_triangulation().get_communicator();
    // Owned vectors: Epetra collects the entries of other ranks' nodes. The
    // impulse adds to what the continua have not yet received.
    TrilinosWrappers::MPI::Vector eps_p(dof_s.locally_owned_dofs(), comm),
      coefficient_gas(dof_s.locally_owned_dofs(), comm),
      coefficient_medium(dof_s.locally_owned_dofs(), comm),
      impulse(dof_v.locally_owned_dofs(), comm);
    impulse = sources.drag_impulse;
    std::vector<unsigned int>            near;
    std::vector<double>                  weights;
    std::vector<types::global_dof_index> s_index, v_index, c_index;
    std::vector<double>                  s_eps, s_cg, s_cm, v_impulse;
    // The volume where the particles are now, where the next sub-cycle's
    // pressure force (its adjoint) will take it from.
    for (unsigned int i = 0; i < dem.n_local(); ++i)
      {
        kernel_weights(dem.positions()[i], near, weights);
        for (unsigned int k = 0; k < near.size(); ++k)
          {
            s_index.push_back(nodes[near[k]].scalar_dof);
            s_eps.push_back(weights[k] / depth * particle_volume);
          }
      }
    // Every rank holds the whole eps_m: a kernel reaches other ranks' nodes.
    const bool by_medium =
      prm.medium_reaction_kernel == CouplingParameters::MediumReactionKernel::medium_fraction;
    const dealii::Vector<double> eps_m = by_medium ?
                                           dealii::Vector<double>(continuum.medium_fraction()) :
                                           dealii::Vector<double>();
    for (const auto &a : averages)
      {
        kernel_weights(a.position, near, weights);
        // The medium's share where the medium is: int eps_m K over the
        // kernel; 0 where no node of it holds medium (then by volume).
        double medium_in_kernel = 0.;
        if (by_medium)
          for (unsigned int k = 0; k < near.size(); ++k)
            medium_in_kernel +=
              weights[k] * nodes[near[k]].volume * eps_m(nodes[near[k]].scalar_dof);
        for (unsigned int k = 0; k < near.size(); ++k)
          {
            const Node  &n = nodes[near[k]];
            const double K = weights[k] / depth;
            const double K_medium =
              medium_in_kernel > 0. ?
                weights[k] * eps_m(n.scalar_dof) / medium_in_kernel / depth :
                K;
            c_index.push_back(n.scalar_dof);
            s_cg.push_back(K * a.coefficient_gas);
            s_cm.push_back(K_medium * a.coefficient_medium);
            for (unsigned int d = 0; d < dim; ++d)
              {
                // The particles' reaction on the gas and the medium.
                v_index.push_back(n.velocity_dofs[d]);
                v_impulse.push_back(-K * a.gas_impulse[d]);
                v_index.push_back(n.velocity_dofs[dim + d]);
                v_impulse.push_back(-K_medium * a.medium_impulse[d]);
              }
          }
      }
    eps_p.add(s_index, s_eps);
    coefficient_gas.add(c_index, s_cg);
    coefficient_medium.add(c_index, s_cm);

    for (auto *target : {&eps_p, &coefficient_gas, &coefficient_medium})
      {
        target->compress(VectorOperation::add);
        hanging_s->distribute(*target);
      }
    sources.eps_p                   = eps_p;
    sources.drag_coefficient_gas    = coefficient_gas;
    sources.drag_coefficient_medium = coefficient_medium;
    sources.interval                = span_of_last_cycle;
    if (with_impulse)
      {
        impulse.add(v_index, v_impulse);
        impulse.compress(VectorOperation::add);
        hanging_v->distribute(impulse);
        sources.drag_impulse = impulse;
      }
  }

  template <int dim>
  void
  ParticleFluidCoupling<dim>::deposit_initial_volume(
    const dem::DEMSolver<dim>                                &dem,
    typename continuum::TwoFluidSolver<dim>::ParticleSources &sources)
  {
    averages.clear();
    span_of_last_cycle = 0.;
    sources.drag_impulse = 0.;
    deposit(dem, sources);
    sources.eps_p_old = sources.eps_p;
  }

  template <int dim>
  void
  ParticleFluidCoupling<dim>::redeposit_after_mesh_change(
    const dem::DEMSolver<dim>                                &dem,
    typename continuum::TwoFluidSolver<dim>::ParticleSources &sources)
  {
    reinit(dem);
    deposit(dem, sources, false);
    sources.eps_p_old = sources.eps_p;
  }

  template <int dim>
  Tensor<1, dim>
  ParticleFluidCoupling<dim>::total_particle_drag() const
  {
    Tensor<1, dim> sum;
    for (const auto &a : averages)
      sum += a.gas_impulse + a.medium_impulse;
    if (span_of_last_cycle > 0.)
      sum /= span_of_last_cycle;
    const MPI_Comm comm =
      continuum.scalar_dof_handler().get_triangulation().get_communicator();
    for (unsigned int d = 0; d < dim; ++d)
      sum[d] = Utilities::MPI::sum(sum[d], comm);
    return sum;
  }

  template class ParticleFluidCoupling<2>;
  template class ParticleFluidCoupling<3>;
} // namespace flotsam::coupling

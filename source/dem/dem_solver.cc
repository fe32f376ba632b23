// The DEM's mechanics: contact detection (cell neighbourhoods, Verlet
// lists), the contact and wall forces, and the velocity Verlet integrator.
// Where the particles are stored and how they move between the handler,
// the arrays and the ranks is in dem_particle_storage.cc.
#include <deal.II/base/mpi.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/fe/mapping.h>

#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/grid_tools_cache.h>

#include <deal.II/numerics/rtree.h>

#include <deal.II/particles/particle_handler.h>

#include <flotsam/closures/contact_law.h>
#include <flotsam/core/bed_geometry.h>
#include <flotsam/core/input_error.h>
#include <flotsam/dem/dem_solver.h>
#include <flotsam/dem/particle_insertion.h>
#include <flotsam/dem/particle_property.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace flotsam::dem
{
  using namespace dealii;

  namespace
  {
    // omega x r for the contact-point velocity.
    inline Tensor<1, 2>
    rotation_velocity(const Tensor<1, 1> &w, const Tensor<1, 2> &r)
    {
      return Tensor<1, 2>({-w[0] * r[1], w[0] * r[0]});
    }
    inline Tensor<1, 3>
    rotation_velocity(const Tensor<1, 3> &w, const Tensor<1, 3> &r)
    {
      return cross_product_3d(w, r);
    }
    inline Tensor<1, 1>
    moment(const Tensor<1, 2> &r, const Tensor<1, 2> &f)
    {
      return Tensor<1, 1>({r[0] * f[1] - r[1] * f[0]});
    }
    inline Tensor<1, 3>
    moment(const Tensor<1, 3> &r, const Tensor<1, 3> &f)
    {
      return cross_product_3d(r, f);
    }

    template <int dim>
    double
    box_distance(const BoundingBox<dim> &a, const BoundingBox<dim> &b)
    {
      double d2 = 0.;
      for (unsigned int d = 0; d < dim; ++d)
        {
          const double gap =
            std::max({0.,
                      a.lower_bound(d) - b.upper_bound(d),
                      b.lower_bound(d) - a.upper_bound(d)});
          d2 += gap * gap;
        }
      return std::sqrt(d2);
    }

    // Wall w as (coordinate direction, position, inward normal sign).
    template <int dim>
    std::tuple<unsigned int, double, double>
    wall_plane(const unsigned int w, const BedGeometry &g)
    {
      switch (w)
        {
          case 0:
            return {0, 0., 1.};
          case 1:
            return {0, g.width, -1.};
          case 2:
            return {dim - 1, 0., 1.};
          case 3:
            return {1, 0., 1.};
          default:
            return {1, g.depth, -1.};
        }
    }
  } // namespace


  template <int dim>
  DEMSolver<dim>::DEMSolver(
    const parallel::DistributedTriangulationBase<dim, dim> &tria,
    const Mapping<dim, dim>                              &mapping,
    const BedGeometry                                    &geometry,
    const DEMParameters                                  &parameters,
    const Tensor<1, dim>                                 &gravity,
    const double                                          dem_steps_per_collision)
    : tria(tria)
    , mapping(mapping)
    , geometry(geometry)
    , prm(parameters)
    , gravity(gravity)
    , n_ranks(Utilities::MPI::n_mpi_processes(tria.get_communicator()))
    , handler(std::make_unique<Particles::ParticleHandler<dim, dim>>(
        tria, mapping, property::n_properties_with_history<dim>))
  {
    max_radius = 0.5 * prm.diameter;
    skin       = prm.verlet_skin * prm.diameter;
    compute_time_step(dem_steps_per_collision);
    build_cell_neighbourhoods();
  }

  template <int dim>
  DEMSolver<dim>::~DEMSolver() = default;

  template <int dim>
  void
  DEMSolver<dim>::compute_time_step(const double dem_steps_per_collision)
  {
    const unsigned int nc = prm.n_classes();
    const double       r  = 0.5 * prm.diameter;
    class_mass.resize(nc);
    class_inertia.resize(nc);
    for (unsigned int c = 0; c < nc; ++c)
      {
        class_mass[c]    = prm.densities[c] * 4. / 3. * M_PI * r * r * r;
        class_inertia[c] = class_mass[c] * prm.diameter * prm.diameter / 10.;
      }

    const auto  &law = prm.contact_law;
    t_collision_min  = std::numeric_limits<double>::infinity();
    eta_pair.resize(nc * nc);
    eta_wall.resize(nc);
    for (unsigned int a = 0; a < nc; ++a)
      {
        for (unsigned int b = 0; b < nc; ++b)
          {
            const double m_eff =
              closures::effective_mass(class_mass[a], class_mass[b]);
            eta_pair[a * nc + b] = closures::normal_damping_coefficient(
              m_eff, law.normal_stiffness, law.restitution);
            t_collision_min =
              std::min(t_collision_min,
                       closures::collision_time(m_eff,
                                                law.normal_stiffness,
                                                eta_pair[a * nc + b]));
          }
        eta_wall[a] = closures::normal_damping_coefficient(
          class_mass[a], law.normal_stiffness, law.restitution);
        t_collision_min = std::min(
          t_collision_min,
          closures::collision_time(class_mass[a], law.normal_stiffness, eta_wall[a]));
      }
    dt_dem = t_collision_min / dem_steps_per_collision;
  }

  template <int dim>
  MPI_Comm
  DEMSolver<dim>::communicator() const
  {
    return tria.get_communicator();
  }

  template <int dim>
  double
  DEMSolver<dim>::particle_mass(const unsigned int density_class) const
  {
    return class_mass[density_class];
  }

  template <int dim>
  const Particles::ParticleHandler<dim, dim> &
  DEMSolver<dim>::particle_handler() const
  {
    return *handler;
  }

  template <int dim>
  Particles::ParticleHandler<dim, dim> &
  DEMSolver<dim>::particle_handler()
  {
    return *handler;
  }

  template <int dim>
  void
  DEMSolver<dim>::set_fluid_force_model(FluidForceModel<dim> *model)
  {
    fluid_model        = model;
    fluid_forces_stale = true;
  }

  // Cells whose particles may touch those of a given cell: all cells within
  // the contact range (two radii and the skin) of its bounding box, found by
  // a breadth-first search over vertex neighbours. On more than one rank,
  // the ghost layer must hold them all.
  template <int dim>
  void
  DEMSolver<dim>::build_cell_neighbourhoods()
  {
    const double range = 2. * max_radius + skin;
    const auto   vertex_to_cells = GridTools::vertex_to_cell_map(tria);

    cell_neighbourhood.assign(tria.n_active_cells(), {});
    cell_owner.assign(tria.n_active_cells(), numbers::invalid_unsigned_int);
    for (const auto &cell : tria.active_cell_iterators())
      if (!cell->is_artificial())
        cell_owner[cell->active_cell_index()] = cell->subdomain_id();
    bool                      needs_artificial = false;
    std::vector<bool>         seen(tria.n_active_cells(), false);
    std::vector<unsigned int> touched;
    for (const auto &cell : tria.active_cell_iterators())
      {
        if (!cell->is_locally_owned())
          continue;
        const auto box = cell->bounding_box();
        std::vector<unsigned int> &hood = cell_neighbourhood[cell->active_cell_index()];
        std::vector<typename Triangulation<dim>::active_cell_iterator> front{cell};
        seen[cell->active_cell_index()] = true;
        touched.assign(1, cell->active_cell_index());
        while (!front.empty())
          {
            std::vector<typename Triangulation<dim>::active_cell_iterator> next;
            for (const auto &c : front)
              for (const unsigned int v : c->vertex_indices())
                for (const auto &n : vertex_to_cells[c->vertex_index(v)])
                  {
                    if (seen[n->active_cell_index()])
                      continue;
                    seen[n->active_cell_index()] = true;
                    touched.push_back(n->active_cell_index());
                    if (box_distance(box, n->bounding_box()) >= range)
                      continue;
                    if (n->is_artificial())
                      {
                        needs_artificial = true;
                        continue;
                      }
                    hood.push_back(n->active_cell_index());
                    next.push_back(n);
                  }
            front.swap(next);
          }
        for (const unsigned int t : touched)
          seen[t] = false;
      }
    // A run without particles (a continuum-only bed) has no contacts.
    const bool has_particles = prm.number_per_density > 0;
    if (has_particles &&
        Utilities::MPI::logical_or(needs_artificial, tria.get_communicator()))
      throw RunError(
        "the DEM contact range (particle diameter + Verlet skin = " +
        std::to_string(range) +
        " m) reaches beyond the ghost cell layer: on several MPI ranks the "
        "cells must be at least that large (use a coarser mesh, a smaller "
        "'particles/verlet skin', or one rank)");
  }

  template <int dim>
  void
  DEMSolver<dim>::insert_random_particles(const double clearance)
  {
    insert_particles(random_particle_seeds<dim>(geometry, prm, clearance));
  }

  template <int dim>
  void
  DEMSolver<dim>::insert_particles(const std::vector<ParticleSeed<dim>> &seeds)
  {
    synchronize_handler();
    GridTools::Cache<dim, dim> cache(tria, mapping);
    const auto &owned_boxes = cache.get_locally_owned_cell_bounding_boxes_rtree();
    const types::particle_index first_id = handler->get_next_free_particle_index();
    std::vector<double> props(property::n_properties_with_history<dim>, 0.);
    unsigned int        n_inserted = 0;
    std::vector<std::pair<BoundingBox<dim>, typename Triangulation<dim>::active_cell_iterator>>
      near;
    for (unsigned int k = 0; k < seeds.size(); ++k)
      {
        const auto &s = seeds[k];
        AssertThrow(s.density_class < prm.n_classes(), ExcInternalError());
        // A point outside every owned cell's bounding box is not ours; the
        // search for it would fail only after visiting every cell (2 s of
        // case 1's start on two ranks, doc/performance.md). A point in
        // another rank's part may still lie in an artificial cell, where
        // the search can fail: such points are not ours either.
        near.clear();
        owned_boxes.query(boost::geometry::index::intersects(s.position),
                          std::back_inserter(near));
        if (near.empty())
          continue;
        std::pair<typename Triangulation<dim>::active_cell_iterator, Point<dim>>
          found;
        try
          {
            found =
              GridTools::find_active_cell_around_point(cache, s.position, near.front().second);
          }
        catch (...)
          {
            continue;
          }
        if (found.first.state() != IteratorState::valid ||
            !found.first->is_locally_owned())
          continue;
        ++n_inserted;
        std::fill(props.begin(), props.end(), 0.);
        props[property::diameter]      = prm.diameter;
        props[property::density]       = prm.densities[s.density_class];
        props[property::density_class] = s.density_class;
        for (unsigned int d = 0; d < dim; ++d)
          props[property::velocity_x + d] = s.velocity[d];
        for (unsigned int d = 0; d < RotationVector<dim>::dimension; ++d)
          props[property::angular_velocity_z + 1 - RotationVector<dim>::dimension + d] =
            s.angular_velocity[d];
        const double m = class_mass[s.density_class];
        for (unsigned int d = 0; d < dim; ++d)
          props[property::force_x + d] = m * gravity[d];
        for (unsigned int c = 0; c < property::contact_history_slots<dim>; ++c)
          props[property::n_properties + c * (1 + dim)] = -1.;
        handler->insert_particle(s.position, found.second, first_id + k,
                                 found.first,
                                 ArrayView<const double>(props.data(), props.size()));
      }
    handler->update_cached_numbers();
    if (Utilities::MPI::sum(n_inserted, tria.get_communicator()) != seeds.size())
      throw InputError("particles", "a particle position lies outside the mesh");
    rebuild_neighbour_lists();
    fluid_forces_stale = true;
  }


  template <int dim>
  void
  DEMSolver<dim>::rebuild_neighbour_lists()
  {
    synchronize_handler();
    handle_particles_outside_domain();
    sort_into_cells();
    load_arrays_from_handler();
    exchange_ghosts();

    std::vector<std::vector<unsigned int>> in_cell(tria.n_active_cells());
    // Per array index: the cell and the properties in the handler.
    std::vector<unsigned int>  cell_of(n_local_particles);
    std::vector<const double *> properties_of(n_local_particles);
    {
      unsigned int k = 0;
      for (auto p = handler->begin(); p != handler->end(); ++p, ++k)
        {
          const unsigned int i = array_index_of_handler_position[k];
          cell_of[i]           = p->get_surrounding_cell()->active_cell_index();
          properties_of[i]     = p->get_properties().data();
          in_cell[cell_of[i]].push_back(i);
        }
      for (unsigned int g = 0; g < ghost_cell.size(); ++g)
        in_cell[ghost_cell[g]].push_back(n_local_particles + g);
    }

    neighbour_begin.assign(n_local_particles + 1, 0);
    neighbour.clear();
    neighbour_elongation.clear();
    wall_elongation.assign(n_local_particles, {});
    std::vector<unsigned int> candidates;
    std::vector<std::pair<unsigned long long, Tensor<1, dim>>> history;
    for (unsigned int i = 0; i < n_local_particles; ++i)
      {
        const unsigned int c = cell_of[i];
        // The history of the contacts that persist, carried in the properties.
        const double *const props = properties_of[i];
        history.clear();
        for (unsigned int s = 0; s < property::contact_history_slots<dim>; ++s)
          {
            const double *slot = &props[property::n_properties + s * (1 + dim)];
            if (slot[0] < 0.)
              continue;
            Tensor<1, dim> xi;
            for (unsigned int d = 0; d < dim; ++d)
              xi[d] = slot[1 + d];
            history.emplace_back(static_cast<unsigned long long>(slot[0]), xi);
          }
        for (unsigned int w = 0; w < n_walls; ++w)
          for (unsigned int d = 0; d < dim; ++d)
            wall_elongation[i][w][d] =
              props[property::wall_history_begin<dim> + w * dim + d];
        candidates.clear();
        const auto add_from = [&](const unsigned int cell_index) {
          for (const unsigned int j : in_cell[cell_index])
            if (j != i)
              {
                const double reach = radius[i] + radius[j] + skin;
                if ((x[j] - x[i]).norm_square() < reach * reach)
                  candidates.push_back(j);
              }
        };
        add_from(c);
        for (const unsigned int n : cell_neighbourhood[c])
          add_from(n);
        std::sort(candidates.begin(), candidates.end(),
                  [&](const unsigned int a, const unsigned int b) {
                    return id[a] < id[b];
                  });
        for (const unsigned int j : candidates)
          {
            neighbour.push_back(j);
            const auto old = std::find_if(history.begin(), history.end(),
                                          [&](const auto &h) { return h.first == id[j]; });
            neighbour_elongation.push_back(old == history.end() ? Tensor<1, dim>() :
                                                                  old->second);
          }
        neighbour_begin[i + 1] = neighbour.size();
      }
    x_at_build.assign(x.begin(), x.begin() + n_local_particles);
    ++build_count;
  }


  template <int dim>
  void
  DEMSolver<dim>::compute_forces(const double h)
  {
    const auto        &law = prm.contact_law;
    const unsigned int nc  = prm.n_classes();
    if (fluid_model != nullptr)
      evaluate_fluid_forces();
    for (auto &f : wall_force_local)
      f = Tensor<1, dim>();

    for (unsigned int i = 0; i < n_local_particles; ++i)
      {
        Tensor<1, dim>      f = mass[i] * gravity;
        RotationVector<dim> t;
        for (unsigned int k = neighbour_begin[i]; k < neighbour_begin[i + 1]; ++k)
          {
            const unsigned int   j     = neighbour[k];
            const Tensor<1, dim> dx    = x[j] - x[i];
            const double         rsum  = radius[i] + radius[j];
            const double         dist2 = dx.norm_square();
            if (dist2 >= rsum * rsum)
              {
                neighbour_elongation[k] = Tensor<1, dim>();
                continue;
              }
            const double         dist = std::sqrt(dist2);
            const Tensor<1, dim> n    = dx / dist;
            const Tensor<1, dim> v_rel =
              (v[j] - rotation_velocity(omega[j], radius[j] * n)) -
              (v[i] + rotation_velocity(omega[i], radius[i] * n));
            const auto c = closures::linear_spring_dashpot(
              rsum - dist, n, v_rel, eta_pair[cls[i] * nc + cls[j]], law, h,
              neighbour_elongation[k]);
            f += c.normal + c.tangential;
            t += moment(radius[i] * n, c.tangential);
          }
        for (unsigned int w = 0; w < n_walls; ++w)
          {
            const auto [d, position, inward] = wall_plane<dim>(w, geometry);
            const double overlap = radius[i] - inward * (x[i][d] - position);
            if (overlap <= 0.)
              {
                wall_elongation[i][w] = Tensor<1, dim>();
                continue;
              }
            Tensor<1, dim> n;
            n[d] = -inward;
            const Tensor<1, dim> v_rel =
              -(v[i] + rotation_velocity(omega[i], radius[i] * n));
            const auto c = closures::linear_spring_dashpot(
              overlap, n, v_rel, eta_wall[cls[i]], law, h, wall_elongation[i][w]);
            f += c.normal + c.tangential;
            t += moment(radius[i] * n, c.tangential);
            wall_force_local[w] -= c.normal + c.tangential;
          }
        force[i]  = f;
        torque[i] = t;
      }
  }

  template <int dim>
  void
  DEMSolver<dim>::evaluate_fluid_forces()
  {
    fluid_forces.explicit_part.assign(n_local_particles, Tensor<1, dim>());
    fluid_forces.coefficient.assign(n_local_particles, 0.);
    fluid_forces.fluid_velocity.assign(n_local_particles, Tensor<1, dim>());
    fluid_model->evaluate(ParticleState<dim>{x, v, mass, cls, id}, fluid_forces);
  }

  // Half a velocity-Verlet kick; the fluid drag coefficient is implicit.
  // The fluid forces are kept apart from force[] (contacts and gravity), so
  // that the first kick after the fields changed already feels the new
  // fields' explicit part (the pressure force) too.
  template <int dim>
  void
  DEMSolver<dim>::kick(const double h)
  {
    for (unsigned int i = 0; i < n_local_particles; ++i)
      {
        const double inv_m = 1. / mass[i];
        if (fluid_model != nullptr)
          {
            const double a = 0.5 * h * fluid_forces.coefficient[i] * inv_m;
            v[i] = (v[i] + 0.5 * h * inv_m * (force[i] + fluid_forces.explicit_part[i]) +
                    a * fluid_forces.fluid_velocity[i]) /
                   (1. + a);
          }
        else
          v[i] += (0.5 * h * inv_m) * force[i];
        omega[i] += (0.5 * h / class_inertia[cls[i]]) * torque[i];
      }
    if (fluid_model != nullptr)
      fluid_model->record_kick(v, 0.5 * h);
  }

  template <int dim>
  void
  DEMSolver<dim>::step(const double h)
  {
    handler_in_sync = false;
    kick(h);
    double max_move2 = 0.;
    for (unsigned int i = 0; i < n_local_particles; ++i)
      {
        x[i] += h * v[i];
        max_move2 = std::max(max_move2, (x[i] - x_at_build[i]).norm_square());
      }
    // The lists hold while no particle has moved half the skin since they
    // were built; the rebuild is collective, so all ranks decide on the
    // largest move of any.
    if (displacement_with_ghosts)
      {
        // The refresh is wasted when a rebuild follows: one step in hundreds.
        max_move2 = update_ghosts(max_move2);
        if (4. * max_move2 > skin * skin)
          rebuild_neighbour_lists();
      }
    else
      {
        if (n_ranks > 1)
          max_move2 = Utilities::MPI::max(max_move2, tria.get_communicator());
        if (4. * max_move2 > skin * skin)
          rebuild_neighbour_lists();
        else
          update_ghosts(max_move2);
      }
    compute_forces(h);
    kick(h);
    ++step_count;
  }

  template <int dim>
  void
  DEMSolver<dim>::advance_to(const double t_end)
  {
    const double span = t_end - current_time;
    if (span <= 0.)
      return;
    // The margin absorbs round-off in span/dt_dem, so that a span of one
    // DEM step is one step.
    const unsigned long long n = std::max<unsigned long long>(
      1, static_cast<unsigned long long>(std::ceil(span / dt_dem - 1e-9)));
    const double h = span / n;
    if (fluid_model != nullptr && fluid_forces_stale)
      {
        evaluate_fluid_forces();
        fluid_forces_stale = false;
      }
    for (unsigned long long s = 0; s < n; ++s)
      step(h);
    current_time = t_end;
  }

  template <int dim>
  unsigned int
  DEMSolver<dim>::n_particles() const
  {
    return handler->n_global_particles();
  }

  template <int dim>
  unsigned int
  DEMSolver<dim>::n_history_overflows() const
  {
    return Utilities::MPI::sum(history_overflow_count, tria.get_communicator());
  }

  template <int dim>
  unsigned int
  DEMSolver<dim>::n_removed_particles() const
  {
    return removed_count;
  }

  template <int dim>
  double
  DEMSolver<dim>::kinetic_energy() const
  {
    double e = 0.;
    for (unsigned int i = 0; i < n_local_particles; ++i)
      e += 0.5 * mass[i] * v[i].norm_square() +
           0.5 * class_inertia[cls[i]] * omega[i].norm_square();
    return Utilities::MPI::sum(e, tria.get_communicator());
  }

  template <int dim>
  std::vector<double>
  DEMSolver<dim>::mean_height_per_class() const
  {
    const unsigned int  nc = prm.n_classes();
    std::vector<double> sum(2 * nc, 0.);
    for (unsigned int i = 0; i < n_local_particles; ++i)
      {
        sum[cls[i]] += x[i][dim - 1];
        sum[nc + cls[i]] += 1.;
      }
    Utilities::MPI::sum(sum, tria.get_communicator(), sum);
    std::vector<double> mean(nc);
    for (unsigned int c = 0; c < nc; ++c)
      mean[c] = sum[nc + c] > 0 ? sum[c] / sum[nc + c] :
                                  std::numeric_limits<double>::quiet_NaN();
    return mean;
  }

  template <int dim>
  Tensor<1, dim>
  DEMSolver<dim>::wall_force(const unsigned int w) const
  {
    return Utilities::MPI::sum(wall_force_local[w], tria.get_communicator());
  }

  template class DEMSolver<2>;
  template class DEMSolver<3>;
} // namespace flotsam::dem

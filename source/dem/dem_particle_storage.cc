// Where the particles live: the handler (which owns them between steps,
// through mesh changes and checkpoints) and the DEM's flat arrays (which the
// contact loop reads), kept in step, and the ghost copies of the particles
// near other ranks. The contact mechanics and the integrator are in
// dem_solver.cc.
#include <deal.II/base/mpi.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/particles/particle_handler.h>
#include <deal.II/particles/property_pool.h>

#include <flotsam/core/bed_geometry.h>
#include <flotsam/core/input_error.h>
#include <flotsam/dem/dem_solver.h>
#include <flotsam/dem/particle_property.h>
#include <flotsam/io/cell_records.h>

#include <algorithm>
#include <map>
#include <sstream>
#include <string>

namespace flotsam::dem
{
  using namespace dealii;

  namespace
  {
    // The motion of one particle as it travels to a ghost copy.
  template <int dim>
  void
  pack_motion(const Point<dim>          &x,
              const Tensor<1, dim>      &v,
              const RotationVector<dim> &w,
              std::vector<double>       &buffer)
  {
    for (unsigned int d = 0; d < dim; ++d)
      buffer.push_back(x[d]);
    for (unsigned int d = 0; d < dim; ++d)
      buffer.push_back(v[d]);
    for (unsigned int d = 0; d < RotationVector<dim>::dimension; ++d)
      buffer.push_back(w[d]);
  }

  template <int dim>
  const double *
  unpack_motion(const double        *b,
                Point<dim>          &x,
                Tensor<1, dim>      &v,
                RotationVector<dim> &w)
  {
    for (unsigned int d = 0; d < dim; ++d)
      x[d] = *b++;
    for (unsigned int d = 0; d < dim; ++d)
      v[d] = *b++;
    for (unsigned int d = 0; d < RotationVector<dim>::dimension; ++d)
      w[d] = *b++;
    return b;
  }
  } // namespace

  // Particles outside the box (only the open top can be crossed
  // physically): stop with a message, or remove them if allowed.
  template <int dim>
  void
  DEMSolver<dim>::handle_particles_outside_domain()
  {
    std::vector<typename Particles::ParticleHandler<dim, dim>::particle_iterator>
                       outside;
    std::ostringstream what;
    bool               through_top_only = true;
    for (auto p = handler->begin(); p != handler->end(); ++p)
      {
        const Point<dim> &q      = p->get_location();
        bool              inside = true;
        for (unsigned int d = 0; d < dim; ++d)
          if (q[d] < 0. || q[d] > geometry.extent<dim>(d))
            {
              inside = false;
              if (!(d == dim - 1 && q[d] > geometry.height))
                through_top_only = false;
            }
        if (!inside)
          {
            outside.push_back(p);
            what << "  particle " << p->get_id() << " (density "
                 << p->get_properties()[property::density] << " kg/m^3) at "
                 << q << '\n';
          }
      }
    const unsigned int n_outside =
      Utilities::MPI::sum<unsigned int>(outside.size(), tria.get_communicator());
    if (n_outside == 0)
      return;
    const bool top_only =
      !Utilities::MPI::logical_or(!through_top_only, tria.get_communicator());
    if (!(prm.allow_removal && top_only))
      {
        const auto all = Utilities::MPI::all_gather(tria.get_communicator(), what.str());
        std::string list;
        for (const auto &s : all)
          list += s;
        std::ostringstream msg;
        msg << n_outside << " particle(s) left the domain at t = " << current_time
            << " s" << (top_only ? " through the open top" : "")
            << ":\n"
            << list
            << (top_only ? "set 'particles/allow removal = true' to remove such "
                           "particles and go on" :
                           "a particle crossed a wall: the DEM time step is too "
                           "large for the contact stiffness, or the input is "
                           "inconsistent");
        throw RunError(msg.str());
      }
    removed_count += n_outside;
    handler->remove_particles(outside);
    handler->update_cached_numbers();
  }

  template <int dim>
  void
  DEMSolver<dim>::synchronize_handler()
  {
    if (handler_in_sync)
      return;
    unsigned int k = 0;
    for (auto p = handler->begin(); p != handler->end(); ++p, ++k)
      {
        const unsigned int i = array_index_of_handler_position[k];
        p->set_location(x[i]);
        auto props = p->get_properties();
        for (unsigned int d = 0; d < dim; ++d)
          {
            props[property::velocity_x + d] = v[i][d];
            props[property::force_x + d]    = force[i][d];
          }
        constexpr unsigned int nr = RotationVector<dim>::dimension;
        for (unsigned int d = 0; d < nr; ++d)
          {
            props[property::angular_velocity_z + 1 - nr + d] = omega[i][d];
            props[property::torque_z + 1 - nr + d]           = torque[i][d];
          }

        // Contact history: the active contacts, largest elongation first if
        // they do not all fit.
        std::vector<unsigned int> active;
        for (unsigned int k = neighbour_begin[i]; k < neighbour_begin[i + 1]; ++k)
          if (neighbour_elongation[k].norm_square() > 0.)
            active.push_back(k);
        constexpr unsigned int slots = property::contact_history_slots<dim>;
        if (active.size() > slots)
          {
            std::sort(active.begin(), active.end(), [&](const unsigned a, const unsigned b) {
              return neighbour_elongation[a].norm_square() >
                     neighbour_elongation[b].norm_square();
            });
            history_overflow_count += active.size() - slots;
            active.resize(slots);
          }
        for (unsigned int c = 0; c < slots; ++c)
          {
            double *slot = &props[property::n_properties + c * (1 + dim)];
            slot[0]      = c < active.size() ? id[neighbour[active[c]]] : -1.;
            for (unsigned int d = 0; d < dim; ++d)
              slot[1 + d] = c < active.size() ? neighbour_elongation[active[c]][d] : 0.;
          }
        for (unsigned int w = 0; w < n_walls; ++w)
          for (unsigned int d = 0; d < dim; ++d)
            props[property::wall_history_begin<dim> + w * dim + d] =
              wall_elongation[i][w][d];
      }
    handler_in_sync = true;
  }

  template <int dim>
  void
  DEMSolver<dim>::load_arrays_from_handler()
  {
    n_local_particles = handler->n_locally_owned_particles();
    const unsigned int n = n_local_particles;
    // The arrays in the order of the ids, not of the handler, whose order
    // follows the history of its re-sorts: sums over the particles (the
    // deposit onto the fields, the diagnostics) are then the same whenever
    // the lists were last rebuilt, and a checkpoint, which rebuilds them,
    // does not change the run.
    std::vector<std::pair<unsigned long long, unsigned int>> by_id;
    by_id.reserve(n);
    unsigned int k = 0;
    for (auto p = handler->begin(); p != handler->end(); ++p, ++k)
      by_id.emplace_back(p->get_id(), k);
    std::sort(by_id.begin(), by_id.end());
    array_index_of_handler_position.resize(n);
    for (unsigned int i = 0; i < n; ++i)
      array_index_of_handler_position[by_id[i].second] = i;

    x.resize(n);
    v.resize(n);
    omega.resize(n);
    radius.resize(n);
    mass.resize(n);
    cls.resize(n);
    id.resize(n);
    force.resize(n);
    torque.resize(n);
    constexpr unsigned int nr = RotationVector<dim>::dimension;
    k                         = 0;
    for (auto p = handler->begin(); p != handler->end(); ++p, ++k)
      {
        const unsigned int i     = array_index_of_handler_position[k];
        const auto         props = p->get_properties();
        x[i]                     = p->get_location();
        for (unsigned int d = 0; d < dim; ++d)
          {
            v[i][d]     = props[property::velocity_x + d];
            force[i][d] = props[property::force_x + d];
          }
        for (unsigned int d = 0; d < nr; ++d)
          {
            omega[i][d]  = props[property::angular_velocity_z + 1 - nr + d];
            torque[i][d] = props[property::torque_z + 1 - nr + d];
          }
        radius[i] = 0.5 * props[property::diameter];
        cls[i]    = static_cast<unsigned int>(props[property::density_class]);
        id[i]     = p->get_id();
        mass[i]   = class_mass[cls[i]];
      }
  }

  template <int dim>
  void
  DEMSolver<dim>::update_cell_association()
  {
    rebuild_neighbour_lists();
    fluid_forces_stale = true;
  }

  template <int dim>
  void
  DEMSolver<dim>::prepare_for_mesh_change()
  {
    synchronize_handler();
    handle_particles_outside_domain();
    sort_into_cells();
  }

  template <int dim>
  void
  DEMSolver<dim>::prepare_for_checkpoint(const std::string &records)
  {
    prepare_for_mesh_change();
    // The checkpoint holds the sum over the ranks; rank 0 carries it on.
    const unsigned int overflows = n_history_overflows();
    history_overflow_count =
      Utilities::MPI::this_mpi_process(tria.get_communicator()) == 0 ? overflows : 0;
    if (io::mesh_carries_checkpoint_data(tria))
      handler->prepare_for_serialization();
    else
      // As deal.II packs them for the mesh's data: the particles of a cell
      // one after the other, in the handler's order.
      io::write_cell_records<dim>(records, tria, [&](const auto &cell) {
        std::vector<char> bytes;
        for (const auto &particle : handler->particles_in_cell(cell))
          {
            const std::size_t end = bytes.size();
            bytes.resize(end + particle.serialized_size_in_bytes());
            particle.write_particle_data_to_memory(bytes.data() + end);
          }
        return bytes;
      });
  }

  template <int dim>
  void
  DEMSolver<dim>::continue_after_checkpoint()
  {
    reinit_after_mesh_change();
  }

  template <int dim>
  void
  DEMSolver<dim>::resume_from_checkpoint(const std::string &records)
  {
    if (Utilities::MPI::this_mpi_process(tria.get_communicator()) != 0)
      history_overflow_count = 0;
    if (io::mesh_carries_checkpoint_data(tria))
      handler->deserialize();
    else
      {
        Particles::PropertyPool<dim, dim> read(handler->n_properties_per_particle());
        io::read_cell_records<dim>(records, tria, [&](const auto &cell, const auto &bytes) {
          const void *data = bytes.data();
          while (data < bytes.data() + bytes.size())
            handler->insert_particle(Particles::Particle<dim, dim>(data, &read), cell);
        });
        handler->update_cached_numbers();
      }
    handler_in_sync = true;
    // The lists of the checkpoint's run, rebuilt: not a build of this run
    // (the count is in the checkpoint, which must be the uninterrupted run's).
    const unsigned int builds = build_count;
    reinit_after_mesh_change();
    build_count = builds;
  }

  // deal.II 9.4 can drop a particle whose reference coordinates round to just
  // outside every cell (e.g. exactly on a face): never silently.
  template <int dim>
  void
  DEMSolver<dim>::sort_into_cells()
  {
    const auto before = Utilities::MPI::sum<unsigned long long>(
      handler->n_locally_owned_particles(), tria.get_communicator());
    handler->sort_particles_into_subdomains_and_cells();
    const auto after = handler->n_global_particles();
    if (after != before)
      throw RunError(std::to_string(before - after) +
                     " particle(s) could not be located in any cell at t = " +
                     std::to_string(current_time) +
                     " s (on a cell face, within round-off of the mesh)");
  }

  template <int dim>
  void
  DEMSolver<dim>::reinit_after_mesh_change()
  {
    // prepare_for_mesh_change() wrote the state, contact history included,
    // into the handler, which carried it through the mesh change.
    AssertThrow(handler_in_sync, ExcInternalError());
    build_cell_neighbourhoods();
    rebuild_neighbour_lists();
    fluid_forces_stale = true;
  }

  // Each local particle goes to every rank owning a cell within contact
  // range of its cell; the receiver files it under that (ghost) cell.
  template <int dim>
  void
  DEMSolver<dim>::exchange_ghosts()
  {
    ghost_send_list.clear();
    ghost_cell.clear();
    ghost_receive_counts.clear();
    if (n_ranks == 1)
      return;
    const unsigned int     me = tria.locally_owned_subdomain();
    constexpr unsigned int nr = RotationVector<dim>::dimension;
    std::map<unsigned int, std::vector<double>> send;
    std::vector<unsigned int>                   ranks;
    unsigned int                                k = 0;
    for (auto p = handler->begin(); p != handler->end(); ++p, ++k)
      {
        const unsigned int i    = array_index_of_handler_position[k];
        const auto         cell = p->get_surrounding_cell();
        ranks.clear();
        for (const unsigned int n : cell_neighbourhood[cell->active_cell_index()])
          if (cell_owner[n] != me)
            ranks.push_back(cell_owner[n]);
        std::sort(ranks.begin(), ranks.end());
        ranks.erase(std::unique(ranks.begin(), ranks.end()), ranks.end());
        const auto cell_id = cell->id().template to_binary<dim>();
        for (const unsigned int r : ranks)
          {
            ghost_send_list[r].push_back(i);
            auto &buffer = send[r];
            buffer.push_back(id[i]);
            buffer.insert(buffer.end(), cell_id.begin(), cell_id.end());
            buffer.push_back(cls[i]);
            buffer.push_back(radius[i]);
            pack_motion<dim>(x[i], v[i], omega[i], buffer);
          }
      }
    const auto received = Utilities::MPI::some_to_some(tria.get_communicator(), send);
    constexpr unsigned int stride = 1 + 4 + 2 + 2 * dim + nr;
    for (const auto &[rank, buffer] : received)
      ghost_receive_counts.emplace_back(rank, buffer.size() / stride);
    displacement_with_ghosts =
      Utilities::MPI::min(static_cast<unsigned int>(ghost_send_list.size() == n_ranks - 1 &&
                                                    ghost_receive_counts.size() == n_ranks - 1),
                          tria.get_communicator()) == 1;
    ghost_send_buffers.resize(ghost_send_list.size());
    ghost_receive_buffers.resize(ghost_receive_counts.size());
    for (const auto &[rank, buffer] : received)
      for (unsigned int k = 0; k + stride <= buffer.size(); k += stride)
        {
          const double *b = &buffer[k];
          id.push_back(static_cast<unsigned long long>(b[0]));
          CellId::binary_type cell_id;
          for (unsigned int c = 0; c < 4; ++c)
            cell_id[c] = static_cast<unsigned int>(b[1 + c]);
          ghost_cell.push_back(
            tria.create_cell_iterator(CellId(cell_id))->active_cell_index());
          cls.push_back(static_cast<unsigned int>(b[5]));
          radius.push_back(b[6]);
          Point<dim>          xi;
          Tensor<1, dim>      vi;
          RotationVector<dim> wi;
          unpack_motion<dim>(b + 7, xi, vi, wi);
          x.push_back(xi);
          v.push_back(vi);
          omega.push_back(wi);
        }
  }

  // Same senders, receivers and order as the last exchange_ghosts(), so
  // each side knows whom it talks to and how much: plain point-to-point
  // messages, without some_to_some()'s discovery of the pattern, its
  // barrier and its serialisation, which cost a few microseconds a step on
  // every rank (doc/performance.md, "Ghost refresh without discovery").
  template <int dim>
  double
  DEMSolver<dim>::update_ghosts(const double move2)
  {
    if (n_ranks == 1)
      return move2;
    constexpr unsigned int nr       = RotationVector<dim>::dimension;
    constexpr unsigned int per_ghost = 2 * dim + nr;
    const MPI_Comm         comm     = tria.get_communicator();
    // Any tag will do: every message of the refresh is received before it
    // returns, and no other traffic of this communicator is in flight.
    constexpr int tag = 4711;
    std::vector<MPI_Request> requests;
    requests.reserve(ghost_receive_counts.size() + ghost_send_list.size());
    for (unsigned int r = 0; r < ghost_receive_counts.size(); ++r)
      {
        auto &buffer = ghost_receive_buffers[r];
        buffer.resize(ghost_receive_counts[r].second * per_ghost + 1);
        requests.emplace_back();
        const int ierr = MPI_Irecv(buffer.data(), buffer.size(), MPI_DOUBLE,
                                   ghost_receive_counts[r].first, tag, comm, &requests.back());
        AssertThrowMPI(ierr);
      }
    unsigned int s = 0;
    for (const auto &[rank, particles] : ghost_send_list)
      {
        auto &buffer = ghost_send_buffers[s++];
        buffer.clear();
        for (const unsigned int i : particles)
          pack_motion<dim>(x[i], v[i], omega[i], buffer);
        buffer.push_back(move2);
        requests.emplace_back();
        const int ierr =
          MPI_Isend(buffer.data(), buffer.size(), MPI_DOUBLE, rank, tag, comm, &requests.back());
        AssertThrowMPI(ierr);
      }
    const int ierr = MPI_Waitall(requests.size(), requests.data(), MPI_STATUSES_IGNORE);
    AssertThrowMPI(ierr);
    unsigned int g       = n_local_particles;
    double       largest = move2;
    for (const auto &buffer : ghost_receive_buffers)
      {
        const double *end = buffer.data() + buffer.size() - 1;
        for (const double *b = buffer.data(); b < end; ++g)
          b = unpack_motion<dim>(b, x[g], v[g], omega[g]);
        largest = std::max(largest, *end);
      }
    return largest;
  }

  template void DEMSolver<2>::handle_particles_outside_domain();
  template void DEMSolver<2>::synchronize_handler();
  template void DEMSolver<2>::load_arrays_from_handler();
  template void DEMSolver<2>::update_cell_association();
  template void DEMSolver<2>::prepare_for_mesh_change();
  template void DEMSolver<2>::prepare_for_checkpoint(const std::string &);
  template void DEMSolver<2>::continue_after_checkpoint();
  template void DEMSolver<2>::resume_from_checkpoint(const std::string &);
  template void DEMSolver<2>::sort_into_cells();
  template void DEMSolver<2>::reinit_after_mesh_change();
  template void DEMSolver<2>::exchange_ghosts();
  template double DEMSolver<2>::update_ghosts(double);
  template void DEMSolver<3>::handle_particles_outside_domain();
  template void DEMSolver<3>::synchronize_handler();
  template void DEMSolver<3>::load_arrays_from_handler();
  template void DEMSolver<3>::update_cell_association();
  template void DEMSolver<3>::prepare_for_mesh_change();
  template void DEMSolver<3>::prepare_for_checkpoint(const std::string &);
  template void DEMSolver<3>::continue_after_checkpoint();
  template void DEMSolver<3>::resume_from_checkpoint(const std::string &);
  template void DEMSolver<3>::sort_into_cells();
  template void DEMSolver<3>::reinit_after_mesh_change();
  template void DEMSolver<3>::exchange_ghosts();
  template double DEMSolver<3>::update_ghosts(double);
} // namespace flotsam::dem

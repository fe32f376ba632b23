#include <deal.II/base/data_out_base.h>
#include <deal.II/base/hdf5.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/lac/vector.h>

#include <deal.II/numerics/data_out.h>

#include <deal.II/particles/data_out.h>
#include <deal.II/particles/particle_handler.h>

#include <flotsam/dem/particle_property.h>
#include <flotsam/io/snapshot_writer.h>

#include <cmath>
#include <fstream>

namespace flotsam::io
{
  using namespace dealii;

  template <int dim>
  SnapshotWriter<dim>::SnapshotWriter(const std::string &directory,
                                      const double       slab_thickness)
    : directory(directory)
    , slab_thickness(slab_thickness)
  {}

  template <int dim>
  SnapshotWriter<dim>::~SnapshotWriter() = default;

  template <int dim>
  void
  SnapshotWriter<dim>::write(
    const double                                          time,
    const parallel::distributed::Triangulation<dim, dim> &tria,
    const Particles::ParticleHandler<dim, dim>           &particles,
    const FieldHook                                      &add_fields,
    const ParticleForceHook                              &fluid_forces)
  {
    write_fields(time, tria, particles, add_fields);
    write_particles(time, tria, particles, fluid_forces);
    ++counter;
  }

  template <int dim>
  void
  SnapshotWriter<dim>::write_fields(
    const double                                          time,
    const parallel::distributed::Triangulation<dim, dim> &tria,
    const Particles::ParticleHandler<dim, dim>           &particles,
    const FieldHook                                      &add_fields)
  {
    const MPI_Comm comm = tria.get_communicator();
    // Cell-wise particle count and volume fraction (particle volume per cell
    // volume; per slab thickness in 2D).
    Vector<float> count(tria.n_active_cells()), eps_p(tria.n_active_cells()),
      rank(tria.n_active_cells());
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const unsigned int c = cell->active_cell_index();
          double             volume = 0.;
          for (const auto &p : particles.particles_in_cell(cell))
            {
              const double d = p.get_properties()[dem::property::diameter];
              volume += M_PI / 6. * d * d * d;
            }
          count[c] = particles.n_particles_in_cell(cell);
          eps_p[c] = volume / (cell->measure() * (dim == 2 ? slab_thickness : 1.));
          rank[c]  = tria.locally_owned_subdomain();
        }

    DataOut<dim> data_out;
    data_out.attach_triangulation(tria);
    data_out.add_data_vector(count, "particles_per_cell", DataOut<dim>::type_cell_data);
    data_out.add_data_vector(eps_p, "eps_p_cellwise", DataOut<dim>::type_cell_data);
    data_out.add_data_vector(rank, "mpi_rank", DataOut<dim>::type_cell_data);
    if (add_fields)
      add_fields(data_out);
    data_out.build_patches();

    const std::string vtu = data_out.write_vtu_with_pvtu_record(
      directory + "/", "solution", counter, comm, 5);
    field_records.emplace_back(time, vtu);
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      {
        std::ofstream pvd(directory + "/solution.pvd");
        DataOutBase::write_pvd_record(pvd, field_records);
      }

    DataOutBase::DataOutFilter filter(
      DataOutBase::DataOutFilterFlags(/*filter_duplicate_vertices=*/false,
                                      /*xdmf_hdf5_output=*/true));
    data_out.write_filtered_data(filter);
    const std::string h5 = "solution_" + Utilities::int_to_string(counter, 5) + ".h5";
    data_out.write_hdf5_parallel(filter, directory + "/" + h5, comm);
    xdmf_entries.push_back(data_out.create_xdmf_entry(filter, h5, time, comm));
    data_out.write_xdmf_file(xdmf_entries, directory + "/solution.xdmf", comm);
  }

  template <int dim>
  void
  SnapshotWriter<dim>::write_particles(
    const double                                          time,
    const parallel::distributed::Triangulation<dim, dim> &tria,
    const Particles::ParticleHandler<dim, dim>           &particles,
    const ParticleForceHook                              &fluid_forces)
  {
    const MPI_Comm comm = tria.get_communicator();
    using namespace dem::property;

    // deal.II wants a name for every property slot; the contact-history
    // slots are written too, as plain numbers.
    const unsigned int       n_slots = n_properties_with_history<dim>;
    std::vector<std::string> names(n_slots);
    for (unsigned int k = n_properties; k < n_slots; ++k)
      names[k] = "contact_history_" + std::to_string(k - n_properties);
    std::vector<DataComponentInterpretation::DataComponentInterpretation>
      interpretation(n_slots, DataComponentInterpretation::component_is_scalar);
    names[diameter]      = "diameter";
    names[density]       = "density";
    names[density_class] = "density_class";
    for (const auto &[first, name] :
         {std::pair<unsigned int, std::string>{velocity_x, "velocity"},
          {angular_velocity_x, "angular_velocity"},
          {force_x, "force"},
          {torque_x, "torque"}})
      for (unsigned int d = 0; d < 3; ++d)
        {
          names[first + d] = name;
          interpretation[first + d] =
            DataComponentInterpretation::component_is_part_of_vector;
        }
    Particles::DataOut<dim, dim> particle_out;
    particle_out.build_patches(particles, names, interpretation);
    const std::string vtu = particle_out.write_vtu_with_pvtu_record(
      directory + "/", "particles", counter, comm, 5);
    particle_records.emplace_back(time, vtu);

    // HDF5: gathered on rank 0, one group per snapshot.
    std::vector<double> local;
    for (const auto &p : particles)
      {
        const auto props = p.get_properties();
        local.push_back(p.get_id());
        local.push_back(props[density_class]);
        for (unsigned int d = 0; d < 3; ++d)
          local.push_back(d < dim ? p.get_location()[d] : 0.);
        for (unsigned int d = 0; d < 3; ++d)
          local.push_back(props[velocity_x + d]);
        for (unsigned int d = 0; d < 3; ++d)
          local.push_back(props[force_x + d]);
        std::array<Tensor<1, dim>, 3> f;
        if (!fluid_forces || !fluid_forces(p.get_id(), f))
          f = {};
        for (const auto &part : f)
          for (unsigned int d = 0; d < 3; ++d)
            local.push_back(d < dim ? part[d] : 0.);
      }
    const auto all = Utilities::MPI::gather(comm, local, 0);
    if (Utilities::MPI::this_mpi_process(comm) != 0)
      return;

    std::ofstream pvd(directory + "/particles.pvd");
    DataOutBase::write_pvd_record(pvd, particle_records);

    const std::vector<std::string> dataset_names = {
      "id", "density_class", "position", "velocity", "force",
      "gas_drag", "medium_drag", "pressure_force"};
    constexpr unsigned int   stride = 2 + 6 * 3;
    std::vector<std::vector<double>> columns(dataset_names.size());
    for (const auto &chunk : all)
      for (unsigned int k = 0; k + stride <= chunk.size(); k += stride)
        {
          columns[0].push_back(chunk[k]);
          columns[1].push_back(chunk[k + 1]);
          for (unsigned int c = 2; c < columns.size(); ++c)
            for (unsigned int d = 0; d < 3; ++d)
              columns[c].push_back(chunk[k + 2 + 3 * (c - 2) + d]);
        }
    const std::string filename = directory + "/particles.h5";
    HDF5::File        file(filename,
                    counter == 0 ? HDF5::File::FileAccessMode::create :
                                   HDF5::File::FileAccessMode::open);
    auto group = file.create_group("snapshot_" + Utilities::int_to_string(counter, 5));
    group.set_attribute("time", time);
    const hsize_t n = columns[0].size();
    for (unsigned int c = 0; c < columns.size(); ++c)
      {
        const std::vector<hsize_t> dims =
          (c < 2) ? std::vector<hsize_t>{n} : std::vector<hsize_t>{n, 3};
        if (n == 0)
          continue;
        auto dataset = group.create_dataset<double>(dataset_names[c], dims);
        dataset.write(columns[c]);
      }
  }

  template class SnapshotWriter<2>;
  template class SnapshotWriter<3>;
} // namespace flotsam::io

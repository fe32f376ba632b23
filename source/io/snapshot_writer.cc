#include <deal.II/base/data_out_base.h>
#include <deal.II/base/hdf5.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/lac/vector.h>

#include <deal.II/numerics/data_out.h>

#include <deal.II/particles/particle_handler.h>

#include <flotsam/dem/particle_property.h>
#include <flotsam/io/snapshot_writer.h>

#include <flotsam/core/input_error.h>

#include <hdf5.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace flotsam::io
{
  using namespace dealii;

  namespace
  {
    // One point patch per particle: id, diameter, density, class, then
    // velocity, angular velocity, contact+gravity force, torque and the three
    // fluid forces as 3-vectors (the fluid forces' third component is 0 in 2D).
    template <int dim>
    class ParticlePatches : public DataOutInterface<0, dim>
    {
    public:
      void
      add(const Point<dim> &location, const std::vector<float> &values)
      {
        AssertDimension(values.size(), get_dataset_names().size());
        DataOutBase::Patch<0, dim> patch;
        patch.vertices[0] = location;
        patch.patch_index = patches.size();
        patch.data.reinit(values.size(), 1);
        for (unsigned int c = 0; c < values.size(); ++c)
          patch.data(c, 0) = values[c];
        patches.push_back(std::move(patch));
      }

    private:
      static constexpr unsigned int n_scalars = 4;
      static inline const std::vector<std::string> vector_names = {
        "velocity", "angular_velocity", "force", "torque", "gas_drag", "medium_drag",
        "pressure_force"};

      const std::vector<DataOutBase::Patch<0, dim>> &
      get_patches() const override
      {
        return patches;
      }

      std::vector<std::string>
      get_dataset_names() const override
      {
        std::vector<std::string> names = {"id", "diameter", "density", "density_class"};
        for (const auto &name : vector_names)
          names.insert(names.end(), 3, name);
        return names;
      }

      std::vector<
        std::tuple<unsigned int,
                   unsigned int,
                   std::string,
                   DataComponentInterpretation::DataComponentInterpretation>>
      get_nonscalar_data_ranges() const override
      {
        std::vector<
          std::tuple<unsigned int,
                     unsigned int,
                     std::string,
                     DataComponentInterpretation::DataComponentInterpretation>>
          ranges;
        for (unsigned int v = 0; v < vector_names.size(); ++v)
          ranges.emplace_back(n_scalars + 3 * v,
                              n_scalars + 3 * v + 2,
                              vector_names[v],
                              DataComponentInterpretation::component_is_part_of_vector);
        return ranges;
      }

      std::vector<DataOutBase::Patch<0, dim>> patches;
    };
  } // namespace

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

    // The fluid forces live in the coupling, not in the particle properties,
    // so the VTU patches are built here instead of by Particles::DataOut.
    ParticlePatches<dim> particle_out;
    for (const auto &p : particles)
      {
        const auto                    props = p.get_properties();
        std::array<Tensor<1, dim>, 3> fluid{};
        if (fluid_forces)
          fluid_forces(p.get_id(), fluid);
        std::vector<float> values = {float(p.get_id()),
                                     float(props[diameter]),
                                     float(props[density]),
                                     float(props[density_class])};
        for (const unsigned int first : {velocity_x, angular_velocity_x, force_x, torque_x})
          for (unsigned int d = 0; d < 3; ++d)
            values.push_back(props[first + d]);
        for (const auto &part : fluid)
          for (unsigned int d = 0; d < 3; ++d)
            values.push_back(d < dim ? part[d] : 0.);
        particle_out.add(p.get_location(), values);
      }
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

  template <int dim>
  void
  SnapshotWriter<dim>::discard_snapshots_after_checkpoint() const
  {
    const std::string filename = directory + "/particles.h5";
    if (!std::filesystem::exists(filename))
      return;
    const hid_t file = H5Fopen(filename.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    if (file < 0)
      throw RunError("cannot open '" + filename + "' to resume");
    for (unsigned int k = counter;; ++k)
      {
        const std::string group = "snapshot_" + Utilities::int_to_string(k, 5);
        if (H5Lexists(file, group.c_str(), H5P_DEFAULT) <= 0)
          break;
        H5Ldelete(file, group.c_str(), H5P_DEFAULT);
      }
    H5Fclose(file);
  }

  template class SnapshotWriter<2>;
  template class SnapshotWriter<3>;
} // namespace flotsam::io

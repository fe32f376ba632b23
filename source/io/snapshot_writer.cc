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

#include <array>
#include <cmath>
#include <iomanip>
#include <sstream>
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
                                      const double       slab_thickness,
                                      const bool         write_vtu,
                                      const bool         write_hdf5)
    : directory(directory)
    , slab_thickness(slab_thickness)
    , vtu(write_vtu)
    , hdf5(write_hdf5)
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

    if (vtu)
      {
        const std::string record = data_out.write_vtu_with_pvtu_record(
          directory + "/", "solution", counter, comm, 5);
        field_records.emplace_back(time, record);
        if (Utilities::MPI::this_mpi_process(comm) == 0)
          {
            std::ofstream pvd(directory + "/solution.pvd");
            DataOutBase::write_pvd_record(pvd, field_records);
          }
      }
    if (!hdf5)
      return;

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
    if (vtu)
      write_particle_vtu(time, comm, particles, fluid_forces);
    if (hdf5)
      write_particle_hdf5(time, comm, particles, fluid_forces);
  }

  template <int dim>
  void
  SnapshotWriter<dim>::write_particle_vtu(const double                                time,
                                          const MPI_Comm                              comm,
                                          const Particles::ParticleHandler<dim, dim> &particles,
                                          const ParticleForceHook &fluid_forces)
  {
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
    const std::string record = particle_out.write_vtu_with_pvtu_record(
      directory + "/", "particles", counter, comm, 5);
    particle_records.emplace_back(time, record);
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      {
        std::ofstream pvd(directory + "/particles.pvd");
        DataOutBase::write_pvd_record(pvd, particle_records);
      }
  }

  namespace
  {
    // The datasets of a particles.h5 snapshot: name, components, HDF5 type
    // of the XDMF entry.
    struct ParticleDataset
    {
      const char  *name;
      unsigned int components;
      bool         integer;
    };
    const std::array<ParticleDataset, 10> particle_datasets = {{{"id", 1, true},
                                                                {"density_class", 1, true},
                                                                {"diameter", 1, false},
                                                                {"density", 1, false},
                                                                {"position", 3, false},
                                                                {"velocity", 3, false},
                                                                {"force", 3, false},
                                                                {"gas_drag", 3, false},
                                                                {"medium_drag", 3, false},
                                                                {"pressure_force", 3, false}}};
  } // namespace

  template <int dim>
  void
  SnapshotWriter<dim>::write_particle_hdf5(const double                                time,
                                           const MPI_Comm                              comm,
                                           const Particles::ParticleHandler<dim, dim> &particles,
                                           const ParticleForceHook &fluid_forces)
  {
    using namespace dem::property;
    // Gathered on rank 0, one group per snapshot; per particle the values
    // of particle_datasets in their order.
    std::vector<double> local;
    for (const auto &p : particles)
      {
        const auto props = p.get_properties();
        local.push_back(p.get_id());
        local.push_back(props[density_class]);
        local.push_back(props[diameter]);
        local.push_back(props[density]);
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
    // Rank 0 writes; its failure is every rank's, so that none waits in the
    // next collective for a rank that has thrown.
    std::string failure;
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      try
        {
          write_particle_file(time, all);
        }
      catch (const RunError &e)
        {
          failure = e.what();
        }
    failure = Utilities::MPI::broadcast(comm, failure, 0);
    if (!failure.empty())
      throw RunError(failure);
  }

  template <int dim>
  void
  SnapshotWriter<dim>::write_particle_file(const double                            time,
                                           const std::vector<std::vector<double>> &all) const
  {
    unsigned int stride = 0;
    for (const auto &d : particle_datasets)
      stride += d.components;
    std::vector<std::vector<double>> columns(particle_datasets.size());
    for (const auto &chunk : all)
      for (unsigned int k = 0; k + stride <= chunk.size(); k += stride)
        for (unsigned int c = 0, offset = k; c < columns.size(); ++c)
          for (unsigned int d = 0; d < particle_datasets[c].components; ++d)
            columns[c].push_back(chunk[offset++]);
    {
      const std::string filename = directory + "/particles.h5";
      // Created also when a run resumed with another output format has
      // none yet.
      HDF5::File file(filename,
                      counter == 0 || !std::filesystem::exists(filename) ?
                        HDF5::File::FileAccessMode::create :
                        HDF5::File::FileAccessMode::open);
      auto group = file.create_group("snapshot_" + Utilities::int_to_string(counter, 5));
      group.set_attribute("time", time);
      const hsize_t n = columns[0].size();
      for (unsigned int c = 0; n > 0 && c < columns.size(); ++c)
        {
          const auto &d = particle_datasets[c];
          const std::vector<hsize_t> dims =
            d.components == 1 ? std::vector<hsize_t>{n} : std::vector<hsize_t>{n, 3};
          if (d.integer)
            group.create_dataset<unsigned int>(d.name, dims)
              .write(std::vector<unsigned int>(columns[c].begin(), columns[c].end()));
          else
            group.create_dataset<double>(d.name, dims).write(columns[c]);
        }
    }
    write_particle_xdmf();
  }

  template <int dim>
  void
  SnapshotWriter<dim>::write_particle_xdmf() const
  {
    // From particles.h5 itself, so that a resumed run needs no state: a
    // temporal collection of point clouds, one per snapshot with particles.
    // Datasets are listed as the file has them (a folder continued from an
    // older version has fewer, with ids as floats).
    const std::string filename = directory + "/particles.h5";
    const hid_t       file     = H5Fopen(filename.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (file < 0)
      throw RunError("cannot read '" + filename + "' to write particles.xdmf");
    std::ostringstream xdmf;
    xdmf << std::setprecision(17) << "<?xml version=\"1.0\" ?>\n"
         << "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
         << "<Xdmf Version=\"2.0\">\n  <Domain>\n"
         << "    <Grid Name=\"particles\" GridType=\"Collection\" "
            "CollectionType=\"Temporal\">\n";
    bool readable = true;
    // Dimensions, number type and precision of a dataset; empty if absent.
    const auto item = [&](const std::string &path) -> std::string {
      if (H5Lexists(file, path.c_str(), H5P_DEFAULT) <= 0)
        return "";
      const hid_t set = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
      if (set < 0)
        return readable = false, "";
      const hid_t space = H5Dget_space(set), type = H5Dget_type(set);
      hsize_t     dims[2] = {0, 0};
      const int   rank    = H5Sget_simple_extent_dims(space, dims, nullptr);
      const bool  integer = H5Tget_class(type) == H5T_INTEGER;
      const auto  bytes   = H5Tget_size(type);
      H5Tclose(type);
      H5Sclose(space);
      H5Dclose(set);
      if (rank < 1)
        return readable = false, "";
      std::ostringstream s;
      s << "<DataItem Dimensions=\"" << dims[0] << (rank == 2 ? " " + std::to_string(dims[1]) : "")
        << "\" NumberType=\"" << (integer ? "UInt" : "Float") << "\" Precision=\"" << bytes
        << "\" Format=\"HDF\">particles.h5:" << path << "</DataItem>";
      return s.str();
    };
    for (unsigned int k = 0; readable; ++k)
      {
        const std::string group = "/snapshot_" + Utilities::int_to_string(k, 5);
        if (H5Lexists(file, group.c_str(), H5P_DEFAULT) <= 0)
          break;
        const std::string position = item(group + "/position");
        if (position.empty())
          continue;
        double      time = 0.;
        const hid_t a =
          H5Aopen_by_name(file, group.c_str(), "time", H5P_DEFAULT, H5P_DEFAULT);
        readable = a >= 0 && H5Aread(a, H5T_NATIVE_DOUBLE, &time) >= 0;
        if (a >= 0)
          H5Aclose(a);
        const std::string n = position.substr(position.find('"') + 1,
                                              position.find(' ', position.find('"')) -
                                                position.find('"') - 1);
        xdmf << "      <Grid Name=\"particles\" GridType=\"Uniform\">\n"
             << "        <Time Value=\"" << time << "\"/>\n"
             << "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n
             << "\" NodesPerElement=\"1\"/>\n"
             << "        <Geometry GeometryType=\"XYZ\">\n          " << position
             << "\n        </Geometry>\n";
        for (const auto &d : particle_datasets)
          if (const std::string entry = item(group + "/" + d.name);
              std::string(d.name) != "position" && !entry.empty())
            xdmf << "        <Attribute Name=\"" << d.name << "\" AttributeType=\""
                 << (d.components == 3 ? "Vector" : "Scalar") << "\" Center=\"Node\">\n          "
                 << entry << "\n        </Attribute>\n";
        xdmf << "      </Grid>\n";
      }
    H5Fclose(file);
    if (!readable)
      throw RunError("'" + filename + "' has a snapshot that cannot be read");
    xdmf << "    </Grid>\n  </Domain>\n</Xdmf>\n";
    // Replaced whole, so that a reader never sees half a file.
    const std::string target = directory + "/particles.xdmf";
    {
      std::ofstream out(target + ".new");
      out << xdmf.str();
      if (!out)
        throw RunError("cannot write '" + target + ".new'");
    }
    std::filesystem::rename(target + ".new", target);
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
    write_particle_xdmf();
  }

  template class SnapshotWriter<2>;
  template class SnapshotWriter<3>;
} // namespace flotsam::io

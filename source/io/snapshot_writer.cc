#include <deal.II/base/data_out_base.h>
#include <deal.II/base/hdf5.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/grid/reference_cell.h>

#include <deal.II/lac/vector.h>

#include <deal.II/numerics/data_out.h>

#include <deal.II/particles/particle_handler.h>

#include <flotsam/dem/particle_property.h>
#include <flotsam/io/snapshot_writer.h>

#include <flotsam/core/input_error.h>
#include <flotsam/core/root_rank.h>

#include <boost/archive/text_iarchive.hpp>
#include <boost/archive/text_oarchive.hpp>
#include <boost/serialization/map.hpp>
#include <boost/serialization/string.hpp>
#include <boost/serialization/vector.hpp>

#include <hdf5.h>

#include <algorithm>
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

    // The cell-wise fields of a snapshot (the others are nodal).
    const std::vector<std::string> cell_field_names = {"particles_per_cell", "eps_p_cellwise",
                                                       "mpi_rank"};

    // An XDMF file of a temporal collection of grids, replacing the old one
    // whole, so that a reader never sees half a file.
    void
    write_xdmf_collection(const std::string &target,
                          const std::string &collection,
                          const std::string &grids)
    {
      {
        std::ofstream out(target + ".new");
        out << "<?xml version=\"1.0\" ?>\n"
            << "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
            << "<Xdmf Version=\"2.0\">\n  <Domain>\n"
            << "    <Grid Name=\"" << collection
            << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n"
            << grids << "    </Grid>\n  </Domain>\n</Xdmf>\n";
        if (!out)
          throw RunError("cannot write '" + target + ".new'");
      }
      std::filesystem::rename(target + ".new", target);
    }

    // The fields of a snapshot in HDF5 (field_hdf5_datasets): gathered on
    // rank 0 from each rank's vertices (shared ones once per rank) and
    // cells, written compressed in single precision (the geometry and the
    // connectivity exactly).
    template <int dim>
    void
    write_field_file(const std::string                       &filename,
                     const double                             time,
                     const std::vector<std::vector<double>>  &values_of_rank,
                     const std::vector<std::vector<unsigned>> &cells_of_rank,
                     const std::vector<std::pair<std::string, unsigned int>> &node_sets,
                     const std::vector<std::string>                          &cell_sets)
    {
      constexpr unsigned int vertices_per_cell = 1u << dim;
      // Per rank: the number of nodes, their coordinates, each node set,
      // each cell set (values_of_rank); the cells by local node (cells_of_rank).
      unsigned long long n_nodes = 0, n_cells = 0;
      for (unsigned int r = 0; r < values_of_rank.size(); ++r)
        {
          n_nodes += static_cast<unsigned long long>(values_of_rank[r][0]);
          n_cells += cells_of_rank[r].size() / vertices_per_cell;
        }
      std::vector<double>       nodes;
      std::vector<unsigned int> cells;
      std::vector<std::vector<float>> node_values(node_sets.size()), cell_values(cell_sets.size());
      unsigned long long offset = 0;
      for (unsigned int r = 0; r < values_of_rank.size(); ++r)
        {
          const auto        &v = values_of_rank[r];
          const unsigned int n = static_cast<unsigned int>(v[0]);
          const unsigned int c = cells_of_rank[r].size() / vertices_per_cell;
          std::size_t        k = 1;
          nodes.insert(nodes.end(), v.begin() + k, v.begin() + k + n * dim);
          k += n * dim;
          for (unsigned int s = 0; s < node_sets.size(); ++s)
            {
              const unsigned int size = n * node_sets[s].second;
              node_values[s].insert(node_values[s].end(), v.begin() + k, v.begin() + k + size);
              k += size;
            }
          for (unsigned int s = 0; s < cell_sets.size(); ++s)
            {
              cell_values[s].insert(cell_values[s].end(), v.begin() + k, v.begin() + k + c);
              k += c;
            }
          for (const unsigned int local : cells_of_rank[r])
            cells.push_back(static_cast<unsigned int>(offset + local));
          offset += n;
        }

      const hid_t file = H5Fcreate(filename.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
      if (file < 0)
        throw RunError("cannot write '" + filename + "'");
      bool       written  = true;
      const bool compress = H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0;
      const auto dataset  = [&](const std::string &name, const hid_t memory_type,
                               const hid_t file_type, const void *data,
                               const hsize_t rows, const hsize_t columns) {
        const hsize_t dims[2]  = {rows, columns};
        const int     rank     = 2;
        const hid_t   space    = H5Screate_simple(rank, dims, nullptr);
        const hid_t   creation = H5Pcreate(H5P_DATASET_CREATE);
        if (compress && rows > 0)
          {
            // Chunks of at most 2^16 rows; shuffling the bytes first lets
            // deflate find the repeated exponents of neighbouring values.
            const hsize_t chunk[2] = {std::min<hsize_t>(rows, 65536), columns};
            H5Pset_chunk(creation, rank, chunk);
            H5Pset_shuffle(creation);
            H5Pset_deflate(creation, 6);
          }
        const hid_t set =
          H5Dcreate2(file, name.c_str(), file_type, space, H5P_DEFAULT, creation, H5P_DEFAULT);
        written = written && set >= 0 &&
                  (rows == 0 || H5Dwrite(set, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0);
        if (set >= 0)
          H5Dclose(set);
        H5Pclose(creation);
        H5Sclose(space);
      };
      dataset("nodes", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, nodes.data(), n_nodes, dim);
      dataset("cells", H5T_NATIVE_UINT, H5T_STD_U32LE, cells.data(), n_cells, vertices_per_cell);
      for (unsigned int s = 0; s < node_sets.size(); ++s)
        dataset(node_sets[s].first, H5T_NATIVE_FLOAT, H5T_IEEE_F32LE, node_values[s].data(),
                n_nodes, node_sets[s].second);
      for (unsigned int s = 0; s < cell_sets.size(); ++s)
        dataset(cell_sets[s], H5T_NATIVE_FLOAT, H5T_IEEE_F32LE, cell_values[s].data(), n_cells, 1);
      {
        const hid_t space = H5Screate(H5S_SCALAR);
        const hid_t a =
          H5Acreate2(file, "time", H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT);
        written = written && a >= 0 && H5Awrite(a, H5T_NATIVE_DOUBLE, &time) >= 0;
        if (a >= 0)
          H5Aclose(a);
        H5Sclose(space);
      }
      written = H5Fclose(file) >= 0 && written;
      if (!written)
        throw RunError("could not write '" + filename + "' (disk full?)");
    }

    // The XDMF grid of one field snapshot, from the file itself (so that
    // its dimensions and types are those written).
    template <int dim>
    std::string
    field_grid(const std::string &directory, const std::string &h5, const double time)
    {
      const std::string filename = directory + "/" + h5;
      const hid_t       file     = H5Fopen(filename.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
      if (file < 0)
        throw RunError("cannot read '" + filename + "' to write solution.xdmf");
      struct Set
      {
        std::string name;
        hsize_t     rows = 0, columns = 1;
        bool        integer = false;
        std::size_t bytes   = 0;
      };
      std::vector<Set> sets;
      H5Literate(
        file, H5_INDEX_NAME, H5_ITER_INC, nullptr,
        [](hid_t group, const char *name, const H5L_info_t *, void *data) -> herr_t {
          const hid_t set = H5Dopen2(group, name, H5P_DEFAULT);
          if (set < 0)
            return 0;
          const hid_t space = H5Dget_space(set), type = H5Dget_type(set);
          hsize_t     dims[2] = {0, 1};
          H5Sget_simple_extent_dims(space, dims, nullptr);
          static_cast<std::vector<Set> *>(data)->push_back(
            {name, dims[0], dims[1], H5Tget_class(type) == H5T_INTEGER, H5Tget_size(type)});
          H5Tclose(type);
          H5Sclose(space);
          H5Dclose(set);
          return 0;
        },
        &sets);
      H5Fclose(file);
      const auto find = [&](const std::string &name) -> const Set & {
        for (const auto &s : sets)
          if (s.name == name)
            return s;
        throw RunError("'" + filename + "' has no dataset '" + name + "'");
      };
      const Set &nodes = find("nodes"), &cells = find("cells");
      const auto item  = [&](const Set &s) {
        std::ostringstream x;
        x << "          <DataItem Dimensions=\"" << s.rows << ' ' << s.columns
          << "\" NumberType=\"" << (s.integer ? "UInt" : "Float") << "\" Precision=\"" << s.bytes
          << "\" Format=\"HDF\">\n            " << h5 << ":/" << s.name
          << "\n          </DataItem>\n";
        return x.str();
      };
      std::ostringstream grid;
      grid << std::setprecision(12) << "      <Grid Name=\"mesh\" GridType=\"Uniform\">\n"
           << "        <Time Value=\"" << time << "\"/>\n"
           << "        <Geometry GeometryType=\"" << (dim == 2 ? "XY" : "XYZ") << "\">\n"
           << item(nodes) << "        </Geometry>\n"
           << "        <Topology TopologyType=\"" << (dim == 2 ? "Quadrilateral" : "Hexahedron")
           << "\" NumberOfElements=\"" << cells.rows << "\">\n"
           << item(cells) << "        </Topology>\n";
      for (const auto &s : sets)
        if (s.name != "nodes" && s.name != "cells")
          grid << "        <Attribute Name=\"" << s.name << "\" AttributeType=\""
               << (s.columns > 1 ? "Vector" : "Scalar") << "\" Center=\""
               << (std::find(cell_field_names.begin(), cell_field_names.end(), s.name) !=
                       cell_field_names.end() ?
                     "Cell" :
                     "Node")
               << "\">\n"
               << item(s) << "        </Attribute>\n";
      grid << "      </Grid>\n";
      return grid.str();
    }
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
    const parallel::DistributedTriangulationBase<dim, dim> &tria,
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
    const parallel::DistributedTriangulationBase<dim, dim> &tria,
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
    // Each vertex once per rank (the nodal fields are continuous: a shared
    // vertex has one value), the cell-wise fields per cell in the order of
    // the patches, which is that of the locally owned cells.
    DataOutBase::DataOutFilter filter(
      DataOutBase::DataOutFilterFlags(/*filter_duplicate_vertices=*/true,
                                      /*xdmf_hdf5_output=*/true));
    data_out.write_filtered_data(filter);
    std::vector<double> values{double(filter.n_nodes())}, coordinates;
    filter.fill_node_data(coordinates);
    values.insert(values.end(), coordinates.begin(), coordinates.end());
    std::vector<std::pair<std::string, unsigned int>> node_sets;
    for (unsigned int s = 0; s < filter.n_data_sets(); ++s)
      {
        const std::string name = filter.get_data_set_name(s);
        if (std::find(cell_field_names.begin(), cell_field_names.end(), name) !=
            cell_field_names.end())
          continue;
        const unsigned int components = filter.get_data_set_dim(s);
        node_sets.emplace_back(name, components);
        values.insert(values.end(), filter.get_data_set(s),
                      filter.get_data_set(s) + filter.n_nodes() * components);
      }
    for (const Vector<float> *field : {&count, &eps_p, &rank})
      for (const auto &cell : tria.active_cell_iterators())
        if (cell->is_locally_owned())
          values.push_back((*field)[cell->active_cell_index()]);
    std::vector<unsigned int> cells;
    filter.fill_cell_data(0, cells);
    const auto all_values = Utilities::MPI::gather(comm, values, 0);
    const auto all_cells  = Utilities::MPI::gather(comm, cells, 0);
    on_root_rank(comm, [&] {
      const std::string h5 = "solution_" + Utilities::int_to_string(counter, 5) + ".h5";
      write_field_file<dim>(directory + "/" + h5, time, all_values, all_cells, node_sets,
                            cell_field_names);
      field_grids.resize(counter);
      field_grids.push_back(field_grid<dim>(directory, h5, time));
      write_field_xdmf();
    });
  }

  template <int dim>
  void
  SnapshotWriter<dim>::write_field_xdmf() const
  {
    std::string grids;
    for (const auto &grid : field_grids)
      grids += grid;
    write_xdmf_collection(directory + "/solution.xdmf", "CellTime", grids);
  }

  template <int dim>
  template <class Archive>
  void
  SnapshotWriter<dim>::serialize(Archive &ar, const unsigned int version)
  {
    ar &counter &field_records &particle_records;
    if (version == 0)
      {
        // A checkpoint from before the compressed field files (only
        // loading sees one): deal.II's XDMF entries of its snapshots.
        std::vector<XDMFEntry> entries;
        ar &entries;
        field_grids.clear();
        for (const auto &entry : entries)
          field_grids.push_back(
            entry.get_xdmf_content(3, ReferenceCells::get_hypercube<dim>()));
      }
    else
      ar &field_grids;
  }

  template <int dim>
  void
  SnapshotWriter<dim>::write_particles(
    const double                                          time,
    const parallel::DistributedTriangulationBase<dim, dim> &tria,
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
    on_root_rank(comm, [&] { write_particle_file(time, all); });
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
    xdmf << std::setprecision(17);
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
    write_xdmf_collection(directory + "/particles.xdmf", "particles", xdmf.str());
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
  template void
  SnapshotWriter<2>::serialize(boost::archive::text_oarchive &, const unsigned int);
  template void
  SnapshotWriter<2>::serialize(boost::archive::text_iarchive &, const unsigned int);
  template void
  SnapshotWriter<3>::serialize(boost::archive::text_oarchive &, const unsigned int);
  template void
  SnapshotWriter<3>::serialize(boost::archive::text_iarchive &, const unsigned int);
} // namespace flotsam::io

#include <deal.II/base/mpi.h>

#include <deal.II/distributed/tria.h>

#include <flotsam/core/input_error.h>
#include <flotsam/io/cell_records.h>

#include <cstdint>
#include <fstream>

namespace flotsam::io
{
  using namespace dealii;

  namespace
  {
    constexpr char magic[] = "flotsam cell records 1\n";

    std::string
    rank_file(const std::string &prefix, MPI_Comm comm)
    {
      return prefix + "." + std::to_string(Utilities::MPI::this_mpi_process(comm));
    }

    template <typename T>
    void
    write_value(std::ostream &out, const T &value)
    {
      out.write(reinterpret_cast<const char *>(&value), sizeof(T));
    }

    template <typename T>
    bool
    read_value(std::istream &in, T &value)
    {
      return bool(in.read(reinterpret_cast<char *>(&value), sizeof(T)));
    }
  } // namespace

  template <int dim>
  bool
  mesh_carries_checkpoint_data(const parallel::DistributedTriangulationBase<dim, dim> &tria)
  {
    return dynamic_cast<const parallel::distributed::Triangulation<dim, dim> *>(&tria) !=
           nullptr;
  }

  template <int dim>
  void
  write_cell_records(const std::string                                    &prefix,
                     const parallel::DistributedTriangulationBase<dim, dim> &tria,
                     const CellPacker<dim>                                &pack)
  {
    const std::string file = rank_file(prefix, tria.get_communicator());
    std::ofstream     out(file, std::ios::binary);
    out.write(magic, sizeof(magic) - 1);
    write_value(out, std::uint64_t(tria.n_locally_owned_active_cells()));
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          write_value(out, cell->id().template to_binary<dim>());
          const std::vector<char> bytes = pack(cell);
          write_value(out, std::uint64_t(bytes.size()));
          out.write(bytes.data(), bytes.size());
        }
    if (!out)
      throw RunError("could not write '" + file + "' (disk full?)");
  }

  template <int dim>
  void
  read_cell_records(const std::string                                    &prefix,
                    const parallel::DistributedTriangulationBase<dim, dim> &tria,
                    const CellUnpacker<dim>                              &unpack)
  {
    const std::string file = rank_file(prefix, tria.get_communicator());
    std::ifstream     in(file, std::ios::binary);
    std::string       head(sizeof(magic) - 1, '\0');
    std::uint64_t     n_cells = 0;
    if (!in.read(head.data(), head.size()) || head != magic || !read_value(in, n_cells))
      throw RunError("'" + file + "' is missing or not a flotsam checkpoint file");
    if (n_cells != tria.n_locally_owned_active_cells())
      throw RunError("'" + file + "' holds " + std::to_string(n_cells) +
                     " cells; this rank owns " +
                     std::to_string(tria.n_locally_owned_active_cells()) +
                     " (the checkpoint is of another mesh or number of ranks)");
    std::vector<char> bytes;
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          CellId::binary_type id;
          std::uint64_t            size = 0;
          if (!read_value(in, id) || !read_value(in, size))
            throw RunError("'" + file + "' ends early");
          if (CellId(id) != cell->id())
            throw RunError("'" + file + "' is of another mesh or partition: cell " +
                           CellId(id).to_string() + " where this run has " +
                           cell->id().to_string());
          bytes.resize(size);
          if (!in.read(bytes.data(), size))
            throw RunError("'" + file + "' ends early");
          unpack(cell, bytes);
        }
  }

  template bool
  mesh_carries_checkpoint_data<2>(const parallel::DistributedTriangulationBase<2, 2> &);
  template bool
  mesh_carries_checkpoint_data<3>(const parallel::DistributedTriangulationBase<3, 3> &);
  template void
  write_cell_records<2>(const std::string &, const parallel::DistributedTriangulationBase<2, 2> &,
                        const CellPacker<2> &);
  template void
  write_cell_records<3>(const std::string &, const parallel::DistributedTriangulationBase<3, 3> &,
                        const CellPacker<3> &);
  template void
  read_cell_records<2>(const std::string &, const parallel::DistributedTriangulationBase<2, 2> &,
                       const CellUnpacker<2> &);
  template void
  read_cell_records<3>(const std::string &, const parallel::DistributedTriangulationBase<3, 3> &,
                       const CellUnpacker<3> &);
} // namespace flotsam::io

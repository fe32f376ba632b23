#ifndef flotsam_io_cell_records_h
#define flotsam_io_cell_records_h

#include <deal.II/grid/tria.h>

#include <functional>
#include <string>
#include <vector>

namespace dealii::parallel
{
  template <int dim, int spacedim>
  class DistributedTriangulationBase;
}

namespace flotsam::io
{
  // Checkpoint data of a mesh that a resumed run builds again instead of
  // loading it (geometry/partition = strips, whose fully distributed mesh
  // deal.II 9.4 cannot save with data of varying size per cell, nor give
  // back to a SolutionTransfer on several ranks): one binary file per rank,
  // '<prefix>.<rank>', with a record per locally owned active cell in the
  // mesh's order, each led by the cell's id. A mesh whose cells or whose
  // partition differ from the writer's is refused at the first record that
  // does not match.
  // Whether the mesh is p4est's, whose Triangulation::save() carries the
  // checkpoint's cell data; otherwise the data goes to cell records.
  template <int dim>
  bool
  mesh_carries_checkpoint_data(
    const dealii::parallel::DistributedTriangulationBase<dim, dim> &tria);

  template <int dim>
  using CellPacker = std::function<std::vector<char>(
    const typename dealii::Triangulation<dim, dim>::active_cell_iterator &)>;
  template <int dim>
  using CellUnpacker =
    std::function<void(const typename dealii::Triangulation<dim, dim>::active_cell_iterator &,
                       const std::vector<char> &)>;

  template <int dim>
  void
  write_cell_records(const std::string                                            &prefix,
                     const dealii::parallel::DistributedTriangulationBase<dim, dim> &tria,
                     const CellPacker<dim>                                        &pack);

  // Throws RunError when the file is missing, short, or of another mesh.
  template <int dim>
  void
  read_cell_records(const std::string                                            &prefix,
                    const dealii::parallel::DistributedTriangulationBase<dim, dim> &tria,
                    const CellUnpacker<dim>                                      &unpack);
} // namespace flotsam::io

#endif

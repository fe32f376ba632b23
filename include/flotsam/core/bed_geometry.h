#ifndef flotsam_core_bed_geometry_h
#define flotsam_core_bed_geometry_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/types.h>

#include <mpi.h>

#include <array>
#include <memory>
#include <string>

namespace dealii
{
  template <int dim, int spacedim>
  class Triangulation;
  namespace parallel
  {
    template <int dim, int spacedim>
    class DistributedTriangulationBase;
  }
} // namespace dealii

namespace flotsam
{
  namespace boundary_id
  {
    constexpr dealii::types::boundary_id wall   = 0;
    constexpr dealii::types::boundary_id inlet  = 1; // bottom: gas inlet
    constexpr dealii::types::boundary_id outlet = 2; // top: pressure outlet
    // The outer faces of a strip partition's ghost layer: no boundary of
    // the bed, so no boundary condition may act on them.
    constexpr dealii::types::boundary_id ghost_layer_edge = 200;
  } // namespace boundary_id

  // The bed: a rectangle [0,width]x[0,height] (2D) or a box
  // [0,width]x[0,depth]x[0,height] (3D, gravity along z), its mesh, and
  // the static bed surface of the medium.
  struct BedGeometry
  {
    double                      width;
    double                      height;
    double                      depth;
    // Cells per coordinate direction (x, then y/z as in extent()); the input
    // entry lists them as width, height[, depth].
    std::array<unsigned int, 3> cells;
    std::string                 mesh_file;
    // Times the cells along the distributor are halved before the run.
    unsigned int                distributor_refinement = 0;
    // How the mesh is shared among the MPI ranks (doc/running.md, "Two or
    // more ranks"): p4est's space-filling curve, which follows deal.II's
    // coarse-cell order and so cuts the bed along its height, or vertical
    // strips of equal width, each with its share of the bed, the freeboard
    // and the particles (fixed meshes only).
    enum class Partition
    {
      curve,
      strips
    };
    Partition partition = Partition::curve;
    double                      static_bed_height;

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(dealii::ParameterHandler &prm, unsigned int dim);

    // Extent along coordinate direction d (x, then y/z).
    template <int dim>
    double
    extent(const unsigned int d) const;

    // The largest ratio of two edges of a structured mesh's cells (1 for
    // squares; 1 with a mesh file, whose cells are the file's business).
    double
    cell_aspect_ratio(unsigned int dim) const;

    // The mesh of the partition: with the curve, the coarse mesh only (a
    // checkpoint's mesh is loaded onto it, or refine_along_distributor()
    // refines it); with strips, the whole mesh, refined along the
    // distributor and shared.
    template <int dim>
    std::unique_ptr<dealii::parallel::DistributedTriangulationBase<dim, dim>>
    make_triangulation(MPI_Comm comm) const;

    // The coarse mesh only.
    template <int dim>
    void
    create_mesh(dealii::Triangulation<dim, dim> &tria) const;

    // Halves the cells that touch the distributor 'distributor_refinement'
    // times, each time the bottom-most row only, so the rows above step up
    // by one level each (p4est's 2:1 balance holds).
    template <int dim>
    void
    refine_along_distributor(dealii::Triangulation<dim, dim> &tria) const;

    // How often the cells along the distributor of a mesh are refined (the
    // deepest level of the cells with an inlet face, over all ranks).
    template <int dim>
    static unsigned int
    distributor_level(
      const dealii::parallel::DistributedTriangulationBase<dim, dim> &tria);
  };
} // namespace flotsam

#endif

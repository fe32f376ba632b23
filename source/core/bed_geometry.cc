#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <deal.II/distributed/fully_distributed_tria.h>
#include <deal.II/distributed/tria.h>

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/grid_tools.h>

#include <flotsam/core/bed_geometry.h>
#include <flotsam/core/input_error.h>

#include <algorithm>
#include <cmath>
#include <fstream>

namespace flotsam
{
  using namespace dealii;

  void
  BedGeometry::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("geometry");
    prm.declare_entry("width", "0.5", Patterns::Double(0.),
                      "Bed width, along x [m].");
    prm.declare_entry("height", "0.8", Patterns::Double(0.),
                      "Bed height, along y in 2D and z in 3D [m].");
    prm.declare_entry("depth", "0.05", Patterns::Double(0.),
                      "Bed depth, along y in 3D; unused in 2D [m].");
    prm.declare_entry("cells", "72, 114",
                      Patterns::List(Patterns::Integer(1), 2, 3),
                      "Number of mesh cells along the width, the height and "
                      "(3D) the depth, in the order of the entries above [-].");
    prm.declare_entry("mesh file", "", Patterns::Anything(),
                      "Optional gmsh .msh file with the bed mesh; it must "
                      "span the box given by width/height/depth and use the "
                      "boundary ids 0 = walls, 1 = inlet, 2 = outlet. Empty: "
                      "a structured mesh with 'cells'.");
    prm.declare_entry("distributor refinement", "0", Patterns::Integer(0, 4),
                      "Times the cells along the distributor (the gas inlet) "
                      "are halved before the run, each time the bottom-most "
                      "row only: 1 splits the bottom row into two rows of "
                      "half height (and half width), 2 the lower of those "
                      "again. It resolves the medium's velocity within a "
                      "resting particle's radius of the plate; the rows above "
                      "meet the coarser cells with hanging nodes. Not with "
                      "adaptive refinement, and on several MPI ranks only "
                      "while the refined cells stay larger than the DEM "
                      "contact range [-].");
    prm.declare_entry("partition", "curve", Patterns::Selection("curve|strips"),
                      "How the mesh is shared among MPI ranks: 'curve' along "
                      "p4est's space-filling curve, which cuts the bed along its "
                      "height (the bottom rank holds the bed and the particles, "
                      "the top one the freeboard); 'strips' in vertical strips "
                      "of equal width, each rank with its share of the bed, "
                      "the freeboard and the particles (faster on two or more "
                      "ranks; not with adaptive refinement; a checkpoint "
                      "resumes on the number of ranks that wrote it). The "
                      "same on one rank.");
    prm.leave_subsection();

    prm.enter_subsection("medium");
    prm.declare_entry("initial bed height", "0.3", Patterns::Double(0.),
                      "Height of the static medium bed surface; particles "
                      "are inserted above it [m].");
    prm.leave_subsection();
  }

  void
  BedGeometry::parse_parameters(ParameterHandler &prm, const unsigned int dim)
  {
    prm.enter_subsection("geometry");
    width     = prm.get_double("width");
    height    = prm.get_double("height");
    depth     = prm.get_double("depth");
    mesh_file = prm.get("mesh file");
    distributor_refinement = prm.get_integer("distributor refinement");
    partition = prm.get("partition") == "strips" ? Partition::strips : Partition::curve;
    const auto c = Utilities::string_to_int(
      Utilities::split_string_list(prm.get("cells")));
    prm.leave_subsection();

    prm.enter_subsection("medium");
    static_bed_height = prm.get_double("initial bed height");
    prm.leave_subsection();

    if (width <= 0. || height <= 0. || (dim == 3 && depth <= 0.))
      throw InputError("geometry", "width, height (and depth in 3D) must be "
                                   "positive");
    if (mesh_file.empty() && c.size() != dim)
      throw InputError("geometry/cells",
                       "needs " + std::to_string(dim) +
                         " values for a " + std::to_string(dim) +
                         "D simulation, got " + std::to_string(c.size()));
    cells = {{1, 1, 1}};
    if (c.size() == 2)
      cells = {{static_cast<unsigned int>(c[0]), static_cast<unsigned int>(c[1]), 1}};
    else if (c.size() == 3) // width, height, depth -> x, y (depth), z (height)
      cells = {{static_cast<unsigned int>(c[0]), static_cast<unsigned int>(c[2]),
                static_cast<unsigned int>(c[1])}};
    // A bed that fills the domain is allowed: closed-box tests use it.
    if (static_bed_height > height)
      throw InputError("medium/initial bed height",
                       "the static bed (" + std::to_string(static_bed_height) +
                         " m) does not fit below the domain height (" +
                         std::to_string(height) + " m)");
    if (!mesh_file.empty() && !std::ifstream(mesh_file))
      throw InputError("geometry/mesh file",
                       "cannot open '" + mesh_file + "'");
  }

  double
  BedGeometry::cell_aspect_ratio(const unsigned int dim) const
  {
    if (!mesh_file.empty())
      return 1.;
    double smallest = width / cells[0], largest = smallest;
    for (unsigned int d = 1; d < dim; ++d)
      {
        const double h = (d == dim - 1 ? height : depth) / cells[d];
        smallest       = std::min(smallest, h);
        largest        = std::max(largest, h);
      }
    return largest / smallest;
  }

  template <int dim>
  double
  BedGeometry::extent(const unsigned int d) const
  {
    if (d == 0)
      return width;
    if (d == dim - 1)
      return height;
    return depth;
  }

  template <int dim>
  std::unique_ptr<parallel::DistributedTriangulationBase<dim, dim>>
  BedGeometry::make_triangulation(MPI_Comm comm) const
  {
    if (partition == Partition::curve)
      {
        auto tria = std::make_unique<parallel::distributed::Triangulation<dim, dim>>(comm);
        create_mesh(*tria);
        return tria;
      }
    // Every rank builds the whole mesh and keeps its strip with one ghost
    // layer around it.
    Triangulation<dim, dim> whole(Triangulation<dim, dim>::limit_level_difference_at_vertices);
    create_mesh(whole);
    refine_along_distributor(whole);
    const double w = width;
    auto tria = std::make_unique<parallel::fullydistributed::Triangulation<dim, dim>>(comm);
    tria->set_partitioner(
      [w](Triangulation<dim, dim> &t, const unsigned int n_ranks) {
        for (const auto &cell : t.active_cell_iterators())
          cell->set_subdomain_id(std::min<unsigned int>(
            n_ranks - 1,
            static_cast<unsigned int>(std::floor(cell->center()[0] / w * n_ranks))));
      },
      TriangulationDescription::Settings::default_setting);
    tria->copy_triangulation(whole);
    // The ghost layer's outer faces have no neighbour in the rank's part of
    // the mesh and so count as boundary faces, with the default id 0 (a
    // wall's); the bed's own boundary lies on the planes of its box.
    const auto on_box = [&](const Point<dim> &x) {
      for (unsigned int d = 0; d < dim; ++d)
        if (std::abs(x[d]) < 1e-9 * extent<dim>(d) ||
            std::abs(x[d] - extent<dim>(d)) < 1e-9 * extent<dim>(d))
          return true;
      return false;
    };
    for (const auto &cell : tria->active_cell_iterators())
      if (cell->is_ghost())
        for (const auto &face : cell->face_iterators())
          if (face->at_boundary() && !on_box(face->center()))
            face->set_boundary_id(boundary_id::ghost_layer_edge);
    return tria;
  }

  template <int dim>
  void
  BedGeometry::create_mesh(Triangulation<dim, dim> &tria) const
  {
    Point<dim> upper;
    for (unsigned int d = 0; d < dim; ++d)
      upper[d] = extent<dim>(d);

    if (mesh_file.empty())
      {
        std::vector<unsigned int> repetitions(cells.begin(),
                                              cells.begin() + dim);
        GridGenerator::subdivided_hyper_rectangle(tria, repetitions,
                                                  Point<dim>(), upper);
        for (const auto &cell : tria.active_cell_iterators())
          for (const auto &face : cell->face_iterators())
            if (face->at_boundary())
              {
                const double z = face->center()[dim - 1];
                if (std::abs(z) < 1e-12 * height)
                  face->set_boundary_id(boundary_id::inlet);
                else if (std::abs(z - height) < 1e-12 * height)
                  face->set_boundary_id(boundary_id::outlet);
                else
                  face->set_boundary_id(boundary_id::wall);
              }
        return;
      }

    GridIn<dim> grid_in(tria);
    std::ifstream in(mesh_file);
    try
      {
        grid_in.read_msh(in);
      }
    catch (const ExceptionBase &e)
      {
        throw InputError("geometry/mesh file",
                         "cannot read '" + mesh_file + "' as gmsh mesh");
      }
    // The DEM walls are the planes of the box, so the mesh must fill it.
    const auto box = GridTools::compute_bounding_box(tria);
    for (unsigned int d = 0; d < dim; ++d)
      if (std::abs(box.lower_bound(d)) > 1e-9 * upper[d] ||
          std::abs(box.upper_bound(d) - upper[d]) > 1e-9 * upper[d])
        throw InputError("geometry/mesh file",
                         "mesh '" + mesh_file +
                           "' does not span [0, width] x [0, height]" +
                           (dim == 3 ? std::string(" x [0, depth]") : "") +
                           " as set in section geometry");
  }

  namespace
  {
    template <class CellIterator>
    bool
    touches_distributor(const CellIterator &cell)
    {
      if (cell->at_boundary())
        for (const auto &face : cell->face_iterators())
          if (face->at_boundary() && face->boundary_id() == boundary_id::inlet)
            return true;
      return false;
    }
  } // namespace

  template <int dim>
  void
  BedGeometry::refine_along_distributor(Triangulation<dim, dim> &tria) const
  {
    for (unsigned int level = 0; level < distributor_refinement; ++level)
      {
        for (const auto &cell : tria.active_cell_iterators())
          if (cell->is_locally_owned() && touches_distributor(cell))
            cell->set_refine_flag();
        tria.execute_coarsening_and_refinement();
      }
  }

  template <int dim>
  unsigned int
  BedGeometry::distributor_level(
    const parallel::DistributedTriangulationBase<dim, dim> &tria)
  {
    unsigned int deepest = 0;
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->is_locally_owned() && touches_distributor(cell))
        deepest = std::max(deepest, static_cast<unsigned int>(cell->level()));
    return Utilities::MPI::max(deepest, tria.get_communicator());
  }

  template double
  BedGeometry::extent<2>(unsigned int) const;
  template double
  BedGeometry::extent<3>(unsigned int) const;
  template std::unique_ptr<parallel::DistributedTriangulationBase<2, 2>>
  BedGeometry::make_triangulation<2>(MPI_Comm) const;
  template std::unique_ptr<parallel::DistributedTriangulationBase<3, 3>>
  BedGeometry::make_triangulation<3>(MPI_Comm) const;
  template void
  BedGeometry::create_mesh<2>(Triangulation<2, 2> &) const;
  template void
  BedGeometry::create_mesh<3>(Triangulation<3, 3> &) const;
  template void
  BedGeometry::refine_along_distributor<2>(Triangulation<2, 2> &) const;
  template void
  BedGeometry::refine_along_distributor<3>(Triangulation<3, 3> &) const;
  template unsigned int
  BedGeometry::distributor_level<2>(const parallel::DistributedTriangulationBase<2, 2> &);
  template unsigned int
  BedGeometry::distributor_level<3>(const parallel::DistributedTriangulationBase<3, 3> &);
} // namespace flotsam

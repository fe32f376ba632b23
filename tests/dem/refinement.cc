// Mesh refinement and coarsening around moving particles: no particle is
// lost or duplicated, each sits inside its (locally owned, active) cell, and
// the particle motion is the same as on the fixed mesh, since contacts do
// not depend on the cells.
#include <deal.II/base/mpi.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/fe/mapping_q.h>

#include <deal.II/particles/particle_handler.h>

#include <flotsam/core/bed_geometry.h>
#include <flotsam/dem/dem_solver.h>
#include <flotsam/simulation/mesh_adaptation.h>

#include <algorithm>
#include <iostream>
#include <map>

using namespace dealii;
using namespace flotsam;

namespace
{
  BedGeometry
  small_bed()
  {
    BedGeometry g;
    g.width             = 0.2;
    g.height            = 0.2;
    g.depth             = 0.05;
    g.cells             = {{8, 8, 1}};
    g.static_bed_height = 0.02;
    return g;
  }

  dem::DEMParameters
  particle_parameters()
  {
    dem::DEMParameters p;
    p.diameter                  = 2e-3;
    p.densities                 = {1400., 2700.};
    p.number_per_density        = 60;
    p.random_seed               = 3;
    p.slab_thickness            = 2e-3;
    p.insertion_volume_fraction = 0.3;
    p.verlet_skin               = 0.1;
    p.allow_removal             = false;
    // With friction, so that the tangential spring history matters: it must
    // survive the mesh changes and migration to the other rank.
    p.contact_law = {1e5, 1e5 * 2. / 7., 0.9, 0.5, 0.3};
    return p;
  }

  // id -> position of all particles, on every rank.
  std::map<unsigned long long, Point<2>>
  all_positions(const dem::DEMSolver<2> &dem)
  {
    std::vector<std::pair<unsigned long long, Point<2>>> local;
    for (unsigned int i = 0; i < dem.n_local(); ++i)
      local.emplace_back(dem.ids()[i], dem.positions()[i]);
    std::map<unsigned long long, Point<2>> all;
    for (const auto &part : Utilities::MPI::all_gather(MPI_COMM_WORLD, local))
      for (const auto &[id, x] : part)
        all[id] = x;
    return all;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const bool root = Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  const auto geometry = small_bed();
  const auto prm      = particle_parameters();
  Tensor<1, 2> g;
  g[1] = -9.81;

  MappingQ<2> mapping(1);
  parallel::distributed::Triangulation<2> fixed_tria(MPI_COMM_WORLD), tria(MPI_COMM_WORLD);
  geometry.create_mesh(fixed_tria);
  geometry.create_mesh(tria);
  dem::DEMSolver<2> fixed(fixed_tria, mapping, geometry, prm, g, 20.);
  dem::DEMSolver<2> adapted(tria, mapping, geometry, prm, g, 20.);
  fixed.insert_random_particles();
  adapted.insert_random_particles();
  const unsigned int n0 = fixed.n_particles();

  MeshAdaptationParameters adaptation;
  adaptation.enabled       = true;
  adaptation.interval      = 1;
  adaptation.maximum_level = 2;
  bool ok = true;
  for (unsigned int cycle = 1; cycle <= 6; ++cycle)
    {
      const double t = 0.025 * cycle;
      fixed.advance_to(t);
      adapted.advance_to(t);
      adapt_mesh<2>(tria, adapted, nullptr, adaptation);

      // Each particle inside its own, locally owned, active cell.
      unsigned int misplaced = 0;
      for (const auto &p : adapted.particle_handler())
        {
          const auto cell = p.get_surrounding_cell();
          if (!cell->is_active() || !cell->is_locally_owned() ||
              !cell->point_inside(p.get_location()))
            ++misplaced;
        }
      misplaced = Utilities::MPI::sum(misplaced, MPI_COMM_WORLD);

      const auto a = all_positions(adapted), f = all_positions(fixed);
      double max_difference = 0.;
      for (const auto &[id, x] : f)
        if (a.count(id))
          max_difference = std::max(max_difference, x.distance(a.at(id)));
      const unsigned int n_local_sum =
        Utilities::MPI::sum(adapted.n_local(), MPI_COMM_WORLD);

      const bool pass = adapted.n_particles() == n0 && n_local_sum == n0 &&
                        a.size() == n0 && misplaced == 0 &&
                        max_difference < 1e-12;
      ok = ok && pass;
      if (root)
        std::cout << "cycle " << cycle << ": cells "
                  << tria.n_global_active_cells() << ", particles "
                  << adapted.n_particles() << " (unique ids " << a.size()
                  << ", reference " << n0 << "), misplaced " << misplaced
                  << ", max distance to fixed-mesh run < 1e-12 m: "
                  << (max_difference < 1e-12 ? "yes" : "no") << "  "
                  << (pass ? "PASS" : "FAIL") << std::endl;
    }
  return ok ? 0 : 1;
}

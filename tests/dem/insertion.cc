// Random particle insertion (random_particle_seeds, 2D), with the
// parameters read through ParameterHandler like the application does:
//  - number per class = 'number per density', classes alternate, all at
//    rest;
//  - no overlaps: smallest centre distance >= d;
//  - all inside the layer above the static bed: x in [r, width - r],
//    y in [h_bed + r, h_bed + H - r] with the layer height
//    H = max(n pi r^2 / (width phi), 2 d) (phi the insertion volume
//    fraction), computed here;
//  - the same seed gives the same list, another seed another one;
//  - the seeds go into a DEMSolver: all particles found, mean heights per
//    class inside the layer;
//  - impossible requests throw flotsam::InputError with a message naming
//    the entry: a layer that does not fit below the top, particles wider
//    than the bed, and a fraction too dense to place at random (0.5 in a
//    bed 4.5 diameters wide: 0.68 of the area the centres can reach, far
//    above the random sequential packing limit 0.547).

#include <deal.II/base/parameter_handler.h>

#include <flotsam/core/input_error.h>
#include <flotsam/dem/dem_solver.h>
#include <flotsam/dem/particle_insertion.h>

#include "dem_test_tools.h"

#include <algorithm>
#include <vector>

using namespace dealii;
using namespace flotsam::dem;

namespace
{
  // Geometry and particle parameters from an input string.
  void
  read(const std::string &input, flotsam::BedGeometry &geometry, DEMParameters &prm)
  {
    ParameterHandler handler;
    flotsam::BedGeometry::declare_parameters(handler);
    DEMParameters::declare_parameters(handler);
    handler.parse_input_from_string(input);
    geometry.parse_parameters(handler, 2);
    prm.parse_parameters(handler);
  }

  const std::string base_input = R"(
subsection geometry
  set width  = 0.1
  set height = 0.2
  set cells  = 10, 20
end
subsection medium
  set initial bed height = 0.05
end
subsection particles
  set densities                 = 1400, 2000, 2700
  set number per density        = 40
  set insertion volume fraction = 0.3
  set random seed               = 7
end
)";

  void
  expect_input_error(const std::string &what, const std::string &changes)
  {
    flotsam::BedGeometry geometry;
    DEMParameters        prm;
    read(base_input + changes, geometry, prm);
    try
      {
        const auto seeds = random_particle_seeds<2>(geometry, prm);
        std::cout << what << ": no exception, " << seeds.size() << " seeds"
                  << std::endl;
        test::report(what + " throws InputError", false);
      }
    catch (const flotsam::InputError &e)
      {
        std::cout << what << ": InputError: " << e.what() << std::endl;
        test::report(what + " throws InputError", true);
      }
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);

  flotsam::BedGeometry geometry;
  DEMParameters        prm;
  read(base_input, geometry, prm);
  test::check_relative("slab thickness (0 = one diameter) [m]", prm.slab_thickness,
                       6.7e-3, 1e-15);

  const auto         seeds = random_particle_seeds<2>(geometry, prm);
  const unsigned int nc    = prm.n_classes();
  const unsigned int n     = nc * prm.number_per_density;
  const double       d     = prm.diameter, r = 0.5 * d;
  const double       layer = std::max(n * M_PI * r * r /
                                  (geometry.width * prm.insertion_volume_fraction),
                                2. * d);
  std::cout << n << " seeds requested, layer height " << std::setprecision(6)
            << layer << " m above the static bed at "
            << geometry.static_bed_height << " m" << std::endl;
  test::report("number of seeds", seeds.size() == n);

  std::vector<unsigned int> count(nc, 0);
  bool                      alternate = true, at_rest = true;
  for (unsigned int k = 0; k < seeds.size(); ++k)
    {
      ++count[seeds[k].density_class];
      alternate = alternate && seeds[k].density_class == k % nc;
      at_rest   = at_rest && seeds[k].velocity.norm() == 0. &&
                seeds[k].angular_velocity.norm() == 0.;
    }
  for (unsigned int c = 0; c < nc; ++c)
    test::report("class " + std::to_string(c) + ": " + std::to_string(count[c]) +
                   " particles (" + std::to_string(prm.number_per_density) +
                   " requested)",
                 count[c] == prm.number_per_density);
  test::report("classes alternate in the list", alternate);
  test::report("all at rest", at_rest);

  double min_dist = 1e300;
  for (unsigned int a = 0; a < seeds.size(); ++a)
    for (unsigned int b = 0; b < a; ++b)
      min_dist = std::min(min_dist, (seeds[a].position - seeds[b].position).norm());
  test::check_bound("smallest centre distance / d", min_dist / d, 1., false, 6);

  double x_min = 1e300, x_max = -1e300, y_min = 1e300, y_max = -1e300;
  for (const auto &s : seeds)
    {
      x_min = std::min(x_min, s.position[0]);
      x_max = std::max(x_max, s.position[0]);
      y_min = std::min(y_min, s.position[1]);
      y_max = std::max(y_max, s.position[1]);
    }
  test::check_bound("smallest x [m]", x_min, r, false, 6);
  test::check_bound("largest x [m]", x_max, geometry.width - r, true, 6);
  test::check_bound("smallest y [m]", y_min, geometry.static_bed_height + r, false, 6);
  test::check_bound("largest y [m]", y_max, geometry.static_bed_height + layer - r,
                    true, 6);

  {
    const auto again = random_particle_seeds<2>(geometry, prm);
    bool       same  = again.size() == seeds.size();
    for (unsigned int k = 0; same && k < seeds.size(); ++k)
      same = (again[k].position - seeds[k].position).norm() == 0.;
    test::report("same seed: same positions", same);
    DEMParameters other = prm;
    other.random_seed   = 8;
    const auto third    = random_particle_seeds<2>(geometry, other);
    test::report("other seed: other positions",
                 third.size() == seeds.size() &&
                   (third[0].position - seeds[0].position).norm() > 0.);
  }

  {
    parallel::distributed::Triangulation<2> tria(MPI_COMM_WORLD);
    geometry.create_mesh<2>(tria);
    MappingQ<2>  mapping(1);
    Tensor<1, 2> g;
    g[1] = -9.81;
    DEMSolver<2> dem(tria, mapping, geometry, prm, g, 20.);
    dem.insert_particles(seeds);
    test::report("all seeds inserted into the DEM", dem.n_particles() == n);
    const auto mean = dem.mean_height_per_class();
    bool       in_layer = mean.size() == nc;
    for (const double y : mean)
      in_layer = in_layer && y > geometry.static_bed_height + r &&
                 y < geometry.static_bed_height + layer - r;
    test::report("mean height of each class inside the layer", in_layer);
  }

  std::cout << "--- impossible requests" << std::endl;
  expect_input_error("layer above the top",
                     "subsection particles\n set number per density = 100\nend\n");
  expect_input_error("particles wider than the bed",
                     "subsection particles\n set diameter = 0.12\n"
                     " set number per density = 1\nend\n"
                     "subsection geometry\n set height = 2\nend\n");
  expect_input_error("too dense to place at random",
                     "subsection particles\n set insertion volume fraction = 0.5\n"
                     " set number per density = 20\nend\n"
                     "subsection geometry\n set width = 0.03\n"
                     " set cells = 3, 20\nend\n");

  std::cout << (test::n_failed() == 0 ? "all checks passed" : "SOME CHECKS FAILED")
            << std::endl;
  return test::n_failed() == 0 ? 0 : 1;
}

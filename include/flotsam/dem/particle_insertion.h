#ifndef flotsam_dem_particle_insertion_h
#define flotsam_dem_particle_insertion_h

#include <flotsam/dem/dem_solver.h>

#include <vector>

namespace flotsam::dem
{
  // 'number per density' particles of each class, at rest, at random
  // non-overlapping positions (seeded, the same on every rank) in a layer
  // above the static bed surface whose height gives the requested solid
  // fraction, starting clearance [m] above the surface. Classes alternate
  // in the list, so they are mixed in space. Throws InputError if the layer
  // does not fit or placement fails.
  template <int dim>
  std::vector<ParticleSeed<dim>>
  random_particle_seeds(const BedGeometry   &geometry,
                        const DEMParameters &prm,
                        double               clearance = 0.);
} // namespace flotsam::dem

#endif

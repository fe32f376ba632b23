#include <flotsam/core/bed_geometry.h>
#include <flotsam/core/input_error.h>
#include <flotsam/dem/particle_insertion.h>

#include <cmath>
#include <random>
#include <string>

namespace flotsam::dem
{
  template <int dim>
  std::vector<ParticleSeed<dim>>
  random_particle_seeds(const BedGeometry   &geometry,
                        const DEMParameters &prm,
                        const double         clearance)
  {
    const unsigned int n = prm.number_per_density * prm.n_classes();
    const double       r = 0.5 * prm.diameter;
    if (n == 0)
      return {};

    // Footprint of one particle: a disc in the 2D slice, a sphere in 3D.
    const double footprint = (dim == 2) ? M_PI * r * r : 4. / 3. * M_PI * r * r * r;
    double       cross_section = geometry.width;
    if (dim == 3)
      cross_section *= geometry.depth;
    const double layer =
      std::max(n * footprint / (cross_section * prm.insertion_volume_fraction),
               2. * prm.diameter);

    // Keep a small gap to the walls so no particle starts in contact.
    const double gap = 1e-3 * prm.diameter;
    Point<dim>   low, high;
    for (unsigned int d = 0; d < dim; ++d)
      {
        low[d]  = r + gap;
        high[d] = geometry.extent<dim>(d) - r - gap;
      }
    const double base = geometry.static_bed_height + clearance;
    low[dim - 1]      = base + r + gap;
    high[dim - 1]     = base + layer - r - gap;
    if (base + layer > geometry.height)
      throw InputError(
        "particles/number per density",
        "the " + std::to_string(n) + " particles need a layer of " +
          std::to_string(layer) + " m above the static bed at " +
          std::to_string(geometry.static_bed_height) + " m" +
          (clearance > 0. ? " + " + std::to_string(clearance) +
                              " m of clearance for the coupling kernel" :
                            std::string()) +
          " (insertion volume fraction " +
          std::to_string(prm.insertion_volume_fraction) +
          "), which does not fit below the domain height " +
          std::to_string(geometry.height) + " m");
    for (unsigned int d = 0; d < dim; ++d)
      if (high[d] <= low[d])
        throw InputError("particles/diameter",
                         "particles do not fit across the bed");

    // Uniform numbers from the raw 32-bit engine output: the same sequence
    // with any standard library.
    std::mt19937 engine(prm.random_seed);
    const auto   uniform = [&](const double a, const double b) {
      return a + (b - a) * (engine() + 0.5) / 4294967296.;
    };

    std::vector<ParticleSeed<dim>> seeds;
    seeds.reserve(n);
    const double       min_dist2     = (2. * r + gap) * (2. * r + gap);
    const unsigned int max_attempts  = 10000;
    for (unsigned int k = 0; k < n; ++k)
      {
        bool placed = false;
        for (unsigned int attempt = 0; attempt < max_attempts && !placed; ++attempt)
          {
            Point<dim> p;
            for (unsigned int d = 0; d < dim; ++d)
              p[d] = uniform(low[d], high[d]);
            placed = true;
            for (const auto &s : seeds)
              if ((s.position - p).norm_square() < min_dist2)
                {
                  placed = false;
                  break;
                }
            if (placed)
              seeds.push_back({p, {}, {}, k % prm.n_classes()});
          }
        if (!placed)
          throw InputError("particles/insertion volume fraction",
                           "could place only " + std::to_string(k) + " of " +
                             std::to_string(n) +
                             " particles without overlap; lower the "
                             "insertion volume fraction");
      }
    return seeds;
  }

  template std::vector<ParticleSeed<2>>
  random_particle_seeds<2>(const BedGeometry &, const DEMParameters &, double);
  template std::vector<ParticleSeed<3>>
  random_particle_seeds<3>(const BedGeometry &, const DEMParameters &, double);
} // namespace flotsam::dem

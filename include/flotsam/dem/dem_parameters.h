#ifndef flotsam_dem_dem_parameters_h
#define flotsam_dem_dem_parameters_h

#include <deal.II/base/parameter_handler.h>

#include <flotsam/closures/contact_law.h>

#include <vector>

namespace flotsam::dem
{
  // Entries of "particles": the coal particles, their insertion and the
  // contact law.
  struct DEMParameters
  {
    double              diameter;
    std::vector<double> densities;
    unsigned int        number_per_density;
    unsigned int        random_seed;
    double              slab_thickness; // 2D; resolved: never 0 after parse
    double              insertion_volume_fraction;
    double              verlet_skin; // in particle diameters
    bool                allow_removal;

    closures::ContactLawParameters contact_law;

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(dealii::ParameterHandler &prm);

    unsigned int
    n_classes() const
    {
      return densities.size();
    }
  };
} // namespace flotsam::dem

#endif

#ifndef flotsam_continuum_manufactured_solution_h
#define flotsam_continuum_manufactured_solution_h

#include <deal.II/base/function.h>

#include <memory>

namespace flotsam::continuum
{
  // A steady manufactured solution for verification (doc/verification.md,
  // "MMS"): the solver imposes its velocities on every boundary (the medium
  // at the side walls or on the distributor excepted if told), starts
  // from its pressure and medium fraction, and adds its sources to the
  // equations, so that the discrete steady state approximates it. Each
  // source is the residual of the continuous equation at the exact fields,
  // computed by the caller with the same closures the solver uses.
  template <int dim>
  struct ManufacturedSolution
  {
    // 2 dim components: gas velocity, then medium velocity [m/s].
    std::shared_ptr<const dealii::Function<dim>> velocity;
    // Pressure [Pa]; its values at the outlet stay those of the start.
    std::shared_ptr<const dealii::Function<dim>> pressure;
    // Medium volume fraction [-]; held fixed (not transported).
    std::shared_ptr<const dealii::Function<dim>> medium_fraction;
    // 2 dim components, added to the right sides of the gas and medium
    // momentum equations [N/m^3].
    std::shared_ptr<const dealii::Function<dim>> momentum_source;
    // Added to the right side of the mixture volume constraint (M6) [1/s].
    std::shared_ptr<const dealii::Function<dim>> volume_source;
    // If set, the medium at the side walls obeys the solver's wall model
    // (zero normal velocity; the tangential one free, fixed or
    // Johnson-Jackson) instead of the manufactured velocity, so that a wall
    // condition can be verified against its analytic consequence.
    bool medium_walls_follow_wall_model = false;
    // The same for the medium on the distributor and its condition there.
    bool medium_distributor_follows_model = false;
  };
} // namespace flotsam::continuum

#endif

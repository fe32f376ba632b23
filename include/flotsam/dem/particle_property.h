#ifndef flotsam_dem_particle_property_h
#define flotsam_dem_particle_property_h

namespace flotsam::dem
{
  // The slots of a particle's property array in the ParticleHandler, the
  // one place that says what a particle carries between DEM re-sorts, mesh
  // changes, MPI migration and output. Vectors always take three slots
  // (the third unused in 2D; angular velocity and torque use only z in 2D).
  namespace property
  {
    enum Index : unsigned int
    {
      diameter,
      density,
      density_class,
      velocity_x,
      velocity_y,
      velocity_z,
      angular_velocity_x,
      angular_velocity_y,
      angular_velocity_z,
      force_x, // contact and gravity force of the last DEM step, for velocity Verlet
      force_y,
      force_z,
      torque_x,
      torque_y,
      torque_z,
      n_properties
    };

    // After these slots each particle carries its contact history, so that
    // it survives re-sorting, mesh changes, migration to another rank and
    // checkpoints: for up to contact_history_slots<dim> contacts a partner id
    // (-1: free) and the tangential spring elongation, then the elongation
    // of each wall contact.
    template <int dim>
    constexpr unsigned int contact_history_slots = (dim == 2) ? 8 : 16;
    template <int dim>
    constexpr unsigned int n_walls = 2 * dim - 1;
    template <int dim>
    constexpr unsigned int wall_history_begin =
      n_properties + contact_history_slots<dim> * (1 + dim);
    template <int dim>
    constexpr unsigned int n_properties_with_history =
      wall_history_begin<dim> + n_walls<dim> * dim;
  } // namespace property
} // namespace flotsam::dem

#endif

#ifndef flotsam_dem_dem_solver_h
#define flotsam_dem_dem_solver_h

#include <mpi.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <flotsam/dem/dem_parameters.h>

#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace dealii
{
  template <int dim, int spacedim>
  class Mapping;
  namespace parallel
  {
    template <int dim, int spacedim>
    class DistributedTriangulationBase;
  }
  namespace Particles
  {
    template <int dim, int spacedim>
    class ParticleHandler;
  }
} // namespace dealii

namespace flotsam
{
  struct BedGeometry;
}

namespace flotsam::dem
{
  using dealii::Point;
  using dealii::Tensor;

  // Angular velocities and torques: the z component in 2D, a vector in 3D.
  template <int dim>
  using RotationVector = Tensor<1, dim == 2 ? 1 : 3>;

  // A particle to insert: all ranks pass the same list, each keeps those in
  // its locally owned cells.
  template <int dim>
  struct ParticleSeed
  {
    Point<dim>          position;
    Tensor<1, dim>      velocity;
    RotationVector<dim> angular_velocity;
    unsigned int        density_class;
  };

  // Read-only view of the locally owned particles during a DEM step, handed
  // to the fluid-force model (the coupling) each sub-step.
  template <int dim>
  struct ParticleState
  {
    const std::vector<Point<dim>>     &position;
    const std::vector<Tensor<1, dim>> &velocity;
    const std::vector<double>         &mass;
    const std::vector<unsigned int>   &density_class;
    const std::vector<unsigned long long> &id;
  };

  // Per-particle fluid force, split for semi-implicit integration: the
  // force on particle i is explicit[i] + coefficient[i] (fluid_velocity[i]
  // - v_i), with the coefficient [kg/s] treated implicitly in v_i.
  template <int dim>
  struct FluidForces
  {
    std::vector<Tensor<1, dim>> explicit_part;
    std::vector<double>         coefficient;
    std::vector<Tensor<1, dim>> fluid_velocity;
  };

  // What the continuum side provides to the DEM; the contact code never sees
  // more than this interface.
  template <int dim>
  class FluidForceModel
  {
  public:
    virtual ~FluidForceModel() = default;
    // Fill forces (already sized to the local particles, zeroed) for the
    // current state.
    virtual void
    evaluate(const ParticleState<dim> &state, FluidForces<dim> &forces) = 0;
    // After each half kick of the given duration [s], the local particles'
    // new velocities: the drag impulse of the kick is duration times the
    // coefficient times (fluid velocity - new velocity), exactly, which a
    // model that hands the reaction back to the fluid adds up.
    virtual void
    record_kick(const std::vector<Tensor<1, dim>> &velocity, const double duration)
    {
      (void)velocity;
      (void)duration;
    }
  };

  // The discrete element model of doc/theory/model.md section 4. Particles are
  // owned by a deal.II ParticleHandler (sorting into cells, MPI ownership,
  // ghosts, mesh changes, output); between re-sorts the time steps run on
  // contiguous arrays with Verlet neighbour lists built from cell
  // neighbourhoods.
  template <int dim>
  class DEMSolver
  {
  public:
    DEMSolver(const dealii::parallel::DistributedTriangulationBase<dim, dim> &tria,
              const dealii::Mapping<dim, dim> &mapping,
              const BedGeometry               &geometry,
              const DEMParameters             &parameters,
              const Tensor<1, dim>            &gravity,
              double                           dem_steps_per_collision);
    ~DEMSolver();

    // Seeded random, non-overlapping insertion of 'number per density'
    // particles of each class above the static bed (DEMParameters), the
    // lowest at least clearance [m] above its surface.
    void
    insert_random_particles(double clearance = 0.);
    void
    insert_particles(const std::vector<ParticleSeed<dim>> &seeds);

    void
    set_fluid_force_model(FluidForceModel<dim> *model);
    // The fields behind the fluid forces changed (the continuum advanced):
    // the next sub-cycle starts with a fresh evaluation.
    void
    fluid_fields_changed()
    {
      fluid_forces_stale = true;
    }

    // Advance from time() to t_end in equal sub-steps of at most
    // time_step().
    void
    advance_to(double t_end);

    // Write the array state back into the ParticleHandler. Cheap to call
    // twice.
    void
    synchronize_handler();
    // The same, and every particle filed under the cell that contains it now
    // (between re-sorts the arrays run ahead of the handler's cells); for
    // output of per-cell fields.
    void
    update_cell_association();
    // Before the mesh changes: the handler gets the current state with every
    // particle in the cell that contains it (the arrays run ahead of the
    // handler's cell association between re-sorts).
    void
    prepare_for_mesh_change();
    // After the mesh changed (and the handler was unpacked).
    void
    reinit_after_mesh_change();

    // Checkpoints (collective). The particles, contact history included,
    // travel in the mesh's checkpoint data (p4est's mesh) or, on a mesh
    // built again at the resume (strips), in the cell records 'records'
    // (io/cell_records.h): prepare_for_checkpoint() before
    // Triangulation::save(), resume_from_checkpoint() after
    // Triangulation::load() and after serialize() read the counters. The
    // neighbour lists are rebuilt, and a run that goes on after writing a
    // checkpoint rebuilds them too (continue_after_checkpoint()), so that
    // it continues as a resumed run does.
    void
    prepare_for_checkpoint(const std::string &records);
    void
    continue_after_checkpoint();
    void
    resume_from_checkpoint(const std::string &records);
    template <class Archive>
    void
    serialize(Archive &ar, const unsigned int)
    {
      ar &current_time &step_count &build_count &removed_count
        &history_overflow_count &*handler;
    }

    const dealii::Particles::ParticleHandler<dim, dim> &
    particle_handler() const;
    dealii::Particles::ParticleHandler<dim, dim> &
    particle_handler();

    double
    time() const
    {
      return current_time;
    }
    double
    time_step() const
    {
      return dt_dem;
    }
    double
    smallest_collision_time() const
    {
      return t_collision_min;
    }
    MPI_Comm
    communicator() const;
    const DEMParameters &
    parameters() const
    {
      return prm;
    }
    double
    particle_mass(const unsigned int density_class) const;

    // Global (all ranks) diagnostics; collective calls.
    unsigned int
    n_particles() const;
    unsigned int
    n_removed_particles() const;
    unsigned long long
    n_steps() const
    {
      return step_count;
    }
    unsigned int
    n_neighbour_list_builds() const
    {
      return build_count;
    }
    double
    kinetic_energy() const;
    // Mean centre height per class (NaN for an empty class).
    std::vector<double>
    mean_height_per_class() const;
    // Force exerted by the particles on wall w at the last step, summed over
    // particles: walls are x = 0, x = width, floor (then y = 0, y = depth in
    // 3D).
    Tensor<1, dim>
    wall_force(unsigned int w) const;
    static constexpr unsigned int n_walls = 2 * dim - 1;
    // Contacts whose history did not fit the property slots (oldest
    // dropped); collective.
    unsigned int
    n_history_overflows() const;

    // Locally owned particles in the array order, for tests and output.
    const std::vector<Point<dim>> &
    positions() const
    {
      return x;
    }
    const std::vector<Tensor<1, dim>> &
    velocities() const
    {
      return v;
    }
    const std::vector<RotationVector<dim>> &
    angular_velocities() const
    {
      return omega;
    }
    const std::vector<unsigned int> &
    density_classes() const
    {
      return cls;
    }
    const std::vector<unsigned long long> &
    ids() const
    {
      return id;
    }
    unsigned int
    n_local() const
    {
      return n_local_particles;
    }

  private:
    void
    compute_time_step(double dem_steps_per_collision);
    void
    build_cell_neighbourhoods();
    void
    rebuild_neighbour_lists();
    void
    sort_into_cells();
    void
    handle_particles_outside_domain();
    void
    load_arrays_from_handler();
    void
    exchange_ghosts();
    // Refreshes the ghosts and returns the largest of 'move2' and the
    // values that the ranks sending ghosts passed with them (their own
    // 'move2').
    double
    update_ghosts(double move2);
    void
    step(double h);
    void
    compute_forces(double h);
    void
    evaluate_fluid_forces();
    void
    kick(double h);

    const dealii::parallel::DistributedTriangulationBase<dim, dim> &tria;
    const dealii::Mapping<dim, dim>                              &mapping;
    const BedGeometry                                            &geometry;
    const DEMParameters                                           prm;
    const Tensor<1, dim>                                          gravity;
    const unsigned int                                            n_ranks;

    std::unique_ptr<dealii::Particles::ParticleHandler<dim, dim>> handler;
    FluidForceModel<dim> *fluid_model = nullptr;
    FluidForces<dim>      fluid_forces;

    double             current_time    = 0.;
    double             dt_dem          = 0.;
    double             t_collision_min = 0.;
    unsigned long long step_count      = 0;
    unsigned int       build_count     = 0;
    unsigned int       removed_count   = 0;
    unsigned int       history_overflow_count = 0;
    bool               handler_in_sync = true;
    // The fluid-force arrays do not match the fields (after they changed)
    // or the particle order (after a re-sort outside step()).
    bool               fluid_forces_stale     = false;

    // Per class (pair) damping coefficients eta_n.
    std::vector<double> eta_pair, eta_wall, class_mass, class_inertia;

    // Locally owned particles [0, n_local) followed by ghosts.
    unsigned int                      n_local_particles = 0;
    std::vector<Point<dim>>           x;
    std::vector<Tensor<1, dim>>       v;
    std::vector<RotationVector<dim>>  omega;
    std::vector<double>               radius;
    std::vector<double>               mass; // local only
    std::vector<unsigned int>         cls;
    std::vector<unsigned long long>   id;
    std::vector<Tensor<1, dim>>       force;  // local only
    std::vector<RotationVector<dim>>  torque; // local only
    std::vector<Point<dim>>           x_at_build;
    // The arrays hold the local particles in the order of their ids; the
    // k-th particle of the handler is at this index.
    std::vector<unsigned int> array_index_of_handler_position;

    // Neighbour lists (CSR), each row sorted by partner id so that forces
    // sum in the same order whatever the partition.
    std::vector<unsigned int>   neighbour_begin;
    std::vector<unsigned int>   neighbour;
    std::vector<Tensor<1, dim>> neighbour_elongation;
    std::vector<std::array<Tensor<1, dim>, n_walls>> wall_elongation;
    std::array<Tensor<1, dim>, n_walls>              wall_force_local;

    double skin = 0., max_radius = 0.;
    // For each active cell index: cells whose particles can touch it.
    std::vector<std::vector<unsigned int>> cell_neighbourhood;
    // Owner rank of each active cell (ghost cells: the neighbour's rank).
    std::vector<unsigned int> cell_owner;
    // Ghosts: copies of other ranks' particles within contact range of ours,
    // exchanged at each rebuild and refreshed every step in the same order.
    std::map<unsigned int, std::vector<unsigned int>> ghost_send_list;
    std::vector<unsigned int>                         ghost_cell;
    // The ranks that send us ghosts and how many each, in rank order (the
    // order of the ghosts in the arrays), and the buffers of the refresh,
    // kept so that a step allocates nothing.
    std::vector<std::pair<unsigned int, unsigned int>> ghost_receive_counts;
    std::vector<std::vector<double>>                   ghost_send_buffers, ghost_receive_buffers;
    // Whether every rank sends ghosts to every other and receives some from
    // each (two ranks with particles on both sides of the cut): then the
    // largest displacement since the rebuild travels with the refresh, and
    // a step needs no reduction of its own (decided at each rebuild, the
    // same on all ranks).
    bool displacement_with_ghosts = false;
  };
} // namespace flotsam::dem

#endif

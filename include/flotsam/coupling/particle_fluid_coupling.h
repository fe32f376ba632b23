#ifndef flotsam_coupling_particle_fluid_coupling_h
#define flotsam_coupling_particle_fluid_coupling_h

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <deal.II/dofs/dof_handler.h>

#include <flotsam/continuum/two_fluid_parameters.h>
#include <flotsam/continuum/two_fluid_solver.h>
#include <flotsam/coupling/coupling_parameters.h>
#include <flotsam/dem/dem_parameters.h>
#include <flotsam/dem/dem_solver.h>

#include <algorithm>
#include <array>
#include <map>
#include <memory>
#include <unordered_map>
#include <vector>

namespace dealii
{
  template <typename number>
  class AffineConstraints;
  namespace GridTools
  {
    template <int dim, int spacedim>
    class Cache;
  }
} // namespace dealii

namespace flotsam::coupling
{
  using dealii::Point;
  using dealii::Tensor;

  // The forces of the continua on one particle, averaged over the last DEM
  // sub-cycle [N] (doc/theory/model.md section 5): gas drag and medium drag
  // (the parts of M12 and M13 proportional to the slip) and the pressure force
  // -V grad p.
  template <int dim>
  struct ParticleFluidForces
  {
    unsigned int   density_class = 0;
    Tensor<1, dim> gas_drag, medium_drag, pressure; // means while on this rank
    // The share of the sub-cycle the particle spent on this rank: 1, or
    // less if it changed rank in the middle (then both ranks report it).
    double presence = 1.;
  };

  // The cells whose largest diagonal is the kernel's least radius
  // (doc/theory/coupling.md, "The kernel's width"): every cell of the mesh,
  // or those holding particles, which only an adaptive mesh that keeps the
  // particles on its finest cells keeps from jumping between levels.
  enum class KernelWidth
  {
    coarsest_cell,
    cells_with_particles
  };

  // The bridge between the DEM and the continua (doc/architecture.md): the
  // fields at each particle (evaluated from the nodal values of its cell,
  // cached until it leaves the cell or the continuum advances) give the DEM
  // its fluid forces every sub-step, and the particles' volume and drag,
  // averaged over the sub-cycle, go back onto the mesh nodes through a
  // kernel normalised on the mesh (M14-M16).
  //
  // The sources are nodal, as the continuum's lumped drag and volume terms
  // are: the kernel weights K_j of a particle satisfy sum_j m_j K_j = 1
  // over the nodes j within its radius (m_j the lumped volume, per unit
  // depth in 2D), so the deposited volume and momentum equal the particles'
  // exactly, next to walls and across MPI ranks as well (each particle is
  // deposited by the rank that owns it, onto nodes of any rank). Cells must
  // be axis-aligned boxes (the bed mesh and its refinements are).
  template <int dim>
  class ParticleFluidCoupling : public dem::FluidForceModel<dim>
  {
  public:
    ParticleFluidCoupling(const CouplingParameters              &parameters,
                          const continuum::TwoFluidParameters   &fluid,
                          const dem::DEMParameters              &particles,
                          const continuum::TwoFluidSolver<dim>  &continuum,
                          KernelWidth width = KernelWidth::coarsest_cell);
    ~ParticleFluidCoupling() override;

    // The node table and the lumped volumes of the current mesh, and the
    // kernel radius for the particles where they are now; after every mesh
    // change (it drops the cached cells).
    void
    reinit(const dem::DEMSolver<dim> &dem);

    // A DEM sub-cycle starts with the current continuum fields: the cached
    // field values are refreshed, the sums restart, and each particle's
    // pressure force for the sub-cycle is the adjoint of its volume deposit,
    // -V sum_j K(x_j) int phi_j grad p, with the kernel at the positions the
    // deposit used (the particles have not moved since; collective).
    void
    begin_sub_cycle(const dem::DEMSolver<dim> &dem);

    // DEM callback: the fluid forces on the local particles for their
    // current state, in the semi-implicit form of dem::FluidForces; each
    // call is one sample of the sub-cycle averages.
    void
    evaluate(const dem::ParticleState<dim> &state,
             dem::FluidForces<dim>         &forces) override;
    // DEM callback: the impulses of a half kick, with the coefficients and
    // fluid velocities of the last evaluate().
    void
    record_kick(const std::vector<Tensor<1, dim>> &velocity, double duration) override;

    // The sub-cycle, of length span [s], is over: its averages become the
    // particle forces and the sources that deposit() spreads.
    void
    end_sub_cycle(double span);

    // The averages of the last sub-cycle onto the nodes (collective): eps_p,
    // the implicit drag coefficients sum K V D / t and the drag force of the
    // particles on each continuum at the fields of the sub-cycle,
    // -sum K V D (u(x_i) - v_i) / t (t the slab thickness in 2D, 1 in 3D).
    // Also the time between the centres of the last two averaging windows,
    // over which eps_p changed from its old level.
    // Without the impulse, only the volume and the drag coefficients are
    // spread, and the impulse in transit is left as it is.
    void
    deposit(const dem::DEMSolver<dim>                                &dem,
            typename continuum::TwoFluidSolver<dim>::ParticleSources &sources,
            bool with_impulse = true) const;
    // The start of a run, before any sub-cycle: the particles' volume at
    // their current positions (no drag), also as the old level, so that the
    // first step has no displacement source (collective).
    void
    deposit_initial_volume(const dem::DEMSolver<dim>                                &dem,
                           typename continuum::TwoFluidSolver<dim>::ParticleSources &sources);

    // After a mesh change: reinit() and the last sub-cycle's volume and
    // drag coefficients onto the new mesh, the volume also as the old
    // level, since the particles' volume fraction did not change over the
    // adaptation (collective). The averages hold the particles' positions,
    // so a rank deposits what it averaged even if the repartition moved the
    // particle to another rank. The impulse in transit is not deposited
    // again: the continuum carried it through the change with its fields
    // (it holds the part of earlier sub-cycles that the continua have not
    // received yet, which the averages no longer know).
    void
    redeposit_after_mesh_change(
      const dem::DEMSolver<dim>                                &dem,
      typename continuum::TwoFluidSolver<dim>::ParticleSources &sources);

    // Per local particle (by id): the averaged forces of the last sub-cycle.
    const std::map<unsigned long long, ParticleFluidForces<dim>> &
    particle_forces() const
    {
      return forces_of_last_cycle;
    }

    // Sum over the local particles of the averaged drag of the last
    // sub-cycle (gas + medium) [N] (collective).
    Tensor<1, dim>
    total_particle_drag() const;

    // The kernel radius: 'kernel radius' particle diameters, but at least
    // the largest diagonal of the mesh or, with cells_with_particles, of
    // the cells that held particles at the last reinit()
    // (doc/theory/coupling.md, "The kernel's width") [m]. A particle that
    // has since moved into a cell wider than that gets the widest radius
    // below, with a warning.
    double
    kernel_radius() const
    {
      return radius;
    }
    // The radius for a particle anywhere on the mesh: at least the largest
    // cell diagonal of the whole mesh [m].
    double
    widest_kernel_radius() const
    {
      return std::max(radius, largest_cell);
    }
    // For a checkpoint (format 5 on): the radius of the last reinit(),
    // which the particles of that time chose. Loading it rebuilds the node
    // buckets; use_widest_kernel() stands for it with older checkpoints,
    // whose runs used the widest radius throughout.
    template <class Archive>
    void
    serialize_kernel_radius(Archive &ar)
    {
      ar &radius;
      if (Archive::is_loading::value)
        sort_nodes_into_buckets();
    }
    void
    use_widest_kernel();
    // Whether a kernel has had to widen since the start of this run part.
    bool
    kernel_widened() const
    {
      return widened;
    }
    // For a checkpoint, taken after deposit(): what the next deposit needs
    // of the past (the averages themselves are already on the mesh).
    template <class Archive>
    void
    serialize(Archive &ar, const unsigned int)
    {
      ar &span_of_last_cycle;
    }

    // What one particle's volume is spread over across the plane: the slab
    // thickness in 2D, 1 in 3D [m].
    double
    slab_depth() const
    {
      return depth;
    }

    // Smallest distance between two vertices of a cell of the mesh [m].
    double
    smallest_cell() const
    {
      return smallest_cell_size;
    }

  private:
    static constexpr unsigned int n_vertices = 1u << dim;

    // A particle's cell: its box and the nodal values the forces need.
    struct CellCache
    {
      bool                                       valid = false;
      Point<dim>                                 lower, upper;
      std::array<double, n_vertices>             eps_m, eps_p;
      std::array<Tensor<1, dim>, n_vertices>     u_g, u_m;
      typename dealii::DoFHandler<dim>::active_cell_iterator cell;
    };

    // Sums over the samples (evaluations) and the kicks of a sub-cycle on
    // this rank.
    struct Accumulator
    {
      unsigned int   n_samples     = 0;
      unsigned int   density_class = 0;
      Point<dim>     position;     // sum of x_i
      double         coefficient_gas = 0., coefficient_medium = 0.; // sum V D
      // The impulses the kicks gave the particle [N s], and the time the
      // kicks covered [s].
      Tensor<1, dim> gas_impulse, medium_impulse, pressure_impulse;
      double         time = 0.;
    };

    struct Record
    {
      CellCache   cache;
      Accumulator sums;
    };

    // The fields at x; refreshes the cache if x left its cell. False if x is
    // in no cell with field values on this rank.
    struct Fields
    {
      double         eps_m, eps_p, eps_g;
      Tensor<1, dim> u_g, u_m;
    };
    // What the last evaluate() gave local particle i, for its kicks.
    struct Drag
    {
      Accumulator   *sums = nullptr; // null: outside this rank's fields
      double         coefficient_gas = 0., coefficient_medium = 0.; // V D
      Tensor<1, dim> u_g, u_m, pressure;
    };
    std::vector<Drag> drag_of_local_particle;
    // Per particle (of all ranks, by id): its pressure force in this
    // sub-cycle [N].
    std::unordered_map<unsigned long long, Tensor<1, dim>> pressure_force;
    Tensor<1, dim>
    adjoint_pressure_force(const Point<dim> &x, const dealii::Vector<double> &grad_p) const;
    bool
    fields_at(const Point<dim> &x, CellCache &cache) const;
    Fields
    interpolate(const Point<dim> &x, const CellCache &cache) const;
    void
    load_cell(const typename dealii::DoFHandler<dim>::active_cell_iterator &cell,
              CellCache                                                   &cache) const;

    // Deposition: the nodes within the kernel radius of x and their weights
    // K_j, normalised (sum m_j K_j = 1); with the widest radius if none is
    // within the kernel radius.
    void
    kernel_weights(const Point<dim>    &x,
                   std::vector<unsigned int> &nodes,
                   std::vector<double>       &weights) const;
    // The unnormalised weights of the nodes within distance r of x; returns
    // sum m_j K_j.
    double
    gather_nodes(const Point<dim>          &x,
                 double                     r,
                 std::vector<unsigned int> &near,
                 std::vector<double>       &weights) const;
    void
    sort_nodes_into_buckets();

    const CouplingParameters             prm;
    const continuum::TwoFluidParameters  fluid;
    const dem::DEMParameters             particles;
    const continuum::TwoFluidSolver<dim> &continuum;
    const double                         particle_volume, depth;
    const KernelWidth                    width;
    double                               radius; // the kernel's [m]
    double                               smallest_cell_size = 0.;
    double                               largest_cell       = 0.; // diagonal [m]
    // One warning per run part when a kernel had to widen.
    mutable bool widened = false;

    // Every unconstrained scalar node of the mesh (all ranks): position,
    // lumped volume, scalar dof and velocity dofs (gas, then medium).
    struct Node
    {
      Point<dim>                                      position;
      double                                          volume;
      dealii::types::global_dof_index                 scalar_dof;
      std::array<dealii::types::global_dof_index, 2 * dim> velocity_dofs;
    };
    std::vector<Node> nodes;
    // Nodes bucketed on a grid of spacing 'radius' over the bed box.
    std::vector<std::vector<unsigned int>> buckets;
    std::array<unsigned int, dim>          n_buckets;
    Point<dim>                             origin;
    unsigned int
    bucket_of(const std::array<int, dim> &b) const;

    std::unordered_map<unsigned long long, Record> records;
    // What evaluate() looked up for local particle i, for the next calls:
    // its record and its pressure force. Valid while the local particles
    // keep their ids and order and neither table changes: every DEM
    // sub-step asks for the same particles (doc/performance.md, "The fluid
    // forces' per-particle lookups kept across sub-steps").
    struct Entry
    {
      Record               *record;
      const Tensor<1, dim> *pressure;
    };
    std::vector<unsigned long long> ids_of_entries;
    std::vector<Entry>              entries;
    void
    look_up_entries(const std::vector<unsigned long long> &ids, unsigned int n);
    // The last sub-cycle, per particle sampled on this rank: a particle
    // that changed rank in the middle is deposited by both, each with what
    // it received there and its share of the time (else its drag
    // coefficient would count twice).
    struct Average
    {
      Point<dim>     position;
      double         coefficient_gas, coefficient_medium; // V D [kg/s]
      Tensor<1, dim> gas_impulse, medium_impulse;         // on the particle [N s]
    };
    std::vector<Average> averages;
    // The length of the last sub-cycle (0 for the instantaneous deposit at
    // the start) [s].
    double span_of_last_cycle = 0.;
    // Ordered by id, as are the sums over it: a hash table's order depends
    // on its history, which a resumed run does not share.
    std::map<unsigned long long, ParticleFluidForces<dim>> forces_of_last_cycle;
    std::vector<unsigned long long>                        ids_in_order;
    std::unique_ptr<dealii::GridTools::Cache<dim, dim>> grid_cache;
    // Hanging nodes of the scalar and velocity layouts.
    std::unique_ptr<dealii::AffineConstraints<double>> hanging_s, hanging_v;
  };
} // namespace flotsam::coupling

#endif

#ifndef flotsam_continuum_two_fluid_solver_h
#define flotsam_continuum_two_fluid_solver_h

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/function.h>
#include <deal.II/base/index_set.h>
#include <deal.II/base/tensor.h>
#include <deal.II/base/timer.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <flotsam/continuum/owned_nodes.h>
#include <flotsam/continuum/phase_fractions.h>
#include <flotsam/continuum/two_fluid_parameters.h>
#include <flotsam/core/bed_geometry.h>
#include <flotsam/linear_algebra/cell_matrix_scatter.h>
#include <flotsam/linear_algebra/diagonal_entries.h>
#include <flotsam/linear_algebra/incomplete_lu.h>
#include <flotsam/linear_algebra/vector_layout.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace dealii
{
  template <int dim, int spacedim>
  class DataOut;
  template <int dim, int spacedim>
  class FEValues;
  template <typename number>
  class Vector;
  template <typename number>
  class FullMatrix;
  namespace parallel::distributed
  {
    template <int dim, typename VectorType, int spacedim>
    class SolutionTransfer;
  }
} // namespace dealii

namespace dealii
{
  template <int dim, int spacedim>
  class FEFaceValues;
} // namespace dealii

namespace flotsam::continuum
{
  namespace internal
  {
    class LocalSum;
  }
  template <int dim>
  struct ManufacturedSolution;

  struct StepReport
  {
    bool         accepted = false;
    unsigned int nonlinear_iterations = 0;
    unsigned int linear_iterations = 0;
    double       clipped_mass_fraction = 0.; // see clip_and_rescale
    // The particle volume the step made room for, int S dt of the
    // constraint's displacement source [m^3, per unit depth in 2D].
    double       displaced_volume = 0.;
    std::string  failure; // why the step was rejected, empty if accepted
    // The kind of failure without its figures, for counting rejections.
    std::string  failure_kind;
  };

  // The timeseries.csv columns of the continuum (doc/cases.md).
  struct ContinuumDiagnostics
  {
    double p_bottom_centre;   // relative to the outlet [Pa]
    double pressure_drop;     // inlet average minus outlet [Pa]
    double medium_mass;       // [kg], per unit depth in 2D [kg/m]
    double mean_speed_medium; // eps_m-weighted mean |u_m| [m/s]
    double bed_height;        // width-averaged eps_m below half packed above it [m]
    double eps_m_min, eps_m_max;
  };

  // The vertical forces on each continuum over the whole domain in the
  // last accepted step, as the discrete momentum equations of that step
  // balance them [N, per unit depth in 2D]; index 0 gas, 1 medium. The
  // forces of the constrained rows (inlet, walls) are their residuals: the
  // force the boundary had to apply to hold the prescribed velocity.
  // Summed, every term of a phase gives minus the residual of its
  // unconstrained rows, which is zero at convergence
  // (doc/theory/momentum_budget.md).
  struct MomentumBudget
  {
    std::array<double, 2> weight{};          // int eps_k rho_k g
    std::array<double, 2> pressure{};        // -int eps_k dp/dy
    double                solid_pressure = 0.; // -int dP_m/dy (medium)
    std::array<double, 2> interphase_drag{}; // gas-medium, equal and opposite
    std::array<double, 2> particle_drag{};   // the particles' drag sources
    double                wall_shear = 0.;   // Johnson-Jackson (medium)
    std::array<double, 2> inlet_force{};     // reactions of the inlet rows
    std::array<double, 2> wall_force{};      // reactions of the wall rows
    std::array<double, 2> momentum_change{}; // -(lumped) d(momentum)/dt
    std::array<double, 2> convection{};      // -int eps_k rho_k u_k.grad v_k
    // The pressure force on the whole domain, (p_inlet - p_outlet) area =
    // -int dp/dy, is pressure[0] + pressure[1] + the particles' share,
    // -int eps_p dp/dy (they feel -V grad p), + the defect of the clamped
    // phase fractions, -int (1 - eps_g - eps_m - eps_p) dp/dy.
    double boundary_pressure = 0., particle_pressure_share = 0.,
           fraction_defect   = 0.;
    // Weight of the medium mass, M_m g, as the diagnostics count it.
    double medium_weight = 0.;

    double
    phase_sum(const unsigned int k) const
    {
      return weight[k] + pressure[k] + (k == 1 ? solid_pressure + wall_shear : 0.) +
             interphase_drag[k] + particle_drag[k] + inlet_force[k] + wall_force[k] +
             momentum_change[k] + convection[k];
    }
  };

  // Gas and medium as two interpenetrating continua (doc/theory/model.md
  // M2-M6) on equal-order Q1 elements; the time step is the pressure
  // correction of doc/theory/numerics.md with partial elimination of the drag,
  // and the medium fraction is transported by a bounded low-order algebraic
  // scheme with the frictional pressure implicit (doc/theory/two_fluid.md).
  //
  // Particle sources (issue 5) enter through particle_sources(): nodal
  // eps_p and, per velocity component, an implicit drag coefficient and an
  // explicit force density; they are zero until the coupling fills them.
  template <int dim>
  class TwoFluidSolver
  {
  public:
    using Vector = dealii::TrilinosWrappers::MPI::Vector;
    static constexpr unsigned int n_velocity_components = 2 * dim;

    TwoFluidSolver(const dealii::parallel::DistributedTriangulationBase<dim, dim> &tria,
                   const dealii::Mapping<dim>     &mapping,
                   const TwoFluidParameters       &parameters,
                   const BedGeometry              &geometry,
                   const dealii::Tensor<1, dim>   &gravity,
                   dealii::TimerOutput            &timer);
    ~TwoFluidSolver();

    // Degrees of freedom and the static bed at rest, hydrostatic pressure.
    void
    setup();

    // Verification only, before setup(): solve for the steady state of a
    // manufactured solution instead of the bed (manufactured_solution.h).
    void
    set_manufactured_solution(
      std::shared_ptr<const ManufacturedSolution<dim>> solution);

    // Verification only, after setup(): replaces the state by eps_m =
    // initial_fraction and the medium velocity (dim components, [m/s]),
    // then moves eps_m by n_steps transport steps of dt alone, no
    // momentum or pressure in between. Below the packed fraction the
    // compaction term is idle, so this is pure transport. Returns the
    // largest mass fraction a step had to clip (clip_and_rescale).
    double
    transport_through_velocity_field(const dealii::Function<dim> &initial_fraction,
                                     const dealii::Function<dim> &medium_velocity,
                                     double                       dt,
                                     unsigned int                 n_steps);

    // Largest step allowed by the CFL number of both phases [s].
    double
    stable_time_step(double cfl) const;

    // Advance from t^n by dt; a rejected step leaves the state at t^n.
    StepReport
    advance(double dt);

    ContinuumDiagnostics
    diagnostics() const;

    // The momentum budget of the last accepted step.
    const MomentumBudget &
    momentum_budget() const
    {
      return last_budget;
    }

    // The inlet gas flux of the following steps (velocity ramps) [m/s].
    void
    set_inlet_superficial_velocity(const double U)
    {
      prm.inlet_superficial_velocity = U;
    }

    // Adds the output contract's fields (doc/cases.md) to data_out.
    void
    add_fields(dealii::DataOut<dim, dim> &data_out) const;

    // Per-cell indicators of where eps_m changes (doc/theory/adaptivity.md).
    enum class VolumeFractionIndicator
    {
      // h^(1+dim/2) |grad eps_m| at the cell centre.
      gradient,
      // Kelly et al. (1983): the jump of the normal derivative of eps_m
      // across the cell's faces.
      kelly
    };
    // Adaptation: flag the cells that hold the given shares of the summed
    // indicator (none refined beyond maximum_level), then transfer.
    void
    flag_cells_by_volume_fraction_indicator(VolumeFractionIndicator indicator,
                                            double                  refine_fraction,
                                            double                  coarsen_fraction,
                                            unsigned int            maximum_level) const;
    // Largest minus smallest eps_m at the vertices of each locally owned
    // cell (by active cell index; 0 elsewhere): how far the fraction
    // changes across the cell.
    dealii::Vector<float>
    cell_volume_fraction_jumps() const;
    void
    prepare_for_mesh_change();
    // Interpolation onto coarser cells does not conserve the medium mass;
    // the fraction is rescaled to the mass before the change, and the
    // relative defect that was corrected is returned.
    double
    reinit_after_mesh_change();

    // Checkpoints (collective): the state of t^n and the particle sources
    // for the next step travel in the mesh's checkpoint data (p4est's
    // mesh), written by Triangulation::save() between
    // prepare_for_checkpoint() and checkpoint_written(), or, on a mesh
    // built again at the resume (strips), in the cell records 'records'
    // (io/cell_records.h); resume_from_checkpoint() reads them back after
    // Triangulation::load() (if any) and setup().
    void
    prepare_for_checkpoint(const std::string &records);
    void
    checkpoint_written();
    void
    resume_from_checkpoint(const std::string &records);
    template <class Archive>
    void
    serialize(Archive &ar, const unsigned int)
    {
      ar &sources.interval;
    }

    // Nodal values of the particles' kernel sums (coupling). The particles
    // hand over momentum as an impulse, not as a force: drag_impulse is what
    // they gave up over their sub-cycles and the continua have not yet
    // received. A step of dt receives the force drag_impulse / max(interval,
    // dt) plus the implicit change A_k (u_k^n - u_k) with A_k the drag
    // coefficient, and deliver_particle_drag() takes what the step received
    // off the impulse. So the continua receive exactly what the particles
    // gave, whatever the step lengths, and the implicit part is paid back by
    // the next step (doc/theory/coupling.md).
    struct ParticleSources
    {
      Vector eps_p, eps_p_old;      // scalar layout [-]
      Vector drag_coefficient_gas;  // scalar layout, A = sum K V D [kg/(m^3 s)]
      Vector drag_coefficient_medium;
      Vector drag_impulse;          // velocity layout [N s/m^3]
      // The time over which the particles brought the change of eps_p from
      // eps_p_old and the drag impulse [s]: rates of change are a property
      // of the particles' motion, not of the length of the step that uses
      // them (a retried, shorter step must not see a larger displacement
      // source or drag). 0: the step's own length.
      double interval = 0.;
    };
    // The particles' drag impulse still to be received, summed over the
    // nodes (vertical component; gas, medium) [N s] per unit depth in 2D
    // (collective).
    std::array<double, 2>
    vertical_drag_in_transit() const
    {
      const auto integrals = drag_impulse_integrals();
      return {{integrals[dim - 1], integrals[2 * dim - 1]}};
    }
    // int eps_p dx over the domain, per unit depth in 2D [m^3] (collective).
    double
    particle_volume() const;
    // The nodal lumped pressure gradient int phi_j grad p / int phi_j
    // (velocity layout, in the gas components): with the lumped volumes,
    // the adjoint of the particle volume deposit in the pressure force
    // (coupling).
    Vector
    nodal_pressure_gradient() const
    {
      return nodal_gradient(p);
    }
    ParticleSources &
    particle_sources();
    const ParticleSources &
    particle_sources() const
    {
      return sources;
    }

    const dealii::DoFHandler<dim> &
    scalar_dof_handler() const
    {
      return dof_scalar;
    }
    const dealii::DoFHandler<dim> &
    velocity_dof_handler() const
    {
      return dof_velocity;
    }
    const Vector &
    medium_fraction() const
    {
      return eps_m;
    }
    // Theta: the granular energy equation's state, the closure's nodal
    // value otherwise.
    const Vector &
    granular_temperature() const
    {
      return theta;
    }
    const Vector &
    pressure() const
    {
      return p;
    }
    const Vector &
    velocities() const
    {
      return u;
    }

  private:
    void
    setup_dofs();
    void
    set_initial_state();
    void
    build_velocity_constraints();
    void
    update_nodal_closures();
    struct LumpedClosureValues
    {
      Vector theta, p_kinetic;
    };
    // Matrices and preconditioners are built once per step, with the
    // coefficients (drag, viscosity, inertia, convection) at t^n; the outer
    // iterations only reassemble right-hand sides. Returns Theta and P_kin
    // of the granular temperature model at the state assembled, lumped
    // onto the nodes (owned): a closure model's nodal values of t^n.
    [[nodiscard]] LumpedClosureValues
    assemble_momentum_matrix(double dt);
    // Theta and P_kin of a closure model (algebraic, constant) become its
    // nodal values of the step.
    void
    take_closure_granular_temperature(const LumpedClosureValues &kinetic);
    void
    add_johnson_jackson_friction(
      const typename dealii::DoFHandler<dim>::active_cell_iterator &cell,
      const std::vector<std::array<unsigned int, 2 * dim>>         &local_dof,
      dealii::FEFaceValues<dim, dim>                               &face_values,
      dealii::FullMatrix<double>                                   &cell_matrix) const;
    PhaseFractions
    phase_fractions(const double eps_m, const double eps_p) const
    {
      return continuum::phase_fractions(eps_m, eps_p,
                                        prm.packed_void_fraction() - prm.packing_tolerance,
                                        prm.dilute_limit);
    }
    // Evaluated before the step is accepted, while t^n is still at hand
    // (collective).
    MomentumBudget
    evaluate_momentum_budget(double dt) const;
    MomentumBudget last_budget;
    void
    keep_constrained_rows(
      const typename dealii::DoFHandler<dim>::active_cell_iterator &cell,
      const std::vector<dealii::types::global_dof_index>           &dofs_v,
      const dealii::FullMatrix<double>                             &cell_matrix,
      const dealii::Vector<double>                                 &cell_rhs);
    // The pressure, solid-pressure and gravity forces of the current
    // iterate on the velocity dofs of one cell (fv_s reinitialised on it).
    void
    add_pressure_and_gravity(const dealii::FEValues<dim, dim>           &fv_s,
                             const std::array<unsigned int, (1u << dim)> &lid,
                             dealii::Vector<double>                     &cell_rhs) const;
    void
    assemble_pressure_matrix();
    // u times the continuity defect of the medium on its momentum rows:
    // the implicit part onto the matrix diagonal, the lagged part into the
    // right side (two_fluid_steps.cc).
    void
    add_medium_continuity_defect(double dt, internal::LocalSum &rhs_sum);
    unsigned int
    solve_momentum_predictor(double dt);
    unsigned int
    solve_pressure_correction(double dt);
    void
    correct_velocities();
    // Lumped L2 projection of grad f onto the nodes (velocity layout, in
    // the gas components).
    Vector
    nodal_gradient(const Vector &f) const;
    unsigned int
    transport_medium_fraction(double dt);
    void
    assemble_scalar_gradient();
    double
    clip_and_rescale(Vector &eps) const;
    // The granular energy equation (M7), positive by construction
    // (granular_energy.cc); with granular_energy only.
    unsigned int
    solve_granular_temperature(double dt);
    // Nodal Lun P_kin of the current eps_m and Theta (granular energy
    // equation).
    void
    update_kinetic_pressure();
    // The bounds of the iterate and its change over one outer iteration,
    // over all ranks (collective; iteration_change.cc): the largest
    // changes, or their volume-weighted rms (convergence norm).
    struct IterationChange
    {
      bool   finite;
      double eps_min, eps_max, d_eps, d_u, u_max, d_theta, theta_max;
    };
    IterationChange
    measure_iteration_change(const Vector &previous_eps, const Vector &previous_u,
                             const Vector &previous_theta) const;
    void
    restore_old_state();
    // displaced_share: of the particle volume not yet made room for, the
    // share the step displaced (1: all of it).
    void
    accept_new_state(double displaced_share = 1.);
    // The drag the accepted step of dt received, taken off the impulse.
    void
    deliver_particle_drag(double dt);
    // The time over which a step of dt spreads the particles' sources (the
    // change of eps_p, the drag impulse): their own interval, at least dt
    // [s].
    double
    source_interval(double dt) const;
    double
    displaced_volume(double dt) const;

    const dealii::parallel::DistributedTriangulationBase<dim, dim> &tria;
    const dealii::Mapping<dim>                                   &mapping;
    TwoFluidParameters                                            prm;
    // The granular energy equation when Theta is a state of its own (the
    // pde model), nullptr when it is a closure.
    const GranularEnergyEquation                                 *granular_energy;
    const BedGeometry                                             geometry;
    const dealii::Tensor<1, dim>                                  gravity;
    dealii::TimerOutput                                          &timer;
    MPI_Comm                                                      comm;

    dealii::FE_Q<dim>       fe_scalar;
    dealii::FESystem<dim>   fe_velocity; // gas 0..dim-1, medium dim..2dim-1
    dealii::DoFHandler<dim> dof_scalar, dof_velocity;
    dealii::IndexSet        owned_s, relevant_s, owned_v, relevant_v;
    // Every vector of the step is made from these (one map per layout)
    // and crosses between owned and ghosted through them.
    std::unique_ptr<linear_algebra::VectorLayout> layout_s, layout_v;
    // to = from through the layout of their size (scalar or velocity).
    void
    assign(Vector &to, const Vector &from) const;

    dealii::AffineConstraints<double> constraints_s;   // hanging nodes
    dealii::AffineConstraints<double> constraints_p;   // + p' = 0 at outlet
    dealii::AffineConstraints<double> constraints_v;   // + velocity BCs
    dealii::AffineConstraints<double> constraints_vh;  // hanging nodes only

    // Velocity dofs of each locally relevant scalar node, by component.
    std::vector<std::array<dealii::types::global_dof_index, 2 * dim>> node_velocity_dofs;
    // The same as positions in the local storage of the ghosted velocity
    // vectors, and the local positions of the scalar nodes of each locally
    // owned cell (by active cell index, in vertex order): the cell loops
    // read the state through these, without an index search or a
    // temporary per access (local_values()).
    std::vector<std::array<unsigned int, 2 * dim>>     node_velocity_lids;
    std::vector<std::array<unsigned int, (1u << dim)>> cell_scalar_lids;
    // The same for the loops over the locally owned nodes.
    OwnedNodes<dim> owned_nodes;
    // Per active cell, for the compaction cap of the eps_m transport.
    std::vector<double> cell_diameter;
    // The local storage of a ghosted vector, in the order of relevant_s
    // (scalars) or relevant_v (velocities).
    static const double *
    local_values(const Vector &v)
    {
      return v.trilinos_vector()[0];
    }

    // The rows of the momentum equations that the velocity constraints
    // replace (inlet and walls), as the cells assembled them before the
    // condensation: their residual is the force of the boundary
    // (momentum_budget()).
    struct ConstrainedRows
    {
      typename dealii::DoFHandler<dim>::active_cell_iterator cell; // scalar
      std::vector<unsigned int>  rows;     // local velocity dofs
      std::vector<bool>          at_inlet; // else at a wall
      std::vector<double>        matrix;   // rows.size() x dofs per cell
      std::vector<double>        rhs;
    };
    std::vector<ConstrainedRows> constrained_rows;

    dealii::TrilinosWrappers::SparseMatrix matrix_v, matrix_p, matrix_e, matrix_t;
    linear_algebra::CellMatrixScatter scatter_v, scatter_p, scatter_e, scatter_t;
    // Where the lumped masses, sinks and the medium-continuity defect go in.
    linear_algebra::DiagonalEntries diagonal_v, diagonal_e, diagonal_e_preconditioner, diagonal_t;
    // The eps_m solve: matrix_e is transport and mass; its preconditioner
    // adds a compact approximation of the compaction operator, which itself
    // is applied through the gradient matrices int phi_i d_a phi_j of the
    // scalar nodes (per mesh).
    dealii::TrilinosWrappers::SparseMatrix matrix_e_preconditioner;
    linear_algebra::CellMatrixScatter      scatter_e_preconditioner;
    std::vector<dealii::TrilinosWrappers::SparseMatrix> scalar_gradient;
    linear_algebra::IncompleteLU              momentum_preconditioner;
    dealii::TrilinosWrappers::PreconditionAMG pressure_preconditioner;
    Vector                                    momentum_rhs_fixed; // owned
    // The diagonal of the step's momentum matrix as assembled (the
    // continuity defect adds to it per outer iteration).
    std::vector<double>                       momentum_diagonal;

    // State (ghosted): the iterate and the last accepted time level.
    Vector eps_m, eps_m_old, p, p_old, u, u_old;
    // Theta is a state of the granular energy equation (theta_old its
    // accepted level), or the closure's nodal value of t^n taken once per
    // step (take_closure_granular_temperature); with the equation P_kin
    // follows Theta and eps_m after every outer iteration, and the solid
    // pressure is lagged by one (ghosted).
    Vector theta, theta_old, p_kinetic, solid_pressure, beta_gm;
    // Lumped quantities of the current momentum system (ghosted).
    // Per unit volume: a_k = eps_k rho_k / dt, the drag beta_gm, and the
    // partial-elimination coefficients d_g, d_m (doc/theory/numerics.md
    // appendix).
    Vector lumped_volume, inertia_gas, inertia_medium, correction_gas,
      correction_medium, medium_diagonal;
    Vector pressure_correction;
    mutable Vector gas_fraction_output;
    ParticleSources sources;
    // The step's share of the drag impulse [N/m^3] (velocity layout).
    Vector particle_drag_force;

    std::pair<std::vector<Vector *>, std::vector<Vector *>>
    checkpointed_vectors();
    using Transfer =
      dealii::parallel::distributed::SolutionTransfer<dim, Vector, dim>;
    std::unique_ptr<Transfer> transfer_s, transfer_v;
    std::shared_ptr<const ManufacturedSolution<dim>> manufactured;
    // Its sources at the quadrature points of the locally owned cells, by
    // active cell index: 2 dim momentum components, then the volume source
    // (evaluating them costs far more than the assembly).
    std::vector<double> manufactured_sources;
    const double *
    manufactured_source(const typename dealii::DoFHandler<dim>::active_cell_iterator &cell,
                        unsigned int q);
    double mass_before_transfer = 0.;
    // int I dx of each component of the drag impulse in transit, by the
    // lumped volumes (collective).
    std::array<double, 2 * dim>
    drag_impulse_integrals() const;
    std::array<double, 2 * dim> impulse_before_transfer{};
    double clipped_mass_fraction = 0.; // largest in the current step
  };
} // namespace flotsam::continuum

#endif

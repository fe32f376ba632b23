// Time convergence of a short two-fluid transient, a guard for changes of
// the time step and of the outer iteration: a 0.1 m x 0.2 m column filled
// with medium at eps_m = 0.5 (below packing, no free surface) on 10 x 20
// cells, free slip for both phases, the granular energy PDE, 0.1 m/s of
// gas. It runs 10 ms with steps of 0.2 ms (the transient starts from rest
// with the gas switched on), then from that state 8 ms more with fixed
// steps of 0.8, 0.4, 0.2 and 0.1 ms, the outer iterations converged far
// below the discretisation error (eps_m changes below 1e-9, velocities
// below 1e-7 of the largest). The scheme is first order in time (implicit
// Euler with the coefficients of t^n), so the differences between the
// solutions of successive steps, d(dt) = || x(dt) - x(dt/2) || over the
// nodes, must halve with dt: the observed order log2(d(2 dt) / d(dt)) of
// eps_m and of the pressure must lie in [0.8, 1.3] for both pairs. No step
// may be rejected (the steps must be the ones asked for).
//
// Not checked, because it does not hold yet (doc/performance.md, "Time
// convergence"): the velocities. The medium momentum eps_m u_m converges
// at first order between the two coarser pairs only (0.84, then 0.38), the
// gas velocity not at all (0.31, then -1: a floor independent of dt); with
// Johnson-Jackson walls or a free bed surface every field's order falls to
// 0.2-0.5. Their orders are printed.

#include "continuum_test_tools.h"

namespace
{
  // Nodal values: eps_m, the gas velocity, the medium momentum eps_m u_m
  // (the medium velocity of a node without medium is not a result), the
  // pressure.
  struct State
  {
    std::vector<double> eps_m, gas_velocity, medium_momentum, p;
    unsigned int        n_rejected;
  };

  State
  nodal_state(const test::ContinuumBed<2> &bed)
  {
    const auto        &solver = *bed.solver;
    const auto        &fe_v   = solver.velocity_dof_handler().get_fe();
    const unsigned int n      = solver.scalar_dof_handler().n_dofs();
    State              s;
    s.eps_m.assign(n, 0.);
    s.p.assign(n, 0.);
    s.gas_velocity.assign(2 * n, 0.);
    s.medium_momentum.assign(2 * n, 0.);
    std::vector<dealii::types::global_dof_index> dofs_s(4), dofs_v(fe_v.n_dofs_per_cell());
    auto vcell = solver.velocity_dof_handler().begin_active();
    for (const auto &cell : solver.scalar_dof_handler().active_cell_iterators())
      {
        cell->get_dof_indices(dofs_s);
        vcell->get_dof_indices(dofs_v);
        for (unsigned int v = 0; v < 4; ++v)
          {
            const auto   i   = dofs_s[v];
            const double eps = solver.medium_fraction()(i);
            s.eps_m[i]       = eps;
            s.p[i]           = solver.pressure()(i);
            for (unsigned int a = 0; a < 2; ++a)
              {
                const auto &u = solver.velocities();
                s.gas_velocity[2 * i + a] = u(dofs_v[fe_v.component_to_system_index(a, v)]);
                s.medium_momentum[2 * i + a] =
                  eps * u(dofs_v[fe_v.component_to_system_index(2 + a, v)]);
              }
          }
        ++vcell;
      }
    return s;
  }

  State
  run(const double dt)
  {
    test::ContinuumBed<2> bed(R"(
      subsection time stepping
        set initial time step = 2e-4
        set maximum time step = 2e-4
        set cfl               = 10
      end
      subsection geometry
        set width  = 0.1
        set height = 0.2
        set cells  = 10, 20
      end
      subsection gas
        set inlet superficial velocity = 0.1
        set wall model = free slip
      end
      subsection medium
        set initial bed height      = 0.2
        set initial volume fraction = 0.5
        set granular temperature model = pde
        set wall model = free slip
      end
      subsection continuum
        set linear solver tolerance      = 1e-12
        set volume fraction tolerance    = 1e-9
        set velocity tolerance           = 1e-7
        set maximum nonlinear iterations = 60
      end
    )");
    bed.run_to(0.01);
    bed.prm.control.maximum_time_step = dt;
    bed.dt                            = dt;
    bed.run_to(0.018);
    State s      = nodal_state(bed);
    s.n_rejected = bed.n_rejected;
    return s;
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  std::vector<State> runs;
  for (const double dt : {8e-4, 4e-4, 2e-4, 1e-4})
    {
      runs.push_back(run(dt));
      test::check_below("rejected steps with dt = " + std::to_string(dt) + " s",
                        runs.back().n_rejected, 0);
    }
  for (const auto &[name, field, checked] :
       std::vector<std::tuple<std::string, std::vector<double> State::*, bool>>{
         {"eps_m", &State::eps_m, true},
         {"pressure", &State::p, true},
         {"medium momentum eps_m u_m", &State::medium_momentum, false},
         {"gas velocity", &State::gas_velocity, false}})
    for (unsigned int k = 0; k + 2 < runs.size(); ++k)
      {
        const double order = std::log2(test::l2_distance(runs[k].*field, runs[k + 1].*field) /
                                       test::l2_distance(runs[k + 1].*field, runs[k + 2].*field));
        const std::string what =
          "observed order in dt of " + name + ", pair " + std::to_string(k + 1);
        if (checked)
          test::check_within(what, order, 1.05, 0.25);
        else
          test::out() << what << " (not checked): " << std::setprecision(2) << order
                      << std::endl;
      }
  return test::exit_code();
}

// The error that stopping the outer iterations leaves, against the time
// discretisation error it must stay below (doc/theory/two_fluid.md, "One
// time step"): a 0.1 m x 0.3 m column of 10 x 30 cells with a packed bed of
// 0.15 m (a free surface, where one node at the surface can hold back a
// max-norm test), 0.1 m/s of gas from rest, the granular energy PDE and
// Johnson-Jackson walls, 20 ms in fixed steps of 0.4 ms. Four runs:
//   - "converged": outer iterations to eps_m changes below 1e-9 and
//     velocity changes below 1e-7 of the largest;
//   - the same with steps of 0.2 ms: d = || x(0.4 ms) - x(0.2 ms) || is
//     the size of the time discretisation error at 0.4 ms (first order);
//   - the production tolerances (1e-4, 1e-2) with the max norm and with
//     the rms norm (`continuum/convergence norm`).
// For eps_m and the pressure, || x(norm) - x(converged) || over the nodes
// must be below half of d (in [0, 0.5]) for both norms: the iterations stop where their
// error is smaller than the one the step makes anyway. The linear solves
// are tight in every run, so that only the stopping test differs. No step
// may be rejected (the steps must be the ones asked for). The outer
// iterations per step of each run are printed.

#include "continuum_test_tools.h"

namespace
{
  struct State
  {
    std::vector<double> eps_m, p;
    unsigned long       n_rejected = 0, outer_iterations = 0, n_steps = 0;
  };

  State
  run(const double dt, const std::string &tolerances)
  {
    test::ContinuumBed<2> bed(R"(
      subsection time stepping
        set initial time step = )" + std::to_string(dt) + R"(
        set maximum time step = )" + std::to_string(dt) + R"(
        set cfl               = 10
      end
      subsection geometry
        set width  = 0.1
        set height = 0.3
        set cells  = 10, 30
      end
      subsection gas
        set inlet superficial velocity = 0.1
      end
      subsection medium
        set initial bed height         = 0.15
        set granular temperature model = pde
        set wall model                 = johnson jackson
      end
      subsection continuum
        set linear solver tolerance      = 1e-12
        set maximum nonlinear iterations = 60
        )" + tolerances + R"(
      end
    )");
    State s;
    bed.run_to(0.02);
    s.outer_iterations = bed.n_outer_iterations;
    s.n_rejected       = bed.n_rejected;
    s.n_steps    = bed.n_steps;
    const unsigned int n = bed.solver->scalar_dof_handler().n_dofs();
    for (unsigned int i = 0; i < n; ++i)
      {
        s.eps_m.push_back(bed.solver->medium_fraction()(i));
        s.p.push_back(bed.solver->pressure()(i));
      }
    return s;
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const std::string converged = "set volume fraction tolerance = 1e-9\n"
                                "set velocity tolerance = 1e-7\n";
  const std::string production = "set volume fraction tolerance = 1e-4\n"
                                 "set velocity tolerance = 1e-2\n";
  const State reference = run(4e-4, converged);
  const State half_step = run(2e-4, converged);
  const State max_norm  = run(4e-4, production + "set convergence norm = max\n");
  const State rms_norm  = run(4e-4, production + "set convergence norm = rms\n");
  for (const auto &[name, s] : std::vector<std::pair<std::string, const State *>>{
         {"converged", &reference},
         {"converged, half step", &half_step},
         {"max norm", &max_norm},
         {"rms norm", &rms_norm}})
    {
      test::check_below("rejected steps, " + name, s->n_rejected, 0);
      test::out() << "outer iterations per step, " << name << ": " << std::setprecision(3)
                  << double(s->outer_iterations) / s->n_steps << std::endl;
    }
  for (const auto &[name, field] :
       std::vector<std::pair<std::string, std::vector<double> State::*>>{{"eps_m", &State::eps_m},
                                                                       {"pressure", &State::p}})
    {
      const double time_error = test::l2_distance(reference.*field, half_step.*field);
      for (const auto &[norm, s] : std::vector<std::pair<std::string, const State *>>{
             {"max", &max_norm}, {"rms", &rms_norm}})
        test::check_within("outer iteration error of " + name + " over the time error, " +
                             norm + " norm",
                           test::l2_distance(s->*field, reference.*field) / time_error,
                           0.25,
                           0.25,
                           2);
    }
  return test::exit_code();
}

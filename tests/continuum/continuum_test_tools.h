// Shared set-up and checks of the continuum tests (not a test itself:
// deal_ii_pickup_tests() only picks up NAME.cc files that have a
// NAME.output next to them).
#ifndef flotsam_tests_continuum_test_tools_h
#define flotsam_tests_continuum_test_tools_h

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/timer.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/fe/mapping_q.h>

#include <flotsam/continuum/manufactured_solution.h>
#include <flotsam/continuum/two_fluid_solver.h>
#include <flotsam/simulation/parameters.h>

#include <algorithm>
#include <cmath>
#include <vector>
#include <functional>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

namespace test
{
  inline unsigned int n_failed = 0;

  // std::cout on rank 0, a sink elsewhere.
  inline std::ostream &
  out()
  {
    static std::ostringstream sink;
    sink.str("");
    return dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0 ? std::cout :
                                                                          sink;
  }

  inline bool
  root()
  {
    return dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  }

  // |measured - reference| <= tolerance |reference|; prints both.
  inline void
  check_relative(const std::string &what,
                 const double       measured,
                 const double       reference,
                 const double       tolerance,
                 const int          digits = 4)
  {
    const double dev  = std::abs(measured - reference) / std::abs(reference);
    const bool   pass = dev <= tolerance;
    n_failed += pass ? 0 : 1;
    if (root())
      std::cout << what << ": measured " << std::setprecision(digits) << measured
                << ", reference " << reference << ", tolerance "
                << std::setprecision(2) << 100. * tolerance << " %: "
                << (pass ? "PASS" : "FAIL") << std::endl;
  }

  // |measured - reference| <= tolerance; prints both.
  inline void
  check_within(const std::string &what,
               const double       measured,
               const double       reference,
               const double       tolerance,
               const int          digits = 3)
  {
    const bool pass = std::abs(measured - reference) <= tolerance;
    n_failed += pass ? 0 : 1;
    if (root())
      std::cout << what << ": measured " << std::setprecision(digits) << measured
                << ", reference " << reference << " +- " << tolerance << ": "
                << (pass ? "PASS" : "FAIL") << std::endl;
  }

  // measured <= bound; prints whether it holds, not the value (which may
  // be round-off).
  inline void
  check_below(const std::string &what, const double measured, const double bound)
  {
    const bool pass = measured <= bound;
    n_failed += pass ? 0 : 1;
    if (root())
      std::cout << what << " <= " << bound << ": " << (pass ? "PASS" : "FAIL")
                << std::endl;
    if (!pass && root())
      std::cout << "  (measured " << measured << ")" << std::endl;
  }

  // measured >= bound, printing the measured value.
  inline void
  check_above(const std::string &what,
              const double       measured,
              const double       bound,
              const int          digits = 4)
  {
    const bool pass = measured >= bound;
    n_failed += pass ? 0 : 1;
    if (root())
      std::cout << what << ": measured " << std::setprecision(digits) << measured
                << ", must be >= " << bound << ": " << (pass ? "PASS" : "FAIL")
                << std::endl;
  }

  inline int
  exit_code()
  {
    if (root())
      std::cout << (n_failed == 0 ? "all checks passed" : "CHECKS FAILED")
                << std::endl;
    return n_failed == 0 ? 0 : 1;
  }

  // The bubbling column of refinement.cc and kelly_indicator.cc: 0.1 m x
  // 0.3 m on 8 x 24 cells, 0.15 m of medium, air at 0.13 m/s, free-slip
  // gas walls, the algebraic granular temperature.
  inline std::string
  small_bubbling_column()
  {
    return R"(
      subsection simulation
        set dimension = 2
      end
      subsection time stepping
        set initial time step = 1e-4
        set maximum time step = 1e-3
      end
      subsection geometry
        set width  = 0.1
        set height = 0.3
        set cells  = 8, 24
      end
      subsection gas
        set inlet superficial velocity = 0.13
        set wall model = free slip
      end
      subsection medium
        set initial bed height = 0.15
      end
    )";
  }

  // The gently fluidized emulsion of uniform_emulsion.cc and
  // coupling/buoyancy.cc: a 0.1 m x 0.4 m column with 0.2 m of medium at
  // 1.1 U_mf (0.07 m/s), free slip for both phases at the walls, the
  // granular energy PDE; cells_across cells over the width, square cells.
  inline std::string
  gently_fluidized_emulsion(const unsigned int cells_across)
  {
    return R"(
      subsection time stepping
        set initial time step = 1e-4
        set maximum time step = 1e-3
      end
      subsection geometry
        set width  = 0.1
        set height = 0.4
        set cells  = )" +
           std::to_string(cells_across) + ", " + std::to_string(4 * cells_across) + R"(
      end
      subsection gas
        set inlet superficial velocity = 0.07
        set wall model = free slip
      end
      subsection medium
        set initial bed height = 0.2
        set granular temperature model = pde
        set wall model = free slip
      end
      subsection continuum
        set linear solver tolerance = 1e-7
      end
    )";
  }

  // A bed built from parameter-file text (doc/cases.md sections), its mesh and
  // the two-fluid solver; time stepping with the CFL limit and retries as
  // in the application.
  template <int dim>
  struct ContinuumBed
  {
    flotsam::Parameters                                    prm;
    dealii::parallel::distributed::Triangulation<dim, dim> tria;
    dealii::MappingQ<dim>                                  mapping;
    dealii::TimerOutput                                    timer;
    std::unique_ptr<flotsam::continuum::TwoFluidSolver<dim>> solver;
    double time = 0., dt;
    unsigned int n_steps = 0, n_rejected = 0;
    unsigned long n_outer_iterations = 0; // of the accepted steps

    // With a manufactured solution, the solver approximates its steady
    // state instead of the bed's.
    explicit ContinuumBed(
      const std::string &parameters,
      std::function<std::shared_ptr<const flotsam::continuum::ManufacturedSolution<dim>>(
        const flotsam::Parameters &)> manufactured = {})
      : tria(MPI_COMM_WORLD)
      , mapping(1)
      , timer(MPI_COMM_WORLD, std::cout, dealii::TimerOutput::never,
              dealii::TimerOutput::wall_times)
    {
      dealii::ParameterHandler handler;
      flotsam::Parameters::declare_parameters(handler);
      handler.parse_input_from_string(parameters);
      prm.parse_parameters(handler);
      prm.geometry.create_mesh(tria);
      prm.geometry.refine_along_distributor(tria);
      solver = std::make_unique<flotsam::continuum::TwoFluidSolver<dim>>(
        tria, mapping, prm.fluid, prm.geometry,
        prm.control.template gravity<dim>(), timer);
      if (manufactured)
        solver->set_manufactured_solution(manufactured(prm));
      solver->setup();
      dt = prm.control.initial_time_step;
    }

    // Advance to t_end; calls observe() after every accepted step.
    template <typename Observer>
    void
    run_to(const double t_end, Observer observe)
    {
      while (time < t_end * (1. - 1e-12))
        {
          double step = std::min({dt, solver->stable_time_step(prm.control.cfl),
                                  t_end - time, prm.control.maximum_time_step});
          while (true)
            {
              const auto report = solver->advance(step);
              if (report.accepted)
                {
                  n_outer_iterations += report.nonlinear_iterations;
                  break;
                }
              ++n_rejected;
              step *= 0.5;
              AssertThrow(step >= prm.control.minimum_time_step,
                          dealii::ExcMessage(report.failure));
            }
          time += step;
          ++n_steps;
          dt = std::min(1.2 * step, prm.control.maximum_time_step);
          observe();
        }
    }

    void
    run_to(const double t_end)
    {
      run_to(t_end, [] {});
    }
  };

  // Euclidean distance of two nodal vectors, as the convergence tests
  // compare whole fields.
  inline double
  l2_distance(const std::vector<double> &a, const std::vector<double> &b)
  {
    double d = 0.;
    for (unsigned int i = 0; i < a.size(); ++i)
      d += (a[i] - b[i]) * (a[i] - b[i]);
    return std::sqrt(d);
  }
} // namespace test

#endif

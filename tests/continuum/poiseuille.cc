// Gas-only channel with the production boundary conditions
// (doc/verification.md, Poiseuille): uniform gas inflow U at the inlet, no
// slip on the side walls, the pressure outlet, no medium. Away from the inlet
// and the outlet the steady flow is plane Poiseuille flow,
//   u_y = (3/2) U (1 - xi^2), xi = 2 x / W - 1,  dp/dy = -12 mu U / W^2,
// written here independently of the solver. Measured in the middle fifth
// of a channel four widths tall (the entrance and outlet disturbances
// decay within about one width at this Reynolds number, rho U W / mu =
// 0.01): the L2 error of the gas velocity on three meshes, whose order
// must be within 0.2 of 2 (Q1), and the pressure gradient on the finest,
// within 1 % (the mean flow rate then matches the inlet's).

#include "manufactured_tools.h"

#include <deal.II/numerics/vector_tools.h>

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  constexpr double W = 1., H = 4., U = 0.01, mu = 1.;
  constexpr double y_low = 0.4 * H, y_high = 0.6 * H;
  std::vector<double> errors;
  double              gradient = 0.;
  const std::vector<unsigned int> cells = {4, 8, 16};
  test::out() << "cells across | L2 error of u_g in the middle (relative) | dp/dy [Pa/m]"
              << std::endl;
  for (const unsigned int n : cells)
    {
      test::ContinuumBed<2> bed(R"(
        subsection simulation
          set dimension = 2
          set gravity   = 0
        end
        subsection time stepping
          set initial time step = 0.01
          set maximum time step = 0.01
          set cfl               = 10
        end
        subsection geometry
          set width  = 1
          set height = 4
          set cells  = )" + std::to_string(n) + ", " + std::to_string(4 * n) + R"(
        end
        subsection gas
          set density                    = 1
          set viscosity                  = 1
          set inlet superficial velocity = 0.01
        end
        subsection medium
          set initial bed height      = 0
          set initial volume fraction = 0
          set density                 = 1
          set diameter                = 1
        end
      )" + test::steady_state_stepping);
      test::run_to_steady_state(bed, 0.01, 1e-7, 10.);

      const test::FunctionOf<2> exact(4, [](const dealii::Point<2> &x, auto &v) {
        const double xi = 2. * x[0] / W - 1.;
        v    = 0.;
        v(1) = 1.5 * U * (1. - xi * xi);
      });
      const dealii::ComponentSelectFunction<2> gas({0, 2}, 4);
      const dealii::QGauss<2>                  quad(3);
      const auto &dof = bed.solver->velocity_dof_handler();
      auto        zero = bed.solver->velocities();
      zero             = 0.;
      double norms[2];
      for (unsigned int k = 0; k < 2; ++k)
        {
          dealii::Vector<double> cellwise(bed.tria.n_active_cells());
          dealii::VectorTools::integrate_difference(
            bed.mapping, dof, k == 0 ? bed.solver->velocities() : zero, exact, cellwise,
            quad, dealii::VectorTools::L2_norm, &gas);
          for (const auto &cell : bed.tria.active_cell_iterators())
            if (cell->center()[1] < y_low || cell->center()[1] > y_high)
              cellwise(cell->active_cell_index()) = 0.;
          norms[k] = cellwise.l2_norm();
        }
      errors.push_back(norms[0] / norms[1]);
      const auto p_at = [&](const double y) {
        return dealii::VectorTools::point_value(bed.mapping, bed.solver->scalar_dof_handler(),
                                                bed.solver->pressure(),
                                                dealii::Point<2>(0.5 * W, y));
      };
      gradient = (p_at(y_high) - p_at(y_low)) / (y_high - y_low);
      test::out() << std::setw(4) << n << "  " << std::scientific << std::setprecision(3)
                  << errors.back() << "  " << gradient << std::defaultfloat << std::endl;
    }
  for (unsigned int i = 1; i < errors.size(); ++i)
    test::check_within("observed L2 order of u_g, " + std::to_string(cells[i - 1]) +
                         " -> " + std::to_string(cells[i]) + " cells",
                       std::log(errors[i - 1] / errors[i]) /
                         std::log(double(cells[i]) / cells[i - 1]),
                       2., 0.2);
  test::check_relative("dp/dy on the finest mesh [Pa/m] vs -12 mu U / W^2", gradient,
                       -12. * mu * U / (W * W), 0.01);
  return test::exit_code();
}

// The packed-bed check shared by ergun_packed_bed (2D) and
// ergun_packed_bed_3d. Not a test itself (no .output next to it).
#ifndef flotsam_tests_continuum_ergun_tools_h
#define flotsam_tests_continuum_ergun_tools_h

#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/fe_values.h>

#include "continuum_test_tools.h"

namespace test
{
  // Packed bed below minimum fluidization (doc/verification.md): at a
  // superficial velocity of 0.03 m/s (about half of U_mf) the medium stays
  // packed and the pressure drop over the bed equals Ergun's
  //   dP/dy = 150 mu U eps_m^2 / (eps_g^3 d^2) + 1.75 rho_g U^2 eps_m / (eps_g^3 d)
  // of the bed's own voidage, integrated over the column, within 5 %. The
  // Ergun formula is written here independently of the solver's drag
  // closure. The column is 0.02 m
  // wide (and 0.01 m deep in 3D), 0.2 m tall, the bed 0.1 m; the geometry
  // section gives the cells.
  template <int dim>
  void
  check_packed_bed_against_ergun(const std::string &geometry)
  {
    ContinuumBed<dim> bed(R"(
      subsection simulation
        set dimension = )" + std::to_string(dim) + R"(
      end
      subsection time stepping
        set initial time step = 1e-4
        set maximum time step = 1e-3
      end
      subsection gas
        set inlet superficial velocity = 0.03
        # four cells across: no slip would block a fifth of the width
        set wall model = free slip
      end
      subsection medium
        set initial bed height = 0.1
      end
    )" + geometry);
    bed.run_to(0.15);

    const auto   d    = bed.solver->diagnostics();
    const auto  &f    = bed.prm.fluid;
    const double area = dim == 2 ? bed.prm.geometry.width :
                                   bed.prm.geometry.width * bed.prm.geometry.depth;
    const double U  = f.inlet_superficial_velocity;
    const double mu = f.gas.viscosity, rho = f.gas.density, dm = f.medium.diameter;
    const auto   ergun_gradient = [&](const double em) {
      const double eg = 1. - em;
      return 150. * mu * U * em * em / (eg * eg * eg * dm * dm) +
             1.75 * rho * U * U * em / (eg * eg * eg * dm);
    };
    // Ergun's gradient of the local voidage integrated over the column (it
    // vanishes where there is no medium), so that the reference needs no
    // bed height: with the mean voidage of a measured height it moved by
    // 4 % with the surface's position within a cell.
    double                    integral = 0.;
    const dealii::QGauss<dim> quad(3);
    dealii::FEValues<dim>     fv(bed.mapping, bed.solver->scalar_dof_handler().get_fe(), quad,
                             dealii::update_values | dealii::update_JxW_values);
    std::vector<double>       e_q(quad.size());
    for (const auto &cell : bed.solver->scalar_dof_handler().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fv.reinit(cell);
          fv.get_function_values(bed.solver->medium_fraction(), e_q);
          for (unsigned int q = 0; q < quad.size(); ++q)
            integral += ergun_gradient(std::clamp(e_q[q], 0., 1.)) * fv.JxW(q);
        }
    const double ergun = dealii::Utilities::MPI::sum(integral, MPI_COMM_WORLD) / area;
    // The gas weight, rho_g g L over the column (bed and freeboard alike to
    // 1e-4 of the drop).
    const double gas_column = rho * 9.81 * bed.prm.geometry.height;
    const double weight     = d.medium_mass * 9.81 / area;

    out() << bed.tria.n_global_active_cells() << " cells; bed height " << std::setprecision(4)
          << d.bed_height << " m, mean eps_m "
          << d.medium_mass / (f.medium.density * area * d.bed_height) << std::endl;
    check_relative("pressure drop over the bed [Pa] vs Ergun of the local voidage",
                   d.pressure_drop - gas_column, ergun, 0.05);
    check_below("pressure drop / bed weight (packed: below 1)",
                (d.pressure_drop - gas_column) / weight, 0.95);
    check_below("eps_m max - packed fraction", d.eps_m_max - 0.6, 0.02);
    check_below("-eps_m min", -d.eps_m_min, 0.);
  }
} // namespace test

#endif

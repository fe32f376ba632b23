// The packed-bed check shared by ergun_packed_bed (2D) and
// ergun_packed_bed_3d. Not a test itself (no .output next to it).
#ifndef flotsam_tests_continuum_ergun_tools_h
#define flotsam_tests_continuum_ergun_tools_h

#include "continuum_test_tools.h"

namespace test
{
  // Packed bed below minimum fluidization (doc/verification.md): at a
  // superficial velocity of 0.03 m/s (about half of U_mf) the medium stays
  // packed and the pressure drop over the bed equals Ergun's
  //   dP/H = 150 mu U eps_m^2 / (eps_g^3 d^2) + 1.75 rho_g U^2 eps_m / (eps_g^3 d)
  // at the bed's own mean voidage, within 5 %. The Ergun formula is written
  // here independently of the solver's drag closure. The column is 0.02 m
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
    const double U     = f.inlet_superficial_velocity;
    const double H     = d.bed_height;
    const double eps_m = d.medium_mass / (f.medium.density * area * H);
    const double eps_g = 1. - eps_m;
    const double mu = f.gas.viscosity, rho = f.gas.density, dm = f.medium.diameter;
    const double ergun_gradient =
      150. * mu * U * eps_m * eps_m / (eps_g * eps_g * eps_g * dm * dm) +
      1.75 * rho * U * U * eps_m / (eps_g * eps_g * eps_g * dm);
    // The gas column above the bed adds rho_g g (L - H).
    const double gas_column = rho * 9.81 * (bed.prm.geometry.height - H);
    const double weight     = d.medium_mass * 9.81 / area;

    out() << "bed height " << std::setprecision(4) << H << " m, mean eps_m " << eps_m
          << std::endl;
    check_relative("pressure drop over the bed [Pa] vs Ergun",
                   d.pressure_drop - gas_column, ergun_gradient * H, 0.05);
    check_below("pressure drop / bed weight (packed: below 1)",
                (d.pressure_drop - gas_column) / weight, 0.95);
    check_below("eps_m max - packed fraction", d.eps_m_max - 0.6, 0.02);
    check_below("-eps_m min", -d.eps_m_min, 0.);
  }
} // namespace test

#endif

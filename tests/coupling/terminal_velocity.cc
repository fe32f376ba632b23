// One particle settling in the gas alone (doc/verification.md, coupling): a
// 6.7 mm particle of 2000 kg/m^3 released at rest in a column of still,
// viscous gas (0.1 Pa s, so that it reaches its terminal velocity, about
// 0.5 m/s, within 0.1 m; relaxation time 0.05 s) with no medium. At the
// terminal state the weight less the buoyancy balances the drag of (M12),
//   (rho_p - rho_g) V g = V D_gp(eps_g, |w|) |w|,   w = u_g(x_p) - v_p,
// whose root |w| is found here by bisection of the drag law at the gas
// fraction the particle sees. Checked: the slip after 0.4 s within 1 % of
// that root. The slip, not the particle velocity, is the invariant: the
// particle's reaction drags the gas around it along (the slab is 100
// particle diameters thick to keep that small; it is printed).

#include <deal.II/numerics/vector_tools.h>

#include <flotsam/closures/drag.h>

#include "coupling_test_tools.h"

int
main(int argc, char **argv)
{
  using namespace dealii;
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const double d = 6.7e-3, rho_p = 2000., x0 = 0.05, y0 = 0.4;
  test::CoupledBed<2> bed(R"(
    subsection simulation
      set dimension = 2
    end
    subsection geometry
      set width  = 0.1
      set height = 0.5
      set cells  = 10, 50
    end
    subsection gas
      set density                    = 1.2
      set viscosity                  = 0.1
      set inlet superficial velocity = 0
    end
    subsection medium
      set initial bed height = 0
    end
    subsection particles
      set diameter           = 6.7e-3
      set densities          = 2000
      set number per density = 0
      set slab thickness     = 0.67
    end
  )",
                          {{Point<2>(x0, y0), Tensor<1, 2>(), {}, 0}});

  while (bed.time < 0.4 - 1e-12)
    bed.step(1e-3);

  const Point<2>     x = bed.dem->positions()[0];
  const Tensor<1, 2> v = bed.dem->velocities()[0];
  Vector<double>     u(4);
  VectorTools::point_value(bed.mapping, bed.continuum->velocity_dof_handler(),
                           bed.continuum->velocities(), x, u);
  const double eps_p = VectorTools::point_value(bed.mapping,
                                                bed.continuum->scalar_dof_handler(),
                                                bed.continuum->particle_sources().eps_p, x);
  const double eps_g = 1. - eps_p;
  const auto  &gas   = bed.prm.fluid.gas;
  const double weight = (rho_p - gas.density) * 9.81;
  double       lo = 0., hi = 10.;
  for (unsigned int k = 0; k < 100; ++k)
    {
      const double w = 0.5 * (lo + hi);
      (flotsam::closures::gidaspow_drag_per_solid_volume(eps_g, w, d, gas) * w < weight ? lo :
                                                                                         hi) = w;
    }
  const double slip = v[1] - u(1);
  test::out() << "particle fell " << std::setprecision(3) << y0 - x[1]
              << " m; gas fraction at the particle " << std::setprecision(4) << eps_g
              << "; gas velocity there " << std::setprecision(2) << u(1) << " m/s"
              << std::endl;
  test::check_relative("terminal slip -(v_p - u_g) [m/s] vs the root of the drag balance",
                       -slip, 0.5 * (lo + hi), 0.01);
  test::check_below("|horizontal particle velocity| [m/s]", std::abs(v[0]), 1e-3);
  return test::exit_code();
}

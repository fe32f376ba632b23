// Velocity ramp through minimum fluidization (doc/verification.md): the
// superficial gas velocity is raised in stages; each stage is held until
// the bed is steady (packed) or statistically steady (fluidized) and its
// pressure drop averaged. Below U_mf the pressure drop grows in proportion
// to U (Ergun); above it, it stays at the bed weight per area (within 2 %).
// U_mf, where the Ergun line of the packed stages meets the weight, is
// compared with Ergun's own value for eps_mf = 0.4, 0.064 m/s (doc/cases.md),
// within 15 %.

#include "continuum_test_tools.h"

#include <vector>

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  test::ContinuumBed<2> bed(R"(
    subsection simulation
      set dimension = 2
    end
    subsection time stepping
      set initial time step = 1e-4
      set maximum time step = 1e-3
    end
    subsection geometry
      set width  = 0.02
      set height = 0.3
      set cells  = 4, 60
    end
    subsection gas
      set inlet superficial velocity = 0.02
      # four cells across: no slip would block a fifth of the width
      set wall model = free slip
    end
    subsection medium
      set initial bed height = 0.2
    end
  )");

  const double W      = bed.prm.geometry.width;
  const double weight = bed.solver->diagnostics().medium_mass * 9.81 / W;
  const double gas_column = bed.prm.fluid.gas.density * 9.81 * bed.prm.geometry.height;
  test::out() << "bed weight per area " << std::setprecision(5) << weight << " Pa"
              << std::endl;

  // The first stage starts from the fluidized initial state and compacts
  // for 0.15 s; the second starts packed; each is then averaged for 0.05 s
  // (packed) or 0.15 s (fluidized).
  const std::vector<double> velocities = {0.02, 0.04, 0.1};
  std::vector<double>       drops;
  for (const double U : velocities)
    {
      const bool   packed       = U < 0.064;
      const double settle       = (U == velocities[1]) ? 0.05 : 0.15;
      const double average_from = settle;
      const double hold         = settle + (packed ? 0.05 : 0.15);
      bed.solver->set_inlet_superficial_velocity(U);
      const double start = bed.time;
      bed.run_to(start + average_from);
      double sum = 0., duration = 0.;
      double last = bed.time;
      bed.run_to(start + hold, [&] {
        const double dt = bed.time - last;
        sum += (bed.solver->diagnostics().pressure_drop - gas_column) * dt;
        duration += dt;
        last = bed.time;
      });
      drops.push_back(sum / duration);
      test::out() << "U = " << U << " m/s: mean pressure drop " << std::setprecision(4)
                  << drops.back() << " Pa = " << drops.back() / weight
                  << " bed weights" << std::endl;
    }

  // Packed stages: dP = k U (+ a small quadratic part); fitted through
  // the origin by least squares.
  const double k = (velocities[0] * drops[0] + velocities[1] * drops[1]) /
                   (velocities[0] * velocities[0] + velocities[1] * velocities[1]);
  test::check_below("packed stage 0.04 m/s: dP / weight", drops[1] / weight, 0.9);
  test::check_relative("fluidized stage 0.1 m/s: dP [Pa] vs bed weight", drops[2],
                       weight, 0.02);
  test::check_relative("U_mf [m/s] vs Ergun at eps_mf = 0.4", weight / k, 0.064, 0.15);
  const auto d = bed.solver->diagnostics();
  test::check_below("eps_m max - packed fraction", d.eps_m_max - 0.6, 0.02);
  test::check_below("-eps_m min", -d.eps_m_min, 0.);
  return test::exit_code();
}

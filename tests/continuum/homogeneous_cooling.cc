// Homogeneous cooling (issue 4, doc/verification.md): a medium at rest filling
// a closed box, without gravity or gas drag, keeps its fraction while its
// granular temperature decays by collisions only,
//   d Theta/dt = -gamma_m / (1.5 rho_m eps_m),  gamma_m = C Theta^{3/2},
// which is Haff's law
//   Theta(t) = Theta_0 / (1 + t/tau)^2,  1/tau = C sqrt(Theta_0) / (3 rho_m eps_m).
// C is computed here from Lun et al.'s formula by hand, not by the closure
// the solver calls. Checked: Theta against Haff within 1 % at three times
// (about 0.6, 0.35 and 0.15 Theta_0), Theta uniform to 1e-8 relative, the
// medium at rest. The step, 1e-5 s = tau/630, keeps the backward-Euler
// error near 0.1 %.

#include <deal.II/lac/trilinos_vector.h>

#include "continuum_test_tools.h"

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const double eps = 0.3, theta_0 = 1e-2;
  test::ContinuumBed<2> bed(R"(
    subsection simulation
      set dimension = 2
      set gravity   = 0
    end
    subsection time stepping
      set initial time step = 1e-5
      set maximum time step = 1e-5
    end
    subsection geometry
      set width  = 0.02
      set height = 0.02
      set cells  = 4, 4
    end
    subsection gas
      set inlet superficial velocity = 0
      # No viscosity: no drag at rest, so no drag sink 3 beta Theta.
      set viscosity = 0
    end
    subsection medium
      set initial bed height          = 0.02
      set initial volume fraction     = 0.3
      set initial perturbation        = 0
      set granular temperature model  = pde
      set initial granular temperature = 1e-2
      set restitution coefficient     = 0.9
    end
  )");

  const auto  &m     = bed.prm.fluid.medium;
  const double e     = m.restitution, eta = 0.5 * (1. + e);
  const double g0    = (1. - 0.5 * eps) / std::pow(1. - eps, 3); // Carnahan-Starling
  const double C     = 48. / std::sqrt(M_PI) * eta * (1. - eta) * m.density * eps *
                   eps * g0 / m.diameter;
  const double tau   = 3. * m.density * eps / (C * std::sqrt(theta_0));
  test::out() << "Haff time tau = " << std::setprecision(4) << tau << " s" << std::endl;

  const auto theta_range = [&] {
    const auto &th = bed.solver->granular_temperature();
    double      lo = 1e300, hi = 0.;
    for (const auto i : th.locally_owned_elements())
      {
        lo = std::min(lo, double(th(i)));
        hi = std::max(hi, double(th(i)));
      }
    return std::make_pair(dealii::Utilities::MPI::min(lo, MPI_COMM_WORLD),
                          dealii::Utilities::MPI::max(hi, MPI_COMM_WORLD));
  };
  double spread = 0.;
  for (const double t : {0.0015, 0.004, 0.01})
    {
      bed.run_to(t, [&] {
        const auto [lo, hi] = theta_range();
        spread = std::max(spread, (hi - lo) / hi);
      });
      const double haff = theta_0 / std::pow(1. + t / tau, 2);
      test::check_relative("Theta at t = " + std::to_string(t).substr(0, 6) +
                             " s [m^2/s^2]",
                           theta_range().second, haff, 0.01, 3);
    }
  test::check_below("largest (max - min)/max of Theta over the run", spread, 1e-8);
  const auto d = bed.solver->diagnostics();
  test::check_below("mean medium speed at the end [m/s]", d.mean_speed_medium, 1e-10);
  test::check_below("eps_m max - min at the end", d.eps_m_max - d.eps_m_min, 1e-10);
  return test::exit_code();
}

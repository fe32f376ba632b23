// Steady homogeneous simple shear (issue 4): the medium at eps_m = 0.3
// sheared at gamma = 100 1/s, u_m = (0, gamma (x - W/2)), imposed on the
// whole boundary (the manufactured-solution hook with zero sources: the
// linear shear with uniform Theta solves the momentum equations and (M7)
// exactly, with adiabatic walls), no gravity, a gas without viscosity that
// follows the medium (no drag at zero slip). (M7) then reduces to the
// balance of viscous production and collisional dissipation,
//   mu_m gamma^2 = gamma_m,  mu_m = mu^ sqrt(Theta),  gamma_m = g^ Theta^{3/2}
// (with beta = 0, mu* = mu_dil), so Theta = mu^ gamma^2 / g^, with mu^ and
// g^ from Lun et al.'s formulas evaluated here by hand. Checked: the PDE's
// Theta at steady state within 1 % of that, and uniform within 3 %. The gap
// is first order in h, from the upwinded momentum convection (graph
// viscosity does not vanish on a shear flow): max error 0.81 % and spread
// 2.4 % on 8 x 8 cells, 0.40 % and 1.3 % on 16 x 16. The box is 1 mm wide
// so that the medium's cell Reynolds number rho eps |u| h / mu_m is about 1;
// 1 cm wide on 4 x 4 cells it is 190, the upwinding dominates the viscosity
// and Theta comes out 22 % high with a 28 % spread. Also printed: MFIX's
// algebraic Theta, K3 gamma^2 / (K4 eps_m) (its simple-shear root), which
// uses a different viscosity (Syamlal et al. 1993's K3 in place of Lun's
// mu_m) and comes out about a quarter lower: that is the difference of the
// two models, not an error of the PDE.

#include <deal.II/base/function.h>

#include "manufactured_tools.h"

int
main(int argc, char **argv)
{
  using namespace dealii;
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const double eps = 0.3, shear_rate = 100., W = 0.001;
  const auto   shear = [=](const Point<2> &x, dealii::Vector<double> &v) {
    v      = 0.;
    v(1)   = shear_rate * (x[0] - 0.5 * W); // gas
    v(3)   = shear_rate * (x[0] - 0.5 * W); // medium
  };
  test::ContinuumBed<2> bed(
    R"(
    subsection simulation
      set dimension = 2
      set gravity   = 0
    end
    subsection geometry
      set width  = 0.001
      set height = 0.001
      set cells  = 8, 8
    end
    subsection gas
      set viscosity = 0
    end
    subsection medium
      set initial bed height           = 0.0005
      set granular temperature model   = pde
      set initial granular temperature = 1e-6
      set restitution coefficient      = 0.9
    end
    subsection continuum
      set linear solver tolerance = 1e-12
    end
  )" + std::string(test::steady_state_stepping),
    [&](const flotsam::Parameters &) {
      auto m             = std::make_shared<flotsam::continuum::ManufacturedSolution<2>>();
      m->velocity        = std::make_shared<test::FunctionOf<2>>(4, shear);
      m->pressure        = std::make_shared<Functions::ZeroFunction<2>>(1);
      m->medium_fraction = std::make_shared<Functions::ConstantFunction<2>>(eps);
      m->momentum_source = std::make_shared<Functions::ZeroFunction<2>>(4);
      m->volume_source   = std::make_shared<Functions::ZeroFunction<2>>(1);
      return std::shared_ptr<const flotsam::continuum::ManufacturedSolution<2>>(m);
    });

  // Lun et al. (1984) with beta = 0 (doc/theory/model.md 3.1), by hand.
  const auto  &m     = bed.prm.fluid.medium;
  const double e = m.restitution, eta = 0.5 * (1. + e), rho = m.density, d = m.diameter;
  const double g0    = (1. - 0.5 * eps) / std::pow(1. - eps, 3);
  const double Sigma = eps * g0, spi = std::sqrt(M_PI);
  const double mu_dil = 5. / 96. * rho * d * spi;               // per sqrt(Theta)
  const double mu_b   = 256. / (5. * M_PI) * mu_dil * eps * Sigma;
  const double mu_hat = (2. + 1.6) / 3. *
                        (mu_dil / (eta * (2. - eta) * g0) * (1. + 1.6 * eta * Sigma) *
                           (1. + 1.6 * eta * (3. * eta - 2.) * Sigma) +
                         0.6 * eta * mu_b);
  const double g_hat = 48. / spi * eta * (1. - eta) * rho * eps * Sigma / d;
  const double theta_lun = mu_hat * shear_rate * shear_rate / g_hat;
  // MFIX's algebraic root for tr D = 0, D:D = gamma^2/2.
  const double K3 = 0.5 * d * rho *
                    (spi / (3. * (3. - e)) *
                       (0.5 * (3. * e + 1.) + 0.4 * (1. + e) * (3. * e - 1.) * Sigma) +
                     8. * Sigma * (1. + e) / (5. * spi));
  const double K4        = 12. * (1. - e * e) * rho * g0 / (d * spi);
  const double theta_alg = K3 * shear_rate * shear_rate / (K4 * eps);

  // Step to the steady state of Theta (backward Euler: its fixed point is
  // the steady discrete solution, whatever the step).
  const auto &theta = bed.solver->granular_temperature();
  double      change = 1.;
  unsigned int steps = 0;
  while (change > 1e-10 && steps < 2000)
    {
      const auto previous = theta;
      const auto report   = bed.solver->advance(2e-3);
      AssertThrow(report.accepted, ExcMessage(report.failure));
      change = 0.;
      for (const auto i : theta.locally_owned_elements())
        change = std::max(change, std::abs(theta(i) - previous(i)) / theta(i));
      change = Utilities::MPI::max(change, MPI_COMM_WORLD);
      ++steps;
    }
  test::check_below("relative change of Theta in the last step", change, 1e-10);
  double lo = 1e300, hi = 0.;
  for (const auto i : theta.locally_owned_elements())
    {
      lo = std::min(lo, double(theta(i)));
      hi = std::max(hi, double(theta(i)));
    }
  lo = Utilities::MPI::min(lo, MPI_COMM_WORLD);
  hi = Utilities::MPI::max(hi, MPI_COMM_WORLD);
  test::check_relative("steady Theta (largest) vs Lun production = dissipation [m^2/s^2]",
                       hi, theta_lun, 0.01);
  test::check_below("(max - min)/max of the steady Theta", (hi - lo) / hi, 0.03);
  test::out() << "MFIX algebraic Theta of this shear: " << std::setprecision(4)
              << theta_alg << " m^2/s^2" << std::endl;
  test::out() << "PDE Theta / algebraic Theta: " << std::setprecision(3) << hi / theta_alg
              << std::endl;
  return test::exit_code();
}

// Johnson-Jackson partial slip (issue 4): the medium at eps_m = 0.3 and a
// constant Theta, driven down a channel of width W between two
// Johnson-Jackson walls by a uniform body force f along y (the
// manufactured-solution hook: the force is its medium momentum source, the
// medium at the walls follows the wall model, and the top and bottom carry
// the analytic profile). No gravity; a gas without viscosity that moves
// with the medium, so there is no drag. The steady profile is
//   u(x) = u_s + f x (W - x) / (2 mu_m),
// and the wall condition mu_m du/dn = -c_w u_s (Johnson & Jackson 1987) with
// du/dn = -f W / (2 mu_m) at x = 0 gives the slip
//   u_s = f W / (2 c_w),  c_w = pi sqrt(3) phi' rho_m eps_m g0 sqrt(Theta)
//                                 / (6 eps_m,max),
// independent of the viscosity, while the centre excess u(W/2) - u_s =
// f W^2 / (8 mu_m) checks mu_m. Both are computed by hand (Lun et al.
// 1984 with beta = 0, Carnahan-Starling g0). Q1 elements are nodally exact
// for this profile, so the tolerances (1 %) only leave room for the
// upwinded convection, whose cell Reynolds number is ~1e-3 here.

#include <deal.II/base/function.h>

#include <deal.II/numerics/vector_tools.h>

#include "johnson_jackson_tools.h"

int
main(int argc, char **argv)
{
  using namespace dealii;
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const double eps = 0.3, theta = 1e-2, specularity = 0.05, force = 100., W = 0.001,
               H = 0.002;
  double mu_m = 0., c_w = 0.;
  const auto slip   = [&] { return force * W / (2. * c_w); };
  const auto excess = [&] { return force * W * W / (8. * mu_m); };

  test::ContinuumBed<2> bed(
    R"(
    subsection simulation
      set dimension = 2
      set gravity   = 0
    end
    subsection geometry
      set width  = 0.001
      set height = 0.002
      set cells  = 8, 16
    end
    subsection gas
      set viscosity = 0
    end
    subsection medium
      set initial bed height            = 0.001
      set granular temperature model    = constant
      set constant granular temperature = 1e-2
      set wall model                    = johnson jackson
      set specularity coefficient       = 0.05
    end
    subsection continuum
      set linear solver tolerance = 1e-12
    end
  )" + std::string(test::steady_state_stepping),
    [&](const flotsam::Parameters &prm) {
      const auto by_hand = test::slip_by_hand(prm, eps, theta, specularity);
      mu_m               = by_hand.mu_m;
      c_w                = by_hand.c_w;
      const double u_s = slip(), mu = mu_m;
      const auto profile = [=](const Point<2> &x, dealii::Vector<double> &v) {
        v    = 0.;
        v(1) = v(3) = u_s + force * x[0] * (W - x[0]) / (2. * mu);
      };
      auto exact             = std::make_shared<flotsam::continuum::ManufacturedSolution<2>>();
      exact->velocity        = std::make_shared<test::FunctionOf<2>>(4, profile);
      exact->pressure        = std::make_shared<Functions::ZeroFunction<2>>(1);
      exact->medium_fraction = std::make_shared<Functions::ConstantFunction<2>>(eps);
      exact->momentum_source =
        std::make_shared<Functions::ConstantFunction<2>>(std::vector<double>{0., 0., 0., force});
      exact->volume_source = std::make_shared<Functions::ZeroFunction<2>>(1);
      exact->medium_walls_follow_wall_model = true;
      return std::shared_ptr<const flotsam::continuum::ManufacturedSolution<2>>(exact);
    });

  // From rest (the manufactured start) to the steady state; the viscous
  // time rho eps W^2 / mu_m is about 0.05 s.
  test::step_to_steady_velocities(bed, 2e-3, slip(), 1e-12, 3000);
  const auto &u = bed.solver->velocities();

  const auto medium_velocity = [&](const double x) {
    dealii::Vector<double> v(4);
    VectorTools::point_value(bed.mapping, bed.solver->velocity_dof_handler(), u,
                             Point<2>(x, 0.5 * H), v);
    return v;
  };
  const auto wall = medium_velocity(0.), centre = medium_velocity(0.5 * W),
             other_wall = medium_velocity(W);
  test::out() << "mu_m = " << std::setprecision(4) << mu_m << " Pa s, c_w = " << c_w
              << " kg/(m^2 s)" << std::endl;
  test::check_relative("wall slip at x = 0 [m/s] vs f W / (2 c_w)", wall(3), slip(), 0.01);
  test::check_relative("wall slip at x = W [m/s] vs f W / (2 c_w)", other_wall(3), slip(),
                       0.01);
  test::check_relative("centre minus wall velocity [m/s] vs f W^2 / (8 mu_m)",
                       centre(3) - wall(3), excess(), 0.01);
  test::check_below("|normal medium velocity| at the wall [m/s]", std::abs(wall(2)), 1e-12);
  return test::exit_code();
}

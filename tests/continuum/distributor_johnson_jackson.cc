// The medium's Johnson-Jackson condition on the distributor (`distributor
// model`): the medium at eps_m = 0.3 and a constant Theta, driven along the
// plate (x) by a uniform body force f over a layer of height H, with the
// distributor at y = 0 and the profile's symmetry plane at the top (the
// manufactured-solution hook: the force is its medium momentum source, the
// medium on the distributor follows its model, the side walls and the top
// carry the analytic profile; the layer is four times as wide as high, so
// that the side walls' imposed slip does not set the middle's). No gravity; a gas without viscosity that
// moves with the medium, so there is no drag. The steady profile is
//   u(y) = u_s + f y (2 H - y) / (2 mu_m),
// and the condition mu_m du/dn = -c_w u_s (Johnson & Jackson 1987) with
// du/dn = -f H / mu_m at y = 0 gives the slip along the plate
//   u_s = f H / c_w,  c_w = pi sqrt(3) phi' rho_m eps_m g0 sqrt(Theta)
//                             / (6 eps_m,max),
// while the medium may not cross the plate (it does not enter with the
// gas). The mid-height minus slip velocity 3 f H^2 / (8 mu_m) checks mu_m.
// Both by hand (Lun et al. 1984 with beta = 0, Carnahan-Starling g0). Q1
// elements are nodally exact for this profile; the 1 % leaves room for the
// upwinded convection (cell Reynolds number ~1e-3). With `no slip` on the
// distributor the slip would be 0 and every check but the first fail.
// That the medium does not cross the plate is not checked here: nothing
// pushes it across.

#include <deal.II/base/function.h>

#include <deal.II/numerics/vector_tools.h>

#include "johnson_jackson_tools.h"

int
main(int argc, char **argv)
{
  using namespace dealii;
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const double eps = 0.3, theta = 1e-2, specularity = 0.05, force = 100., W = 0.004,
               H = 0.001;
  double mu_m = 0., c_w = 0.;
  const auto slip   = [&] { return force * H / c_w; };
  const auto profile_at = [&](const double y) {
    return slip() + force * y * (2. * H - y) / (2. * mu_m);
  };

  test::ContinuumBed<2> bed(
    R"(
    subsection simulation
      set dimension = 2
      set gravity   = 0
    end
    subsection geometry
      set width  = 0.004
      set height = 0.001
      set cells  = 32, 8
    end
    subsection gas
      set viscosity = 0
    end
    subsection medium
      set initial bed height            = 0.0005
      set granular temperature model    = constant
      set constant granular temperature = 1e-2
      set wall model                    = no slip
      set distributor model             = johnson jackson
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
        v(0) = v(2) = u_s + force * x[1] * (2. * H - x[1]) / (2. * mu);
      };
      auto exact             = std::make_shared<flotsam::continuum::ManufacturedSolution<2>>();
      exact->velocity        = std::make_shared<test::FunctionOf<2>>(4, profile);
      exact->pressure        = std::make_shared<Functions::ZeroFunction<2>>(1);
      exact->medium_fraction = std::make_shared<Functions::ConstantFunction<2>>(eps);
      exact->momentum_source =
        std::make_shared<Functions::ConstantFunction<2>>(std::vector<double>{0., 0., force, 0.});
      exact->volume_source = std::make_shared<Functions::ZeroFunction<2>>(1);
      exact->medium_distributor_follows_model = true;
      return std::shared_ptr<const flotsam::continuum::ManufacturedSolution<2>>(exact);
    });

  // From rest to the steady state; the viscous time rho eps H^2 / mu_m is
  // about 0.05 s.
  test::step_to_steady_velocities(bed, 2e-3, slip(), 1e-12, 3000);
  const auto &u = bed.solver->velocities();

  const auto medium_velocity = [&](const double y) {
    dealii::Vector<double> v(4);
    VectorTools::point_value(bed.mapping, bed.solver->velocity_dof_handler(), u,
                             Point<2>(0.5 * W, y), v);
    return v;
  };
  const auto plate = medium_velocity(0.), quarter = medium_velocity(0.25 * H),
             middle = medium_velocity(0.5 * H);
  test::out() << "mu_m = " << std::setprecision(4) << mu_m << " Pa s, c_w = " << c_w
              << " kg/(m^2 s)" << std::endl;
  test::check_relative("medium slip along the distributor [m/s] vs f H / c_w", plate(2),
                       slip(), 0.01);
  test::check_relative("medium at y = H/4 [m/s] vs the profile", quarter(2),
                       profile_at(0.25 * H), 0.01);
  test::check_relative("mid-height minus slip velocity [m/s] vs 3 f H^2 / (8 mu_m)",
                       middle(2) - plate(2), profile_at(0.5 * H) - slip(), 0.01);
  return test::exit_code();
}

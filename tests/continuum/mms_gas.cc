// Gas-only manufactured solution (doc/verification.md, single-phase MMS): a
// steady, divergence-free vortex with pressure in the unit square, no
// medium, velocities imposed on the whole boundary. At Re = rho U L / mu
// = 1e-2 the flow is viscous, so the graph viscosity that upwinds the
// convection (first order, ~ Re_h) stays far below the Q1 error.
// Expected L2 orders: 2 for the velocity (Q1); 1.5 for the pressure:
// equal-order Q1 with the projection stabilisation K (G p - grad p) is
// second order inside, but the lumped nodal gradient G p is one-sided, so
// first order, at the boundary nodes, and an O(h) error on the boundary
// cell row gives h^(3/2) in L2. The pressure error away from the boundary
// is printed to show the interior order of about 2. The medium is absent
// (eps_m = 0, its velocity 0), so only u_g and p are measured.

#include "manufactured_tools.h"

namespace
{
  using dealii::Point;
  using dealii::Tensor;

  struct GasVortex : test::ExactFields<2>
  {
    static constexpr double U = 0.01, P = 0.05; // [m/s], [Pa]
    double
    medium_fraction(const Point<2> &) const override
    {
      return 0.;
    }
    Tensor<1, 2>
    velocity(const unsigned int phase, const Point<2> &x) const override
    {
      Tensor<1, 2> u;
      if (phase == 0)
        {
          u[0] = U * std::sin(M_PI * x[0]) * std::cos(M_PI * x[1]);
          u[1] = -U * std::cos(M_PI * x[0]) * std::sin(M_PI * x[1]);
        }
      return u;
    }
    double
    pressure(const Point<2> &x) const override
    {
      return P * std::cos(M_PI * x[0]) * std::sin(M_PI * x[1]); // 0 at the outlet
    }
  };
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const auto parameters = [](const unsigned int n) {
    return test::unit_square_parameters(n, R"(
      subsection medium
        # The absent medium (eps_m = 0 is held at the solver's dilute
        # limit) relaxes to its steady velocity in eps rho_m / beta_gm.
        set diameter = 1
        set density  = 1
        set granular temperature model = constant
      end
    )");
  };
  test::convergence_study<2>(parameters, std::make_shared<GasVortex>(), {8, 16, 32},
                             /*dt [s]=*/0.01, /*max_time [s]=*/5., {2., 2., 1.5},
                             {true, false, true});
  return test::exit_code();
}

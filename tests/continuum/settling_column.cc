// Settling column (doc/verification.md): medium at eps_m = 0.35 released in
// still gas (no inflow) settles into a packed bed. The suspension is denser
// than half the packed fraction, the bed_height threshold, so the printed
// surface is the suspension's top until it meets the packed layer (at 0.3,
// the threshold itself, rounding decided which of the two was found). Checked: eps_m stays in
// [0, eps_max + 0.02] at every step, the medium mass is conserved to 1e-10
// relative, and the packed height equals initial mass / (rho_m eps_max W)
// within one cell. The MPI variant gives the same output on 2 ranks.

#include "continuum_test_tools.h"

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
      set height = 0.12
      set cells  = 4, 24
    end
    subsection gas
      set inlet superficial velocity = 0
    end
    subsection medium
      set initial bed height      = 0.1
      set initial volume fraction = 0.35
      set initial perturbation    = 0
    end
  )");

  const auto   start = bed.solver->diagnostics();
  double       eps_min = start.eps_m_min, eps_max = start.eps_m_max, drift = 0.;
  const double cell    = bed.prm.geometry.height / bed.prm.geometry.cells[1];
  // The same output on 1 and 2 ranks (settling_column.mpirun=2.output):
  // the bed surface on the way down, to 4 digits.
  for (const double t : {0.05, 0.1, 0.2})
    {
      bed.run_to(t);
      test::out() << "t = " << t << " s: bed height " << std::setprecision(4)
                  << bed.solver->diagnostics().bed_height << " m" << std::endl;
    }
  bed.run_to(0.4, [&] {
    const auto d = bed.solver->diagnostics();
    eps_min      = std::min(eps_min, d.eps_m_min);
    eps_max      = std::max(eps_max, d.eps_m_max);
    drift = std::max(drift, std::abs(d.medium_mass - start.medium_mass) /
                              start.medium_mass);
  });
  const auto d = bed.solver->diagnostics();
  const double packed_height =
    start.medium_mass / (bed.prm.fluid.medium.density *
                         bed.prm.fluid.medium.packing_fraction *
                         bed.prm.geometry.width);
  test::check_below("largest relative medium mass change over the run", drift,
                    1e-10);
  test::check_below("-(smallest eps_m over all steps)", -eps_min, 0.);
  test::check_below("largest eps_m over all steps - packed fraction",
                    eps_max - bed.prm.fluid.medium.packing_fraction, 0.02);
  test::out() << "packed height: measured " << std::setprecision(4)
              << d.bed_height << " m, reference " << packed_height
              << " m, allowed difference one cell (" << cell << " m)" << std::endl;
  test::check_below("|packed height - reference| / cell size",
                    std::abs(d.bed_height - packed_height) / cell, 1.);
  test::check_below("mean medium speed at the end [m/s]", d.mean_speed_medium, 1e-2);
  return test::exit_code();
}

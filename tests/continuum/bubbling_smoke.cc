// Short bubbling run on a coarse mesh (VERIFICATION.md): a 0.1 m wide bed of
// 0.15 m at twice U_mf on 1 cm cells, 0.6 s. Checked: eps_m stays in
// [0, eps_max + 0.02] at every step, the medium mass is conserved to 1e-10,
// the bed expands, and the bottom pressure fluctuates (bubbles) around the
// bed weight per area: mean within 5 %, standard deviation above 0.5 % of
// it over the second half of the run.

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
      set width  = 0.1
      set height = 0.3
      set cells  = 10, 30
    end
    subsection gas
      set inlet superficial velocity = 0.13
      set wall model = free slip
    end
    subsection medium
      set initial bed height = 0.15
    end
  )");

  const auto   start   = bed.solver->diagnostics();
  const double weight  = start.medium_mass * 9.81 / bed.prm.geometry.width;
  const double t_end   = 0.6;
  double       eps_min = 1., eps_max = 0., drift = 0., height_max = 0.;
  std::vector<double> drops;
  bed.run_to(t_end, [&] {
    const auto d = bed.solver->diagnostics();
    eps_min      = std::min(eps_min, d.eps_m_min);
    eps_max      = std::max(eps_max, d.eps_m_max);
    drift = std::max(drift, std::abs(d.medium_mass - start.medium_mass) /
                              start.medium_mass);
    height_max = std::max(height_max, d.bed_height);
    if (bed.time >= 0.5 * t_end)
      drops.push_back(d.pressure_drop);
  });
  double mean = 0., var = 0.;
  for (const double p : drops)
    mean += p / drops.size();
  for (const double p : drops)
    var += (p - mean) * (p - mean) / drops.size();

  test::check_below("largest relative medium mass change", drift, 1e-10);
  test::check_below("-(smallest eps_m over all steps)", -eps_min, 0.);
  test::check_below("largest eps_m over all steps - packed fraction",
                    eps_max - bed.prm.fluid.medium.packing_fraction, 0.02);
  test::check_above("largest bed expansion [m]", height_max - start.bed_height,
                    0.005, 2);
  test::check_relative("mean pressure drop [Pa] vs bed weight", mean, weight, 0.05, 3);
  test::check_above("pressure drop standard deviation / bed weight",
                    std::sqrt(var) / weight, 0.005, 2);
  return test::exit_code();
}

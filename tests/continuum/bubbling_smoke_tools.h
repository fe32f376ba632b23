// The short bubbling run of bubbling_smoke.cc and bubbling_smoke_pde.cc
// (doc/verification.md): a 0.1 m wide bed of 0.15 m at twice U_mf on 1 cm
// cells, to t_end, with the granular temperature model given. Checked:
// eps_m stays in [0, eps_max + 0.02] at every step, the medium mass is
// conserved to 1e-10, the bed expands, and the bottom pressure fluctuates
// (bubbles) around the bed weight per area: mean within 5 %, standard
// deviation above 0.5 % of it from window_start to t_end; Theta stays
// positive.
#ifndef flotsam_tests_bubbling_smoke_tools_h
#define flotsam_tests_bubbling_smoke_tools_h

#include "continuum_test_tools.h"

#include <string>
#include <vector>

namespace test
{
  inline int
  run_bubbling_smoke(const std::string &granular_temperature_model,
                     const double       t_end,
                     const double       window_start)
  {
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
        set granular temperature model = )" +
                              granular_temperature_model + R"(
      end
    )");

    const auto   start   = bed.solver->diagnostics();
    const double weight  = start.medium_mass * 9.81 / bed.prm.geometry.width;
    double       eps_min = 1., eps_max = 0., drift = 0., height_max = 0.;
    double       theta_min = 1e300, theta_bed_sum = 0.;
    unsigned int theta_samples = 0;
    std::vector<double> drops;
    bed.run_to(t_end, [&] {
      const auto d = bed.solver->diagnostics();
      eps_min      = std::min(eps_min, d.eps_m_min);
      eps_max      = std::max(eps_max, d.eps_m_max);
      drift = std::max(drift, std::abs(d.medium_mass - start.medium_mass) /
                                start.medium_mass);
      height_max = std::max(height_max, d.bed_height);
      const auto &theta = bed.solver->granular_temperature();
      const auto &eps   = bed.solver->medium_fraction();
      for (const auto i : theta.locally_owned_elements())
        {
          theta_min = std::min(theta_min, double(theta(i)));
          if (eps(i) > 0.3)
            {
              theta_bed_sum += theta(i);
              ++theta_samples;
            }
        }
      if (bed.time >= window_start)
        drops.push_back(d.pressure_drop);
    });
    double mean = 0., var = 0.;
    for (const double p : drops)
      mean += p / drops.size();
    for (const double p : drops)
      var += (p - mean) * (p - mean) / drops.size();
    theta_min = dealii::Utilities::MPI::min(theta_min, MPI_COMM_WORLD);

    test::check_below("largest relative medium mass change", drift, 1e-10);
    test::check_below("-(smallest eps_m over all steps)", -eps_min, 0.);
    test::check_below("largest eps_m over all steps - packed fraction",
                      eps_max - bed.prm.fluid.medium.packing_fraction, 0.02);
    test::check_above("largest bed expansion [m]", height_max - start.bed_height,
                      0.005, 2);
    test::check_relative("mean pressure drop [Pa] vs bed weight", mean, weight, 0.05, 3);
    test::check_above("pressure drop standard deviation / bed weight",
                      std::sqrt(var) / weight, 0.005, 2);
    // The algebraic Theta is zero where there is no medium; the PDE keeps
    // its floor everywhere.
    const bool pde = granular_temperature_model == "pde";
    test::check_above("smallest nodal Theta over all steps [m^2/s^2]", theta_min,
                      pde ? dynamic_cast<const flotsam::continuum::GranularEnergyEquation &>(
                              *bed.prm.fluid.granular_temperature)
                              .theta_floor :
                            0.,
                      1);
    test::out() << "mean Theta where eps_m > 0.3 over all steps: "
                << std::setprecision(1)
                << theta_bed_sum / std::max(theta_samples, 1u) << " m^2/s^2"
                << std::endl;
    return test::exit_code();
  }
} // namespace test

#endif

// The momentum budget of a bubbling bed (doc/theory/momentum_budget.md): a
// 0.2 m wide bed of 0.15 m at 1.5 U_mf on 20 mm cells with the reference
// closures (granular energy PDE, Johnson-Jackson medium walls, gas no slip),
// 0 to 1.5 s, on 1 and 2 ranks. Checked: the vertical forces on the gas, on
// the medium and on the bed (the reactions of the inlet and wall rows
// included) add up to zero within 0.5 % of the bed weight in every step and
// within 1e-4 of it over 0.5-1.5 s; the gas-medium drag cancels, and the
// budget's pressure force on the domain equals the pressure-drop diagnostic
// times the width. Over 0.5-1.5 s, the
// medium's inertia and convection together must carry less than 0.5 % of
// the weight, as a statistically steady bed's must (before the continuity
// defect was subtracted they pulled the bed down with 10.7 % of its weight).

#include "continuum_test_tools.h"

#include <algorithm>

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  test::ContinuumBed<2> bed(R"(
    subsection time stepping
      set initial time step = 1e-4
      set maximum time step = 1e-3
    end
    subsection geometry
      set width  = 0.2
      set height = 0.4
      set cells  = 10, 20
    end
    subsection gas
      set inlet superficial velocity = 0.1
      set wall model = no slip
    end
    subsection medium
      set initial bed height = 0.15
      set granular temperature model = pde
      set wall model = johnson jackson
    end
    subsection continuum
      set linear solver tolerance = 1e-7
    end
  )");
  const double width = bed.prm.geometry.width;

  double worst_gas = 0., worst_medium = 0., worst_bed = 0., worst_drag = 0.,
         worst_pressure = 0.;
  double duration = 0., inertia = 0., weight_sum = 0., dp_sum = 0.;
  double gas_sum = 0., medium_sum = 0., bed_total = 0.;
  double last = bed.time;
  bed.run_to(1.5, [&] {
    const double dt = bed.time - last;
    last            = bed.time;
    const auto  &b  = bed.solver->momentum_budget();
    const double weight = -(b.medium_weight + b.weight[0]);
    // The bed: its boundary pressure, weights, the boundaries' forces and
    // the momentum terms; the interphase drag cancels.
    const double bed_sum = b.boundary_pressure + b.fraction_defect + b.weight[0] +
                           b.weight[1] + b.solid_pressure + b.wall_shear +
                           b.inlet_force[0] + b.inlet_force[1] + b.wall_force[0] +
                           b.wall_force[1] + b.momentum_change[0] +
                           b.momentum_change[1] + b.convection[0] + b.convection[1];
    worst_gas    = std::max(worst_gas, std::abs(b.phase_sum(0)) / weight);
    worst_medium = std::max(worst_medium, std::abs(b.phase_sum(1)) / weight);
    worst_bed    = std::max(worst_bed, std::abs(bed_sum) / weight);
    worst_drag   = std::max(worst_drag,
                          std::abs(b.interphase_drag[0] + b.interphase_drag[1]) / weight);
    const double dp = bed.solver->diagnostics().pressure_drop;
    worst_pressure =
      std::max(worst_pressure, std::abs(b.boundary_pressure - dp * width) / weight);
    if (bed.time > 0.5)
      {
        duration += dt;
        inertia += (b.momentum_change[1] + b.convection[1]) * dt;
        gas_sum += b.phase_sum(0) * dt;
        medium_sum += b.phase_sum(1) * dt;
        bed_total += bed_sum * dt;
        weight_sum += weight * dt;
        dp_sum += dp * width * dt;
      }
  });

  // A step's budget closes to its outer iterations' convergence (the
  // velocity tolerance); the issue's bound for any window is 0.5 % of the
  // weight, and it must hold for every single step too.
  test::check_below("largest |gas budget| / weight of a step", worst_gas, 0.005);
  test::check_below("largest |medium budget| / weight of a step", worst_medium, 0.005);
  test::check_below("largest |bed budget| / weight of a step", worst_bed, 0.005);
  test::check_below("|time-mean gas budget| / weight, 0.5-1.5 s",
                    std::abs(gas_sum / weight_sum), 1e-4);
  test::check_below("|time-mean medium budget| / weight, 0.5-1.5 s",
                    std::abs(medium_sum / weight_sum), 1e-4);
  test::check_below("|time-mean bed budget| / weight, 0.5-1.5 s",
                    std::abs(bed_total / weight_sum), 1e-4);
  test::check_below("largest |gas-medium drag sum| / weight of a step", worst_drag, 1e-12);
  test::check_below("largest |budget pressure force - pressure drop x width| / weight",
                    worst_pressure, 1e-10);
  test::check_below("|time-mean medium inertia and convection| / weight, 0.5-1.5 s",
                    std::abs(inertia / weight_sum), 0.005);
  // The rest of the weight is carried by the boundaries (gas wall strip,
  // inlet rows, some 3 % on these cells, less on finer ones): reported only.
  test::out() << "time-mean pressure drop / weight, 0.5-1.5 s: " << std::setprecision(2)
              << dp_sum / weight_sum << std::endl;
  return test::exit_code();
}

// Momentum conservation of the whole hybrid, step by step
// (doc/verification.md, coupling; doc/theory/coupling.md): a box closed at
// the bottom (no inflow) and at the sides, open at the top at p = 0, with a
// medium bed of 0.1 m at eps_m = 0.45 that settles, and six coarse
// particles of two densities thrown through the bed and the freeboard, far
// enough from the walls and from each other that they touch neither in the
// 30 steps of 2e-4 s. The outer iterations and the linear solvers are
// converged far below their defaults, so that each phase's residual is
// small. Checked in every step, each relative to the weight of the bed
// (medium, gas and particles):
// - the bed: its momentum change (gas, medium, particles and the drag
//   impulse in transit) equals the external forces (weights, the pressure
//   on the boundary, the reactions of the walls and of the closed
//   distributor, solid pressure) to 1e-10;
// - the particles: their momentum change equals weight, pressure force and
//   drag to 1e-10 of their weight (the drag they report is the impulse the
//   kicks gave; round-off of the velocity differences is about 1e-12);
// - the pressure force on the particles equals the share -int eps_p dp/dy
//   that the continua give up, to 1e-12 of the particles' weight (the
//   kernel adjoint);
// - the drag the continua received plus the drag the particles received
//   equals minus the change of the impulse in transit, to 1e-12 of the
//   particles' weight, and after each step the impulse in transit is the
//   reaction of the sub-cycle just done within 0.1 of the particles' weight
//   times the step (the implicit part of a step is paid back by the next,
//   not accumulated; here the drag is 0.1-1.5 times the weight).

#include <flotsam/diagnostics/momentum_budget.h>

#include "coupling_test_tools.h"

#include <algorithm>
#include <cmath>

int
main(int argc, char **argv)
{
  using namespace dealii;
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const double d = 6.7e-3;
  const std::vector<flotsam::dem::ParticleSeed<2>> seeds = {
    {Point<2>(0.0313, 0.0427), Tensor<1, 2>({0.05, -0.1}), {}, 0},
    {Point<2>(0.0688, 0.0541), Tensor<1, 2>({-0.05, 0.2}), {}, 1},
    {Point<2>(0.0506, 0.0834), Tensor<1, 2>({0., -0.3}), {}, 1},
    {Point<2>(0.0322, 0.1318), Tensor<1, 2>({0.1, -0.5}), {}, 0},
    {Point<2>(0.0671, 0.1525), Tensor<1, 2>({0., -1.}), {}, 1},
    {Point<2>(0.0517, 0.1746), Tensor<1, 2>({-0.1, 0.3}), {}, 0}};
  test::CoupledBed<2> bed(
    R"(
    subsection simulation
      set dimension = 2
    end
    subsection geometry
      set width  = 0.1
      set height = 0.2
      set cells  = 10, 20
    end
    subsection gas
      set inlet superficial velocity = 0
    end
    subsection medium
      set initial bed height      = 0.1
      set initial volume fraction = 0.45
    end
    subsection continuum
      set maximum nonlinear iterations = 200
      set volume fraction tolerance    = 1e-14
      set velocity tolerance           = 1e-12
      set linear solver tolerance      = 1e-14
    end
    subsection particles
      set diameter           = 6.7e-3
      set densities          = 1400, 2700
      set number per density = 0
      set slab thickness     = 6.7e-3
    end
  )",
    seeds);
  const MPI_Comm comm    = MPI_COMM_WORLD;
  const double   depth   = bed.coupling->slab_depth();
  const double   gravity = 9.81;
  flotsam::diagnostics::MomentumBudgetRecorder<2> budget;
  budget.take_row(0., *bed.dem, depth, comm);

  double worst_bed = 0., worst_particles = 0., worst_pressure = 0., worst_drag = 0.;
  double worst_gas = 0., worst_medium = 0., particle_weight = 0., largest_transit = 0.;
  double exchanged = 0.;
  constexpr double dt = 2e-4;
  constexpr unsigned int n_steps = 30;
  for (unsigned int n = 0; n < n_steps; ++n)
    {
      const auto report = bed.continuum->advance(dt);
      AssertThrow(report.accepted, ExcMessage(report.failure));
      const auto continuum_budget = bed.continuum->momentum_budget();
      bed.coupling->begin_sub_cycle(*bed.dem);
      bed.dem->fluid_fields_changed();
      bed.dem->advance_to(bed.time + dt);
      bed.coupling->end_sub_cycle(dt);
      bed.coupling->deposit(*bed.dem, bed.continuum->particle_sources());
      const auto transit = bed.continuum->vertical_drag_in_transit();
      budget.add_step(continuum_budget, *bed.dem, bed.coupling.get(), transit, gravity, dt,
                      comm);
      bed.time += dt;
      auto row = budget.take_row(bed.time, *bed.dem, depth, comm);
      // Rows are divided by the bed weight; the particles' own terms are
      // small next to it, so they are also checked against the particles'
      // weight.
      particle_weight = -row["particle_weight"];
      const double to_particles = 1. / particle_weight;
      worst_bed       = std::max(worst_bed, std::abs(row["bed_imbalance"]));
      worst_gas       = std::max(worst_gas, std::abs(row["gas_imbalance"]));
      worst_medium    = std::max(worst_medium, std::abs(row["medium_imbalance"]));
      worst_particles = std::max(worst_particles,
                                 std::abs(row["particle_imbalance"]) * to_particles);
      worst_pressure  = std::max(worst_pressure,
                                std::abs(row["particle_pressure_defect"]) * to_particles);
      for (const char *phase : {"gas", "medium"})
        worst_drag = std::max(worst_drag,
                              std::abs(row[std::string(phase) + "_particle_drag_defect"] -
                                       row[std::string(phase) + "_drag_in_transit_change"]) *
                                to_particles);
      exchanged += std::abs(row["particle_gas_drag"] + row["particle_medium_drag"]) *
                   to_particles * dt;
      // What is in transit after a step is the reaction of the sub-cycle just
      // done and the step's implicit part, nothing older.
      const double last_drag = row["particle_gas_drag"] + row["particle_medium_drag"];
      largest_transit = std::max(
        largest_transit,
        std::abs((transit[0] + transit[1]) / (row["bed_weight"] * dt) + last_drag) *
          to_particles);
    }
  unsigned int contacts_possible = 0;
  const auto  &x = bed.dem->positions();
  for (unsigned int i = 0; i < x.size() && i < bed.dem->n_local(); ++i)
    {
      contacts_possible += std::min(x[i][0], 0.1 - x[i][0]) < d ||
                           std::min(x[i][1], 0.2 - x[i][1]) < d;
      for (unsigned int j = 0; j < i; ++j)
        contacts_possible += x[i].distance(x[j]) < d;
    }
  test::out() << "particles " << bed.dem->n_particles() << ", particle weight / bed weight "
              << std::setprecision(3) << particle_weight << ", mean |drag| / particle weight "
              << exchanged / (n_steps * dt) << std::endl;
  test::check_below("particles touching a wall or each other at the end", contacts_possible,
                    0.);
  test::check_below("worst |gas residual| / bed weight", worst_gas, 1e-10);
  test::check_below("worst |medium residual| / bed weight", worst_medium, 1e-10);
  test::check_below("worst |bed momentum change - external forces| / bed weight", worst_bed,
                    1e-10);
  test::check_below("worst |particle momentum change - forces| / particle weight",
                    worst_particles, 1e-10);
  test::check_below("worst |particles' pressure force - continua's share| / particle weight",
                    worst_pressure, 1e-12);
  test::check_below("worst |drag received by both sides + change in transit| / particle weight",
                    worst_drag, 1e-12);
  test::check_below(
    "worst |impulse in transit / dt + last sub-cycle's drag| / particle weight",
    largest_transit, 0.1);
  return test::exit_code();
}

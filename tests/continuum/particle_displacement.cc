// The particle volume term of the mixture constraint: particles that fill
// the bed at dε_p/dt = r displace gas, so the gas leaving through the
// outlet exceeds the inflow by r times the bed volume. From summing the
// continuity equations of gas, medium and particles,
//   div(eps_g u_g + eps_m u_m) = -div(eps_p u_p) = d eps_p / dt.
// A gas-only column (U = 0.05 m/s, 0.05 m x 0.2 m) reaches its steady
// flow, then eps_p grows uniformly at r = 0.05 1/s; the outlet flux
// (eps_g u_g + eps_m u_m) . n, integrated over the outlet, must be
// U W + r W H within 1 %, against U W without the particles. With the
// opposite sign the excess would be -r W H (a 40 % difference).
//
// Then the steps change length as the application's do, and one is
// retried: the particles keep filling at r, and each step gets the
// deposit of the sub-cycle before it (eps_p where the particles are at its
// end, with its length as the interval), as the coupling gives it. The particle volume the steps make room for,
// sum of int S dt, must equal the volume the deposits brought,
// int eps_p(end) - int eps_p(start), to 1e-10 once a step at least as long
// as the particles' interval has taken up what was left (a source spread
// over the interval alone lost the share a retried, shorter step skipped).

#include <deal.II/fe/fe_values.h>

#include "continuum_test_tools.h"

namespace
{
  // Integral of the mixture flux over the outlet [m^2/s].
  double
  outlet_flux(const test::ContinuumBed<2> &bed)
  {
    using namespace dealii;
    const auto             &solver = *bed.solver;
    const QGauss<1>         quad(3);
    FEFaceValues<2>         fv(bed.mapping, solver.velocity_dof_handler().get_fe(), quad,
                       update_values | update_JxW_values | update_normal_vectors);
    FEFaceValues<2>         fs(bed.mapping, solver.scalar_dof_handler().get_fe(), quad,
                       update_values);
    std::vector<Tensor<1, 2>> ug(quad.size()), um(quad.size());
    std::vector<double>       em(quad.size()), ep(quad.size());
    const FEValuesExtractors::Vector gas(0), medium(2);
    double flux = 0.;
    auto   scell = solver.scalar_dof_handler().begin_active();
    for (const auto &cell : solver.velocity_dof_handler().active_cell_iterators())
      {
        for (const unsigned int f : cell->face_indices())
          if (cell->face(f)->at_boundary() &&
              cell->face(f)->boundary_id() == flotsam::boundary_id::outlet)
            {
              fv.reinit(cell, f);
              fs.reinit(scell, f);
              fv[gas].get_function_values(solver.velocities(), ug);
              fv[medium].get_function_values(solver.velocities(), um);
              fs.get_function_values(solver.medium_fraction(), em);
              fs.get_function_values(solver.particle_sources().eps_p, ep);
              for (unsigned int q = 0; q < quad.size(); ++q)
                flux += ((1. - em[q] - ep[q]) * ug[q] + em[q] * um[q]) *
                        fv.normal_vector(q) * fv.JxW(q);
            }
        ++scell;
      }
    return flux;
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  test::ContinuumBed<2> bed(R"(
    subsection simulation
      set dimension = 2
    end
    subsection time stepping
      set initial time step = 1e-3
      set maximum time step = 1e-3
    end
    subsection geometry
      set width  = 0.05
      set height = 0.2
      set cells  = 5, 20
    end
    subsection gas
      set inlet superficial velocity = 0.05
      set wall model                 = free slip
    end
    subsection medium
      set initial bed height      = 0
      set initial volume fraction = 0
    end
  )");
  constexpr double U = 0.05, W = 0.05, H = 0.2, r = 0.05;
  bed.run_to(0.05);
  test::check_relative("outlet flux without particles [m^2/s] vs U W", outlet_flux(bed),
                       U * W, 0.01);

  auto &eps_p = bed.solver->particle_sources().eps_p;
  for (unsigned int step = 0; step < 20; ++step)
    {
      constexpr double dt = 1e-3;
      // eps_p_old is eps_p of the last accepted step.
      dealii::TrilinosWrappers::MPI::Vector next(eps_p.locally_owned_elements(),
                                                 MPI_COMM_WORLD);
      next = bed.solver->particle_sources().eps_p_old;
      next.add(r * dt);
      eps_p = next;
      const auto report = bed.solver->advance(dt);
      AssertThrow(report.accepted, dealii::ExcMessage(report.failure));
    }
  test::out() << "eps_p after the ramp: " << std::setprecision(3) << eps_p(0) << std::endl;
  test::check_relative("outlet flux while particles fill the bed [m^2/s] vs U W + r W H",
                       outlet_flux(bed), U * W + r * W * H, 0.01);

  // The application's order: step n uses the deposit of sub-cycle n-1,
  // and a retried step is a shorter one with the same deposit.
  const std::vector<double> steps = {1e-3, 4e-4, 1e-3, 4e-4, 5e-4 /* retried */,
                                     1e-3, 4e-4, 1e-3, 2e-3};
  // eps_p is uniform: its integral is W H times any nodal value.
  const auto volume = [&](const dealii::TrilinosWrappers::MPI::Vector &eps) {
    return W * H * eps(0);
  };
  double t = 0., last_span = 1e-3, displaced = 0.;
  const double start = volume(bed.solver->particle_sources().eps_p_old);
  double       deposited = start;
  for (unsigned int n = 0; n < steps.size(); ++n)
    {
      const bool retried = (n == 4);
      if (!retried)
        {
          // The deposit of the sub-cycle that ended at t.
          dealii::TrilinosWrappers::MPI::Vector next(eps_p.locally_owned_elements(),
                                                     MPI_COMM_WORLD);
          next = 0.;
          next.add(r * t + 0.02);
          eps_p                                        = next;
          bed.solver->particle_sources().interval = last_span;
          deposited                                    = volume(eps_p);
        }
      const auto report = bed.solver->advance(steps[n]);
      AssertThrow(report.accepted, dealii::ExcMessage(report.failure));
      displaced += report.displaced_volume;
      t += steps[n];
      last_span = steps[n];
    }
  test::check_relative("particle volume made room for [m^2] vs brought by the deposits",
                       displaced, deposited - start, 1e-10, 6);
  return test::exit_code();
}

// Particles landing on a packed bed (doc/theory/coupling.md, "Where there
// is almost no medium"): 40 coal particles of 6.7 mm (1400 and 2700
// kg/m^3) fall from rest 2.5-5 cm above a packed 0.15 m bed of medium in
// a 0.1 m x 0.3 m column of 5 mm cells and land on it. Where the particles
// are and the medium is not, the nodes hold a trace of medium with no
// inertia; the medium's share of the particles' drag is spread with the
// 'medium fraction' kernel, so those nodes receive none of it. Checked at
// every step over 0.12 s: the medium at nodes with eps_m < 1e-4 and eps_p
// > 0.01 moves at most twice as fast as the fastest particle so far, plus
// 0.1 m/s (nothing else drives it). With 'medium reaction kernel = volume'
// (the default) the trace medium ran away, 103 m/s beyond that bound: the
// check fails. On 2 ranks too (trace_medium.mpirun=2.output): the eps_m
// that weights a kernel reaching another rank's nodes is gathered whole.

#include <deal.II/base/mpi.h>

#include <flotsam/continuum/two_fluid_solver.h>

#include "coupling_test_tools.h"

int
main(int argc, char **argv)
{
  using namespace dealii;
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  constexpr int dim = 2;
  std::vector<flotsam::dem::ParticleSeed<dim>> seeds;
  for (unsigned int row = 0; row < 4; ++row)
    for (unsigned int column = 0; column < 10; ++column)
      seeds.push_back({Point<dim>(0.0077 + 0.0095 * column, 0.1765 + 0.009 * row),
                       Tensor<1, dim>(), {}, (row + column) % 2});
  test::CoupledBed<dim> bed(R"(
    subsection simulation
      set dimension = 2
    end
    subsection geometry
      set width  = 0.1
      set height = 0.3
      set cells  = 20, 60
    end
    subsection gas
      set inlet superficial velocity = 0.1
    end
    subsection medium
      set initial bed height         = 0.15
      set initial volume fraction    = 0.6
      set packed volume fraction     = 0.6
      set granular temperature model = pde
      set wall model                 = johnson jackson
    end
    subsection continuum
      set convergence norm = rms
    end
    subsection particles
      set diameter           = 6.7e-3
      set densities          = 1400, 2700
      set number per density = 0
    end
    subsection coupling
      set medium reaction kernel = medium fraction
    end
  )",
                            seeds);

  const auto &dof_s = bed.continuum->scalar_dof_handler();
  const auto &dof_v = bed.continuum->velocity_dof_handler();
  const auto  trace_medium_speed = [&]() {
    const auto &eps_m = bed.continuum->medium_fraction();
    const auto &eps_p = bed.continuum->particle_sources().eps_p;
    const auto &u     = bed.continuum->velocities();
    double      fastest = 0.;
    for (const auto &cell : dof_s.active_cell_iterators())
      if (cell->is_locally_owned())
      {
        const typename DoFHandler<dim>::active_cell_iterator vcell(
          &dof_s.get_triangulation(), cell->level(), cell->index(), &dof_v);
        for (const unsigned int v : cell->vertex_indices())
          {
            const auto g = cell->vertex_dof_index(v, 0);
            if (eps_m(g) >= 1e-4 || eps_p(g) <= 0.01)
              continue;
            Tensor<1, dim> u_m;
            for (unsigned int d = 0; d < dim; ++d)
              u_m[d] = u(vcell->vertex_dof_index(v, dim + d));
            fastest = std::max(fastest, u_m.norm());
          }
      }
    return Utilities::MPI::max(fastest, MPI_COMM_WORLD);
  };

  const double T = 0.12;
  double       dt = 1e-4, fastest_particle = 0., worst_excess = -1e300;
  unsigned int n_trace_samples = 0;
  while (bed.time < T - 1e-12)
    {
      dt = std::min(bed.step(std::min(dt, T - bed.time)) * 1.2, 5e-4);
      for (const auto &v : bed.dem->velocities())
        fastest_particle = std::max(fastest_particle, v.norm());
      fastest_particle = Utilities::MPI::max(fastest_particle, MPI_COMM_WORLD);
      const double trace = trace_medium_speed();
      n_trace_samples += trace > 0. ? 1 : 0;
      worst_excess = std::max(worst_excess, trace - (2. * fastest_particle + 0.1));
    }
  double lowest = 1.;
  for (const auto &x : bed.dem->positions())
    lowest = std::min(lowest, x[1]);
  lowest = Utilities::MPI::min(lowest, MPI_COMM_WORLD);
  test::out() << "particles: " << Utilities::MPI::sum(bed.dem->n_local(), MPI_COMM_WORLD)
              << std::endl;
  test::check_below("lowest particle centre at the end, landed [m]", lowest, 0.16);
  test::check_below("-(steps with particles over trace medium), at least 10",
                    -double(n_trace_samples), -10.);
  test::check_below("largest trace-medium speed - (2 x fastest particle + 0.1 m/s) [m/s]",
                    worst_excess, 0.);
  return test::exit_code();
}

// Kernel exactness and the momentum invariant (doc/verification.md, coupling):
// particles moving through a bed (at a corner, against a wall, on the edge
// of a refined region with hanging nodes, and across the partition in the
// mpirun=2 variant) are deposited after one coupled step. Checked, each
// to 1e-12 relative, with integrals of the finite element fields computed
// here by quadrature:
//   int eps_p dx           = N V / t_slab           (volume)
//   int I_pg + I_pm dx     = -sum_i F_drag,i dt / t_slab (momentum, M14-M15;
//                             the impulse the continua have to receive)
// and that every particle felt a drag (the invariant is not 0 = 0).
// One particle falls at 3 m/s through the freeboard from 1 mm above the
// partition (on 2 ranks, p4est gives rank 0 the cells up to y = 0.12 for
// x < 0.02) across it within the step: the DEM re-sorts it to the other
// rank in the middle of the sub-cycle, both ranks sampled it, and each
// deposits its share (presence). Checked that it was seen by all ranks (1
// or 2) with shares adding to 1; a particle once deposited in full by both
// ranks broke the volume.

#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/fe_values.h>

#include <deal.II/grid/grid_refinement.h>

#include "coupling_test_tools.h"

int
main(int argc, char **argv)
{
  using namespace dealii;
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const double d = 6.7e-3, slab = 6.7e-3;
  const std::vector<flotsam::dem::ParticleSeed<2>> seeds = {
    {Point<2>(0.0034, 0.0034), Tensor<1, 2>({0.1, -0.2}), {}, 0},  // corner
    {Point<2>(0.0034, 0.06), Tensor<1, 2>({0., 0.3}), {}, 0},      // left wall
    {Point<2>(0.05, 0.05), Tensor<1, 2>({-0.2, 0.1}), {}, 0},      // refinement edge
    {Point<2>(0.08, 0.02), Tensor<1, 2>({0.05, 0.05}), {}, 0},
    {Point<2>(0.0966, 0.15), Tensor<1, 2>({0., -0.1}), {}, 0},     // right wall
    {Point<2>(0.03, 0.17), Tensor<1, 2>({0.2, 0.}), {}, 0},        // freeboard
    {Point<2>(0.015, 0.121), Tensor<1, 2>({0., -3.}), {}, 0}};     // crossing ranks
  const unsigned long long crossing = seeds.size() - 1; // ids follow the seeds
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
    subsection medium
      set initial bed height      = 0.1
      set initial volume fraction = 0.45
    end
    subsection particles
      set diameter           = 6.7e-3
      set densities          = 1400, 2700
      set number per density = 0
      set slab thickness     = 6.7e-3
    end
  )",
    seeds,
    [](auto &tria) {
      // The left half once finer: hanging nodes along x = 0.05.
      for (const auto &cell : tria.active_cell_iterators())
        if (cell->is_locally_owned() && cell->center()[0] < 0.05)
          cell->set_refine_flag();
      tria.execute_coarsening_and_refinement();
    });
  const double dt = bed.step(1e-3);

  const auto &sources = bed.continuum->particle_sources();
  const auto &dof_s   = bed.continuum->scalar_dof_handler();
  const auto &dof_v   = bed.continuum->velocity_dof_handler();
  const QGauss<2> quad(2);
  FEValues<2>     fv_s(bed.mapping, dof_s.get_fe(), quad, update_values | update_JxW_values);
  FEValues<2>     fv_v(bed.mapping, dof_v.get_fe(), quad, update_values | update_JxW_values);
  std::vector<double>         e(quad.size());
  std::vector<Tensor<1, 2>>   fg(quad.size()), fm(quad.size());
  double                      volume = 0.;
  Tensor<1, 2>                momentum;
  for (const auto &cell : dof_s.active_cell_iterators())
    if (cell->is_locally_owned())
      {
        fv_s.reinit(cell);
        fv_v.reinit(typename DoFHandler<2>::active_cell_iterator(&bed.tria, cell->level(),
                                                                 cell->index(), &dof_v));
        fv_s.get_function_values(sources.eps_p, e);
        fv_v[FEValuesExtractors::Vector(0)].get_function_values(sources.drag_impulse, fg);
        fv_v[FEValuesExtractors::Vector(2)].get_function_values(sources.drag_impulse, fm);
        for (unsigned int q = 0; q < quad.size(); ++q)
          {
            volume += e[q] * fv_s.JxW(q);
            momentum += (fg[q] + fm[q]) * fv_s.JxW(q);
          }
      }
  volume = Utilities::MPI::sum(volume, MPI_COMM_WORLD);
  for (unsigned int a = 0; a < 2; ++a)
    momentum[a] = Utilities::MPI::sum(momentum[a], MPI_COMM_WORLD);

  const double V_total = seeds.size() * M_PI * d * d * d / 6. / slab;
  const Tensor<1, 2> drag = bed.coupling->total_particle_drag() * dt / slab;
  unsigned int without_drag = 0;
  for (const auto &[id, f] : bed.coupling->particle_forces())
    if ((f.gas_drag + f.medium_drag).norm() == 0.)
      ++without_drag;
  without_drag = Utilities::MPI::sum(without_drag, MPI_COMM_WORLD);
  const auto  &forces = bed.coupling->particle_forces();
  const auto   seen   = forces.find(crossing);
  const double crossing_share =
    Utilities::MPI::sum(seen != forces.end() ? seen->second.presence : 0., MPI_COMM_WORLD);
  const unsigned int crossing_ranks =
    Utilities::MPI::sum(seen != forces.end() ? 1u : 0u, MPI_COMM_WORLD);
  const unsigned int ranks_with_particles =
    Utilities::MPI::sum(bed.dem->n_local() > 0 ? 1u : 0u, MPI_COMM_WORLD);
  test::out() << "particles " << bed.dem->n_particles() << " on " << ranks_with_particles
              << " rank(s), mesh cells " << bed.tria.n_global_active_cells() << std::endl;
  test::check_relative("int eps_p dx [m^2] vs N V / t_slab", volume, V_total, 1e-12);
  test::check_below("|int (I_pg + I_pm) dx + sum F_drag dt / t_slab| / |sum F_drag dt / t_slab|",
                    (momentum + drag).norm() / drag.norm(), 1e-12);
  test::check_below("particles that felt no drag", without_drag, 0.);
  test::check_relative("ranks that deposited the crossing particle", crossing_ranks,
                       Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD), 0.);
  test::check_relative("its shares of the sub-cycle, summed", crossing_share, 1., 1e-12);
  return test::exit_code();
}

// The kernel's width on an adaptive mesh (doc/theory/coupling.md, "The
// kernel's width"): 3 mm particles over 20 mm cells refined twice in a band
// of the freeboard (5 mm cells, diagonal 7.07 mm, for 0.1 < y < 0.14; the
// 2:1 balance makes 10 mm cells of 0.14-0.16). The kernel must not be
// narrower than the cells the particles are in, or it may reach no node,
// and must not be wider, or it spreads a particle over 28 mm where a
// uniform 5 mm mesh spreads it over 2.5 d = 7.5 mm (which threw landing
// particles out of adaptive beds). With the rule cells_with_particles
// (what a run that keeps the particles on the finest cells uses), checked:
//   - particles in the band only: radius 2.5 d (to 1e-12), not the
//     coarse cells' diagonal;
//   - one particle resting in a coarse cell: radius its diagonal, 28.28 mm;
//   - a particle leaving the band at 31 m/s, into a 20 mm cell after one
//     step of 1 ms, whose nodes are all farther than 7.5 mm: its kernel
//     widens to the widest radius, and the deposited volume int eps_p dx
//     is still N V / t_slab to 1e-12 (without the widening the run stops:
//     no node within the radius).
// And with the rule coarsest_cell (any other run), the particles in the
// band get the coarse cells' diagonal.

#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/fe_values.h>

#include "coupling_test_tools.h"

namespace
{
  const std::string input = R"(
    subsection simulation
      set dimension = 2
    end
    subsection geometry
      set width  = 0.1
      set height = 0.2
      set cells  = 5, 10
    end
    subsection medium
      set initial bed height      = 0.1
      set initial volume fraction = 0.45
    end
    subsection particles
      set diameter           = 3e-3
      set densities          = 1400, 2700
      set number per density = 0
      set slab thickness     = 3e-3
    end
  )";

  // The band 0.1 <= y <= 0.14 twice refined.
  void
  refine_band(dealii::parallel::distributed::Triangulation<2, 2> &tria)
  {
    for (unsigned int pass = 0; pass < 2; ++pass)
      {
        for (const auto &cell : tria.active_cell_iterators())
          if (cell->is_locally_owned() && cell->center()[1] > 0.1 && cell->center()[1] < 0.14)
            cell->set_refine_flag();
        tria.execute_coarsening_and_refinement();
      }
  }

  double
  deposited_volume(const test::CoupledBed<2> &bed)
  {
    using namespace dealii;
    const auto     &dof_s = bed.continuum->scalar_dof_handler();
    const QGauss<2> quad(2);
    FEValues<2>     fv(bed.mapping, dof_s.get_fe(), quad, update_values | update_JxW_values);
    std::vector<double> e(quad.size());
    double              volume = 0.;
    for (const auto &cell : dof_s.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fv.reinit(cell);
          fv.get_function_values(bed.continuum->particle_sources().eps_p, e);
          for (unsigned int q = 0; q < quad.size(); ++q)
            volume += e[q] * fv.JxW(q);
        }
    return Utilities::MPI::sum(volume, MPI_COMM_WORLD);
  }
} // namespace

int
main(int argc, char **argv)
{
  using namespace dealii;
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const double d = 3e-3, coarse_diagonal = std::sqrt(2.) * 0.02;
  const double V = M_PI * d * d * d / 6. / d;
  const auto   by_particles = flotsam::coupling::KernelWidth::cells_with_particles;

  {
    // x = 0.05 is the middle of a coarse column: its cell's nodes are 10 mm
    // to either side.
    const std::vector<flotsam::dem::ParticleSeed<2>> seeds = {
      {Point<2>(0.02, 0.12), Tensor<1, 2>(), {}, 0},
      {Point<2>(0.07, 0.11), Tensor<1, 2>(), {}, 1},
      {Point<2>(0.05, 0.139), Tensor<1, 2>({0., 31.}), {}, 0}};
    test::CoupledBed<2> bed(input, seeds, refine_band, by_particles);
    test::out() << "mesh cells " << bed.tria.n_global_active_cells() << ", widest kernel "
                << bed.coupling->widest_kernel_radius() << " m" << std::endl;
    test::check_relative("particles in 5 mm cells: kernel radius [m] vs 2.5 d",
                         bed.coupling->kernel_radius(), 2.5 * d, 1e-12);
    test::check_relative("widest kernel [m] vs the coarse cells' diagonal",
                         bed.coupling->widest_kernel_radius(), coarse_diagonal, 1e-12);
    bed.step(1e-3);
    Point<2> leaver;
    for (unsigned int i = 0; i < bed.dem->n_local(); ++i)
      if (bed.dem->ids()[i] == 2)
        leaver = bed.dem->positions()[i];
    test::check_within("the leaving particle's height [m] (in the 20 mm cell of "
                       "0.16-0.18, 10-14 mm from its nodes)",
                       leaver[1], 0.17, 0.003);
    test::check_relative("kernels widened (1: some)", bed.coupling->kernel_widened() ? 1. : 0.,
                         1., 0.);
    test::check_relative("int eps_p dx [m^2] vs N V / t_slab", deposited_volume(bed),
                         seeds.size() * V, 1e-12);
  }
  {
    const std::vector<flotsam::dem::ParticleSeed<2>> seeds = {
      {Point<2>(0.02, 0.12), Tensor<1, 2>(), {}, 0},
      {Point<2>(0.05, 0.17), Tensor<1, 2>(), {}, 1}};
    test::CoupledBed<2> bed(input, seeds, refine_band, by_particles);
    test::check_relative("a particle in a 20 mm cell: kernel radius [m] vs its diagonal",
                         bed.coupling->kernel_radius(), coarse_diagonal, 1e-12);
    test::check_below("kernels widened", bed.coupling->kernel_widened() ? 1. : 0., 0.);
  }
  {
    const std::vector<flotsam::dem::ParticleSeed<2>> seeds = {
      {Point<2>(0.02, 0.12), Tensor<1, 2>(), {}, 0}};
    test::CoupledBed<2> bed(input, seeds, refine_band);
    test::check_relative("rule coarsest_cell, a particle in a 5 mm cell: kernel radius [m] "
                         "vs the coarse cells' diagonal",
                         bed.coupling->kernel_radius(), coarse_diagonal, 1e-12);
  }
  return test::exit_code();
}

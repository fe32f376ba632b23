// The Kelly indicator of eps_m (adaptive refinement/strategy = kelly,
// doc/theory/adaptivity.md) on a packed bed at rest: the eps_m change is the
// bed surface, and the cells refined for the largest 30 % of the summed
// indicator must be the surface cells (eps_m changes across them by more
// than half the packed fraction) or their face neighbours, where the normal
// derivative of eps_m jumps. Then the mesh is changed: the medium mass is
// carried to 1e-12, and the bed runs 0.02 s on the new mesh with its mass
// conserved to 1e-10.

#include <deal.II/distributed/tria.h>

#include "continuum_test_tools.h"

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  test::ContinuumBed<2> bed(test::small_bubbling_column());
  using Solver = flotsam::continuum::TwoFluidSolver<2>;

  const auto        jumps   = bed.solver->cell_volume_fraction_jumps();
  const double      packed  = bed.prm.fluid.medium.packing_fraction;
  const auto        surface = [&](const auto &cell) {
    return jumps[cell->active_cell_index()] > 0.5 * packed;
  };
  const double mass0 = bed.solver->diagnostics().medium_mass;
  bed.solver->flag_cells_by_volume_fraction_indicator(Solver::VolumeFractionIndicator::kelly,
                                                      0.3, 0., 1);
  unsigned int surface_cells = 0, flagged = 0, flagged_surface = 0, flagged_away = 0;
  for (const auto &cell : bed.tria.active_cell_iterators())
    {
      surface_cells += surface(cell) ? 1 : 0;
      if (!cell->refine_flag_set())
        continue;
      ++flagged;
      bool borders_surface = surface(cell);
      flagged_surface += borders_surface ? 1 : 0;
      for (const unsigned int f : cell->face_indices())
        if (!cell->at_boundary(f) && surface(cell->neighbor(f)))
          borders_surface = true;
      flagged_away += borders_surface ? 0 : 1;
    }
  test::out() << surface_cells << " cells at the bed surface, " << flagged
              << " flagged for refinement" << std::endl;
  test::check_above("surface cells flagged", flagged_surface, 1, 3);
  test::check_below("flagged cells neither at nor beside the surface", flagged_away, 0);

  bed.tria.prepare_coarsening_and_refinement();
  bed.solver->prepare_for_mesh_change();
  bed.tria.execute_coarsening_and_refinement();
  bed.solver->reinit_after_mesh_change();
  const double mass1 = bed.solver->diagnostics().medium_mass;
  test::check_above("cells after the change", bed.tria.n_global_active_cells(), 8 * 24 + 3, 4);
  test::check_below("mass change across the transfer (relative)",
                    std::abs(mass1 - mass0) / mass0, 1e-12);
  bed.run_to(0.02);
  const auto d = bed.solver->diagnostics();
  test::check_below("medium mass change over 0.02 s on the new mesh (relative)",
                    std::abs(d.medium_mass - mass0) / mass0, 1e-10);
  test::check_below("eps_m max - packed fraction at the end", d.eps_m_max - packed, 0.02);
  return test::exit_code();
}

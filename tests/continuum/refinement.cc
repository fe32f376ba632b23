// Fields through mesh adaptation (doc/theory/numerics.md "Adaptivity"): a
// bubbling bed is adapted every 0.04 s by the eps_m-jump indicator (refine
// 30 %, coarsen 30 %, one level) and keeps running on the meshes with hanging
// nodes. After every transfer: eps_m in [0, eps_max + 0.02], the mass
// equal to the mass before it to 1e-12 (the coarsening defect, printed,
// is corrected), and over the whole run the mass conserved to 1e-10.

#include <deal.II/distributed/tria.h>

#include "continuum_test_tools.h"

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  test::ContinuumBed<2> bed(test::small_bubbling_column());

  const double mass0 = bed.solver->diagnostics().medium_mass;
  double largest_defect = 0., transfer_error = 0., eps_min = 1., eps_max = 0.;
  unsigned int n_adaptations = 0, largest_cells = 0, n_hanging_runs = 0;
  for (unsigned int cycle = 0; cycle < 5; ++cycle)
    {
      bed.run_to(bed.time + 0.04);
      const double before = bed.solver->diagnostics().medium_mass;
      bed.solver->flag_cells_by_volume_fraction_indicator(
        flotsam::continuum::TwoFluidSolver<2>::VolumeFractionIndicator::gradient, 0.3, 0.3, 1);
      bed.tria.prepare_coarsening_and_refinement();
      bed.solver->prepare_for_mesh_change();
      bed.tria.execute_coarsening_and_refinement();
      const double defect = bed.solver->reinit_after_mesh_change();
      const auto   d      = bed.solver->diagnostics();
      largest_defect = std::max(largest_defect, std::abs(defect));
      transfer_error = std::max(transfer_error, std::abs(d.medium_mass - before) / before);
      eps_min        = std::min(eps_min, d.eps_m_min);
      eps_max        = std::max(eps_max, d.eps_m_max);
      largest_cells  = std::max<unsigned int>(largest_cells, bed.tria.n_global_active_cells());
      ++n_adaptations;
      if (bed.tria.n_global_active_cells() > 8 * 24)
        ++n_hanging_runs;
    }
  bed.run_to(bed.time + 0.01);
  const auto d = bed.solver->diagnostics();

  test::out() << n_adaptations << " adaptations, up to " << largest_cells
              << " cells; largest coarsening mass defect corrected: "
              << std::scientific << std::setprecision(1) << largest_defect
              << std::defaultfloat << std::endl;
  test::check_above("adaptations that refined the mesh", n_hanging_runs, 1);
  test::check_above("largest coarsening mass defect (transfer exercised)",
                    largest_defect, 1e-12, 2);
  test::check_below("mass change across a transfer (relative)", transfer_error, 1e-12);
  test::check_below("medium mass change over the run (relative)",
                    std::abs(d.medium_mass - mass0) / mass0, 1e-10);
  test::check_below("-(smallest eps_m after a transfer)", -eps_min, 0.);
  test::check_below("largest eps_m after a transfer - packed fraction",
                    eps_max - bed.prm.fluid.medium.packing_fraction, 0.02);
  test::check_below("eps_m max - packed fraction at the end", d.eps_m_max - 0.6, 0.02);
  return test::exit_code();
}

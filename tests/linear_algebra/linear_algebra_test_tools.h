// What the linear_algebra tests share: the checks and their verdict, and
// the Q1 test mesh with hanging nodes.
#ifndef flotsam_tests_linear_algebra_test_tools_h
#define flotsam_tests_linear_algebra_test_tools_h

#include <deal.II/base/mpi.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_q.h>

#include <deal.II/grid/grid_generator.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparsity_tools.h>

#include <iostream>
#include <string>

namespace test
{
  inline unsigned int n_failed = 0;

  inline void
  check(const bool pass, const std::string &what, MPI_Comm comm)
  {
    n_failed += pass ? 0 : 1;
    if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
      std::cout << (pass ? "PASS " : "FAIL ") << what << std::endl;
  }

  // Prints the verdict; the exit code of the test.
  inline int
  finish(MPI_Comm comm)
  {
    if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
      std::cout << (n_failed == 0 ? "all checks passed" : "SOME CHECKS FAILED") << std::endl;
    return n_failed == 0 ? 0 : 1;
  }

  // The unit square or cube, refined globally, with the cells of one
  // corner refined once more (hanging nodes).
  template <int dim>
  void
  make_mesh_with_hanging_nodes(dealii::parallel::distributed::Triangulation<dim> &tria)
  {
    dealii::GridGenerator::hyper_cube(tria);
    tria.refine_global(dim == 2 ? 4 : 2);
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->is_locally_owned() && cell->center()[0] < 0.3 && cell->center()[1] < 0.4)
        cell->set_refine_flag();
    tria.execute_coarsening_and_refinement();
  }

  // Q1 on that mesh: the dofs, their hanging-node constraints and the
  // distributed sparsity pattern a Trilinos matrix is made from.
  template <int dim>
  struct HangingNodeQ1
  {
    explicit HangingNodeQ1(MPI_Comm comm)
      : tria(comm)
      , fe(1)
      , dof(tria)
    {
      make_mesh_with_hanging_nodes(tria);
      dof.distribute_dofs(fe);
      owned = dof.locally_owned_dofs();
      dealii::DoFTools::extract_locally_relevant_dofs(dof, relevant);
      constraints.reinit(relevant);
      dealii::DoFTools::make_hanging_node_constraints(dof, constraints);
      constraints.close();
      pattern.reinit(relevant.size(), relevant.size(), relevant);
      dealii::DoFTools::make_sparsity_pattern(dof, pattern, constraints, false);
      dealii::SparsityTools::distribute_sparsity_pattern(pattern, owned, comm, relevant);
    }

    dealii::parallel::distributed::Triangulation<dim> tria;
    dealii::FE_Q<dim>                                 fe;
    dealii::DoFHandler<dim>                           dof;
    dealii::IndexSet                                  owned, relevant;
    dealii::AffineConstraints<double>                 constraints;
    dealii::DynamicSparsityPattern                    pattern;
  };
} // namespace test

#endif

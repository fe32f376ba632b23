// The vector layout of the continuum (doc/performance.md, "Two ranks")
// against deal.II's own operations, on a Q1 mesh with hanging nodes, on one
// rank and on two:
// - owned into ghosted (the ghosts fetched through the one Epetra_Import)
//   and ghosted into owned equal deal.II's operator= to the last bit;
// - sums over the relevant entries added onto their owners equal a
//   writable ghosted vector summed with compress(add), to the last bit;
// - vectors made by the layout share its map (so Epetra compares maps by
//   pointer, not entry by entry with a collective).

#include <deal.II/base/mpi.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_q.h>

#include <deal.II/grid/grid_generator.h>

#include <deal.II/lac/trilinos_vector.h>

#include "linear_algebra_test_tools.h"

#include <flotsam/linear_algebra/vector_layout.h>

#include <cmath>
#include <iostream>
#include <string>

using namespace dealii;

namespace
{
  using test::check;

  // Largest |a - b| over the entries each rank stores locally.
  double
  local_difference(const TrilinosWrappers::MPI::Vector &a,
                   const TrilinosWrappers::MPI::Vector &b,
                   MPI_Comm                             comm)
  {
    const int n = a.trilinos_vector().MyLength();
    double    d = n == b.trilinos_vector().MyLength() ? 0. : 1.;
    for (int i = 0; i < n && d == 0.; ++i)
      d = std::max(d, std::abs(a.trilinos_vector()[0][i] - b.trilinos_vector()[0][i]));
    return Utilities::MPI::max(d, comm);
  }

  template <int dim>
  void
  run(MPI_Comm comm)
  {
    parallel::distributed::Triangulation<dim> tria(comm);
    test::make_mesh_with_hanging_nodes(tria);
    const FE_Q<dim> fe(1);
    DoFHandler<dim> dofs(tria);
    dofs.distribute_dofs(fe);
    const IndexSet owned = dofs.locally_owned_dofs();
    IndexSet       relevant;
    DoFTools::extract_locally_relevant_dofs(dofs, relevant);
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      std::cout << dim << "D: " << dofs.n_dofs() << " dofs" << std::endl;

    const flotsam::linear_algebra::VectorLayout layout(owned, relevant, comm);
    using Vector = TrilinosWrappers::MPI::Vector;

    Vector x = layout.owned_vector();
    for (const auto g : owned)
      x(g) = std::sin(0.37 * g) + 1e-3 * g;
    x.compress(VectorOperation::insert);

    Vector ghosted_by_layout = layout.ghosted_vector(), ghosted_by_dealii;
    ghosted_by_dealii.reinit(owned, relevant, comm);
    layout.assign(ghosted_by_layout, x);
    ghosted_by_dealii = x;
    check(local_difference(ghosted_by_layout, ghosted_by_dealii, comm) == 0.,
          "owned into ghosted: the entries of operator=", comm);

    Vector back_by_layout = layout.owned_vector(), back_by_dealii(owned, comm);
    layout.assign(back_by_layout, ghosted_by_dealii);
    back_by_dealii = ghosted_by_dealii;
    check(local_difference(back_by_layout, back_by_dealii, comm) == 0. &&
            local_difference(back_by_layout, x, comm) == 0.,
          "ghosted into owned: the owned entries", comm);

    // Contributions that differ by rank, so that a wrong owner or a lost
    // ghost changes the sum.
    const unsigned int  rank = Utilities::MPI::this_mpi_process(comm);
    std::vector<double> sums(relevant.n_elements());
    for (unsigned int k = 0; k < sums.size(); ++k)
      sums[k] = (1. + rank) * (0.1 + std::cos(0.11 * relevant.nth_index_in_set(k)));
    Vector by_layout = layout.owned_vector();
    by_layout        = 0.5;
    layout.add_relevant_sums(by_layout, sums);

    Vector by_compress;
    by_compress.reinit(owned, relevant, comm, /*vector_writable=*/true);
    by_compress = 0.5;
    std::vector<types::global_dof_index> ghost_index;
    std::vector<double>                  ghost_value;
    unsigned int                         k = 0;
    for (const auto g : relevant)
      {
        if (owned.is_element(g))
          by_compress.trilinos_vector()[0][owned.index_within_set(g)] += sums[k];
        else
          {
            ghost_index.push_back(g);
            ghost_value.push_back(sums[k]);
          }
        ++k;
      }
    by_compress.add(ghost_index, ghost_value);
    by_compress.compress(VectorOperation::add);
    check(local_difference(by_layout, by_compress, comm) == 0.,
          "sums onto the owners: those of compress(add)", comm);

    const Vector copy = layout.owned_vector();
    check(copy.trilinos_vector().Map().DataPtr() ==
            by_layout.trilinos_vector().Map().DataPtr(),
          "vectors of the layout share one map", comm);
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  run<2>(MPI_COMM_WORLD);
  run<3>(MPI_COMM_WORLD);
  return test::finish(MPI_COMM_WORLD);
}

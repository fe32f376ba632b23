// The continuum's table of owned nodes (doc/performance.md, "Nodal loops
// without index searches") against deal.II's access by global index, on a
// Q1 mesh with hanging nodes, on one rank and on two:
// - node k is the k-th owned index, hanging exactly when the hanging-node
//   constraints constrain it;
// - the scalar reader gives v(i) for owned and for ghosted vectors, the
//   velocity reader v(dof) of each of the 2 dim components, both layouts;
// - what the writers put at node k is v(i) (scalar) and v(dof) (velocity);
// - a vector of another size, and a ghosted vector given to a writer on
//   two ranks, are refused.

#include <deal.II/base/mpi.h>

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>

#include <deal.II/lac/trilinos_vector.h>

#include "../linear_algebra/linear_algebra_test_tools.h"

#include <flotsam/continuum/owned_nodes.h>

#include <array>
#include <cmath>
#include <iostream>
#include <stdexcept>

using namespace dealii;

namespace
{
  using test::check;
  using Vector = TrilinosWrappers::MPI::Vector;

  double
  value_of(const types::global_dof_index i)
  {
    return std::sin(0.37 * i) + 1e-3 * i;
  }

  template <typename F>
  bool
  throws_logic_error(F &&f)
  {
    try
      {
        f();
      }
    catch (const std::logic_error &)
      {
        return true;
      }
    return false;
  }

  template <int dim>
  void
  run(MPI_Comm comm)
  {
    test::HangingNodeQ1<dim> scalar(comm);
    const FESystem<dim>      fe_velocity(FE_Q<dim>(1), 2 * dim);
    DoFHandler<dim>          dof_velocity(scalar.tria);
    dof_velocity.distribute_dofs(fe_velocity);
    const IndexSet owned_v = dof_velocity.locally_owned_dofs();
    IndexSet       relevant_v;
    DoFTools::extract_locally_relevant_dofs(dof_velocity, relevant_v);

    // The velocity dofs of each relevant scalar node, as the solver builds them.
    std::vector<std::array<types::global_dof_index, 2 * dim>> node_velocity_dofs(
      scalar.relevant.n_elements());
    for (const auto &cell : scalar.dof.active_cell_iterators())
      if (!cell->is_artificial())
        {
          const typename DoFHandler<dim>::active_cell_iterator vcell(&scalar.tria, cell->level(),
                                                                     cell->index(),
                                                                     &dof_velocity);
          for (const unsigned int v : cell->vertex_indices())
            for (unsigned int c = 0; c < 2 * dim; ++c)
              node_velocity_dofs[scalar.relevant.index_within_set(cell->vertex_dof_index(v, 0))]
                                [c] = vcell->vertex_dof_index(v, c);
        }

    const flotsam::linear_algebra::VectorLayout scalars(scalar.owned, scalar.relevant, comm),
      velocities(owned_v, relevant_v, comm);
    flotsam::continuum::OwnedNodes<dim> nodes;
    nodes.reinit(scalars, velocities, node_velocity_dofs, scalar.constraints);
    unsigned int n_hanging = 0;
    for (unsigned int k = 0; k < nodes.size(); ++k)
      n_hanging += nodes.hanging(k) ? 1 : 0;
    n_hanging = Utilities::MPI::sum(n_hanging, comm);
    const unsigned int n_owned = Utilities::MPI::sum(nodes.size(), comm);
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      std::cout << dim << "D: " << scalar.dof.n_dofs() << " scalar nodes, " << n_owned
                << " owned over the ranks, " << n_hanging << " of them hanging" << std::endl;
    check(n_owned == scalar.dof.n_dofs() && n_hanging > 0,
          "every node owned once, some hanging", comm);

    bool order = nodes.size() == scalar.owned.n_elements();
    bool hanging = true;
    for (unsigned int k = 0; k < nodes.size() && order; ++k)
      {
        order   = order && nodes.index(k) == scalar.owned.nth_index_in_set(k);
        hanging = hanging && nodes.hanging(k) == scalar.constraints.is_constrained(nodes.index(k));
      }
    check(Utilities::MPI::min(order ? 1 : 0, comm) == 1, "node k is the k-th owned index", comm);
    check(Utilities::MPI::min(hanging ? 1 : 0, comm) == 1,
          "hanging exactly where the constraints are", comm);

    Vector s_owned(scalar.owned, comm), v_owned(owned_v, comm);
    for (const auto i : scalar.owned)
      s_owned(i) = value_of(i);
    for (const auto i : owned_v)
      v_owned(i) = value_of(i) + 2.;
    s_owned.compress(VectorOperation::insert);
    v_owned.compress(VectorOperation::insert);
    Vector s_ghosted(scalar.owned, scalar.relevant, comm), v_ghosted(owned_v, relevant_v, comm);
    s_ghosted = s_owned;
    v_ghosted = v_owned;

    bool scalar_reads = true, velocity_reads = true;
    for (const Vector *v : {&s_owned, &s_ghosted})
      {
        const auto read = nodes.scalar(*v);
        for (unsigned int k = 0; k < nodes.size(); ++k)
          scalar_reads = scalar_reads && read[k] == (*v)(nodes.index(k));
      }
    for (const Vector *v : {&v_owned, &v_ghosted})
      {
        const auto read = nodes.velocity(*v);
        for (unsigned int k = 0; k < nodes.size(); ++k)
          for (unsigned int c = 0; c < 2 * dim; ++c)
            velocity_reads = velocity_reads && read(k, c) == (*v)(nodes.velocity_dof(k, c)) &&
                             nodes.velocity_dof(k, c) ==
                               node_velocity_dofs[nodes.ghosted(k)][c];
      }
    check(Utilities::MPI::min(scalar_reads ? 1 : 0, comm) == 1,
          "scalar reads equal v(i), owned and ghosted", comm);
    check(Utilities::MPI::min(velocity_reads ? 1 : 0, comm) == 1,
          "velocity reads equal v(dof), owned and ghosted", comm);

    Vector s_written(scalar.owned, comm), v_written(owned_v, comm);
    double *s_out = nodes.writable_scalar(s_written);
    const auto v_out = nodes.writable_velocity(v_written);
    for (unsigned int k = 0; k < nodes.size(); ++k)
      {
        s_out[k] = -value_of(nodes.index(k));
        for (unsigned int c = 0; c < 2 * dim; ++c)
          v_out(k, c) = -value_of(nodes.velocity_dof(k, c));
      }
    bool written = true;
    for (const auto i : scalar.owned)
      written = written && s_written(i) == -value_of(i);
    for (const auto i : owned_v)
      written = written && v_written(i) == -value_of(i);
    check(Utilities::MPI::min(written ? 1 : 0, comm) == 1,
          "the writers reach v(i) and v(dof) of every owned entry", comm);

    bool refused = throws_logic_error([&] { nodes.scalar(v_owned); }) &&
                   throws_logic_error([&] { nodes.velocity(s_owned); }) &&
                   throws_logic_error([&] { nodes.writable_scalar(v_written); });
    // (On one rank a ghosted vector has no ghosts and is an owned one.)
    if (Utilities::MPI::n_mpi_processes(comm) > 1)
      refused = refused && throws_logic_error([&] { nodes.writable_scalar(s_ghosted); }) &&
                throws_logic_error([&] { nodes.writable_velocity(v_ghosted); });
    check(Utilities::MPI::min(refused ? 1 : 0, comm) == 1,
          "vectors of another layout are refused", comm);
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const MPI_Comm                   comm = MPI_COMM_WORLD;
  run<2>(comm);
  run<3>(comm);
  return test::finish(comm);
}

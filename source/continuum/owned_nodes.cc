#include <flotsam/continuum/owned_nodes.h>

#include <Epetra_MultiVector.h>

#include <stdexcept>

namespace flotsam::continuum
{
  using namespace dealii;

  template <int dim>
  void
  OwnedNodes<dim>::reinit(
    const linear_algebra::VectorLayout                               &scalars,
    const linear_algebra::VectorLayout                               &velocities,
    const std::vector<std::array<types::global_dof_index, 2 * dim>> &node_velocity_dofs,
    const AffineConstraints<double>                                  &hanging_constraints)
  {
    const IndexSet &owned_v = velocities.owned();
    n_owned             = scalars.owned().n_elements();
    n_relevant          = scalars.relevant().n_elements();
    n_owned_velocity    = owned_v.n_elements();
    n_relevant_velocity = velocities.relevant().n_elements();
    global_index.assign(scalars.owned().begin(), scalars.owned().end());
    ghosted_position = scalars.ghosted_positions();
    is_hanging.resize(n_owned);
    velocity_dofs.resize(n_owned);
    velocity_owned_position.resize(n_owned);
    velocity_ghosted_position.resize(n_owned);
    for (unsigned int k = 0; k < n_owned; ++k)
      {
        is_hanging[k]    = hanging_constraints.is_constrained(global_index[k]);
        velocity_dofs[k] = node_velocity_dofs[ghosted_position[k]];
        for (unsigned int c = 0; c < n_components; ++c)
          {
            // The nodal loops write an owned node's velocities into owned
            // vectors: both handlers must give a vertex to the same rank.
            if (!owned_v.is_element(velocity_dofs[k][c]))
              throw std::logic_error("OwnedNodes: an owned scalar node with a velocity dof "
                                     "owned by another rank");
            velocity_owned_position[k][c] = owned_v.index_within_set(velocity_dofs[k][c]);
            velocity_ghosted_position[k][c] =
              velocities.ghosted_position(velocity_owned_position[k][c]);
          }
      }
  }

  template <int dim>
  typename OwnedNodes<dim>::Scalar
  OwnedNodes<dim>::scalar(const Vector &v) const
  {
    const auto length = static_cast<unsigned int>(v.trilinos_vector().MyLength());
    if (length == n_owned)
      return Scalar(v.trilinos_vector()[0], nullptr);
    if (length == n_relevant)
      return Scalar(v.trilinos_vector()[0], ghosted_position);
    throw std::logic_error("OwnedNodes::scalar: a vector of another layout");
  }

  template <int dim>
  typename OwnedNodes<dim>::Velocity
  OwnedNodes<dim>::velocity(const Vector &v) const
  {
    const auto length = static_cast<unsigned int>(v.trilinos_vector().MyLength());
    if (length == n_owned_velocity)
      return Velocity(v.trilinos_vector()[0], &velocity_owned_position);
    if (length == n_relevant_velocity)
      return Velocity(v.trilinos_vector()[0], &velocity_ghosted_position);
    throw std::logic_error("OwnedNodes::velocity: a vector of another layout");
  }

  template <int dim>
  double *
  OwnedNodes<dim>::writable_scalar(Vector &v) const
  {
    if (static_cast<unsigned int>(v.trilinos_vector().MyLength()) != n_owned ||
        v.has_ghost_elements())
      throw std::logic_error("OwnedNodes::writable_scalar: not an owned scalar vector");
    return v.trilinos_vector()[0];
  }

  template <int dim>
  typename OwnedNodes<dim>::WritableVelocity
  OwnedNodes<dim>::writable_velocity(Vector &v) const
  {
    if (static_cast<unsigned int>(v.trilinos_vector().MyLength()) != n_owned_velocity ||
        v.has_ghost_elements())
      throw std::logic_error("OwnedNodes::writable_velocity: not an owned velocity vector");
    return WritableVelocity(v.trilinos_vector()[0], &velocity_owned_position);
  }

  template class OwnedNodes<2>;
  template class OwnedNodes<3>;
} // namespace flotsam::continuum

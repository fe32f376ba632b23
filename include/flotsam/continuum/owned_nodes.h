#ifndef flotsam_continuum_owned_nodes_h
#define flotsam_continuum_owned_nodes_h

#include <deal.II/base/index_set.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_vector.h>

#include <flotsam/linear_algebra/vector_layout.h>

#include <array>
#include <vector>

namespace flotsam::continuum
{
  /**
   * The locally owned scalar nodes of the continuum and where their values
   * sit in the local storage of the Trilinos vectors, set up once per mesh,
   * for the loops over nodes. Node k is the k-th index of the owned set,
   * the k-th entry of an owned scalar vector; a ghosted one holds it at
   * another position (the order of the relevant set); its 2 dim velocity
   * components (gas, then medium) sit at their own positions in the owned
   * and in the ghosted velocity vectors. Reading `v(i)` by global index
   * instead searches the vector's map on every access and builds a
   * temporary (doc/performance.md, "Nodal loops without index searches").
   *
   * The accessors take a vector of either kind and tell them apart by their
   * local length; a vector of another layout is a logic error.
   */
  template <int dim>
  class OwnedNodes
  {
  public:
    using Vector = dealii::TrilinosWrappers::MPI::Vector;
    static constexpr unsigned int n_components = 2 * dim;

    // node_velocity_dofs: the velocity dofs of each relevant scalar node,
    // in the order of scalars.relevant(); hanging: the scalar hanging-node
    // constraints. The scalar layout must outlive this table: the ghosted
    // positions of the nodes are its own.
    void
    reinit(const linear_algebra::VectorLayout                              &scalars,
           const linear_algebra::VectorLayout                              &velocities,
           const std::vector<std::array<dealii::types::global_dof_index, 2 * dim>> &node_velocity_dofs,
           const dealii::AffineConstraints<double>                          &hanging);

    unsigned int
    size() const
    {
      return n_owned;
    }
    dealii::types::global_dof_index
    index(const unsigned int k) const
    {
      return global_index[k];
    }
    // A hanging node, whose values the constraints interpolate.
    bool
    hanging(const unsigned int k) const
    {
      return is_hanging[k];
    }
    // Its position in a ghosted scalar vector (and in the tables by
    // relevant node, node_velocity_lids).
    unsigned int
    ghosted(const unsigned int k) const
    {
      return ghosted_position[k];
    }
    // The position of its component c in an owned velocity vector (the
    // local row of the momentum matrix).
    unsigned int
    owned_velocity_position(const unsigned int k, const unsigned int c) const
    {
      return velocity_owned_position[k][c];
    }
    // The global velocity dof of component c.
    dealii::types::global_dof_index
    velocity_dof(const unsigned int k, const unsigned int c) const
    {
      return velocity_dofs[k][c];
    }

    class Scalar
    {
    public:
      double
      operator[](const unsigned int k) const
      {
        return data[position ? position[k] : k];
      }

    private:
      friend class OwnedNodes;
      Scalar(const double *data, const unsigned int *position)
        : data(data)
        , position(position)
      {}
      const double       *data;
      const unsigned int *position;
    };

    // Velocity components of the nodes, read-only (Number = const double)
    // or writable (Number = double).
    template <typename Number>
    class VelocityComponents
    {
    public:
      Number &
      operator()(const unsigned int k, const unsigned int c) const
      {
        return data[(*position)[k][c]];
      }

    private:
      friend class OwnedNodes;
      VelocityComponents(Number *data, const std::vector<std::array<unsigned int, 2 * dim>> *position)
        : data(data)
        , position(position)
      {}
      Number                                               *data;
      const std::vector<std::array<unsigned int, 2 * dim>> *position;
    };
    using Velocity         = VelocityComponents<const double>;
    using WritableVelocity = VelocityComponents<double>;

    // Read access to a scalar vector (owned or ghosted).
    Scalar
    scalar(const Vector &v) const;
    // Read access to a velocity-layout vector (owned or ghosted).
    Velocity
    velocity(const Vector &v) const;
    // Write access to an owned scalar vector: entry k is node k.
    double *
    writable_scalar(Vector &v) const;
    // Write access to an owned velocity-layout vector.
    WritableVelocity
    writable_velocity(Vector &v) const;

  private:
    unsigned int n_owned = 0, n_relevant = 0, n_owned_velocity = 0, n_relevant_velocity = 0;
    std::vector<dealii::types::global_dof_index>                          global_index;
    std::vector<bool>                                                     is_hanging;
    std::vector<std::array<dealii::types::global_dof_index, 2 * dim>> velocity_dofs;
    const unsigned int                                                   *ghosted_position = nullptr;
    std::vector<std::array<unsigned int, 2 * dim>> velocity_owned_position,
      velocity_ghosted_position;
  };
} // namespace flotsam::continuum

#endif

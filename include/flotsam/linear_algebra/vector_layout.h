#ifndef flotsam_linear_algebra_vector_layout_h
#define flotsam_linear_algebra_vector_layout_h

#include <deal.II/base/index_set.h>

#include <deal.II/lac/trilinos_vector.h>

#include <memory>
#include <vector>

class Epetra_Import;

namespace flotsam::linear_algebra
{
  /**
   * One parallel layout of Trilinos vectors, the locally owned entries and
   * the locally relevant ones (owned plus ghosts), set up once per mesh.
   * deal.II builds a new Epetra_Map for every vector made from an IndexSet,
   * and a new Epetra_Import for every assignment between an owned and a
   * ghosted vector; on more than one rank each of those is collective
   * (directories of the map's entries, all-to-all exchanges) and they cost
   * more than the arithmetic of the steps (doc/performance.md, "Two ranks").
   * Vectors made here share one map, and the ghost exchanges reuse one
   * Epetra_Import. On one rank owned and relevant coincide and every
   * operation is the plain copy deal.II does.
   */
  class VectorLayout
  {
  public:
    using Vector = dealii::TrilinosWrappers::MPI::Vector;

    VectorLayout(const dealii::IndexSet &owned,
                 const dealii::IndexSet &relevant,
                 const MPI_Comm          comm);
    ~VectorLayout();

    /// A zero vector of the owned entries (writable).
    Vector
    owned_vector() const;
    /// A zero vector of the relevant entries (read-only ghosts).
    Vector
    ghosted_vector() const;

    /// @p to = @p from, whichever of the two holds ghosts: owned into
    /// ghosted fetches the ghosts from their owners (collective), ghosted
    /// into owned copies the owned entries (local), equal kinds copy.
    void
    assign(Vector &to, const Vector &from) const;

    /// @p owned += @p sums, entries in the local order of a ghosted vector
    /// (that of relevant()), each summed onto the rank that owns it: the
    /// owner's own contribution first, then the others' (as compress() of a
    /// writable ghosted vector adds them). Collective.
    void
    add_relevant_sums(Vector &owned, const std::vector<double> &sums) const;

    const dealii::IndexSet &
    owned() const
    {
      return owned_entries;
    }
    const dealii::IndexSet &
    relevant() const
    {
      return relevant_entries;
    }
    /// Where the owned entry with local index k sits in a ghosted vector's
    /// local storage (the order of relevant()).
    unsigned int
    ghosted_position(const unsigned int k) const
    {
      return owned_within_relevant[k];
    }
    const unsigned int *
    ghosted_positions() const
    {
      return owned_within_relevant.data();
    }

  private:
    dealii::IndexSet               owned_entries, relevant_entries;
    Vector                         owned_template, ghosted_template;
    std::unique_ptr<Epetra_Import> ghost_import;
    // Position in relevant() of each owned entry.
    std::vector<unsigned int> owned_within_relevant;
  };
} // namespace flotsam::linear_algebra

#endif

#include <flotsam/linear_algebra/vector_layout.h>

#include <Epetra_Import.h>
#include <Epetra_Vector.h>

#include <stdexcept>

namespace flotsam::linear_algebra
{
  VectorLayout::VectorLayout(const dealii::IndexSet &owned,
                             const dealii::IndexSet &relevant,
                             const MPI_Comm          comm)
    : owned_entries(owned)
    , relevant_entries(relevant)
  {
    owned_template.reinit(owned, comm);
    ghosted_template.reinit(owned, relevant, comm);
    if (ghosted_template.has_ghost_elements())
      ghost_import =
        std::make_unique<Epetra_Import>(ghosted_template.trilinos_vector().Map(),
                                        owned_template.trilinos_vector().Map());
    owned_within_relevant.reserve(owned.n_elements());
    for (const auto g : owned)
      owned_within_relevant.push_back(relevant.index_within_set(g));
  }

  VectorLayout::~VectorLayout() = default;

  VectorLayout::Vector
  VectorLayout::owned_vector() const
  {
    Vector v;
    v.reinit(owned_template);
    return v;
  }

  VectorLayout::Vector
  VectorLayout::ghosted_vector() const
  {
    Vector v;
    v.reinit(ghosted_template);
    return v;
  }

  void
  VectorLayout::assign(Vector &to, const Vector &from) const
  {
    if (to.has_ghost_elements() == from.has_ghost_elements())
      to = from;
    else if (to.has_ghost_elements())
      {
        if (to.trilinos_vector().Import(from.trilinos_vector(), *ghost_import, Insert) != 0)
          throw std::runtime_error("VectorLayout: the ghost exchange failed");
      }
    else
      {
        if (static_cast<std::size_t>(to.trilinos_vector().MyLength()) !=
              owned_within_relevant.size() ||
            static_cast<std::size_t>(from.trilinos_vector().MyLength()) !=
              relevant_entries.n_elements())
          throw std::logic_error("VectorLayout::assign: a vector of another layout");
        const double *ghosted = from.trilinos_vector()[0];
        double       *own     = to.trilinos_vector()[0];
        for (unsigned int i = 0; i < owned_within_relevant.size(); ++i)
          own[i] = ghosted[owned_within_relevant[i]];
      }
  }

  void
  VectorLayout::add_relevant_sums(Vector &owned, const std::vector<double> &sums) const
  {
    if (sums.size() != relevant_entries.n_elements() ||
        static_cast<std::size_t>(owned.trilinos_vector().MyLength()) != owned_entries.n_elements())
      throw std::logic_error("VectorLayout::add_relevant_sums: a vector of another layout");
    if (!ghost_import)
      {
        // Zeros skipped: a -0 entry stays -0, as with compress().
        double *own = owned.trilinos_vector()[0];
        for (unsigned int i = 0; i < sums.size(); ++i)
          if (sums[i] != 0.)
            own[i] += sums[i];
        return;
      }
    const Epetra_Vector view(View, ghosted_template.trilinos_vector().Map(),
                             const_cast<double *>(sums.data()));
    if (owned.trilinos_vector().Export(view, *ghost_import, Epetra_AddLocalAlso) != 0)
      throw std::runtime_error("VectorLayout: the sum over the ranks failed");
  }
} // namespace flotsam::linear_algebra

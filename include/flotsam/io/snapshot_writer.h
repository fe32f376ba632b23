#ifndef flotsam_io_snapshot_writer_h
#define flotsam_io_snapshot_writer_h

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace dealii
{
  namespace parallel::distributed
  {
    template <int dim, int spacedim>
    class Triangulation;
  }
  namespace Particles
  {
    template <int dim, int spacedim>
    class ParticleHandler;
  }
  class XDMFEntry;
  template <int dim, int spacedim>
  class DataOut;
} // namespace dealii

namespace flotsam::io
{
  // Snapshots for ParaView and for scripts: fields on the mesh as
  // solution.pvd (VTU) and solution.xdmf (HDF5), particles as particles.pvd
  // (VTU) and particles.h5 (one group per snapshot with id, density class,
  // position, velocity, force).
  template <int dim>
  class SnapshotWriter
  {
  public:
    SnapshotWriter(const std::string &directory, double slab_thickness);
    ~SnapshotWriter();

    // add_fields attaches the continuum's fields, if there are any.
    using FieldHook = std::function<void(dealii::DataOut<dim, dim> &)>;
    void
    write(double                                                      time,
          const dealii::parallel::distributed::Triangulation<dim, dim> &tria,
          const dealii::Particles::ParticleHandler<dim, dim> &particles,
          const FieldHook                                    &add_fields = {});

  private:
    void
    write_fields(double                                                      time,
                 const dealii::parallel::distributed::Triangulation<dim, dim> &tria,
                 const dealii::Particles::ParticleHandler<dim, dim> &particles,
                 const FieldHook                                    &add_fields);
    void
    write_particles(double                                                      time,
                    const dealii::parallel::distributed::Triangulation<dim, dim> &tria,
                    const dealii::Particles::ParticleHandler<dim, dim> &particles);

    std::string                                directory;
    double                                     slab_thickness;
    unsigned int                               counter = 0;
    std::vector<std::pair<double, std::string>> field_records, particle_records;
    std::vector<dealii::XDMFEntry>              xdmf_entries;
  };
} // namespace flotsam::io

#endif

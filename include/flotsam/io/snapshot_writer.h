#ifndef flotsam_io_snapshot_writer_h
#define flotsam_io_snapshot_writer_h

#include <deal.II/base/tensor.h>
#include <deal.II/particles/particle.h>

#include <mpi.h>

#include <boost/mpl/int.hpp>
#include <boost/mpl/integral_c_tag.hpp>
#include <boost/serialization/version.hpp>

#include <array>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace dealii
{
  namespace parallel
  {
    template <int dim, int spacedim>
    class DistributedTriangulationBase;
  }
  namespace Particles
  {
    template <int dim, int spacedim>
    class ParticleHandler;
  }
  template <int dim, int spacedim>
  class DataOut;
} // namespace dealii

namespace flotsam::io
{
  // Snapshots for ParaView and for scripts: fields on the mesh as
  // solution.pvd (VTU) and solution.xdmf (HDF5), particles as particles.pvd
  // (VTU) and particles.h5 with particles.xdmf (one group per snapshot with
  // id, density class, diameter, density, position, velocity, force), both
  // with the three fluid forces; VTU, HDF5 or both.
  template <int dim>
  class SnapshotWriter
  {
  public:
    SnapshotWriter(const std::string &directory,
                   double             slab_thickness,
                   bool               write_vtu  = true,
                   bool               write_hdf5 = true);
    ~SnapshotWriter();

    // add_fields attaches the continuum's fields, if there are any.
    using FieldHook = std::function<void(dealii::DataOut<dim, dim> &)>;
    // The fluid forces on a particle (gas drag, medium drag, pressure) [N];
    // false if it has none (zeros are written).
    using ParticleForceHook = std::function<bool(dealii::types::particle_index,
                                                 std::array<dealii::Tensor<1, dim>, 3> &)>;
    void
    write(double                                                      time,
          const dealii::parallel::DistributedTriangulationBase<dim, dim> &tria,
          const dealii::Particles::ParticleHandler<dim, dim> &particles,
          const FieldHook                                    &add_fields = {},
          const ParticleForceHook                            &fluid_forces = {});

    // The records of the snapshots written so far (pvd, xdmf, the counter),
    // for a checkpoint (text archives; version 0: before the compressed
    // field files).
    template <class Archive>
    void
    serialize(Archive &ar, unsigned int version);

    // After a resume: drops from particles.h5 the snapshots an interrupted
    // run wrote after its checkpoint; they are written again (rank 0).
    void
    discard_snapshots_after_checkpoint() const;

  private:
    void
    write_fields(double                                                      time,
                 const dealii::parallel::DistributedTriangulationBase<dim, dim> &tria,
                 const dealii::Particles::ParticleHandler<dim, dim> &particles,
                 const FieldHook                                    &add_fields);
    void
    write_particles(double                                                      time,
                    const dealii::parallel::DistributedTriangulationBase<dim, dim> &tria,
                    const dealii::Particles::ParticleHandler<dim, dim> &particles,
                    const ParticleForceHook                            &fluid_forces);

    void
    write_particle_vtu(double                                              time,
                       MPI_Comm                                            comm,
                       const dealii::Particles::ParticleHandler<dim, dim> &particles,
                       const ParticleForceHook                            &fluid_forces);
    void
    write_particle_hdf5(double                                              time,
                        MPI_Comm                                            comm,
                        const dealii::Particles::ParticleHandler<dim, dim> &particles,
                        const ParticleForceHook                            &fluid_forces);
    // particles.h5's group of this snapshot from the gathered values of
    // all ranks, and particles.xdmf (rank 0).
    void
    write_particle_file(double time, const std::vector<std::vector<double>> &all) const;
    // particles.xdmf for the snapshots in particles.h5 so far (rank 0).
    void
    write_particle_xdmf() const;
    // solution.xdmf from field_grids (rank 0).
    void
    write_field_xdmf() const;

    std::string                                directory;
    double                                     slab_thickness;
    bool                                       vtu, hdf5;
    unsigned int                               counter = 0;
    std::vector<std::pair<double, std::string>> field_records, particle_records;
    // Per field snapshot in HDF5: its grid in solution.xdmf.
    std::vector<std::string> field_grids;
  };
} // namespace flotsam::io

namespace boost::serialization
{
  template <int dim>
  struct version<flotsam::io::SnapshotWriter<dim>>
  {
    using type = boost::mpl::int_<1>;
    using tag  = boost::mpl::integral_c_tag;
    static constexpr int value = type::value;
  };
} // namespace boost::serialization

#endif

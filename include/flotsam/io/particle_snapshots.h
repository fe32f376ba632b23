#ifndef flotsam_io_particle_snapshots_h
#define flotsam_io_particle_snapshots_h

#include <functional>
#include <string>
#include <vector>

namespace flotsam::io
{
  // One snapshot of particles.h5 (SnapshotWriter): its time, and per
  // particle the density class and the position (x, y, z; z = 0 in 2D).
  struct ParticleSnapshot
  {
    double                    time;
    std::vector<unsigned int> density_class;
    std::vector<double>       position; // [3 * particle + coordinate]
  };

  // Calls 'visit' with every snapshot of 'filename' in the order written;
  // serial (rank 0's file). Throws RunError when the file cannot be read.
  void
  for_each_particle_snapshot(const std::string                                   &filename,
                             const std::function<void(const ParticleSnapshot &)> &visit);
} // namespace flotsam::io

#endif

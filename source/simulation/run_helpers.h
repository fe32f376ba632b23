// The checkpoint layout and the clocks that the translation units of
// Simulation share. Private to source/simulation.
#ifndef flotsam_source_simulation_run_helpers_h
#define flotsam_source_simulation_run_helpers_h

#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <string>

namespace flotsam::simulation_internal
{
  inline double
  wall_seconds()
  {
    return std::chrono::duration<double>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
  }

  // Events (diagnostics rows, snapshots, the end) fall on multiples of
  // their interval; steps are shortened to land on them.
  inline double
  event_time(const unsigned int n, const double interval)
  {
    return n * interval;
  }

  // The number of the first event after t, events at t included as already
  // written: a resumed run counts on the grid of its own interval, which
  // may differ from that of the run it continues.
  inline unsigned int
  first_event_after(const double t, const double interval)
  {
    return static_cast<unsigned int>(std::floor(t / interval * (1. + 1e-12))) + 1;
  }

  // The latest complete checkpoint; a new one is written beside it and
  // takes its place only when complete, so that a run killed while
  // writing still has the previous one.
  inline std::filesystem::path
  checkpoint_directory(const std::string &output_directory)
  {
    return std::filesystem::path(output_directory) / "checkpoint";
  }

  // The one to resume from: a run killed between removing the old
  // checkpoint and renaming the new one left only the new one, complete
  // once its summary.txt is there.
  inline std::filesystem::path
  checkpoint_to_resume(const std::string &output_directory)
  {
    const auto kept  = checkpoint_directory(output_directory);
    const auto fresh = std::filesystem::path(kept.string() + ".new");
    if (!std::filesystem::exists(kept / "summary.txt") &&
        std::filesystem::exists(fresh / "summary.txt"))
      return fresh;
    return kept;
  }

  // The layout of a checkpoint's state and attached data; raised whenever
  // it changes, so that a checkpoint of another version is refused with a
  // message instead of failing in the middle of reading it. Checkpoints
  // written before the number existed read as format 0.
  // Format 2 added the separation statistics, format 3 the record of the
  // mesh adaptations, format 4 the step cap after a rejection, format 5
  // the coupling kernel's radius (chosen by the particles' cells), format 6
  // the strip partition (its data in cell records, no saved mesh); formats
  // 1 to 5 are still read, with the missing statistics starting empty, no
  // cap in force and the widest kernel (the rule of their time) at the
  // resume.
  constexpr unsigned int checkpoint_format = 6;
  constexpr unsigned int checkpoint_format_without_separation = 1;

  // What a resumed run must agree with; also for the user to read.
  struct CheckpointSummary
  {
    unsigned int dimension = 0;
    unsigned int coarse_cells = 0;
    unsigned int format = 0;
    // Of a structured mesh, per coordinate direction (0: not recorded).
    std::array<unsigned int, 3> cells{{0, 0, 0}};
    bool                        strips = false; // geometry/partition
    unsigned int                ranks  = 0;     // that wrote it

    void
    write(const std::filesystem::path &file, const double time,
          const unsigned int step, const unsigned int n_particles,
          const unsigned int n_ranks) const
    {
      std::ofstream out(file);
      out << std::setprecision(17) << "format " << checkpoint_format << "\n"
          << "dimension " << dimension << "\n"
          << "cells_x " << cells[0] << "\n"
          << "cells_y " << cells[1] << "\n"
          << "cells_z " << cells[2] << "\n"
          << "coarse_cells " << coarse_cells << "\n"
          << "time " << time << "\n"
          << "step " << step << "\n"
          << "particles " << n_particles << "\n"
          << "ranks " << n_ranks << "\n"
          << "strips " << strips << "\n";
    }

    static CheckpointSummary
    read(const std::filesystem::path &file)
    {
      std::ifstream     in(file);
      CheckpointSummary s;
      std::string       key;
      double            value;
      while (in >> key >> value)
        {
          if (key == "dimension")
            s.dimension = value;
          else if (key == "coarse_cells")
            s.coarse_cells = value;
          else if (key == "format")
            s.format = value;
          else if (key == "ranks")
            s.ranks = value;
          else if (key == "strips")
            s.strips = value != 0.;
          else if (key.rfind("cells_", 0) == 0 && key.size() == 7 && key[6] >= 'x' &&
                   key[6] <= 'z')
            s.cells[key[6] - 'x'] = value;
        }
      return s;
    }
  };
} // namespace flotsam::simulation_internal

#endif

#ifndef flotsam_io_run_parts_h
#define flotsam_io_run_parts_h

#include <string>
#include <vector>

namespace flotsam::io
{
  // One part of a run: from its start, or a resume, to its end, its stop or
  // its last checkpoint (doc/running.md "What a run costs"). The parts of a
  // resumed run come from its checkpoint, so the work of a part that died
  // after its last checkpoint, and was done again, is not counted twice.
  struct RunPart
  {
    double        start_time = 0., end_time = 0.; // simulated [s]
    unsigned long steps = 0;                      // time steps taken
    unsigned int  ranks = 1;                      // MPI processes
    double        wall_seconds = 0.;
    double        cpu_seconds = 0.; // user + system, summed over the ranks
    std::string   commit;           // of the code that ran the part
  };

  // User + system CPU time of this process so far [s].
  double
  process_cpu_seconds();

  // The whole run as one part: from the first part's start to the last
  // one's end, steps, wall and CPU seconds summed; ranks 0 and commit
  // "several" where the parts differ in them.
  RunPart
  whole_run(const std::vector<RunPart> &parts);

  // run_parts.csv: a row per part, and the whole run's CPU (and wall)
  // seconds per simulated second in the last row ("all").
  void
  write_run_parts(const std::string &filename, const std::vector<RunPart> &parts);

  // The parts in a file that write_run_parts() wrote (none if it does not
  // exist or cannot be read: a resumed run then records from the resume).
  std::vector<RunPart>
  read_run_parts(const std::string &filename);
} // namespace flotsam::io

#endif

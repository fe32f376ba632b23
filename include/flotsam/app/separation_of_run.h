#ifndef flotsam_app_separation_of_run_h
#define flotsam_app_separation_of_run_h

#include <optional>
#include <string>

namespace flotsam
{
  // What 'flotsam --separation DIR' may change of the run's own settings.
  struct SeparationRequest
  {
    std::string           directory;
    std::optional<double> window_start, window_end; // [s]
    std::string           cut;                      // empty: the run's own
  };

  // The separation figures of a finished (or stopped) run, from its
  // particles.h5 snapshots and the parameters.prm it wrote: prints them and
  // writes DIRECTORY/separation.csv (doc/running.md). Serial. Throws
  // InputError or RunError.
  void
  separation_of_run(const SeparationRequest &request);
} // namespace flotsam

#endif

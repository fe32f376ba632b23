#ifndef flotsam_io_run_log_h
#define flotsam_io_run_log_h

#include <fstream>
#include <memory>
#include <string>

namespace flotsam::io
{
  // The run's log.txt is what the screen showed, from the first line: while
  // a RunLog lives, everything written to std::cout and std::cerr also goes
  // into memory, and from open() on into the file (the output directory is
  // only known, and checked, after the set-up lines were printed).
  class RunLog
  {
  public:
    RunLog();
    ~RunLog();
    RunLog(const RunLog &) = delete;
    RunLog &
    operator=(const RunLog &) = delete;

    // Writes what was kept and follows from then on; append: continue an
    // existing file (a resumed run). False if the file cannot be written.
    bool
    open(const std::string &file, bool append);

  private:
    class Tee;
    std::ofstream         file;
    std::string           kept;
    std::unique_ptr<Tee>  out, err;
  };
} // namespace flotsam::io

#endif

#ifndef flotsam_app_application_h
#define flotsam_app_application_h

namespace flotsam
{
  // The whole command-line program: flotsam [--help] [--print-parameters]
  // [--dry-run] FILE.prm. Returns the process exit status; input errors are
  // reported as one message, never as an exception dump. MPI must be
  // initialised by the caller.
  int
  run_application(int argc, char **argv);
} // namespace flotsam

#endif

#ifndef flotsam_core_input_error_h
#define flotsam_core_input_error_h

#include <stdexcept>
#include <string>

namespace flotsam
{
  // A problem with the user's input. The application prints the message
  // and exits with a non-zero status; nothing has been written yet.
  class InputError : public std::runtime_error
  {
  public:
    InputError(const std::string &entry, const std::string &problem)
      : std::runtime_error("entry '" + entry + "': " + problem)
    {}
  };

  // A run that cannot go on (e.g. a particle left the domain). Raised after
  // output may have been written; the message says why and when.
  class RunError : public std::runtime_error
  {
  public:
    using std::runtime_error::runtime_error;
  };
} // namespace flotsam

#endif

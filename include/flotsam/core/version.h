#ifndef flotsam_core_version_h
#define flotsam_core_version_h

namespace flotsam
{
  // The project version (CMakeLists.txt) and the git commit the library was
  // built from ("…-dirty" with uncommitted changes), for the run banner.
  const char *
  version();
  const char *
  commit();
} // namespace flotsam

#endif

// Small shared helpers for the closure unit tests (not a test itself: it has
// no .output). Each check prints the measured value, the reference, their
// relative difference and the tolerance, and counts failures.
#ifndef flotsam_tests_closures_closure_check_h
#define flotsam_tests_closures_closure_check_h

#include <cmath>
#include <iomanip>
#include <iostream>
#include <string>

namespace closure_check
{
  inline unsigned int n_failed = 0;

  inline void
  print_result(const bool pass)
  {
    if (!pass)
      ++n_failed;
    std::cout << ": " << (pass ? "PASS" : "FAIL") << std::endl;
  }

  // |measured - reference| <= tolerance |reference|.
  inline void
  check(const std::string &what,
        const double       measured,
        const double       reference,
        const double       tolerance)
  {
    const double dev = std::abs(measured - reference) / std::abs(reference);
    std::cout << what << ": measured " << std::setprecision(10)
              << std::defaultfloat << measured << ", reference " << reference
              << ", rel. diff " << std::scientific << std::setprecision(1)
              << dev << ", tolerance " << std::setprecision(0) << tolerance
              << std::defaultfloat;
    print_result(dev <= tolerance);
  }

  // |measured| <= tolerance, for quantities whose reference is 0.
  inline void
  check_zero(const std::string &what,
             const double       measured,
             const double       tolerance)
  {
    std::cout << what << ": measured " << std::scientific
              << std::setprecision(1) << measured << ", reference 0"
              << ", tolerance (absolute) " << std::setprecision(0)
              << tolerance << std::defaultfloat;
    print_result(std::abs(measured) <= tolerance);
  }

  // A condition (monotonicity, positivity, ...), with the numbers behind it.
  inline void
  check_true(const std::string &what, const bool condition)
  {
    std::cout << what;
    print_result(condition);
  }

  inline int
  finish()
  {
    std::cout << (n_failed == 0 ? "all checks passed" : "SOME CHECKS FAILED")
              << std::endl;
    return n_failed == 0 ? 0 : 1;
  }
} // namespace closure_check

#endif

// The continuum step's controller (doc/theory/numerics.md, "The step
// size"), on scripted histories of accepted and rejected attempts with
// the maximum step of the case files (7e-4 s) and the target of 6 outer
// iterations:
// - the defaults keep the rule of before: a failed step is retried with
//   half its length, the step then grows by 1.2 per easy step and is back
//   at the failed length after 4 steps;
// - with 'step cap after rejection' = 0.8, 'step cap rise' = 1.02 and
//   'retry fraction' = 0.7: the retry is 0.7 of the failed step, every
//   later step stays below 0.8 x 1.02^k of it, and the maximum is reached
//   only after 12 steps; a second failure of one step halves it;
// - the cap never shortens a step below the one that just succeeded, and
//   more outer iterations than the target shrink the step by 0.8.

#include <deal.II/base/parameter_handler.h>

#include <flotsam/core/step_size.h>

#include "../closures/closure_check.h"

#include <cmath>
#include <iostream>
#include <string>

using closure_check::check;
using closure_check::check_true;

namespace
{
  flotsam::SimulationControl
  control(const std::string &time_stepping)
  {
    dealii::ParameterHandler prm;
    flotsam::SimulationControl::declare_parameters(prm);
    prm.parse_input_from_string(R"(
      subsection simulation
        set output directory = unused
      end
      subsection time stepping
        set maximum time step = 7e-4
        set target outer iterations = 6
        )" + time_stepping + R"(
      end)");
    flotsam::SimulationControl c;
    c.parse_parameters(prm);
    return c;
  }

  // Accepted steps of 2 outer iterations after one failure of a 7e-4 s
  // step; returns how many accepted steps the proposal needs to be back
  // at the maximum, and checks each proposal against the bound.
  unsigned int
  recover(const flotsam::SimulationControl &c,
          const double                      expected_retry,
          const double                      cap_fraction)
  {
    const double failed = 7e-4;
    double       dt     = flotsam::retry_step(c, failed, 1);
    check("retry after the first failure [s]", dt, expected_retry, 1e-12);
    flotsam::StepProposal p =
      flotsam::propose_next_step(c, {failed, failed}, dt, 2, 1, failed);
    check("proposal after the accepted retry [s]", p.step, dt, 1e-12);
    bool         within_bound = true;
    unsigned int k            = 0;
    for (; p.step < c.maximum_time_step * (1. - 1e-12) && k < 100; ++k)
      {
        dt = p.step;
        p  = flotsam::propose_next_step(c, p, dt, 2, 0, 0.);
        if (cap_fraction > 0.)
          within_bound &=
            p.step <= std::max(dt, cap_fraction * failed * std::pow(1.02, k + 1)) * (1. + 1e-12);
      }
    if (cap_fraction > 0.)
      check_true("every proposal within 0.8 x 1.02^k of the failed step", within_bound);
    return k;
  }
} // namespace

int
main()
{
  std::cout << "defaults (retry fraction 0.5, no cap)" << std::endl;
  const auto plain = control("");
  check("accepted steps until the maximum again", recover(plain, 3.5e-4, 0.), 4, 0);
  {
    // 3.5e-4 -> 4.2e-4 -> 5.04e-4 -> 6.048e-4 -> 7e-4
    const auto p = flotsam::propose_next_step(plain, {3.5e-4, 7e-4}, 3.5e-4, 2, 0, 0.);
    check("growth by 1.2 after an easy step [s]", p.step, 4.2e-4, 1e-12);
    const auto q = flotsam::propose_next_step(plain, {5e-4, 7e-4}, 5e-4, 8, 0, 0.);
    check("shrink by 0.8 after a hard step [s]", q.step, 4e-4, 1e-12);
  }

  std::cout << "cap 0.8 rising 1.02 a step, retry fraction 0.7" << std::endl;
  const auto capped = control("set step cap after rejection = 0.8\n"
                              "set step cap rise = 1.02\n"
                              "set retry fraction = 0.7");
  check("accepted steps until the maximum again", recover(capped, 4.9e-4, 0.8), 12, 0);
  check("retry after a second failure [s]", flotsam::retry_step(capped, 4.9e-4, 2),
        2.45e-4, 1e-12);
  {
    // The step after the retry: 1.2 x 4.9e-4 = 5.88e-4 would exceed the
    // cap, 0.8 x 7e-4 x 1.02 = 5.712e-4.
    const auto p = flotsam::propose_next_step(capped, {4.9e-4, 5.6e-4}, 4.9e-4, 2, 0, 0.);
    check("first step after the retry, at the cap [s]", p.step, 5.712e-4, 1e-12);
  }
  {
    // A retry longer than the cap (retry fraction 0.9 > 0.8): the cap does
    // not shorten the step that just succeeded.
    const auto wide = control("set step cap after rejection = 0.8\n"
                              "set retry fraction = 0.9");
    const double dt = flotsam::retry_step(wide, 7e-4, 1);
    const auto   p  = flotsam::propose_next_step(wide, {7e-4, 7e-4}, dt, 2, 1, 7e-4);
    check("proposal after a retry above the cap [s]", p.step, 6.3e-4, 1e-12);
  }
  return closure_check::finish();
}

#include <flotsam/core/step_size.h>

#include <algorithm>

namespace flotsam
{
  double
  retry_step(const SimulationControl &control, const double failed_dt, const unsigned int attempt)
  {
    return failed_dt * (attempt == 1 ? control.retry_fraction : 0.5);
  }

  StepProposal
  propose_next_step(const SimulationControl &control,
                    const StepProposal      &previous,
                    const double             dt,
                    const unsigned int       outer_iterations,
                    const unsigned int       rejected,
                    const double             first_failed_dt)
  {
    const double largest = control.maximum_time_step;
    // Fewer outer iterations than the target: the step could be longer;
    // more: the next one risks a rejection, which costs a whole attempt.
    const unsigned int target = control.target_outer_iterations;
    const double       growth =
      outer_iterations < target ? 1.2 : (outer_iterations > target ? 0.8 : 1.);
    StepProposal next;
    next.step = rejected > 0 ? dt : std::min(largest, std::max(previous.step, dt) * growth);
    next.cap  = largest;
    if (control.step_cap_after_rejection > 0.)
      {
        // A step that failed is likely to fail again from a similar state:
        // stay below it for a while instead of growing back into it, which
        // in the 5 mm beds costs an attempt every 5-14 steps.
        next.cap = rejected > 0 ? control.step_cap_after_rejection * first_failed_dt :
                                  std::min(largest, previous.cap * control.step_cap_rise);
        next.step = std::min(next.step, std::max(dt, next.cap));
      }
    return next;
  }
} // namespace flotsam

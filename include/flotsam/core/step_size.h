#ifndef flotsam_core_step_size_h
#define flotsam_core_step_size_h

#include <flotsam/core/simulation_control.h>

namespace flotsam
{
  // How the continuum step's length follows the outer iterations and the
  // rejected attempts (doc/theory/numerics.md, "The step size").

  // The step to try after the attempt-th failed attempt (1, 2, ...) of a
  // step, the last of length failed_dt: 'retry fraction' of it after the
  // first failure, half of it after every later one.
  double
  retry_step(const SimulationControl &control, double failed_dt, unsigned int attempt);

  struct StepProposal
  {
    double step; // the longest next step the controller allows [s]
    // The bound after a rejection, rising by 'step cap rise' per accepted
    // step; the maximum time step when no cap is in force [s].
    double cap;
  };

  // After an accepted step of length dt that took outer_iterations and
  // followed `rejected` failed attempts (the first of them of length
  // first_failed_dt): the next proposal, from the previous one.
  StepProposal
  propose_next_step(const SimulationControl &control,
                    const StepProposal      &previous,
                    double                   dt,
                    unsigned int             outer_iterations,
                    unsigned int             rejected,
                    double                   first_failed_dt);
} // namespace flotsam

#endif

#ifndef flotsam_diagnostics_momentum_budget_h
#define flotsam_diagnostics_momentum_budget_h

#include <flotsam/continuum/two_fluid_solver.h>
#include <flotsam/coupling/particle_fluid_coupling.h>
#include <flotsam/dem/dem_solver.h>

#include <array>
#include <map>
#include <string>
#include <vector>

namespace flotsam::diagnostics
{
  // budget.csv: the vertical momentum budget of the gas, the medium, the
  // particles and the whole bed, each term time-averaged over a diagnostics
  // interval and divided by the weight of the bed (medium, gas and
  // particles), upward positive (doc/theory/momentum_budget.md). The
  // imbalance columns are the sums of the terms of each balance; they
  // vanish when the discrete equations hold and the terms are what the
  // equations contain.
  template <int dim>
  class MomentumBudgetRecorder
  {
  public:
    static std::vector<std::string>
    columns();

    // After an accepted continuum step of length dt, the DEM sub-cycle over
    // it and the deposit; drag_in_transit: the vertical drag impulse the
    // continua have still to receive after the deposit (gas, medium;
    // TwoFluidSolver::vertical_drag_in_transit) (collective).
    void
    add_step(const continuum::MomentumBudget &budget,
             const dem::DEMSolver<dim>                                     &dem,
             const coupling::ParticleFluidCoupling<dim>                    *coupling,
             const std::array<double, 2>                                   &drag_in_transit,
             double                                                         gravity,
             double                                                         dt,
             MPI_Comm                                                       comm);

    // The row of the interval since the last call, then a new interval
    // starts (collective: the particles' momentum, per depth as the
    // particle forces in add_step).
    std::map<std::string, double>
    take_row(double time, const dem::DEMSolver<dim> &dem, double depth, MPI_Comm comm);

    template <class Archive>
    void
    serialize(Archive &ar, const unsigned int)
    {
      ar &sums &duration &particle_momentum_at_start &started &drag_in_transit_before;
    }

  private:
    std::map<std::string, double> sums; // force x time [N s (/m in 2D)]
    double                        duration                   = 0.;
    double                        particle_momentum_at_start = 0.;
    bool                          started                    = false;
    std::array<double, 2>         drag_in_transit_before{{0., 0.}};
  };
} // namespace flotsam::diagnostics

#endif

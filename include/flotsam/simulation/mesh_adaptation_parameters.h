#ifndef flotsam_simulation_mesh_adaptation_parameters_h
#define flotsam_simulation_mesh_adaptation_parameters_h

#include <deal.II/base/parameter_handler.h>

namespace flotsam
{
  // When and where the mesh follows the bubbles (doc/theory/adaptivity.md).
  struct MeshAdaptationParameters
  {
    enum class Strategy
    {
      // A cell is refined where eps_m changes across it by more than the
      // refine threshold and coarsened where by less than the coarsen one:
      // the refined band follows the bubble edges and the bed surface
      // whatever share of the bed they are.
      eps_m_jump,
      // The cells holding the given shares of the summed indicator
      // h^(1+dim/2) |grad eps_m| are refined and coarsened.
      fixed_fraction,
      // The same with Kelly's indicator of eps_m (the jump of its normal
      // derivative across faces).
      kelly
    };

    bool         enabled       = false;
    Strategy     strategy      = Strategy::eps_m_jump;
    double       refine_threshold  = 0.03;
    double       coarsen_threshold = 0.01;
    double       refine_fraction   = 0.2;
    double       coarsen_fraction  = 0.3;
    unsigned int minimum_level = 0;
    unsigned int maximum_level = 2;
    unsigned int interval      = 20; // steps
    double       time_interval = 0.; // s; > 0 replaces interval
    bool         refine_around_particles = false;
    double       particle_margin         = 0.; // m
    // Partition weight of one particle, in cells.
    double particle_weight = 0.;

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(dealii::ParameterHandler &prm);
  };
} // namespace flotsam

#endif

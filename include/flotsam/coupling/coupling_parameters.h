#ifndef flotsam_coupling_coupling_parameters_h
#define flotsam_coupling_coupling_parameters_h

#include <deal.II/base/parameter_handler.h>

#include <flotsam/closures/drag.h>

namespace flotsam::coupling
{
  // The 'coupling' section (doc/cases.md): the DEM particles and the continua
  // exchange drag and volume (doc/theory/model.md section 5).
  struct CouplingParameters
  {
    bool enabled = true;
    // Support radius of the deposition kernel, in particle diameters [-].
    double kernel_radius = 2.5;
    // e_mp, C_f and C1 of the medium-particle drag (M13).
    closures::SolidSolidDragParameters medium_particle;
    // A particle moves at most this fraction of the smallest cell per
    // continuum step [-].
    double particle_courant = 0.25;
    // How the medium's share of a particle's drag (its coefficient and
    // reaction) is spread onto the nodes: by the kernel alone, or by the
    // kernel weighted by the nodes' eps_m, so that nodes without medium
    // receive none (doc/theory/coupling.md, "Where there is almost no
    // medium").
    enum class MediumReactionKernel
    {
      volume,
      medium_fraction
    };
    MediumReactionKernel medium_reaction_kernel = MediumReactionKernel::medium_fraction;

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(dealii::ParameterHandler &prm);
  };
} // namespace flotsam::coupling

#endif

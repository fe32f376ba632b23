#ifndef flotsam_simulation_parameters_h
#define flotsam_simulation_parameters_h

#include <deal.II/base/parameter_handler.h>

#include <flotsam/continuum/two_fluid_parameters.h>
#include <flotsam/core/bed_geometry.h>
#include <flotsam/coupling/coupling_parameters.h>
#include <flotsam/core/simulation_control.h>
#include <flotsam/dem/dem_parameters.h>
#include <flotsam/diagnostics/layer_parameters.h>
#include <flotsam/diagnostics/separation.h>
#include <flotsam/simulation/mesh_adaptation_parameters.h>

#include <string>

namespace flotsam
{
  // All entries of a run; each member declares and parses its own section.
  struct Parameters
  {
    SimulationControl             control;
    BedGeometry                   geometry;
    continuum::TwoFluidParameters fluid;
    dem::DEMParameters            particles;
    MeshAdaptationParameters      adaptation;
    diagnostics::LayerParameters  layers;
    diagnostics::SeparationParameters separation;
    coupling::CouplingParameters  coupling;

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(dealii::ParameterHandler &prm);
  };
} // namespace flotsam

#endif

#include <flotsam/core/input_error.h>
#include <flotsam/simulation/parameters.h>

namespace flotsam
{
  void
  Parameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    SimulationControl::declare_parameters(prm);
    BedGeometry::declare_parameters(prm);
    continuum::TwoFluidParameters::declare_parameters(prm);
    dem::DEMParameters::declare_parameters(prm);
    MeshAdaptationParameters::declare_parameters(prm);
    diagnostics::LayerParameters::declare_parameters(prm);
    diagnostics::SeparationParameters::declare_parameters(prm);
    coupling::CouplingParameters::declare_parameters(prm);
  }

  void
  Parameters::parse_parameters(dealii::ParameterHandler &prm)
  {
    control.parse_parameters(prm);
    geometry.parse_parameters(prm, control.dimension);
    fluid.parse_parameters(prm);
    particles.parse_parameters(prm);
    adaptation.parse_parameters(prm);
    layers.parse_parameters(prm);
    separation.parse_parameters(prm);
    coupling.parse_parameters(prm);
    // The adaptation would coarsen the distributor's rows again.
    if (adaptation.enabled && geometry.distributor_refinement > 0)
      throw InputError("geometry/distributor refinement",
                       "cannot be combined with adaptive refinement yet (set "
                       "'adaptive refinement/enabled = false' or the "
                       "distributor refinement to 0)");
    // deal.II 9.4 refines only meshes that p4est shares.
    if (adaptation.enabled && geometry.partition == BedGeometry::Partition::strips)
      throw InputError("geometry/partition",
                       "'strips' cannot be combined with adaptive refinement (set "
                       "'adaptive refinement/enabled = false' or the partition to "
                       "'curve')");
  }
} // namespace flotsam

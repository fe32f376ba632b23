#ifndef flotsam_diagnostics_layer_parameters_h
#define flotsam_diagnostics_layer_parameters_h

#include <deal.II/base/parameter_handler.h>

namespace flotsam::diagnostics
{
  // The horizontal layers of the sliced-bed statistics (LayerStatistics) and
  // their averaging window; apart from bed_diagnostics.h so that the run's
  // parameters do not pull in the DEM and coupling headers.
  struct LayerParameters
  {
    double       layer_thickness;
    unsigned int n_layers;
    double       averaging_start;
    double       averaging_end;

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(dealii::ParameterHandler &prm);
  };
} // namespace flotsam::diagnostics

#endif

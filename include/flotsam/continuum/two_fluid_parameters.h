#ifndef flotsam_continuum_two_fluid_parameters_h
#define flotsam_continuum_two_fluid_parameters_h

#include <deal.II/base/parameter_handler.h>

#include <flotsam/closures/drag.h>
#include <flotsam/closures/kinetic_theory.h>
#include <flotsam/continuum/granular_temperature.h>
#include <flotsam/core/bed_geometry.h>

#include <memory>

#include <string>

namespace flotsam::continuum
{
  // How the outer iterations' changes are measured against their
  // tolerances: the largest change at any node, or the volume-weighted root
  // mean square over the nodes (doc/theory/two_fluid.md, "One time step").
  enum class ConvergenceNorm
  {
    max,
    rms
  };

  enum class MediumWallModel
  {
    free_slip,
    no_slip,
    johnson_jackson
  };

  // The gas and medium continua (doc/theory/model.md sections 2, 3) and the
  // settings of their solver (doc/theory/numerics.md); sections gas, medium
  // and continuum.
  struct TwoFluidParameters
  {
    bool enabled;

    closures::GasProperties gas;
    double                  inlet_superficial_velocity;
    double                  outlet_pressure;
    bool                    gas_wall_slip;

    closures::MediumProperties medium;
    double                     initial_volume_fraction;
    double                     initial_perturbation;
    double                     static_bed_height;
    double                     friction_angle; // [rad]
    closures::DragSwitch       drag_switch;
    std::shared_ptr<const GranularTemperatureModel> granular_temperature;
    MediumWallModel            wall_model;
    MediumWallModel            distributor_model;
    double                     specularity;      // phi' of Johnson-Jackson [-]
    double                     wall_restitution; // e_w of Johnson-Jackson [-]

    unsigned int max_nonlinear_iterations;
    double       volume_fraction_tolerance;
    double       velocity_tolerance;
    ConvergenceNorm convergence_norm;
    double       linear_tolerance;
    double       packing_tolerance;
    double       dilute_limit;
    bool         medium_continuity_defect;
    bool         theta_once_per_step;

    // The medium's condition on a boundary face: the side walls' or the
    // distributor's (the outlet has none).
    MediumWallModel
    medium_condition(const dealii::types::boundary_id id) const
    {
      return id == boundary_id::inlet ? distributor_model : wall_model;
    }

    // Whether the Johnson-Jackson friction and energy flux act on a
    // boundary face of this id.
    bool
    johnson_jackson_on(const dealii::types::boundary_id id) const
    {
      return id != boundary_id::outlet &&
             medium_condition(id) == MediumWallModel::johnson_jackson;
    }

    bool
    any_johnson_jackson() const
    {
      return wall_model == MediumWallModel::johnson_jackson ||
             distributor_model == MediumWallModel::johnson_jackson;
    }

    // Void fraction of the packed bed, eps_g* = 1 - eps_m,max.
    double
    packed_void_fraction() const
    {
      return 1. - medium.packing_fraction;
    }

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(dealii::ParameterHandler &prm);
  };
} // namespace flotsam::continuum

#endif

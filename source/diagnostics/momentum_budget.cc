#include <deal.II/base/mpi.h>

#include <flotsam/diagnostics/momentum_budget.h>

#include <cmath>
#include <limits>

namespace flotsam::diagnostics
{
  using namespace dealii;

  namespace
  {
    // The terms of each balance; a balance's imbalance is the sum of its
    // terms.
    const std::vector<std::string> gas_terms = {
      "gas_weight",          "gas_pressure",    "gas_medium_drag",
      "gas_particle_drag",   "gas_inlet_force", "gas_wall_force",
      "gas_momentum_change", "gas_convection"};
    const std::vector<std::string> medium_terms = {
      "medium_weight",          "medium_pressure",      "medium_solid_pressure",
      "medium_gas_drag",        "medium_particle_drag", "medium_wall_shear",
      "medium_inlet_force",     "medium_wall_force",    "medium_momentum_change",
      "medium_convection"};
    const std::vector<std::string> particle_terms = {
      "particle_weight",      "particle_pressure",   "particle_gas_drag",
      "particle_medium_drag", "particle_wall_force", "particle_momentum_change"};
    // The bed as a whole: the pressure on its boundary, every weight, the
    // boundaries' reactions and the momentum changes. The interphase forces
    // cancel but for their defects: the pressure force the clamped phase
    // fractions add, the particles' pressure force less their kernel share
    // of -grad p, and the drag the particles feel less the drag deposited.
    const std::vector<std::string> bed_terms = {
      "boundary_pressure",      "gas_weight",
      "medium_weight",          "particle_weight",
      "medium_solid_pressure",  "medium_wall_shear",
      "gas_inlet_force",        "gas_wall_force",
      "medium_inlet_force",     "medium_wall_force",
      "particle_wall_force",    "gas_momentum_change",
      "medium_momentum_change", "particle_momentum_change",
      "gas_convection",         "medium_convection",
      "phase_fraction_defect",  "particle_pressure_defect",
      "gas_particle_drag_defect", "medium_particle_drag_defect"};

    template <int dim>
    double
    vertical_particle_momentum(const dem::DEMSolver<dim> &dem,
                               const double               depth,
                               MPI_Comm                   comm)
    {
      double P = 0.;
      for (unsigned int i = 0; i < dem.n_local(); ++i)
        P += dem.particle_mass(dem.density_classes()[i]) * dem.velocities()[i][dim - 1];
      return Utilities::MPI::sum(P, comm) / depth;
    }
  } // namespace

  template <int dim>
  std::vector<std::string>
  MomentumBudgetRecorder<dim>::columns()
  {
    std::vector<std::string> c = {"time", "interval", "bed_weight"};
    for (const auto *terms : {&gas_terms, &medium_terms, &particle_terms})
      c.insert(c.end(), terms->begin(), terms->end());
    for (const char *name : {"boundary_pressure", "phase_fraction_defect",
                             "particle_pressure_defect", "gas_particle_drag_defect",
                             "medium_particle_drag_defect", "gas_drag_in_transit_change",
                             "medium_drag_in_transit_change"})
      c.push_back(name);
    for (const char *name : {"gas_imbalance", "medium_imbalance", "particle_imbalance",
                             "bed_imbalance"})
      c.push_back(name);
    return c;
  }

  template <int dim>
  void
  MomentumBudgetRecorder<dim>::add_step(
    const continuum::MomentumBudget &b,
    const dem::DEMSolver<dim>                                     &dem,
    const coupling::ParticleFluidCoupling<dim>                    *coupling,
    const std::array<double, 2>                                   &drag_in_transit,
    const double                                                   gravity,
    const double                                                   dt,
    MPI_Comm                                                       comm)
  {
    const auto add = [&](const std::string &name, const double force) {
      sums[name] += force * dt;
    };
    add("gas_weight", b.weight[0]);
    add("gas_pressure", b.pressure[0]);
    add("gas_medium_drag", b.interphase_drag[0]);
    add("gas_particle_drag", b.particle_drag[0]);
    add("gas_inlet_force", b.inlet_force[0]);
    add("gas_wall_force", b.wall_force[0]);
    add("gas_momentum_change", b.momentum_change[0]);
    add("gas_convection", b.convection[0]);
    add("medium_weight", b.weight[1]);
    add("medium_pressure", b.pressure[1]);
    add("medium_solid_pressure", b.solid_pressure);
    add("medium_gas_drag", b.interphase_drag[1]);
    add("medium_particle_drag", b.particle_drag[1]);
    add("medium_wall_shear", b.wall_shear);
    add("medium_inlet_force", b.inlet_force[1]);
    add("medium_wall_force", b.wall_force[1]);
    add("medium_momentum_change", b.momentum_change[1]);
    add("medium_convection", b.convection[1]);
    add("boundary_pressure", b.boundary_pressure);
    add("phase_fraction_defect", -b.fraction_defect);
    add("medium_mass_weight", b.medium_weight);

    // The particles, per unit depth in 2D like the continua.
    const double depth = coupling ? coupling->slab_depth() : 1.;
    double       weight = 0., pressure = 0., gas_drag = 0., medium_drag = 0.;
    for (unsigned int i = 0; i < dem.n_local(); ++i)
      weight -= dem.particle_mass(dem.density_classes()[i]) * gravity;
    if (coupling)
      for (const auto &[id, f] : coupling->particle_forces())
        {
          pressure += f.presence * f.pressure[dim - 1];
          gas_drag += f.presence * f.gas_drag[dim - 1];
          medium_drag += f.presence * f.medium_drag[dim - 1];
        }
    double local[4] = {weight, pressure, gas_drag, medium_drag};
    Utilities::MPI::sum(ArrayView<const double>(local, 4),
                        comm,
                        ArrayView<double>(local, 4));
    double walls = 0.;
    for (unsigned int w = 0; w < dem::DEMSolver<dim>::n_walls; ++w)
      walls -= dem.wall_force(w)[dim - 1];
    add("particle_weight", local[0] / depth);
    add("particle_pressure", local[1] / depth);
    add("particle_gas_drag", local[2] / depth);
    add("particle_medium_drag", local[3] / depth);
    add("particle_wall_force", walls / depth);
    add("particle_pressure_defect", (local[1] - b.particle_pressure_share * depth) / depth);
    add("gas_particle_drag_defect", b.particle_drag[0] + local[2] / depth);
    add("medium_particle_drag_defect", b.particle_drag[1] + local[3] / depth);
    // The momentum the particles gave up and the continua have not yet
    // received is part of the bed's momentum: minus its change, like the
    // other momentum changes. It is the drag defect, exactly.
    add("gas_drag_in_transit_change", -(drag_in_transit[0] - drag_in_transit_before[0]) / dt);
    add("medium_drag_in_transit_change",
        -(drag_in_transit[1] - drag_in_transit_before[1]) / dt);
    drag_in_transit_before = drag_in_transit;
    duration += dt;
  }

  template <int dim>
  std::map<std::string, double>
  MomentumBudgetRecorder<dim>::take_row(const double               time,
                                        const dem::DEMSolver<dim> &dem,
                                        const double               depth,
                                        MPI_Comm                   comm)
  {
    const double P = vertical_particle_momentum(dem, depth, comm);
    std::map<std::string, double> row;
    row["time"]     = time;
    row["interval"] = duration;
    if (started && duration > 0.)
      {
        sums["particle_momentum_change"] = -(P - particle_momentum_at_start);
        const double weight = -(sums["gas_weight"] + sums["medium_mass_weight"] +
                                sums["particle_weight"]) /
                              duration;
        row["bed_weight"] = weight;
        for (const auto &name : columns())
          if (name != "time" && name != "interval" && name != "bed_weight" &&
              name.find("imbalance") == std::string::npos)
            row[name] = sums[name] / duration / weight;
        const auto total = [&](const std::vector<std::string> &terms) {
          double s = 0.;
          for (const auto &t : terms)
            s += row[t];
          return s;
        };
        row["gas_imbalance"]      = total(gas_terms);
        row["medium_imbalance"]   = total(medium_terms);
        row["particle_imbalance"] = total(particle_terms);
        row["bed_imbalance"]      = total(bed_terms);
      }
    else
      for (const auto &name : columns())
        if (name != "time" && name != "interval")
          row[name] = std::numeric_limits<double>::quiet_NaN();
    sums.clear();
    duration                   = 0.;
    particle_momentum_at_start = P;
    started                    = true;
    return row;
  }

  template class MomentumBudgetRecorder<2>;
  template class MomentumBudgetRecorder<3>;
} // namespace flotsam::diagnostics

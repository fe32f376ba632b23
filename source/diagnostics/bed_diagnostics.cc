#include <deal.II/base/mpi.h>

#include <flotsam/core/input_error.h>
#include <flotsam/diagnostics/bed_diagnostics.h>
#include <flotsam/io/csv_writer.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>

namespace flotsam::diagnostics
{
  using namespace dealii;

  void
  LayerParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("diagnostics");
    prm.declare_entry("layer thickness", "0.05", Patterns::Double(0.),
                      "Thickness of the horizontal layers of layers.csv, "
                      "counted from the floor [m].");
    prm.declare_entry("number of layers", "7", Patterns::Integer(1),
                      "Number of layers; particles above the top layer count "
                      "in it [-].");
    prm.declare_entry("averaging start", "15", Patterns::Double(0.),
                      "Start of the time window of the statistics of layers.csv and "
                      "separation.csv [s].");
    prm.declare_entry("averaging end", "25", Patterns::Double(0.),
                      "End of the time window of the statistics of layers.csv and "
                      "separation.csv [s].");
    prm.leave_subsection();
  }

  void
  LayerParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("diagnostics");
    layer_thickness = prm.get_double("layer thickness");
    n_layers        = prm.get_integer("number of layers");
    averaging_start = prm.get_double("averaging start");
    averaging_end   = prm.get_double("averaging end");
    prm.leave_subsection();
    if (layer_thickness <= 0.)
      throw InputError("diagnostics/layer thickness", "must be > 0");
    if (averaging_end < averaging_start)
      throw InputError("diagnostics/averaging end", "before 'averaging start'");
  }

  std::string
  class_suffix(const double density)
  {
    return std::to_string(static_cast<int>(std::lround(density)));
  }

  std::vector<std::string>
  timeseries_columns(const std::vector<double> &densities)
  {
    std::vector<std::string> c = {"time",
                                  "dt",
                                  "n_particles",
                                  "p_bottom_centre",
                                  "pressure_drop",
                                  "medium_mass",
                                  "mean_speed_medium",
                                  "bed_height",
                                  "eps_m_min",
                                  "eps_m_max"};
    for (const std::string prefix : {"mean_height_",
                                     "fz_gd_",
                                     "fz_cd_",
                                     "fz_p_",
                                     "fz_total_",
                                     "f_gd_mag_",
                                     "f_cd_mag_"})
      for (const double rho : densities)
        c.push_back(prefix + class_suffix(rho));
    c.push_back("kinetic_energy");
    c.push_back("n_removed");
    return c;
  }

  template <int dim>
  std::map<std::string, double>
  particle_timeseries_values(const dem::DEMSolver<dim> &dem)
  {
    std::map<std::string, double> row;
    row["n_particles"]    = dem.n_particles();
    row["kinetic_energy"] = dem.kinetic_energy();
    row["n_removed"]      = dem.n_removed_particles();
    const auto  heights   = dem.mean_height_per_class();
    const auto &densities = dem.parameters().densities;
    for (unsigned int c = 0; c < densities.size(); ++c)
      row["mean_height_" + class_suffix(densities[c])] = heights[c];
    return row;
  }

  template <int dim>
  std::map<std::string, double>
  particle_force_values(const dem::DEMSolver<dim>                  &dem,
                        const coupling::ParticleFluidCoupling<dim> &coupling,
                        const double                                gravity)
  {
    const auto        &densities = dem.parameters().densities;
    const unsigned int nc        = densities.size();
    // Per class: count, then the six sums, each particle weighted by its
    // share of the sub-cycle on this rank (a particle that changed rank is
    // reported by both).
    std::vector<double> sums(7 * nc, 0.);
    for (const auto &[id, f] : coupling.particle_forces())
      {
        double      *s = &sums[7 * f.density_class];
        const double w = f.presence;
        s[0] += w;
        s[1] += w * f.gas_drag[dim - 1];
        s[2] += w * f.medium_drag[dim - 1];
        s[3] += w * f.pressure[dim - 1];
        s[4] += w * (f.gas_drag[dim - 1] + f.medium_drag[dim - 1] + f.pressure[dim - 1]);
        s[5] += w * f.gas_drag.norm();
        s[6] += w * f.medium_drag.norm();
      }
    std::vector<double> global(sums.size());
    Utilities::MPI::sum(sums, dem.communicator(), global);
    std::map<std::string, double> row;
    const std::array<std::string, 6> prefix = {
      {"fz_gd_", "fz_cd_", "fz_p_", "fz_total_", "f_gd_mag_", "f_cd_mag_"}};
    for (unsigned int c = 0; c < nc; ++c)
      {
        const double n      = global[7 * c];
        const double weight = dem.particle_mass(c) * gravity;
        for (unsigned int k = 0; k < prefix.size(); ++k)
          row[prefix[k] + class_suffix(densities[c])] =
            n > 0. ? global[7 * c + 1 + k] / (n * weight) :
                     std::numeric_limits<double>::quiet_NaN();
      }
    return row;
  }

  template <int dim>
  LayerStatistics<dim>::LayerStatistics(const LayerParameters    &parameters,
                                        const dem::DEMParameters &dem)
    : prm(parameters)
    , densities(dem.densities)
    , share_sum(parameters.n_layers * dem.n_classes(), 0.)
  {}

  template <int dim>
  void
  LayerStatistics<dim>::sample(const double time, const dem::DEMSolver<dim> &dem)
  {
    if (time < prm.averaging_start || time > prm.averaging_end)
      return;
    const unsigned int  nc = densities.size();
    // All particles of a class have the same mass: count shares.
    std::vector<double> count(prm.n_layers * nc + nc, 0.);
    const auto &x   = dem.positions();
    const auto &cls = dem.density_classes();
    for (unsigned int i = 0; i < dem.n_local(); ++i)
      {
        const int layer = std::clamp<int>(
          static_cast<int>(std::floor(x[i][dim - 1] / prm.layer_thickness)),
          0, prm.n_layers - 1);
        count[layer * nc + cls[i]] += 1.;
        count[prm.n_layers * nc + cls[i]] += 1.;
      }
    std::vector<double> global(count.size());
    Utilities::MPI::sum(count, dem.communicator(), global);
    for (unsigned int l = 0; l < prm.n_layers; ++l)
      for (unsigned int c = 0; c < nc; ++c)
        if (global[prm.n_layers * nc + c] > 0)
          share_sum[l * nc + c] += global[l * nc + c] / global[prm.n_layers * nc + c];
    ++samples;
  }

  template <int dim>
  void
  LayerStatistics<dim>::write(const std::string &filename, MPI_Comm comm) const
  {
    if (Utilities::MPI::this_mpi_process(comm) != 0)
      return;
    std::vector<std::string> columns = {"layer", "y_low", "y_high"};
    for (const double rho : densities)
      columns.push_back("share_" + class_suffix(rho));
    columns.push_back("mean_density");
    io::CSVWriter      csv(filename, columns);
    const unsigned int nc = densities.size();
    for (unsigned int l = 0; l < prm.n_layers; ++l)
      {
        std::map<std::string, double> row = {{"layer", l},
                                             {"y_low", l * prm.layer_thickness},
                                             {"y_high", (l + 1) * prm.layer_thickness}};
        if (samples > 0)
          {
            // Particle mass over particle volume in the layer; classes have
            // equal numbers and sizes, so shares stand for volumes.
            double mass = 0., volume = 0.;
            for (unsigned int c = 0; c < nc; ++c)
              {
                const double share = share_sum[l * nc + c] / samples;
                row["share_" + class_suffix(densities[c])] = share;
                mass += share * densities[c];
                volume += share;
              }
            row["mean_density"] = volume > 0 ? mass / volume : std::nan("");
          }
        csv.write_row(row);
      }
  }

  template <int dim>
  SeparationStatistics<dim>::SeparationStatistics(const SeparationParameters &parameters,
                                                  const LayerParameters      &window,
                                                  const dem::DEMParameters   &dem,
                                                  const double domain_height)
    : prm(parameters)
    , densities(dem.densities)
    , window_start(window.averaging_start)
    , window_end(window.averaging_end)
    , top(domain_height)
    , distributions(dem.n_classes(), domain_height, parameters.bin_width,
                    parameters.n_blocks, window.averaging_start, window.averaging_end)
  {}

  template <int dim>
  std::string
  SeparationStatistics<dim>::settings_changed_since_checkpoint() const
  {
    const HeightDistributions configured(densities.size(), top, prm.bin_width, prm.n_blocks,
                                         window_start, window_end);
    std::ostringstream s;
    if (distributions.window_start() != window_start || distributions.window_end() != window_end)
      s << " window " << distributions.window_start() << "-" << distributions.window_end()
        << " s (now " << window_start << "-" << window_end << " s)";
    if (distributions.n_blocks() != prm.n_blocks)
      s << " " << distributions.n_blocks() << " blocks (now " << prm.n_blocks << ")";
    if (distributions.bin_width() != prm.bin_width ||
        distributions.n_bins() != configured.n_bins() ||
        distributions.n_classes() != configured.n_classes())
      s << " bins of " << distributions.bin_width() << " m (now " << prm.bin_width << " m)";
    return s.str();
  }

  template <int dim>
  void
  SeparationStatistics<dim>::sample(const double time, const dem::DEMSolver<dim> &dem)
  {
    if (!distributions.in_window(time))
      return;
    const unsigned int  nc = densities.size(), nb = distributions.n_bins();
    // counts [c * nb + b], then the height sums [c]
    std::vector<double> local(nc * nb + nc, 0.);
    const auto         &x   = dem.positions();
    const auto         &cls = dem.density_classes();
    for (unsigned int i = 0; i < dem.n_local(); ++i)
      {
        const double height = x[i][dim - 1];
        local[cls[i] * nb + distributions.bin(height)] += 1.;
        local[nc * nb + cls[i]] += height;
      }
    std::vector<double> global(local.size());
    Utilities::MPI::sum(local, dem.communicator(), global);
    distributions.add_sample(time,
                             std::vector<double>(global.begin(), global.begin() + nc * nb),
                             std::vector<double>(global.begin() + nc * nb, global.end()));
  }

  template <int dim>
  SeparationResult
  SeparationStatistics<dim>::result() const
  {
    return analyse_separation(distributions, densities, prm.cut, prm.model);
  }

  template std::map<std::string, double>
  particle_timeseries_values<2>(const dem::DEMSolver<2> &);
  template std::map<std::string, double>
  particle_timeseries_values<3>(const dem::DEMSolver<3> &);
  template std::map<std::string, double>
  particle_force_values<2>(const dem::DEMSolver<2> &,
                           const coupling::ParticleFluidCoupling<2> &,
                           double);
  template std::map<std::string, double>
  particle_force_values<3>(const dem::DEMSolver<3> &,
                           const coupling::ParticleFluidCoupling<3> &,
                           double);
  template class LayerStatistics<2>;
  template class LayerStatistics<3>;
  template class SeparationStatistics<2>;
  template class SeparationStatistics<3>;
} // namespace flotsam::diagnostics

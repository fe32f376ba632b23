#include <flotsam/core/input_error.h>
#include <flotsam/diagnostics/bed_diagnostics.h>
#include <flotsam/diagnostics/separation.h>
#include <flotsam/io/csv_writer.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <numeric>
#include <sstream>

namespace flotsam::diagnostics
{
  using namespace dealii;

  namespace
  {
    const double nan = std::numeric_limits<double>::quiet_NaN();

    // Medium density of the imperfection I = Ep / (rho50 - 1000): the
    // water of dense-medium practice (doc/theory/separation.md).
    constexpr double imperfection_reference_density = 1000.;

    double
    partition_model_slope(const PartitionModel model, const double z)
    {
      if (model == PartitionModel::logistic)
        {
          const double F = partition_model_value(model, z);
          return F * (1. - F);
        }
      return std::exp(-0.5 * z * z) / std::sqrt(2. * M_PI);
    }

    double
    sum_of_squares(const std::vector<double> &rho,
                   const std::vector<double> &P,
                   const PartitionModel       model,
                   const double               cut_density,
                   const double               scale)
    {
      double sum = 0.;
      for (unsigned int i = 0; i < rho.size(); ++i)
        {
          const double r =
            partition_model_value(model, (rho[i] - cut_density) / scale) - P[i];
          sum += r * r;
        }
      return sum;
    }

    // Jackknife standard error of the leave-one-block-out values.
    double
    jackknife_error(const std::vector<double> &values)
    {
      const unsigned int n = values.size();
      if (n < 2)
        return nan;
      const double mean = std::accumulate(values.begin(), values.end(), 0.) / n;
      if (!std::isfinite(mean))
        return nan;
      double sum = 0.;
      for (const double v : values)
        sum += (v - mean) * (v - mean);
      return std::sqrt((n - 1.) / n * sum);
    }
  } // namespace

  double
  partition_model_value(const PartitionModel model, const double z)
  {
    if (model == PartitionModel::logistic)
      return 1. / (1. + std::exp(-z));
    return 0.5 * std::erfc(-z / std::sqrt(2.));
  }

  double
  ecart_probable_per_scale(const PartitionModel model)
  {
    // Phi^-1(0.75), the probable error of the normal distribution.
    return model == PartitionModel::logistic ? std::log(3.) : 0.6744897501960817;
  }

  PartitionFit
  fit_partition_curve(const std::vector<double> &densities,
                      const std::vector<double> &sinks_fraction,
                      const PartitionModel       model)
  {
    std::vector<double> rho, P;
    for (unsigned int i = 0; i < densities.size(); ++i)
      if (std::isfinite(sinks_fraction[i]))
        {
          rho.push_back(densities[i]);
          P.push_back(sinks_fraction[i]);
        }
    PartitionFit fit{nan, nan, nan, nan, nan, FitStatus::no_data};
    if (rho.size() < 2)
      return fit;
    const double lo    = *std::min_element(rho.begin(), rho.end());
    const double hi    = *std::max_element(rho.begin(), rho.end());
    const double range = hi - lo;
    if (!(range > 0.))
      return fit;
    // s between a thousandth of the range (a step) and a hundred ranges
    // (flat); a grid over (rho50, ln s) first, so that Levenberg-Marquardt
    // starts in the basin of the global minimum.
    const double u_min = std::log(1e-3 * range), u_max = std::log(100. * range);
    double       best_r = 0., best_u = 0., best = std::numeric_limits<double>::max();
    for (unsigned int i = 0; i <= 120; ++i)
      for (unsigned int j = 0; j <= 60; ++j)
        {
          const double r = lo - range + 3. * range * i / 120.;
          const double u = u_min + (u_max - u_min) * j / 60.;
          const double S = sum_of_squares(rho, P, model, r, std::exp(u));
          if (S < best)
            {
              best   = S;
              best_r = r;
              best_u = u;
            }
        }
    double r = best_r, u = best_u, lambda = 1e-3;
    for (unsigned int it = 0; it < 200; ++it)
      {
        const double s = std::exp(u);
        // Gauss-Newton normal equations J^T J dp = -J^T res
        double a11 = 0., a12 = 0., a22 = 0., b1 = 0., b2 = 0.;
        for (unsigned int i = 0; i < rho.size(); ++i)
          {
            const double z   = (rho[i] - r) / s;
            const double res = partition_model_value(model, z) - P[i];
            const double f   = partition_model_slope(model, z);
            const double j1 = -f / s, j2 = -f * z;
            a11 += j1 * j1;
            a12 += j1 * j2;
            a22 += j2 * j2;
            b1 -= j1 * res;
            b2 -= j2 * res;
          }
        bool improved = false;
        while (lambda < 1e12)
          {
            const double m11 = a11 * (1. + lambda) + 1e-300, m22 = a22 * (1. + lambda) + 1e-300;
            const double det = m11 * m22 - a12 * a12;
            const double dr = (b1 * m22 - b2 * a12) / det;
            const double du = (m11 * b2 - a12 * b1) / det;
            const double r_new = r + dr;
            const double u_new = std::clamp(u + du, u_min, u_max);
            const double S_new = sum_of_squares(rho, P, model, r_new, std::exp(u_new));
            if (std::isfinite(S_new) && S_new < best)
              {
                const bool converged =
                  std::abs(dr) < 1e-10 * range && std::abs(u_new - u) < 1e-12;
                r = r_new, u = u_new, best = S_new;
                lambda = std::max(lambda / 10., 1e-12);
                improved = !converged;
                break;
              }
            lambda *= 10.;
          }
        if (!improved)
          break;
      }
    fit.cut_density    = r;
    fit.scale          = std::exp(u);
    fit.ecart_probable = ecart_probable_per_scale(model) * fit.scale;
    fit.imperfection   = fit.ecart_probable / (r - imperfection_reference_density);
    fit.rms_residual   = std::sqrt(best / rho.size());
    bool resolved      = false;
    for (const double rho_i : rho)
      {
        const double F = partition_model_value(model, (rho_i - r) / fit.scale);
        resolved       = resolved || std::min(F, 1. - F) >= 0.005;
      }
    if (!resolved)
      {
        fit.status         = FitStatus::sharper_than_classes;
        fit.ecart_probable = nan;
        fit.imperfection   = nan;
      }
    else if (partition_model_value(model, (hi - r) / fit.scale) -
               partition_model_value(model, (lo - r) / fit.scale) <
             0.05)
      fit.status = FitStatus::no_separation;
    else if (r < lo || r > hi)
      fit.status = FitStatus::cut_outside_classes;
    else
      fit.status = FitStatus::fitted;
    return fit;
  }

  CutRule
  parse_cut_rule(const std::string &text, const std::string &entry)
  {
    CutRule rule;
    if (text == "median")
      rule.kind = CutRule::median;
    else if (text == "maximum separation")
      rule.kind = CutRule::maximum_separation;
    else
      {
        std::size_t used = 0;
        try
          {
            rule.height = std::stod(text, &used);
          }
        catch (const std::exception &)
          {
            used = 0;
          }
        if (used == 0 || text.find_first_not_of(" \t", used) != std::string::npos)
          throw InputError(entry, "'" + text +
                                    "' is none of 'median', 'maximum separation' "
                                    "or a height in m");
        if (!(rule.height > 0.))
          throw InputError(entry, "a cut height must be > 0 m");
        rule.kind = CutRule::fixed;
      }
    return rule;
  }

  void
  SeparationParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("diagnostics");
    prm.declare_entry(
      "separation cut", "median", Patterns::Anything(),
      "Height of the cut between floats (above) and sinks (below) of "
      "separation.csv: 'median' (the height that splits the particles into "
      "equal halves), 'maximum separation' (where the heaviest class's "
      "fraction below the cut exceeds the lightest's the most), or a height "
      "[m]. Read from the time-averaged height distributions of the "
      "averaging window.");
    prm.declare_entry("partition curve", "logistic",
                      Patterns::Selection("logistic|normal"),
                      "The monotone curve fitted through the partition points "
                      "to give the cut density rho50 and the ecart probable Ep: "
                      "logistic 1/(1 + exp(-(rho - rho50)/s)) or normal "
                      "Phi((rho - rho50)/s) [-].");
    prm.declare_entry("separation blocks", "10", Patterns::Integer(2, 1000),
                      "Number of equal time blocks of the averaging window; "
                      "the standard errors of separation.csv are their "
                      "jackknife estimates [-].");
    prm.declare_entry("height bin", "0.001", Patterns::Double(0.),
                      "Bin width of the particle height distributions from "
                      "which the cut and the partition are read [m].");
    prm.leave_subsection();
  }

  void
  SeparationParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("diagnostics");
    cut      = parse_cut_rule(prm.get("separation cut"), "diagnostics/separation cut");
    model    = prm.get("partition curve") == "logistic" ? PartitionModel::logistic :
                                                          PartitionModel::normal;
    n_blocks = prm.get_integer("separation blocks");
    bin_width = prm.get_double("height bin");
    prm.leave_subsection();
    if (!(bin_width > 0.))
      throw InputError("diagnostics/height bin", "must be > 0");
  }

  HeightDistributions::HeightDistributions(const unsigned int n_classes,
                                           const double       top,
                                           const double       bin_width,
                                           const unsigned int n_blocks,
                                           const double       window_start,
                                           const double       window_end)
    : classes(n_classes)
    , n_height_bins(std::max(1, static_cast<int>(std::ceil(top / bin_width))))
    , width(bin_width)
    , blocks(n_blocks)
    , start(window_start)
    , end(window_end)
    , block_counts(n_blocks, std::vector<double>(n_classes * n_height_bins, 0.))
    , block_height_sums(n_blocks, std::vector<double>(n_classes, 0.))
    , block_samples(n_blocks, 0)
  {}

  bool
  HeightDistributions::in_window(const double time) const
  {
    return blocks > 0 && time >= start && time <= end;
  }

  unsigned int
  HeightDistributions::bin(const double height) const
  {
    return std::clamp<int>(static_cast<int>(std::floor(height / width)), 0,
                           n_height_bins - 1);
  }

  void
  HeightDistributions::add_sample(const double               time,
                                  const std::vector<double> &counts,
                                  const std::vector<double> &height_sums)
  {
    if (!in_window(time))
      return;
    const unsigned int k =
      end > start ? std::min<unsigned int>(blocks - 1,
                                           static_cast<unsigned int>(
                                             (time - start) / (end - start) * blocks)) :
                    0;
    for (unsigned int i = 0; i < counts.size(); ++i)
      block_counts[k][i] += counts[i];
    for (unsigned int c = 0; c < classes; ++c)
      block_height_sums[k][c] += height_sums[c];
    ++block_samples[k];
  }

  unsigned int
  HeightDistributions::n_samples() const
  {
    return std::accumulate(block_samples.begin(), block_samples.end(), 0u);
  }

  namespace
  {
    // The fraction of a distribution (counts in bins of 'width' from 0)
    // below 'height', linear inside a bin.
    double
    fraction_below(const double *counts, const unsigned int n_bins, const double width,
                   const double height)
    {
      double total = 0., below = 0.;
      for (unsigned int b = 0; b < n_bins; ++b)
        {
          total += counts[b];
          below += counts[b] * std::clamp(height / width - b, 0., 1.);
        }
      return total > 0. ? below / total : nan;
    }

    double
    cut_height(const CutRule              &cut,
               const std::vector<double>  &counts,
               const std::vector<double>  &densities,
               const unsigned int          n_bins,
               const double                width)
    {
      const unsigned int nc = densities.size();
      if (cut.kind == CutRule::fixed)
        return cut.height;
      if (cut.kind == CutRule::median)
        {
          std::vector<double> pooled(n_bins, 0.);
          for (unsigned int c = 0; c < nc; ++c)
            for (unsigned int b = 0; b < n_bins; ++b)
              pooled[b] += counts[c * n_bins + b];
          const double half = 0.5 * std::accumulate(pooled.begin(), pooled.end(), 0.);
          if (!(half > 0.))
            return nan;
          double below = 0.;
          for (unsigned int b = 0; b < n_bins; ++b)
            {
              if (below + pooled[b] >= half && pooled[b] > 0.)
                return width * (b + (half - below) / pooled[b]);
              below += pooled[b];
            }
          return width * n_bins;
        }
      const unsigned int heavy =
        std::max_element(densities.begin(), densities.end()) - densities.begin();
      const unsigned int light =
        std::min_element(densities.begin(), densities.end()) - densities.begin();
      // On bin edges; the middle of the first run of edges at the maximum,
      // so that a gap between the classes is cut in its middle.
      std::vector<double> gap(n_bins + 1);
      for (unsigned int e = 0; e <= n_bins; ++e)
        gap[e] = fraction_below(&counts[heavy * n_bins], n_bins, width, e * width) -
                 fraction_below(&counts[light * n_bins], n_bins, width, e * width);
      if (!std::isfinite(gap[0]))
        return nan;
      const double largest = *std::max_element(gap.begin(), gap.end());
      unsigned int first   = 0;
      while (gap[first] < largest - 1e-12)
        ++first;
      unsigned int last = first;
      while (last + 1 <= n_bins && gap[last + 1] >= largest - 1e-12)
        ++last;
      return 0.5 * (first + last) * width;
    }
  } // namespace

  SeparationResult
  analyse_separation(const HeightDistributions &distributions,
                     const std::vector<double>  &densities,
                     const CutRule              &cut,
                     const PartitionModel        model,
                     const std::vector<bool>    &use)
  {
    const unsigned int nc = densities.size(), nb = distributions.n_bins();
    SeparationResult   result;
    result.window_start = distributions.window_start();
    result.window_end   = distributions.window_end();
    std::vector<double> counts(nc * nb, 0.), height_sums(nc, 0.);
    result.n_samples = 0;
    result.n_blocks  = 0;
    std::vector<unsigned int> filled;
    for (unsigned int k = 0; k < distributions.n_blocks(); ++k)
      if ((use.empty() || use[k]) && distributions.samples(k) > 0)
        {
          filled.push_back(k);
          ++result.n_blocks;
          result.n_samples += distributions.samples(k);
          for (unsigned int i = 0; i < counts.size(); ++i)
            counts[i] += distributions.counts(k)[i];
          for (unsigned int c = 0; c < nc; ++c)
            height_sums[c] += distributions.height_sums(k)[c];
        }
    result.cut_height = cut_height(cut, counts, densities, nb, distributions.bin_width());
    for (unsigned int c = 0; c < nc; ++c)
      {
        const double n = std::accumulate(&counts[c * nb], &counts[c * nb] + nb, 0.);
        result.sinks_fraction.push_back(
          std::isfinite(result.cut_height) ?
            fraction_below(&counts[c * nb], nb, distributions.bin_width(), result.cut_height) :
            nan);
        result.mean_height.push_back(n > 0. ? height_sums[c] / n : nan);
      }
    result.model = model;
    result.fit   = fit_partition_curve(densities, result.sinks_fraction, model);
    for (const double rho : densities)
      result.fitted_sinks_fraction.push_back(
        std::isfinite(result.fit.cut_density) ?
          partition_model_value(model, (rho - result.fit.cut_density) / result.fit.scale) :
          nan);

    result.cut_height_se = result.cut_density_se = result.ecart_probable_se =
      result.imperfection_se = nan;
    result.sinks_fraction_se.assign(nc, nan);
    result.mean_height_se.assign(nc, nan);
    if (!use.empty() || filled.size() < 2)
      return result;
    std::vector<double>              cut_h, rho50, ep, imperfection;
    std::vector<std::vector<double>> sinks(nc), heights(nc);
    // A fit's error only from fits of the same kind: a leave-one-out that
    // lost a class (all its samples in the block left out) or whose status
    // differs would give a finite but meaningless spread. rho50 has none
    // when the curve is a step between classes or flat.
    bool fits_comparable = result.fit.status == FitStatus::fitted ||
                           result.fit.status == FitStatus::cut_outside_classes;
    for (const unsigned int left_out : filled)
      {
        std::vector<bool> others(distributions.n_blocks(), true);
        others[left_out] = false;
        const auto r     = analyse_separation(distributions, densities, cut, model, others);
        fits_comparable  = fits_comparable && r.fit.status == result.fit.status;
        for (unsigned int c = 0; c < nc; ++c)
          fits_comparable = fits_comparable && std::isfinite(r.sinks_fraction[c]) ==
                                                 std::isfinite(result.sinks_fraction[c]);
        cut_h.push_back(r.cut_height);
        rho50.push_back(r.fit.cut_density);
        ep.push_back(r.fit.ecart_probable);
        imperfection.push_back(r.fit.imperfection);
        for (unsigned int c = 0; c < nc; ++c)
          {
            sinks[c].push_back(r.sinks_fraction[c]);
            heights[c].push_back(r.mean_height[c]);
          }
      }
    result.cut_height_se     = jackknife_error(cut_h);
    if (fits_comparable)
      {
        result.cut_density_se    = jackknife_error(rho50);
        result.ecart_probable_se = jackknife_error(ep);
        result.imperfection_se   = jackknife_error(imperfection);
      }
    for (unsigned int c = 0; c < nc; ++c)
      {
        result.sinks_fraction_se[c] = jackknife_error(sinks[c]);
        result.mean_height_se[c]    = jackknife_error(heights[c]);
      }
    return result;
  }

  void
  write_separation_csv(const std::string         &filename,
                       const SeparationResult    &result,
                       const std::vector<double> &densities)
  {
    std::vector<std::string> columns = {"window_start",
                                        "window_end",
                                        "samples",
                                        "blocks",
                                        "cut_height",
                                        "cut_height_se",
                                        "cut_density",
                                        "cut_density_se",
                                        "ecart_probable",
                                        "ecart_probable_se",
                                        "imperfection",
                                        "imperfection_se",
                                        "fit_scale",
                                        "fit_curve",
                                        "fit_rms_residual",
                                        "fit_status"};
    for (const std::string prefix :
         {"sinks_", "sinks_se_", "fitted_sinks_", "mean_height_", "mean_height_se_"})
      for (const double rho : densities)
        columns.push_back(prefix + class_suffix(rho));
    std::map<std::string, double> row = {
      {"window_start", result.window_start},
      {"window_end", result.window_end},
      {"samples", result.n_samples},
      {"blocks", result.n_blocks},
      {"cut_height", result.cut_height},
      {"cut_height_se", result.cut_height_se},
      {"cut_density", result.fit.cut_density},
      {"cut_density_se", result.cut_density_se},
      {"ecart_probable", result.fit.ecart_probable},
      {"ecart_probable_se", result.ecart_probable_se},
      {"imperfection", result.fit.imperfection},
      {"imperfection_se", result.imperfection_se},
      {"fit_scale", result.fit.scale},
      {"fit_curve", static_cast<double>(result.model)},
      {"fit_rms_residual", result.fit.rms_residual},
      {"fit_status", static_cast<double>(result.fit.status)}};
    for (unsigned int c = 0; c < densities.size(); ++c)
      {
        const std::string k = class_suffix(densities[c]);
        row["sinks_" + k]          = result.sinks_fraction[c];
        row["sinks_se_" + k]       = result.sinks_fraction_se[c];
        row["fitted_sinks_" + k]   = result.fitted_sinks_fraction[c];
        row["mean_height_" + k]    = result.mean_height[c];
        row["mean_height_se_" + k] = result.mean_height_se[c];
      }
    io::CSVWriter csv(filename, columns);
    csv.write_row(row);
  }

  std::string
  separation_report(const SeparationResult &result, const std::vector<double> &densities)
  {
    std::ostringstream out;
    out << "flotsam: separation over " << result.window_start << "-" << result.window_end
        << " s (" << result.n_samples << " samples in " << result.n_blocks
        << " blocks; +- one jackknife standard error):";
    if (result.n_samples == 0)
      {
        out << " no samples (the run did not reach the averaging window)";
        return out.str();
      }
    const auto pm = [&](const double v, const double se, const int digits) {
      std::ostringstream s;
      s << std::fixed << std::setprecision(digits) << v;
      if (std::isfinite(se))
        s << " +- " << se;
      return s.str();
    };
    out << "\nflotsam:   cut at " << pm(result.cut_height, result.cut_height_se, 4)
        << " m; fraction of each class below it (sinks):";
    for (unsigned int c = 0; c < densities.size(); ++c)
      out << ' ' << class_suffix(densities[c]) << ": "
          << pm(result.sinks_fraction[c], result.sinks_fraction_se[c], 3);
    out << "\nflotsam:   ";
    switch (result.fit.status)
      {
        case FitStatus::no_data:
          out << "no partition curve (fewer than two classes with particles)";
          break;
        case FitStatus::no_separation:
          out << "no separation: the fitted partition rises by less than 0.05 across "
                 "the classes (Ep "
              << pm(result.fit.ecart_probable, result.ecart_probable_se, 0) << " kg/m^3)";
          break;
        case FitStatus::sharper_than_classes:
          out << "the partition is sharper than the density classes resolve: rho50 "
              << pm(result.fit.cut_density, result.cut_density_se, 0)
              << " kg/m^3, Ep not resolved";
          break;
        default:
          out << "rho50 " << pm(result.fit.cut_density, result.cut_density_se, 0)
              << " kg/m^3, Ep " << pm(result.fit.ecart_probable, result.ecart_probable_se, 0)
              << " kg/m^3, I " << pm(result.fit.imperfection, result.imperfection_se, 3)
              << (result.fit.status == FitStatus::cut_outside_classes ?
                    " (rho50 outside the classes: extrapolated)" :
                    "");
      }
    return out.str();
  }
} // namespace flotsam::diagnostics

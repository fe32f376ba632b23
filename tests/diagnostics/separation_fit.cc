// The separation figures (doc/theory/separation.md) on synthetic data with
// a known answer:
// - partition points on a logistic / normal curve of known rho50 and Ep:
//   the fit returns them;
// - a bed of 5 x 200 particles in 10 time blocks whose fraction below a cut
//   follows a known curve, each block off by a known number of particles:
//   the partition points, their jackknife errors (for a mean over blocks,
//   exactly sd / sqrt(B)) and the fitted rho50 and Ep;
// - two classes in separate height bands: the median and the
//   maximum-separation cuts fall on the gap, the curve is sharper than the
//   classes resolve;
// - a mixed bed (every class half below the cut): no separation.

#include <flotsam/diagnostics/separation.h>

#include "../closures/closure_check.h"

#include <cmath>
#include <iostream>
#include <vector>

namespace dg = flotsam::diagnostics;
using closure_check::check;
using closure_check::check_true;
using closure_check::check_zero;

namespace
{
  const std::vector<double> densities = {1400., 1700., 2000., 2300., 2700.};

  // Heights of a sample at bin centres: n_below of n particles evenly in
  // [0.05, 0.15) m, the others in [0.20, 0.30) m.
  void
  place(const dg::HeightDistributions &d,
        const unsigned int             c,
        const unsigned int             n_below,
        const unsigned int             n,
        std::vector<double>           &counts,
        std::vector<double>           &sums)
  {
    for (unsigned int i = 0; i < n; ++i)
      {
        const bool   below = i < n_below;
        const double h     = below ? 0.05 + 0.1 * (i + 0.5) / n_below :
                                     0.20 + 0.1 * (i - n_below + 0.5) / (n - n_below);
        counts[c * d.n_bins() + d.bin(h)] += 1.;
        sums[c] += h;
      }
  }
} // namespace

int
main()
{
  std::cout << "--- exact partition points" << std::endl;
  for (const auto model : {dg::PartitionModel::logistic, dg::PartitionModel::normal})
    {
      const double rho50 = 1850., ep = 150.;
      const double s     = ep / dg::ecart_probable_per_scale(model);
      std::vector<double> P;
      for (const double rho : densities)
        P.push_back(dg::partition_model_value(model, (rho - rho50) / s));
      const auto        fit  = dg::fit_partition_curve(densities, P, model);
      const std::string name = model == dg::PartitionModel::logistic ? "logistic" : "normal";
      check(name + " rho50", fit.cut_density, rho50, 1e-8);
      check(name + " Ep", fit.ecart_probable, ep, 1e-6);
      check(name + " I = Ep / (rho50 - 1000)", fit.imperfection, ep / (rho50 - 1000.), 1e-6);
      check_true(name + " status fitted", fit.status == dg::FitStatus::fitted);
    }
  // Ep by definition: (rho75 - rho25) / 2 of the curve
  for (const auto model : {dg::PartitionModel::logistic, dg::PartitionModel::normal})
    {
      const double k = dg::ecart_probable_per_scale(model);
      check("F(Ep/s) = 0.75", dg::partition_model_value(model, k), 0.75, 1e-12);
    }

  std::cout << "--- 5 classes x 200 particles, 10 blocks, cut at 0.175 m" << std::endl;
  {
    const unsigned int n = 200, B = 10;
    // Ep wide enough that every class keeps more than the largest offset
    // of particles on either side of the cut.
    const double       rho50 = 1950., ep = 250.;
    const auto         model = dg::PartitionModel::logistic;
    const double       s     = ep / std::log(3.);
    dg::HeightDistributions d(densities.size(), 0.8, 1e-3, B, 15., 25.);
    // Block k holds one sample with round(P n) + offset[k] particles below.
    const int           offset[B] = {2, -1, 0, 3, -2, 1, -3, 0, 2, -2};
    std::vector<double> block_fraction[5];
    for (unsigned int k = 0; k < B; ++k)
      {
        std::vector<double> counts(densities.size() * d.n_bins(), 0.), sums(densities.size());
        for (unsigned int c = 0; c < densities.size(); ++c)
          {
            const int below =
              std::lround(n * dg::partition_model_value(model, (densities[c] - rho50) / s)) +
              offset[k];
            place(d, c, below, n, counts, sums);
            block_fraction[c].push_back(double(below) / n);
          }
        d.add_sample(15.5 + k, counts, sums);
      }
    check_true("10 samples in the window", d.n_samples() == B);
    dg::CutRule cut;
    cut.kind   = dg::CutRule::fixed;
    cut.height = 0.175;
    const auto r = dg::analyse_separation(d, densities, cut, model);
    for (unsigned int c = 0; c < densities.size(); ++c)
      {
        double mean = 0., ss = 0.;
        for (const double f : block_fraction[c])
          mean += f / B;
        for (const double f : block_fraction[c])
          ss += (f - mean) * (f - mean);
        const std::string k = std::to_string(int(densities[c]));
        check("sinks fraction " + k, r.sinks_fraction[c], mean, 1e-12);
        // the jackknife of a mean is its standard error sd / sqrt(B)
        check("jackknife error of sinks fraction " + k, r.sinks_fraction_se[c],
              std::sqrt(ss / (B - 1.) / B), 1e-10);
      }
    // The fractions are whole particles of 200: each point off the curve by
    // at most 0.0025 (the block offsets average to 0), which moves rho50
    // by at most 0.0025 / F'(0) = 0.01 s = 2.3 kg/m^3 and Ep by a few %.
    check("rho50 of 200-particle classes", r.fit.cut_density, rho50, 2.3 / rho50);
    check("Ep of 200-particle classes", r.fit.ecart_probable, ep, 0.03);
    check_true("standard errors of rho50 and Ep finite and > 0",
               r.cut_density_se > 0. && r.ecart_probable_se > 0. &&
                 std::isfinite(r.cut_density_se) && std::isfinite(r.ecart_probable_se));
    // mean heights: per block the mean of the placed heights
    check("mean height of the 2700 class", r.mean_height[4],
          [&] {
            double sum = 0.;
            for (unsigned int k = 0; k < B; ++k)
              {
                const unsigned int below =
                  std::lround(n * dg::partition_model_value(model, (2700. - rho50) / s)) +
                  offset[k];
                sum += (below * 0.10 + (n - below) * 0.25) / n / B;
              }
            return sum;
          }(),
          1e-12);
  }

  std::cout << "--- two classes in separate bands" << std::endl;
  {
    const std::vector<double> two = {1400., 2700.};
    dg::HeightDistributions   d(2, 0.8, 1e-3, 4, 0., 1.);
    std::vector<double>       counts(2 * d.n_bins(), 0.), sums(2, 0.);
    for (unsigned int i = 0; i < 100; ++i)
      {
        counts[0 * d.n_bins() + d.bin(0.2005 + 0.001 * i)] += 1.; // light above
        counts[1 * d.n_bins() + d.bin(0.1005 + 0.001 * i)] += 1.; // heavy below
      }
    for (const double t : {0.1, 0.35, 0.6, 0.85})
      d.add_sample(t, counts, sums);
    for (const auto kind : {dg::CutRule::median, dg::CutRule::maximum_separation})
      {
        dg::CutRule cut;
        cut.kind          = kind;
        const auto        r    = dg::analyse_separation(d, two, cut, dg::PartitionModel::logistic);
        const std::string name = kind == dg::CutRule::median ? "median" : "maximum separation";
        check(name + " cut on the gap", r.cut_height, 0.2, 1e-12);
        check_zero("light class below the " + name + " cut", r.sinks_fraction[0], 1e-12);
        check("heavy class below the " + name + " cut", r.sinks_fraction[1], 1., 1e-12);
        check_true("status: sharper than the classes resolve",
                   r.fit.status == dg::FitStatus::sharper_than_classes &&
                     std::isnan(r.fit.ecart_probable));
        check_true("rho50 between the classes",
                   r.fit.cut_density > 1400. && r.fit.cut_density < 2700.);
      }
  }

  std::cout << "--- a mixed bed" << std::endl;
  {
    const std::vector<double> P = {0.5, 0.49, 0.51, 0.5, 0.5};
    const auto fit = dg::fit_partition_curve(densities, P, dg::PartitionModel::logistic);
    check_true("status: no separation", fit.status == dg::FitStatus::no_separation);
    check_true("Ep larger than the density range", fit.ecart_probable > 1300.);
  }

  std::cout << "--- cut rules from text" << std::endl;
  check_true("'median'", dg::parse_cut_rule("median", "x").kind == dg::CutRule::median);
  check("'0.25'", dg::parse_cut_rule("0.25", "x").height, 0.25, 0.);
  bool refused = false;
  try
    {
      dg::parse_cut_rule("0.25 m", "x");
    }
  catch (const std::exception &)
    {
      refused = true;
    }
  check_true("'0.25 m' refused", refused);

  std::cout << (closure_check::n_failed == 0 ? "ALL PASS" : "SOME FAILED") << std::endl;
  return closure_check::n_failed == 0 ? 0 : 1;
}

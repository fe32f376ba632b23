#ifndef flotsam_diagnostics_separation_h
#define flotsam_diagnostics_separation_h

#include <deal.II/base/parameter_handler.h>

#include <string>
#include <vector>

// How well the bed separates by density, as a coal-preparation engineer
// judges a separator (doc/theory/separation.md): the partition (Tromp)
// curve at a cut height, the cut density rho50, the ecart probable Ep and
// the imperfection I, with block-jackknife standard errors.
namespace flotsam::diagnostics
{
  // The smooth monotone curve fitted through the partition points,
  // P(rho) = F((rho - rho50) / s).
  enum class PartitionModel : unsigned int
  {
    logistic = 0, // F(z) = 1 / (1 + exp(-z))
    normal   = 1  // F(z) = Phi(z), the error-function curve
  };

  double
  partition_model_value(PartitionModel model, double z);

  // Ep / s: (z75 - z25) / 2, ln 3 for the logistic, Phi^-1(0.75) for the
  // normal curve.
  double
  ecart_probable_per_scale(PartitionModel model);

  enum class FitStatus : unsigned int
  {
    fitted                 = 0,
    // The fitted curve is within 0.005 of 0 or 1 at every class: the band
    // of 25-75 % lies between two classes, Ep is not resolved by them.
    sharper_than_classes   = 1,
    // rho50 lies outside the range of the classes' densities: extrapolated.
    cut_outside_classes    = 2,
    // Fewer than two classes with particles, or no samples.
    no_data                = 3,
    // The fitted curve rises by less than 0.05 from the lightest class to
    // the heaviest: a mixed bed, whose rho50 means nothing.
    no_separation          = 4
  };

  struct PartitionFit
  {
    double    cut_density;    // rho50 [kg/m^3]
    double    scale;          // s [kg/m^3]
    double    ecart_probable; // Ep [kg/m^3]
    double    imperfection;   // I = Ep / (rho50 - 1000 kg/m^3) [-]
    double    rms_residual;   // of the fractions [-]
    FitStatus status;
  };

  // Least-squares fit of P(rho) to the fractions of each class reporting to
  // the sinks; pure. NaN fractions (empty classes) are left out.
  PartitionFit
  fit_partition_curve(const std::vector<double> &densities,
                      const std::vector<double> &sinks_fraction,
                      PartitionModel             model);

  // Where the cut between floats and sinks lies.
  struct CutRule
  {
    enum Kind
    {
      median,             // splits the particles into equal halves
      maximum_separation, // maximises F_heaviest(h) - F_lightest(h)
      fixed               // at 'height'
    } kind   = median;
    double height = 0.; // [m], for 'fixed'
  };

  struct SeparationParameters
  {
    CutRule        cut;
    PartitionModel model;
    unsigned int   n_blocks;
    double         bin_width;

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(dealii::ParameterHandler &prm);
  };

  // The cut rule of an entry's text: 'median', 'maximum separation' or a
  // height in m; throws InputError naming 'entry'.
  CutRule
  parse_cut_rule(const std::string &text, const std::string &entry);

  // Particle heights of the samples in a time window, per density class,
  // in equal time blocks (for the jackknife), as counts in height bins.
  class HeightDistributions
  {
  public:
    HeightDistributions() = default;
    HeightDistributions(unsigned int n_classes,
                        double       top,
                        double       bin_width,
                        unsigned int n_blocks,
                        double       window_start,
                        double       window_end);

    bool
    in_window(double time) const;

    unsigned int
    bin(double height) const;

    unsigned int
    n_bins() const
    {
      return n_height_bins;
    }

    unsigned int
    n_classes() const
    {
      return classes;
    }

    // One sample: counts[c * n_bins() + b] particles of class c in bin b,
    // height_sums[c] the sum of their heights; ignored outside the window.
    void
    add_sample(double                     time,
               const std::vector<double> &counts,
               const std::vector<double> &height_sums);

    unsigned int
    n_samples() const;

    template <class Archive>
    void
    serialize(Archive &ar, const unsigned int)
    {
      ar &classes &n_height_bins &width &blocks &start &end &block_counts
        &block_height_sums &block_samples;
    }

    unsigned int
    n_blocks() const
    {
      return blocks;
    }

    double
    bin_width() const
    {
      return width;
    }

    double
    window_start() const
    {
      return start;
    }

    double
    window_end() const
    {
      return end;
    }

    // Of block k: counts [c * n_bins + b], height sums [c], samples.
    const std::vector<double> &
    counts(unsigned int k) const
    {
      return block_counts[k];
    }

    const std::vector<double> &
    height_sums(unsigned int k) const
    {
      return block_height_sums[k];
    }

    unsigned int
    samples(unsigned int k) const
    {
      return block_samples[k];
    }

  private:

    unsigned int classes       = 0;
    unsigned int n_height_bins = 0;
    double       width         = 0.;
    unsigned int blocks        = 0;
    double       start         = 0.;
    double       end           = 0.;
    // [block][c * n_bins + b]
    std::vector<std::vector<double>> block_counts;
    // [block][c]
    std::vector<std::vector<double>> block_height_sums;
    std::vector<unsigned int>        block_samples;
  };

  // Everything separation.csv holds; standard errors from the block
  // jackknife (NaN with fewer than two blocks holding samples).
  struct SeparationResult
  {
    double              window_start, window_end;
    unsigned int        n_samples, n_blocks;
    double              cut_height, cut_height_se;
    std::vector<double> sinks_fraction, sinks_fraction_se;
    std::vector<double> mean_height, mean_height_se;
    std::vector<double> fitted_sinks_fraction;
    PartitionModel      model;
    PartitionFit        fit;
    double              cut_density_se, ecart_probable_se, imperfection_se;
  };

  // The figures of the blocks marked in 'use' (all when empty), with the
  // jackknife errors when all are used.
  SeparationResult
  analyse_separation(const HeightDistributions &distributions,
                     const std::vector<double>  &densities,
                     const CutRule              &cut,
                     PartitionModel              model,
                     const std::vector<bool>    &use = {});

  // The columns of separation.csv, one row: the window, the cut, the fit
  // with its standard errors and per class the partition point, the fitted
  // curve and the mean height.
  void
  write_separation_csv(const std::string         &filename,
                       const SeparationResult    &result,
                       const std::vector<double> &densities);

  // One line per figure, for the end of a run's screen output.
  std::string
  separation_report(const SeparationResult    &result,
                    const std::vector<double> &densities);
} // namespace flotsam::diagnostics

#endif

#ifndef flotsam_diagnostics_bed_diagnostics_h
#define flotsam_diagnostics_bed_diagnostics_h

#include <deal.II/base/parameter_handler.h>

#include <flotsam/coupling/particle_fluid_coupling.h>
#include <flotsam/dem/dem_solver.h>
#include <flotsam/diagnostics/layer_parameters.h>
#include <flotsam/diagnostics/separation.h>

#include <map>
#include <string>
#include <vector>

namespace flotsam::diagnostics
{
  // The columns of timeseries.csv (doc/cases.md contract, in that order, then
  // flotsam's own) for the given density classes.
  std::vector<std::string>
  timeseries_columns(const std::vector<double> &densities);

  // Column suffix of a density class: the density as an integer.
  std::string
  class_suffix(double density);

  // The timeseries values the DEM provides now; collective.
  template <int dim>
  std::map<std::string, double>
  particle_timeseries_values(const dem::DEMSolver<dim> &dem);

  // The fluid-force columns per density class (doc/cases.md): the mean
  // vertical gas drag, medium drag and pressure force of the last DEM
  // sub-cycle and their sum, and the mean magnitudes of the two drags, each
  // divided by the particle weight m g; collective.
  template <int dim>
  std::map<std::string, double>
  particle_force_values(const dem::DEMSolver<dim>                     &dem,
                        const coupling::ParticleFluidCoupling<dim> &coupling,
                        double                                        gravity);

  // Where each density class sits: the share of its mass in each horizontal
  // layer (bottom to top; particles above the top layer count in it),
  // averaged over the samples taken inside the averaging window, as in the
  // sliced-bed experiment.
  template <int dim>
  class LayerStatistics
  {
  public:
    LayerStatistics(const LayerParameters &parameters, const dem::DEMParameters &dem);

    void
    sample(double time, const dem::DEMSolver<dim> &dem);
    unsigned int
    n_samples() const
    {
      return samples;
    }
    // Collective; rank 0 writes.
    void
    write(const std::string &filename, MPI_Comm comm) const;

    template <class Archive>
    void
    serialize(Archive &ar, const unsigned int)
    {
      ar &share_sum &samples;
    }

  private:
    LayerParameters     prm;
    std::vector<double> densities;
    // mass share sums [layer * n_classes + class]
    std::vector<double> share_sum;
    unsigned int        samples = 0;
  };

  // The particle height distributions of the averaging window, sampled with
  // the diagnostics rows, and the separation figures read from them
  // (separation.h).
  template <int dim>
  class SeparationStatistics
  {
  public:
    SeparationStatistics(const SeparationParameters &parameters,
                         const LayerParameters      &window,
                         const dem::DEMParameters   &dem,
                         double                      domain_height);

    // Collective.
    void
    sample(double time, const dem::DEMSolver<dim> &dem);

    SeparationResult
    result() const;

    // After a resume: how the statistics carried by the checkpoint (window,
    // blocks, bins) differ from this run's parameters; empty if they agree.
    // They are kept: the samples already taken cannot be rebinned.
    std::string
    settings_changed_since_checkpoint() const;

    template <class Archive>
    void
    serialize(Archive &ar, const unsigned int)
    {
      ar &distributions;
    }

  private:
    SeparationParameters prm;
    std::vector<double>  densities;
    double               window_start, window_end, top;
    HeightDistributions  distributions;
  };
} // namespace flotsam::diagnostics

#endif

#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <flotsam/simulation/simulation.h>

#include "run_helpers.h"

#include <algorithm>
#include <iomanip>
#include <numeric>
#include <sstream>

// What a run tells the user while it runs and at its end.
namespace flotsam
{
  using namespace dealii;
  using namespace simulation_internal;

  template <int dim>
  void
  Simulation<dim>::report_progress(const bool force)
  {
    const double now = wall_seconds();
    if (!force && (prm.control.progress_interval_wall <= 0. ||
                   now - wall_last_progress < prm.control.progress_interval_wall))
      return;
    wall_last_progress = now;
    const double elapsed = now - wall_start;
    const double left = time > time_at_start ? elapsed * (prm.control.end_time - time) /
                                                  (time - time_at_start) :
                                                0.;
    const auto duration = [](const double seconds) {
      const long long   s = std::llround(seconds);
      std::ostringstream d;
      if (s >= 3600)
        d << s / 3600 << " h " << (s % 3600) / 60 << " min";
      else if (s >= 60)
        d << s / 60 << " min " << s % 60 << " s";
      else
        d << s << " s";
      return d.str();
    };
    std::ostringstream line;
    line << "t = " << std::setprecision(4) << std::fixed << time << " of "
         << std::defaultfloat << prm.control.end_time << " s ("
         << std::llround(100. * time / prm.control.end_time) << " %)"
         << "  step " << step_number << "  dt = " << std::scientific
         << std::setprecision(2) << last_dt << " s";
    if (continuum)
      line << " (" << last_nonlinear_iterations << " outer, "
           << last_linear_iterations << " linear its, " << n_rejected_steps
           << " rejected)";
    line << "  DEM steps " << dem->n_steps() << " of " << dem->time_step()
         << " s  wall " << duration(elapsed) << ", left ~" << duration(left) << "  ("
         << Utilities::MPI::n_mpi_processes(comm) << " MPI rank(s))";
    pcout << line.str() << std::endl;
  }

  template <int dim>
  void
  Simulation<dim>::print_summary()
  {
    const auto now = dem->mean_height_per_class();
    std::ostringstream line;
    line << "flotsam: t = " << time << " s, " << dem->n_particles()
         << " particles in the bed (" << dem->n_removed_particles()
         << " removed); mean height per class [m]:";
    for (unsigned int c = 0; c < now.size(); ++c)
      line << ' ' << diagnostics::class_suffix(prm.particles.densities[c])
           << ": " << std::setprecision(4) << now[c];
    const auto window = coupling ? separation->result() : diagnostics::SeparationResult();
    if (coupling)
      line << '\n' << diagnostics::separation_report(window, prm.particles.densities);
    if (coupling && now.size() > 1 && window.n_samples == 0)
      line << "\nflotsam: no verdict on the density order: the run did not reach the "
              "averaging window";
    else if (coupling && now.size() > 1)
      {
        // On the window's mean heights: instantaneous ones fluctuate by
        // more than the classes are apart. Classes are listed by density;
        // segregated means each class sits above the next heavier one.
        const auto &heights = window.mean_height;
        std::vector<unsigned int> order(heights.size());
        std::iota(order.begin(), order.end(), 0u);
        std::sort(order.begin(), order.end(), [&](unsigned int a, unsigned int b) {
          return prm.particles.densities[a] < prm.particles.densities[b];
        });
        unsigned int inversions = 0;
        for (unsigned int k = 0; k + 1 < order.size(); ++k)
          if (!(heights[order[k]] > heights[order[k + 1]]))
            ++inversions;
        line << "\nflotsam: over the averaging window the lightest class sits "
             << (heights[order.front()] > heights[order.back()] ? "above" : "below")
             << " the heaviest (" << std::setprecision(3)
             << heights[order.front()] - heights[order.back()] << " m); "
             << inversions << " of " << order.size() - 1
             << " neighbouring pairs of classes are out of density order";
      }
    if (continuum)
      {
        line << "\nflotsam: " << step_number << " continuum steps, "
             << n_rejected_steps << " rejected attempts";
        if (n_rejected_steps > 0)
          {
            const auto most_common = std::max_element(
              rejections_by_kind.begin(), rejections_by_kind.end(),
              [](const auto &a, const auto &b) { return a.second < b.second; });
            line << " (" << most_common->second << " of them: "
                 << most_common->first << ")";
          }
      }
    if (n_adaptations > 0)
      line << "\nflotsam: " << n_adaptations << " mesh adaptations, " << fewest_cells
           << " to " << most_cells << " cells; largest relative change across one: "
           << std::setprecision(2) << std::scientific << largest_medium_mass_change
           << " of the medium mass, " << largest_particle_volume_change
           << " of the particle volume" << std::defaultfloat << "; particles lost or gained: "
           << particles_changed_by_adaptation;
    // Timings only where the timer summary is printed: tests switch both off.
    if (prm.control.timer_summary && !run_parts.empty())
      {
        const auto per_simulated_second = [](const io::RunPart &p) {
          return p.end_time > p.start_time ? p.cpu_seconds / (p.end_time - p.start_time) : 0.;
        };
        const io::RunPart all = io::whole_run(run_parts);
        line << "\nflotsam: cost " << std::setprecision(4) << run_parts.back().cpu_seconds
             << " CPU s on " << run_parts.back().ranks << " rank(s), "
             << per_simulated_second(run_parts.back()) << " per simulated s";
        if (run_parts.size() > 1)
          line << "; the whole run from t = " << all.start_time << " s, in "
               << run_parts.size() << " parts: " << all.cpu_seconds << " CPU s, "
               << per_simulated_second(all) << " per simulated s";
        line << " (run_parts.csv)";
      }
    pcout << line.str() << '\n'
          << "flotsam: results in " << prm.control.output_directory
          << "/ (timeseries.csv, layers.csv" << (coupling ? ", separation.csv" : "");
    const auto &c = prm.control;
    if (c.output_interval > 0.)
      pcout << (c.output_vtu && c.output_hdf5 ? ", solution.pvd/.xdmf, particles.pvd/.xdmf" :
                c.output_vtu                  ? ", solution.pvd, particles.pvd" :
                                                ", solution.xdmf, particles.xdmf");
    pcout << ")" << std::endl;
  }

  template class Simulation<2>;
  template class Simulation<3>;
} // namespace flotsam

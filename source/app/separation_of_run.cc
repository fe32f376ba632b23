#include <deal.II/base/parameter_handler.h>

#include <flotsam/app/separation_of_run.h>
#include <flotsam/core/input_error.h>
#include <flotsam/simulation/parameters.h>
#include <flotsam/diagnostics/separation.h>
#include <flotsam/io/particle_snapshots.h>

#include <algorithm>
#include <filesystem>
#include <iostream>

namespace flotsam
{
  void
  separation_of_run(const SeparationRequest &request)
  {
    namespace fs       = std::filesystem;
    const fs::path dir = request.directory;
    if (!fs::exists(dir / "parameters.prm"))
      throw InputError("--separation", "there is no parameters.prm in '" + dir.string() +
                                         "' (not an output folder of flotsam?)");
    dealii::ParameterHandler prm;
    Parameters::declare_parameters(prm);
    prm.parse_input((dir / "parameters.prm").string());
    // Only what the analysis needs: the geometry section may name a mesh
    // file relative to where the run was started.
    prm.enter_subsection("simulation");
    const unsigned int dim = prm.get_integer("dimension");
    prm.leave_subsection();
    dem::DEMParameters particles;
    particles.parse_parameters(prm);
    diagnostics::LayerParameters window;
    window.parse_parameters(prm);
    diagnostics::SeparationParameters separation;
    separation.parse_parameters(prm);
    if (request.window_start)
      window.averaging_start = *request.window_start;
    if (request.window_end)
      window.averaging_end = *request.window_end;
    if (window.averaging_end < window.averaging_start)
      throw InputError("--to", "the window ends before it starts");
    if (!request.cut.empty())
      separation.cut = diagnostics::parse_cut_rule(request.cut, "--cut");

    if (!fs::exists(dir / "particles.h5"))
      throw RunError("there is no particles.h5 in '" + dir.string() +
                     "' (a run with 'simulation/output format = vtu' or without snapshots)");
    std::vector<io::ParticleSnapshot> snapshots;
    double                            top = 0.;
    io::for_each_particle_snapshot((dir / "particles.h5").string(),
                                   [&](const io::ParticleSnapshot &s) {
                                     if (s.time < window.averaging_start ||
                                         s.time > window.averaging_end)
                                       return;
                                     for (unsigned int i = 0; i < s.density_class.size(); ++i)
                                       top = std::max(top, s.position[3 * i + dim - 1]);
                                     snapshots.push_back(s);
                                   });
    const unsigned int nc = particles.n_classes();
    diagnostics::HeightDistributions distributions(nc, top + separation.bin_width,
                                                   separation.bin_width,
                                                   separation.n_blocks,
                                                   window.averaging_start,
                                                   window.averaging_end);
    for (const auto &s : snapshots)
      {
        std::vector<double> counts(nc * distributions.n_bins(), 0.), sums(nc, 0.);
        for (unsigned int i = 0; i < s.density_class.size(); ++i)
          {
            const unsigned int c = s.density_class[i];
            if (c >= nc)
              throw RunError("particles.h5 has density class " + std::to_string(c) +
                             "; parameters.prm lists " + std::to_string(nc));
            const double height = s.position[3 * i + dim - 1];
            counts[c * distributions.n_bins() + distributions.bin(height)] += 1.;
            sums[c] += height;
          }
        distributions.add_sample(s.time, counts, sums);
      }
    const auto result = diagnostics::analyse_separation(distributions, particles.densities,
                                                        separation.cut, separation.model);
    std::cout << diagnostics::separation_report(result, particles.densities) << std::endl;
    diagnostics::write_separation_csv((dir / "separation.csv").string(), result,
                                      particles.densities);
    std::cout << "flotsam: wrote " << (dir / "separation.csv").string() << std::endl;
  }
} // namespace flotsam

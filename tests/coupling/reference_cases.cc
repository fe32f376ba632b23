// The four reference cases (doc/verification.md, runs): each parameter file of
// parameter_files/ starts, runs three continuum steps with its particles
// coupled, and writes the output contract of doc/cases.md. Checked per case:
// the files exist, timeseries.csv has every contract column, and in its
// last row the continuum and fluid-force columns are finite (the coupling
// acted), the pressure drop is positive and eps_m stays in [0, 0.61]; the
// particle output (VTU and HDF5) carries the three fluid forces per particle,
// and the gas drag and pressure force on the particles are not zero; the
// momentum budget (budget.csv) of the gas, the medium, the particles and the
// bed closes within 0.5 % of the bed weight in every row.

#include <deal.II/base/hdf5.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <flotsam/simulation/simulation.h>

#include "coupling_test_tools.h"

#include <filesystem>
#include <fstream>
#include <iterator>

int
main(int argc, char **argv)
{
  using namespace dealii;
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const auto source = std::filesystem::path(__FILE__).parent_path() / ".." / ".." /
                      "parameter_files";
  for (const unsigned int n : {1u, 2u, 3u, 4u})
    {
      const std::string directory = "case-" + std::to_string(n) + "-results";
      ParameterHandler  handler;
      flotsam::Parameters::declare_parameters(handler);
      handler.parse_input((source / ("case" + std::to_string(n) + ".prm")).string());
      handler.parse_input_from_string(R"(
        subsection simulation
          set end time             = 3e-4
          set output interval      = 3e-4
          set diagnostics interval = 1e-4
          set output directory     = )" + directory + R"(
          set overwrite output     = true
          set progress interval    = 0
          set timer summary        = false
          set print run banner     = false
        end
        subsection time stepping
          set initial time step = 1e-4
          set maximum time step = 1e-4
        end)");
      flotsam::Parameters prm;
      prm.parse_parameters(handler);
      flotsam::run_simulation(prm, false);

      const std::string case_name = "case " + std::to_string(n);
      bool              files     = true;
      for (const char *file : {"timeseries.csv", "layers.csv", "solution.pvd", "solution.xdmf",
                               "particles.pvd", "particles.h5", "continuum_steps.csv",
                               "budget.csv"})
        files = files && std::filesystem::exists(directory + "/" + file);
      test::check_below(case_name + ": output files missing", files ? 0. : 1., 0.);

      const auto last  = test::read_rows(directory + "/timeseries.csv").back();
      const auto value = [&](const std::string &name) {
        const auto column = last.find(name);
        return column == last.end() ? std::numeric_limits<double>::quiet_NaN() :
                                      column->second;
      };
      std::vector<std::string> contract = {"time", "dt", "n_particles", "p_bottom_centre",
                                           "pressure_drop", "medium_mass",
                                           "mean_speed_medium", "bed_height", "eps_m_min",
                                           "eps_m_max"};
      for (const double rho : prm.particles.densities)
        for (const std::string prefix : {"mean_height_", "fz_gd_", "fz_cd_", "fz_p_",
                                         "fz_total_", "f_gd_mag_", "f_cd_mag_"})
          contract.push_back(prefix + flotsam::diagnostics::class_suffix(rho));
      unsigned int not_finite = 0;
      for (const auto &name : contract)
        if (!std::isfinite(value(name)))
          ++not_finite;
      test::check_relative(case_name + ": time of the last row [s]", value("time"), 3e-4,
                           1e-9);
      test::check_below(case_name + ": contract columns missing or not finite", not_finite,
                        0.);
      test::check_above(case_name + ": pressure drop [Pa]", value("pressure_drop"), 0.);
      test::check_within(case_name + ": eps_m_max", value("eps_m_max"), 0.6, 0.01);

      double worst_imbalance = 0.;
      unsigned int budget_rows = 0;
      for (const auto &row : test::read_rows(directory + "/budget.csv"))
        if (std::isfinite(row.at("bed_weight")))
          {
            ++budget_rows;
            for (const char *balance : {"gas_imbalance", "medium_imbalance",
                                        "particle_imbalance", "bed_imbalance"})
              worst_imbalance = std::max(worst_imbalance, std::abs(row.at(balance)));
          }
      test::check_above(case_name + ": budget.csv rows", budget_rows, 3, 1);
      test::check_below(case_name + ": largest |imbalance| / bed weight in budget.csv",
                        worst_imbalance, 0.005);
      std::ifstream      vtu(directory + "/particles_00001.0.vtu");
      const std::string  vtu_text((std::istreambuf_iterator<char>(vtu)),
                                 std::istreambuf_iterator<char>());
      unsigned int       missing_in_vtu = 0;
      HDF5::File         h5(directory + "/particles.h5", HDF5::File::FileAccessMode::open);
      auto               snapshot = h5.open_group("snapshot_00001");
      for (const std::string force : {"gas_drag", "medium_drag", "pressure_force"})
        {
          if (vtu_text.find("Name=\"" + force + "\"") == std::string::npos)
            ++missing_in_vtu;
          if (force == "medium_drag")
            continue; // the particles still fall through the freeboard
          double sum_of_magnitudes = 0.;
          for (const double f : snapshot.open_dataset(force).read<std::vector<double>>())
            sum_of_magnitudes += std::abs(f);
          test::check_above(case_name + ": sum of |" + force + "| in particles.h5 [N]",
                            sum_of_magnitudes, 1e-12);
        }
      test::check_below(case_name + ": fluid forces missing in the particle VTU",
                        missing_in_vtu, 0.);
    }
  return test::exit_code();
}

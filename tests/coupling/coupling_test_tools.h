// A coupled bed for the coupling tests: mesh, continuum, DEM and coupling
// built from parameter-file text, stepped in the order of the application
// (Simulation: continuum step, DEM sub-cycle with the new fields, deposit).
// Not a test itself (no .output next to it).
#ifndef flotsam_tests_coupling_coupling_test_tools_h
#define flotsam_tests_coupling_coupling_test_tools_h

#include <flotsam/coupling/particle_fluid_coupling.h>
#include <flotsam/dem/dem_solver.h>

#include "../continuum/continuum_test_tools.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace test
{
  // A gently fluidized column for the rise-and-sink tests: 4200 kg/m^3
  // medium at eps_m = 0.5 (an emulsion of about 2100 kg/m^3), 0.15 m deep
  // in a 0.1 m x 0.3 m box of 10 mm cells, air at 0.08 m/s.
  inline const std::string gently_fluidized_column = R"(
    subsection simulation
      set dimension = 2
    end
    subsection geometry
      set width  = 0.1
      set height = 0.3
      set cells  = 10, 30
    end
    subsection gas
      set inlet superficial velocity = 0.08
    end
    subsection medium
      set initial bed height      = 0.15
      set initial volume fraction = 0.5
    end
  )";

  // Light and heavy coal for the runs of the whole application on that
  // column: 10 particles each of 6.7 mm, 1400 and 3500 kg/m^3, coupled.
  inline const std::string light_and_heavy_particles = R"(
    subsection particles
      set diameter           = 6.7e-3
      set densities          = 1400, 3500
      set number per density = 10
    end
    subsection coupling
      set enabled = true
    end
  )";

  // The rows of a timeseries.csv, each by column name.
  inline std::vector<std::map<std::string, double>>
  read_rows(const std::string &csv_file)
  {
    const auto split = [](const std::string &line) {
      std::vector<std::string> fields;
      std::stringstream        s(line);
      for (std::string f; std::getline(s, f, ',');)
        fields.push_back(f);
      return fields;
    };
    std::ifstream csv(csv_file);
    std::string   line;
    std::getline(csv, line);
    const auto                                 header = split(line);
    std::vector<std::map<std::string, double>> rows;
    while (std::getline(csv, line))
      {
        const auto fields = split(line);
        auto      &row    = rows.emplace_back();
        for (unsigned int k = 0; k < header.size() && k < fields.size(); ++k)
          row[header[k]] = std::stod(fields[k]);
      }
    return rows;
  }

  // Largest |a - b| / max(|a|, |b|) over all values of two tables of rows,
  // where either exceeds 1e-12; infinite if they differ in shape or columns.
  inline double
  largest_relative_difference(const std::vector<std::map<std::string, double>> &a,
                              const std::vector<std::map<std::string, double>> &b)
  {
    const double mismatch = std::numeric_limits<double>::infinity();
    if (a.size() != b.size() || a.empty())
      return mismatch;
    double largest = 0.;
    for (unsigned int r = 0; r < a.size(); ++r)
      for (const auto &[name, x] : a[r])
        {
          const auto y = b[r].find(name);
          if (y == b[r].end() || std::isnan(x) != std::isnan(y->second))
            return mismatch;
          const double scale = std::max(std::abs(x), std::abs(y->second));
          if (!std::isnan(x) && scale > 1e-12)
            largest = std::max(largest, std::abs(x - y->second) / scale);
        }
    return largest;
  }

  template <int dim>
  struct CoupledBed
  {
    flotsam::Parameters                                    prm;
    dealii::parallel::distributed::Triangulation<dim, dim> tria;
    dealii::MappingQ<dim>                                  mapping;
    dealii::TimerOutput                                    timer;
    std::unique_ptr<flotsam::continuum::TwoFluidSolver<dim>>       continuum;
    std::unique_ptr<flotsam::dem::DEMSolver<dim>>                  dem;
    std::unique_ptr<flotsam::coupling::ParticleFluidCoupling<dim>> coupling;
    double time = 0.;

    // refine(tria) may refine the mesh before anything is set up.
    CoupledBed(const std::string                                       &parameters,
               const std::vector<flotsam::dem::ParticleSeed<dim>>      &seeds,
               std::function<void(dealii::parallel::distributed::Triangulation<dim, dim> &)>
                 refine = {},
               const flotsam::coupling::KernelWidth kernel_width =
                 flotsam::coupling::KernelWidth::coarsest_cell)
      : tria(MPI_COMM_WORLD)
      , mapping(1)
      , timer(MPI_COMM_WORLD, std::cout, dealii::TimerOutput::never,
              dealii::TimerOutput::wall_times)
    {
      dealii::ParameterHandler handler;
      flotsam::Parameters::declare_parameters(handler);
      handler.parse_input_from_string(parameters);
      prm.parse_parameters(handler);
      prm.geometry.create_mesh(tria);
      prm.geometry.refine_along_distributor(tria);
      if (refine)
        refine(tria);
      continuum = std::make_unique<flotsam::continuum::TwoFluidSolver<dim>>(
        tria, mapping, prm.fluid, prm.geometry, prm.control.template gravity<dim>(), timer);
      continuum->setup();
      dem = std::make_unique<flotsam::dem::DEMSolver<dim>>(
        tria, mapping, prm.geometry, prm.particles, prm.control.template gravity<dim>(),
        prm.control.dem_steps_per_collision);
      dem->insert_particles(seeds);
      coupling = std::make_unique<flotsam::coupling::ParticleFluidCoupling<dim>>(
        prm.coupling, prm.fluid, prm.particles, *continuum, kernel_width);
      coupling->reinit(*dem);
      dem->set_fluid_force_model(coupling.get());
      coupling->deposit_initial_volume(*dem, continuum->particle_sources());
    }

    // One step of dt (halved until the continuum accepts it).
    double
    step(double dt)
    {
      while (true)
        {
          const auto report = continuum->advance(dt);
          if (report.accepted)
            break;
          dt *= 0.5;
          AssertThrow(dt >= prm.control.minimum_time_step, dealii::ExcMessage(report.failure));
        }
      coupling->begin_sub_cycle(*dem);
      dem->fluid_fields_changed();
      dem->advance_to(time + dt);
      coupling->end_sub_cycle(dt);
      coupling->deposit(*dem, continuum->particle_sources());
      time += dt;
      return dt;
    }
  };
} // namespace test

#endif

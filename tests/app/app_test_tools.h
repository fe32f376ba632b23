// Shared by the tests that run the whole application on an input text.
#ifndef flotsam_tests_app_test_tools_h
#define flotsam_tests_app_test_tools_h

#include <deal.II/base/parameter_handler.h>

#include <flotsam/simulation/simulation.h>

#include <hdf5.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

namespace test
{
  // A bubbling column of 5 x 15 cells of 20 mm (0.1 m x 0.3 m, bed 0.15 m,
  // air at 0.12 m/s), adapted every 0.01 s by the eps_m jump (refine above
  // 0.1, coarsen below 0.05) up to 2 levels: 5 mm cells at the bed surface
  // and the bubble edges.
  inline const std::string adaptive_column = R"(
    subsection simulation
      set dimension = 2
    end
    subsection geometry
      set width  = 0.1
      set height = 0.3
      set cells  = 5, 15
    end
    subsection gas
      set inlet superficial velocity = 0.12
    end
    subsection medium
      set initial bed height = 0.15
    end
    subsection adaptive refinement
      set enabled           = true
      set time interval     = 0.01
      set maximum level     = 2
      set refine threshold  = 0.1
      set coarsen threshold = 0.05
    end
  )";

  // The particles dropped onto adaptive_column: 10 each of 3 mm, 1400 and
  // 3500 kg/m^3, coupled (on several ranks the DEM contact range must fit
  // in the 5 mm cells).
  inline const std::string small_particles = R"(
    subsection particles
      set diameter           = 3e-3
      set densities          = 1400, 3500
      set number per density = 10
    end
    subsection coupling
      set enabled = true
    end
  )";

  // The demo's bubbling bed (20 mm cells, 500 particles of 6.7 mm in five
  // density classes, Theta from the PDE, Johnson-Jackson walls, the step
  // cap after a rejection of the 5 mm case files), without its output
  // directory and end time.
  inline const std::string demo_bubbling_bed = R"(
    subsection simulation
      set dimension            = 2
      set output interval      = 0.1
      set diagnostics interval = 0.01
      set progress interval    = 0
      set overwrite output     = true
      set timer summary        = false
    end
    subsection time stepping
      set initial time step       = 1e-4
      set minimum time step       = 1e-7
      set maximum time step       = 1e-3
      set cfl                     = 0.3
      set retry fraction           = 0.7
      set step cap after rejection = 0.8
      set dem steps per collision = 20
    end
    subsection geometry
      set width  = 0.5
      set height = 0.8
      set cells  = 25, 40
    end
    subsection gas
      set density                    = 1.205
      set viscosity                  = 1.8e-5
      set inlet superficial velocity = 0.1
      set outlet pressure            = 0
    end
    subsection medium
      set diameter                     = 2e-4
      set density                      = 4200
      set initial bed height           = 0.3
      set initial volume fraction      = 0.6
      set packed volume fraction       = 0.6
      set restitution coefficient      = 0.9
      set angle of internal friction   = 30
      set granular temperature model   = pde
      set drag model                   = gidaspow
      set wall model                   = johnson jackson
      set specularity coefficient      = 0.05
      set wall restitution coefficient = 0.2
    end
    subsection continuum
      set linear solver tolerance = 1e-7
    end
    subsection particles
      set diameter                   = 0.0067
      set densities                  = 1400, 1700, 2000, 2300, 2700
      set number per density         = 100
      set random seed                = 1
      set slab thickness             = 0
      set normal stiffness           = 1e5
      set tangential stiffness ratio = 0.2857142857
      set restitution coefficient    = 0.9
      set tangential damping ratio   = 0.5
      set friction coefficient       = 0
    end
    subsection coupling
      set enabled                       = true
      set kernel radius                 = 2.5
      set restitution coefficient       = 0.9
      set friction coefficient          = 0.1
      set segregation slope coefficient = 0
    end
    subsection diagnostics
      set averaging start = 0.05
      set averaging end   = 0.2
    end
  )";

  // The bytes of a file the run wrote (empty if there is none).
  inline std::string
  file_contents(const std::filesystem::path &file)
  {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }

  // Runs flotsam on the input text (later entries override earlier ones)
  // and returns what it printed, which is kept off the test's output. An
  // error thrown by the run passes on, with std::cout given back first.
  inline std::string
  run_application(const std::string &input)
  {
    dealii::ParameterHandler handler;
    flotsam::Parameters::declare_parameters(handler);
    handler.parse_input_from_string(input);
    flotsam::Parameters prm;
    prm.parse_parameters(handler);
    std::ostringstream log;
    struct Capture
    {
      std::streambuf *terminal;
      ~Capture()
      {
        std::cout.rdbuf(terminal);
      }
    } capture{std::cout.rdbuf(log.rdbuf())};
    flotsam::run_simulation(prm, false);
    return log.str();
  }

  // A dataset of an HDF5 file the run wrote (solution_NNNNN.h5,
  // particles.h5), as doubles.
  inline std::vector<double>
  read_dataset(const std::string &file_name, const std::string &name)
  {
    const hid_t         file  = H5Fopen(file_name.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    const hid_t         set   = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
    const hid_t         space = H5Dget_space(set);
    std::vector<double> v(H5Sget_simple_extent_npoints(space));
    H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    H5Sclose(space);
    H5Dclose(set);
    H5Fclose(file);
    return v;
  }
} // namespace test

#endif

// Shared by the tests that run the whole application on an input text.
#ifndef flotsam_tests_app_test_tools_h
#define flotsam_tests_app_test_tools_h

#include <deal.II/base/parameter_handler.h>

#include <flotsam/simulation/simulation.h>

#include <hdf5.h>

#include <iostream>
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

// The particle snapshots a reader opens (doc/running.md, output files): 40
// particles of two densities poured into an empty 2D box, a snapshot every
// 0.05 s, once with 'output format = hdf5' and once with 'vtu'.
// - particles.xdmf names, for every snapshot of particles.h5, datasets that
//   exist with the dimensions and number type it states (what an XDMF
//   reader relies on), with increasing times;
// - ids and density classes are integers, diameter and density the
//   particles' own;
// - each format writes its files only.

#include <deal.II/base/mpi.h>

#include "../continuum/continuum_test_tools.h"
#include "app_test_tools.h"

#include <hdf5.h>

#include <filesystem>
#include <fstream>
#include <regex>

namespace
{
  void
  run(const std::string &directory, const std::string &format)
  {
    test::run_application(R"(
      subsection simulation
        set dimension            = 2
        set end time             = 0.2
        set output directory     = )" +
                                    directory + R"(
        set output format        = )" +
                                    format + R"(
        set overwrite output     = true
        set output interval      = 0.05
        set diagnostics interval = 0.05
        set progress interval    = 0
        set timer summary        = false
      end
      subsection geometry
        set width  = 0.1
        set height = 0.2
        set cells  = 10, 20
      end
      subsection medium
        set initial bed height = 0.05
      end
      subsection particles
        set diameter           = 5e-3
        set densities          = 1400, 2700
        set number per density = 20
      end
      subsection continuum
        set enabled = false
      end)");
  }

  unsigned int
  count_files(const std::string &directory, const std::string &extension)
  {
    unsigned int n = 0;
    for (const auto &f : std::filesystem::directory_iterator(directory))
      n += f.path().extension() == extension;
    return n;
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  run("snapshots-hdf5", "hdf5");
  run("snapshots-vtu", "vtu");
  if (!test::root())
    return test::exit_code();

  std::ifstream      in("snapshots-hdf5/particles.xdmf");
  std::ostringstream text;
  text << in.rdbuf();
  const std::string xdmf = text.str();

  const hid_t file = H5Fopen("snapshots-hdf5/particles.h5", H5F_ACC_RDONLY, H5P_DEFAULT);
  unsigned int n_groups = 0;
  while (H5Lexists(file, ("snapshot_" + dealii::Utilities::int_to_string(n_groups, 5)).c_str(),
                   H5P_DEFAULT) > 0)
    ++n_groups;

  // every DataItem: its dimensions, number type and dataset
  const std::regex item(
    R"rx(<DataItem Dimensions="(\d+)( 3)?" NumberType="(\w+)" Precision="\d" Format="HDF">particles\.h5:(/snapshot_\d+/\w+)</DataItem>)rx");
  unsigned int n_items = 0, n_matching = 0;
  for (auto m = std::sregex_iterator(xdmf.begin(), xdmf.end(), item);
       m != std::sregex_iterator();
       ++m)
    {
      ++n_items;
      const std::string path = (*m)[4];
      if (H5Lexists(file, path.c_str(), H5P_DEFAULT) <= 0)
        continue;
      const hid_t set   = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
      const hid_t space = H5Dget_space(set);
      const hid_t type  = H5Dget_type(set);
      hsize_t     dims[2] = {0, 0};
      const int   rank    = H5Sget_simple_extent_dims(space, dims, nullptr);
      const bool  integer = H5Tget_class(type) == H5T_INTEGER;
      const bool  vector  = (*m)[2].matched;
      n_matching += dims[0] == std::stoul((*m)[1]) && rank == (vector ? 2 : 1) &&
                    (!vector || dims[1] == 3) && integer == ((*m)[3] == "UInt");
      H5Tclose(type);
      H5Sclose(space);
      H5Dclose(set);
    }
  test::check_relative("snapshots in particles.h5 (0, 0.05, ..., 0.2 s)", n_groups, 5, 0.);
  const std::regex grid("GridType=\"Uniform\"");
  test::check_relative("grids in particles.xdmf",
                       std::distance(std::sregex_iterator(xdmf.begin(), xdmf.end(), grid),
                                     std::sregex_iterator()),
                       n_groups, 0.);
  test::check_relative("DataItems in particles.xdmf (10 per snapshot)", n_items, 10 * n_groups,
                       0.);
  test::check_relative("DataItems naming a dataset of that shape and type", n_matching, n_items,
                       0.);
  std::vector<double> times;
  const std::regex    time(R"rx(<Time Value="([^"]+)"/>)rx");
  for (auto m = std::sregex_iterator(xdmf.begin(), xdmf.end(), time); m != std::sregex_iterator();
       ++m)
    times.push_back(std::stod((*m)[1]));
  test::check_above("times increasing (smallest step) [s]",
                    [&] {
                      double step = 1.;
                      for (unsigned int k = 1; k < times.size(); ++k)
                        step = std::min(step, times[k] - times[k - 1]);
                      return step;
                    }(),
                    0.049);

  // the particle properties of the last snapshot
  const auto read = [](const std::string &name) {
    return test::read_dataset("snapshots-hdf5/particles.h5", "/snapshot_00004/" + name);
  };
  const auto   cls = read("density_class"), diameter = read("diameter"), density = read("density");
  unsigned int right = 0;
  for (unsigned int i = 0; i < cls.size(); ++i)
    right += diameter[i] == 5e-3 && density[i] == (cls[i] == 0 ? 1400. : 2700.);
  test::check_relative("particles with their diameter and class density", right, 40, 0.);
  H5Fclose(file);

  test::check_within("hdf5: .vtu files", count_files("snapshots-hdf5", ".vtu"), 0, 0.);
  test::check_relative("hdf5: .h5 files (5 field snapshots, particles.h5)",
                       count_files("snapshots-hdf5", ".h5"), 6, 0.);
  test::check_within("vtu: .h5 files", count_files("snapshots-vtu", ".h5"), 0, 0.);
  test::check_relative("vtu: .vtu files (5 field and 5 particle snapshots)",
                       count_files("snapshots-vtu", ".vtu"), 10, 0.);
  return test::exit_code();
}

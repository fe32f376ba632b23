// The field snapshots a reader opens (doc/running.md, output files): a
// coupled bed of 10 x 20 cells (0.1 m x 0.2 m, medium 0.1 m deep at
// eps_m = 0.6, 20 particles), a snapshot every 0.01 s to 0.02 s, written
// as VTU and HDF5.
// - solution.xdmf names, for every snapshot, datasets of its
//   solution_NNNNN.h5 with the dimensions, number type and precision it
//   states;
// - every vertex is stored once ((10 + 1) x (20 + 1) nodes on one rank),
//   and the cell-wise fields once per cell (200 values, centred on cells);
// - the file's fields are the run's: at t = 0 the medium volume in it is
//   that of timeseries.csv, none above the bed surface, and the particle
//   counts per cell add up to the 20 particles;
// - the datasets are compressed: a snapshot takes at most half the bytes
//   of the former layout (deal.II's, every vertex once per cell, float64,
//   uncompressed; on the demo's 1000 cells 566 kB, now 73 kB, against 84 kB
//   of VTU).

#include <deal.II/base/mpi.h>

#include "../coupling/coupling_test_tools.h"
#include "app_test_tools.h"

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>

namespace
{
  void
  run(const std::string &directory)
  {
    test::run_application(R"(
      subsection simulation
        set dimension            = 2
        set end time             = 0.02
        set output directory     = )" +
                                    directory + R"(
        set output format        = both
        set overwrite output     = true
        set output interval      = 0.01
        set diagnostics interval = 0.01
        set progress interval    = 0
        set timer summary        = false
      end
      subsection geometry
        set width  = 0.1
        set height = 0.2
        set cells  = 10, 20
      end
      subsection medium
        set initial bed height      = 0.1
        set initial volume fraction = 0.6
      end
      subsection particles
        set diameter           = 5e-3
        set densities          = 1400, 2700
        set number per density = 10
      end
      subsection coupling
        set enabled = true
      end)");
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const std::string directory = "field-snapshots";
  run(directory);
  if (!test::root())
    return test::exit_code();

  std::ifstream      in(directory + "/solution.xdmf");
  std::ostringstream text;
  text << in.rdbuf();
  const std::string xdmf = text.str();

  // every DataItem: its dimensions, number type, precision and dataset
  const std::regex item(
    R"rx(<DataItem Dimensions="(\d+) (\d+)" NumberType="(\w+)" Precision="(\d)" Format="HDF">\s*(solution_\d+\.h5):/(\w+)\s*</DataItem>)rx");
  unsigned int n_items = 0, n_matching = 0, n_compressed = 0;
  for (auto m = std::sregex_iterator(xdmf.begin(), xdmf.end(), item);
       m != std::sregex_iterator();
       ++m)
    {
      ++n_items;
      const hid_t file =
        H5Fopen((directory + "/" + (*m)[5].str()).c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
      const std::string name = "/" + (*m)[6].str();
      if (file < 0 || H5Lexists(file, name.c_str(), H5P_DEFAULT) <= 0)
        continue;
      const hid_t set      = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
      const hid_t space    = H5Dget_space(set);
      const hid_t type     = H5Dget_type(set);
      const hid_t creation = H5Dget_create_plist(set);
      hsize_t     dims[2]  = {0, 0};
      const int   rank     = H5Sget_simple_extent_dims(space, dims, nullptr);
      n_matching += rank == 2 && dims[0] == std::stoul((*m)[1]) &&
                    dims[1] == std::stoul((*m)[2]) &&
                    (H5Tget_class(type) == H5T_INTEGER) == ((*m)[3] == "UInt") &&
                    H5Tget_size(type) == std::stoul((*m)[4]);
      n_compressed += H5Pget_nfilters(creation) > 0;
      H5Pclose(creation);
      H5Tclose(type);
      H5Sclose(space);
      H5Dclose(set);
      H5Fclose(file);
    }
  // 3 snapshots (0, 0.01, 0.02 s), each: nodes, cells, 6 scalar and 2
  // vector nodal fields, 3 cell fields.
  test::check_relative("DataItems in solution.xdmf (13 per snapshot, 3 snapshots)", n_items,
                       39, 0.);
  test::check_relative("DataItems naming a dataset of that shape, type and precision",
                       n_matching, n_items, 0.);
  test::check_relative("compressed datasets", n_compressed, n_items, 0.);
  const std::regex cell_centred("Center=\"Cell\"");
  test::check_relative("cell-centred attributes (3 per snapshot)",
                       std::distance(std::sregex_iterator(xdmf.begin(), xdmf.end(),
                                                          cell_centred),
                                     std::sregex_iterator()),
                       9, 0.);

  const std::string first = directory + "/solution_00000.h5";
  const auto        nodes = test::read_dataset(first, "/nodes"),
             eps_m = test::read_dataset(first, "/eps_m"),
             count = test::read_dataset(first, "/particles_per_cell");
  test::check_relative("nodes, each vertex once ((10 + 1) x (20 + 1))", nodes.size() / 2, 231,
                       0.);
  test::check_relative("cells of the particle counts", count.size(), 200, 0.);
  double particles = 0.;
  for (const double c : count)
    particles += c;
  test::check_relative("particles counted in the cells at t = 0", particles, 20, 0.);
  // The medium in the file is the run's: its volume, the integral of the
  // bilinear eps_m (the mean of a cell's four vertex values times its
  // area), against timeseries.csv's medium mass at t = 0 (per metre of
  // depth) over the medium density, to the float32 precision of the values.
  const std::vector<double> cell_vertices = test::read_dataset(first, "/cells");
  double volume = 0.;
  for (unsigned int c = 0; c < cell_vertices.size(); c += 4)
    {
      double mean = 0., x_min = 1e9, x_max = -1e9, y_min = 1e9, y_max = -1e9;
      for (unsigned int v = 0; v < 4; ++v)
        {
          const unsigned int k = cell_vertices[c + v];
          mean += 0.25 * eps_m[k];
          x_min = std::min(x_min, nodes[2 * k]);
          x_max = std::max(x_max, nodes[2 * k]);
          y_min = std::min(y_min, nodes[2 * k + 1]);
          y_max = std::max(y_max, nodes[2 * k + 1]);
        }
      volume += mean * (x_max - x_min) * (y_max - y_min);
    }
  const auto rows = test::read_rows(directory + "/timeseries.csv");
  test::check_relative("medium volume in solution_00000.h5 against timeseries.csv [m^3/m]",
                       volume, rows.front().at("medium_mass") / 4200., 1e-5, 6);
  unsigned int above = 0;
  for (unsigned int k = 0; k < eps_m.size(); ++k)
    above += nodes[2 * k + 1] > 0.1 + 1e-9 && eps_m[k] == 0.;
  test::check_relative("nodes above the bed surface without medium (10 rows of 11)", above,
                       110, 0.);

  // The former layout: every vertex once per cell, float64, uncompressed.
  const double former = 200. * 4 * 8 * (2 + 6 + 2 * 3 + 3) + 200. * 4 * 4;
  test::check_below("size of solution_00001.h5 over that of the former layout",
                    std::filesystem::file_size(directory + "/solution_00001.h5") / former,
                    0.5);
  return test::exit_code();
}

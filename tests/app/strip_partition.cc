// The strip partition (geometry/partition = strips; doc/running.md "Two or
// more ranks"), on two ranks, with the demo's bubbling bed (25 x 40 cells
// of 20 mm, 500 particles):
//
// - the mesh: each rank owns the cells whose centres lie in its vertical
//   strip of half the width, from the distributor to the outlet (so each
//   holds part of the bed and part of the freeboard), and the outer faces
//   of its ghost layer, which deal.II's fully distributed mesh makes
//   boundary faces with the wall's id, carry the id of no boundary: no
//   boundary condition acts inside the bed;
// - the run: over 0-0.03 s it agrees with the same run on p4est's
//   partition to 1e-6 relative in the pressure drop, the bottom pressure,
//   the medium's mean speed, the particles' kinetic energy and the class
//   mean heights (timeseries.csv). The two partitions precondition the
//   linear solves with other blocks (block-Jacobi ILU), so their iterates
//   differ at the solver tolerance, 1e-7 here (measured when written: 1e-8;
//   the fluid forces on a class, 1e-6, and the contact drag, a force of
//   1e-7 N, to 1e-3), and the bed is chaotic, so only the first 0.03 s are
//   compared;
// - checkpoints, which this mesh keeps in per-rank cell records instead
//   of the mesh's data: a run stopped at 0.04 s and resumed to 0.1 s is the
//   uninterrupted run (checkpoint at 0.04 s) to the last bit, in every CSV
//   and in the final checkpoint's files; a resume with the other partition
//   is refused with a message naming the entry.

#include <deal.II/base/mpi.h>

#include <deal.II/distributed/tria_base.h>

#include <flotsam/core/input_error.h>
#include <flotsam/simulation/simulation.h>

#include "../coupling/coupling_test_tools.h"
#include "app_test_tools.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>

namespace
{
  std::string
  input(const std::string &directory, const double end_time, const bool resume,
        const double checkpoint_interval, const std::string &partition)
  {
    return test::demo_bubbling_bed + R"(
      subsection simulation
        set output directory    = )" +
           directory + R"(
        set end time            = )" +
           std::to_string(end_time) + R"(
        set resume              = )" +
           (resume ? "true" : "false") + R"(
        set checkpoint interval = )" +
           std::to_string(checkpoint_interval) + R"(
      end
      subsection geometry
        set partition = )" +
           partition + R"(
      end)";
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  MPI_Comm                                 comm    = MPI_COMM_WORLD;
  const unsigned int                       rank    = dealii::Utilities::MPI::this_mpi_process(comm);
  const unsigned int                       n_ranks = dealii::Utilities::MPI::n_mpi_processes(comm);
  {
    dealii::ParameterHandler handler;
    flotsam::Parameters::declare_parameters(handler);
    handler.parse_input_from_string(input("unused", 0.1, false, 0., "strips"));
    flotsam::Parameters prm;
    prm.parse_parameters(handler);
    const auto   tria   = prm.geometry.make_triangulation<2>(comm);
    const double width  = prm.geometry.width;
    const double height = prm.geometry.height;
    const double h      = height / prm.geometry.cells[1];
    unsigned int outside_strip = 0, owned = 0, edge_faces = 0, walls_inside = 0;
    double       lowest = height, highest = 0.;
    for (const auto &cell : tria->active_cell_iterators())
      {
        if (cell->is_locally_owned())
          {
            ++owned;
            const auto x = cell->center();
            if (x[0] < rank * width / n_ranks || x[0] > (rank + 1) * width / n_ranks)
              ++outside_strip;
            lowest  = std::min(lowest, x[1]);
            highest = std::max(highest, x[1]);
          }
        if (!cell->is_artificial())
          for (const auto &face : cell->face_iterators())
            if (face->at_boundary())
              {
                const auto x        = face->center();
                const bool on_plane = x[0] < 1e-9 || x[0] > width - 1e-9 || x[1] < 1e-9 ||
                                      x[1] > height - 1e-9;
                edge_faces += face->boundary_id() == flotsam::boundary_id::ghost_layer_edge;
                walls_inside += !on_plane && face->boundary_id() == flotsam::boundary_id::wall;
              }
      }
    namespace MPI = dealii::Utilities::MPI;
    test::check_relative("owned cells, all ranks (25 x 40)", MPI::sum(owned, comm), 1000, 0.);
    test::check_relative("owned cells outside the rank's strip, all ranks",
                         1. + MPI::sum(outside_strip, comm), 1., 0.);
    test::check_below("lowest owned cell centre of any rank [m] (every rank reaches "
                      "the distributor)",
                      MPI::max(lowest, comm), 0.6 * h);
    test::check_above("highest owned cell centre of any rank [m] (and the outlet)",
                      MPI::min(highest, comm), height - 0.6 * h);
    test::check_relative("ghost layer's outer faces, all ranks (a column of 40 each)",
                         MPI::sum(edge_faces, comm), 40. * n_ranks, 0.);
    test::check_relative("wall faces off the box's planes, all ranks",
                         1. + MPI::sum(walls_inside, comm), 1., 0.);
  }

  test::run_application(input("strips-whole", 0.1, false, 0.04, "strips"));
  test::run_application(input("strips-parts", 0.04, false, 0.04, "strips"));
  test::run_application(input("strips-parts", 0.1, true, 0.04, "strips"));
  test::run_application(input("curve", 0.03, false, 0., "curve"));
  std::string refused = "(not refused)";
  try
    {
      test::run_application(input("strips-parts", 0.2, true, 0.04, "curve"));
    }
  catch (const flotsam::InputError &e)
    {
      refused = e.what();
    }
  MPI_Barrier(comm);

  {
    const auto bulk = [](const std::vector<std::map<std::string, double>> &rows) {
      std::vector<std::map<std::string, double>> kept;
      for (unsigned int r = 0; r < std::min<std::size_t>(rows.size(), 4); ++r)
        {
          kept.emplace_back();
          for (const auto &[name, value] : rows[r])
            if (name == "pressure_drop" || name == "p_bottom_centre" ||
                name == "mean_speed_medium" || name == "kinetic_energy" ||
                name.rfind("mean_height_", 0) == 0)
              kept.back()[name] = value;
        }
      return kept;
    };
    const auto strips = bulk(test::read_rows("strips-whole/timeseries.csv"));
    const auto curve  = bulk(test::read_rows("curve/timeseries.csv"));
    test::check_relative("timeseries.csv rows over 0-0.03 s, strips and curve",
                         curve.size(), 4, 0.);
    test::check_relative("timeseries.csv columns compared (pressures, speed, energy, 5 "
                         "heights)",
                         curve.back().size(), 9, 0.);
    test::check_below("timeseries.csv over 0-0.03 s: largest relative difference, strips "
                      "vs curve",
                      test::largest_relative_difference(strips, curve), 1e-6);
  }

  const std::filesystem::path whole("strips-whole"), parts("strips-parts");
  std::vector<std::string> files{"timeseries.csv", "continuum_steps.csv", "budget.csv",
                                 "layers.csv",     "separation.csv",      "checkpoint/state"};
  for (unsigned int r = 0; r < n_ranks; ++r)
    for (const std::string records : {"checkpoint/fields.", "checkpoint/particles."})
      files.push_back(records + std::to_string(r));
  for (const auto &file : files)
    {
      const std::string a = test::file_contents(whole / file), b = test::file_contents(parts / file);
      test::check_relative(file + ": written, and the same bytes resumed and "
                                  "uninterrupted (1 = yes)",
                           !a.empty() && a == b ? 1. : 0., 1., 0.);
    }
  if (test::root())
    std::cout << "resumed with partition = curve: " << refused << std::endl;
  test::check_relative("resume with the other partition refused on the entry (1 = yes)",
                       refused.find("entry 'geometry/partition'") == 0 ? 1. : 0., 1., 0.);
  return test::exit_code();
}

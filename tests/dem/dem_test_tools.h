// Shared set-up and reporting for the DEM unit tests (not a test itself:
// deal_ii_pickup_tests() only picks up NAME.cc files that have a
// NAME.output next to them).
#ifndef flotsam_tests_dem_test_tools_h
#define flotsam_tests_dem_test_tools_h

#include <deal.II/base/mpi.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/fe/mapping_q.h>

#include <flotsam/core/bed_geometry.h>
#include <flotsam/dem/dem_parameters.h>
#include <flotsam/dem/dem_solver.h>

#include <array>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <string>

namespace test
{
  // The reference contact parameters of doc/theory/model.md section 4, one
  // density class of 1400 kg/m^3, no friction.
  inline flotsam::dem::DEMParameters
  reference_parameters()
  {
    flotsam::dem::DEMParameters p;
    p.diameter                  = 6.7e-3;
    p.densities                 = {1400.};
    p.number_per_density        = 0;
    p.random_seed               = 1;
    p.slab_thickness            = p.diameter;
    p.insertion_volume_fraction = 0.3;
    p.verlet_skin               = 0.1;
    p.allow_removal             = false;
    p.contact_law.normal_stiffness         = 1e5;
    p.contact_law.tangential_stiffness     = 2. / 7. * 1e5;
    p.contact_law.restitution              = 0.9;
    p.contact_law.tangential_damping_ratio = 0.5;
    p.contact_law.friction_coefficient     = 0.;
    return p;
  }

  // Mass of a sphere of diameter d, computed here independently of the
  // solver.
  inline double
  sphere_mass(const double density, const double d)
  {
    return density * M_PI * d * d * d / 6.;
  }

  // Collision time of the damped linear contact with the damping of (M11),
  // written in the closed form t_c = sqrt(m/k) sqrt(pi^2 + ln^2 e), which
  // follows from (M11) and t_c = pi / sqrt(k/m - eta^2/(4 m^2)).
  inline double
  reference_collision_time(const double m_eff, const double k, const double e)
  {
    const double l = std::log(e);
    return std::sqrt(m_eff / k) * std::sqrt(M_PI * M_PI + l * l);
  }

  // The box, its mesh and mapping; they must outlive the DEMSolver.
  template <int dim>
  struct Bed
  {
    flotsam::BedGeometry                              geometry;
    dealii::parallel::distributed::Triangulation<dim> tria;
    dealii::MappingQ<dim>                             mapping;

    Bed(const double                       width,
        const double                       height,
        const double                       depth,
        const std::array<unsigned int, 3> &cells,
        const double                       static_bed_height = 0.)
      : tria(MPI_COMM_WORLD)
      , mapping(1)
    {
      geometry.width             = width;
      geometry.height            = height;
      geometry.depth             = depth;
      geometry.cells             = cells;
      geometry.mesh_file         = "";
      geometry.static_bed_height = static_bed_height;
      geometry.create_mesh<dim>(tria);
    }
  };

  // Index of the local particle with the given id (the array order changes
  // whenever the neighbour lists are rebuilt).
  template <int dim>
  unsigned int
  index_of(const flotsam::dem::DEMSolver<dim> &dem, const unsigned long long id)
  {
    for (unsigned int i = 0; i < dem.n_local(); ++i)
      if (dem.ids()[i] == id)
        return i;
    return std::numeric_limits<unsigned int>::max();
  }

  // Advance by exactly one DEM step and return its length. advance_to()
  // takes ceil((t_end - time()) / time_step() (1 - 1e-12)) equal sub-steps,
  // and after ~1e4 steps the rounding of t_end - time() exceeds 1e-12 of a
  // step, so advance_to(time() + time_step()) would at times take two half
  // steps: aim slightly short of a full step instead.
  template <int dim>
  double
  step_once(flotsam::dem::DEMSolver<dim> &dem)
  {
    const double             t0 = dem.time();
    const unsigned long long n0 = dem.n_steps();
    dem.advance_to(t0 + dem.time_step() * (1. - 1e-9));
    AssertThrow(dem.n_steps() == n0 + 1, dealii::ExcInternalError());
    return dem.time() - t0;
  }

  // Counts failed checks; main returns it.
  inline unsigned int &
  n_failed()
  {
    static unsigned int n = 0;
    return n;
  }

  inline void
  report(const std::string &what, const bool pass)
  {
    if (!pass)
      ++n_failed();
    std::cout << "  " << what << ": " << (pass ? "PASS" : "FAIL") << std::endl;
  }

  // |measured - reference| <= tolerance * |reference|. 'digits' significant
  // digits are printed for the measured and reference values; the deviation
  // with two (it is a discretisation error, or printed as a bound when it is
  // round-off).
  inline bool
  check_relative(const std::string &what,
                 const double       measured,
                 const double       reference,
                 const double       tolerance,
                 const int          digits = 6)
  {
    const double dev  = std::abs(measured - reference) / std::abs(reference);
    const bool   pass = dev <= tolerance;
    std::cout << what << ":\n"
              << std::setprecision(digits) << std::defaultfloat
              << "  measured  " << measured << "\n"
              << "  reference " << reference << "\n"
              << std::scientific << std::setprecision(1);
    if (tolerance <= 1e-8) // round-off level: the deviation is not printed
      std::cout << "  relative deviation "
                << (pass ? "below tolerance " : "above tolerance ")
                << tolerance << "\n";
    else
      std::cout << "  relative deviation " << dev << ", tolerance "
                << tolerance << "\n";
    std::cout << std::defaultfloat;
    report(what, pass);
    return pass;
  }

  // |measured - reference| <= tolerance * |reference| for vectors.
  template <int dim>
  inline bool
  check_vector(const std::string          &what,
               const dealii::Tensor<1, dim> &measured,
               const dealii::Tensor<1, dim> &reference,
               const double                 tolerance,
               const int                    digits = 8)
  {
    const double dev  = (measured - reference).norm() / reference.norm();
    const bool   pass = dev <= tolerance;
    std::cout << what << ":\n"
              << std::setprecision(digits) << std::defaultfloat
              << "  measured  (" << measured << ")\n"
              << "  reference (" << reference << ")\n"
              << std::scientific << std::setprecision(1);
    if (tolerance <= 1e-8)
      std::cout << "  relative deviation |m - r|/|r| "
                << (pass ? "below tolerance " : "above tolerance ")
                << tolerance << "\n";
    else
      std::cout << "  relative deviation |m - r|/|r| " << dev
                << ", tolerance " << tolerance << "\n";
    std::cout << std::defaultfloat;
    report(what, pass);
    return pass;
  }

  // measured <= bound (or >= bound when !upper).
  inline bool
  check_bound(const std::string &what,
              const double       measured,
              const double       bound,
              const bool         upper = true,
              const int          digits = 3)
  {
    const bool pass = upper ? (measured <= bound) : (measured >= bound);
    std::cout << what << ":\n" << std::scientific << std::setprecision(digits - 1);
    if (upper && bound <= 1e-8) // round-off level: the value is not printed
      std::cout << "  measured  " << (pass ? "<= " : "> ") << bound << "\n";
    else
      std::cout << "  measured  " << measured << "\n"
                << "  required  " << (upper ? "<= " : ">= ") << bound << "\n";
    std::cout << std::defaultfloat;
    report(what, pass);
    return pass;
  }
} // namespace test

#endif

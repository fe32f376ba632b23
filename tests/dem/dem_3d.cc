// The dim = 3 instantiations: DEMSolver<3> and random_particle_seeds<3> in
// a box [0, 0.1] x [0, 0.05] x [0, 0.2] (gravity along -z), reference
// contact law.
//  1. Free fall with a 3D initial velocity: exact (velocity Verlet,
//     constant force), tolerance 1e-9 relative.
//  2. No gravity: five particles, one towards each wall (x = 0, x = width,
//     floor z = 0, y = 0, y = depth) at 1 m/s, their gaps offset by a
//     fifth of a DEM step each: rebound/impact ratio = e_n within the
//     leading discretisation bound (zeta w0 h + (w0 h)^2/8)(1 + e)/e
//     (see wall_bounce.cc), contact duration = t_c(m_eff = m) within 2 %,
//     wall impulse from wall_force(w) = -(momentum change) to round-off.
//  3. Friction 0.1, sliding oblique impact on the floor with the
//     tangential velocity along t = (0.6, 0.8, 0) (2 m/s, normal 1 m/s):
//     v_t change = -mu (1 + e) v_n t, omega = (5/2) mu (1 + e) v_n / r
//     (z x t) (within 2 %, see oblique_impact.cc), and the angular momentum
//     about the contact point Q = I omega - m r (n x v), n = (0, 0, -1),
//     conserved to round-off.
//  4. Random insertion in 3D: counts, no overlaps, inside the layer.
// Particles are placed off the cell faces: with deal.II 9.4 a particle
// exactly on a face can be dropped by the re-sort into cells.

#include <flotsam/dem/dem_solver.h>
#include <flotsam/dem/particle_insertion.h>

#include "dem_test_tools.h"

#include <algorithm>
#include <vector>

using namespace dealii;
using namespace flotsam::dem;

namespace
{
  constexpr double width = 0.1, depth = 0.05, height = 0.2;
  const std::array<unsigned int, 3> cells = {{4, 2, 8}};
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);

  const DEMParameters ref = test::reference_parameters();
  const double        r   = 0.5 * ref.diameter;
  const double        m   = test::sphere_mass(1400., ref.diameter);
  const double        e   = ref.contact_law.restitution;

  {
    std::cout << "=== 1. free fall" << std::endl;
    test::Bed<3> bed(width, height, depth, cells);
    Tensor<1, 3> g;
    g[2] = -9.81;
    DEMSolver<3> dem(bed.tria, bed.mapping, bed.geometry, ref, g, 20.);
    const Point<3> x0(0.03, 0.02, 0.17);
    Tensor<1, 3>   v0;
    v0[0] = 0.15;
    v0[1] = 0.05;
    v0[2] = 0.4;
    dem.insert_particles({{x0, v0, {}, 0}});
    const double t = 0.15;
    dem.advance_to(t);
    test::check_vector("position [m]", dem.positions()[0],
                       Tensor<1, 3>(x0 + v0 * t + 0.5 * g * t * t), 1e-9);
    test::check_vector("velocity [m/s]", dem.velocities()[0], v0 + g * t, 1e-9);
    test::check_bound("|angular velocity| [1/s]", dem.angular_velocities()[0].norm(),
                      0.);
  }

  {
    std::cout << "=== 2. bounces on the five walls" << std::endl;
    test::Bed<3> bed(width, height, depth, cells);
    DEMSolver<3> dem(bed.tria, bed.mapping, bed.geometry, ref, Tensor<1, 3>(), 20.);
    const double h   = dem.time_step();
    const double t_c = test::reference_collision_time(
      m, ref.contact_law.normal_stiffness, e);
    const double l     = std::log(e);
    const double zeta  = -l / std::sqrt(M_PI * M_PI + l * l);
    const double w0_h  = std::sqrt(ref.contact_law.normal_stiffness / m) * h;
    const double bound = (zeta * w0_h + w0_h * w0_h / 8.) * (1. + e) / e;

    // wall w: direction, plane position, sign of the velocity towards it.
    const std::array<unsigned int, 5> dir  = {{0, 0, 2, 1, 1}};
    const std::array<double, 5>       wpos = {{0., width, 0., 0., depth}};
    const std::array<std::string, 5> name = {
      {"x = 0", "x = width", "floor z = 0", "y = 0", "y = depth"}};
    std::vector<ParticleSeed<3>> seeds(5);
    for (unsigned int w = 0; w < 5; ++w)
      {
        const double sign = (wpos[w] == 0.) ? -1. : 1.;
        const double gap  = 2e-3 + w / 5. * h * 1.;
        // (Not on a cell face: see the note at the top.)
        Point<3>     p(0.0513, 0.0237, 0.1013);
        // Keep the others apart: spread along a direction other than dir.
        p[dir[w] == 2 ? 0 : 2] += (w - 2.) * 0.012;
        p[dir[w]]                 = wpos[w] - sign * (r + gap);
        seeds[w].position         = p;
        seeds[w].velocity[dir[w]] = sign * 1.;
        seeds[w].density_class    = 0;
      }
    dem.insert_particles(seeds);

    std::array<double, 5>       t_start, t_end, o_prev;
    std::array<Tensor<1, 3>, 5> impulse, previous;
    t_start.fill(-1.);
    t_end.fill(-1.);
    const auto overlap = [&](const unsigned int w, const Point<3> &x) {
      return r - std::abs(x[dir[w]] - wpos[w]);
    };
    for (unsigned int w = 0; w < 5; ++w)
      o_prev[w] = overlap(w, seeds[w].position);
    double t_prev = 0.;
    while (t_prev < 2. * 3e-3 + 2. * t_c)
      {
        const double dt = test::step_once(dem);
        const double t  = dem.time();
        for (unsigned int w = 0; w < 5; ++w)
          {
            const double o = overlap(w, dem.positions()[test::index_of(dem, w)]);
            if (o_prev[w] <= 0. && o > 0.)
              t_start[w] = t_prev + (t - t_prev) * (-o_prev[w]) / (o - o_prev[w]);
            if (o_prev[w] > 0. && o <= 0.)
              t_end[w] = t_prev + (t - t_prev) * o_prev[w] / (o_prev[w] - o);
            o_prev[w] = o;
            // The solver's wall numbering: 0, 1 (x), 2 floor, 3, 4 (y).
            impulse[w] += 0.5 * dt * (previous[w] + dem.wall_force(w));
            previous[w] = dem.wall_force(w);
          }
        t_prev = t;
      }
    for (unsigned int w = 0; w < 5; ++w)
      {
        std::cout << "--- wall " << w << ": " << name[w] << std::endl;
        const unsigned int  i  = test::index_of(dem, w);
        const Tensor<1, 3> &v  = dem.velocities()[i];
        const Tensor<1, 3>  dp = m * (v - seeds[w].velocity);
        test::report("contact began and ended",
                     t_start[w] > 0. && t_end[w] > t_start[w]);
        test::check_relative("rebound/impact speed ratio (tolerance: the "
                             "discretisation bound)",
                             -v[dir[w]] / seeds[w].velocity[dir[w]], e, bound);
        test::check_relative("contact duration [s]", t_end[w] - t_start[w], t_c,
                             2e-2);
        test::check_vector("wall impulse [N s]", impulse[w], Tensor<1, 3>(-dp),
                           1e-10);
        Tensor<1, 3> off_normal = v - seeds[w].velocity;
        off_normal[dir[w]]      = 0.;
        test::check_bound("|velocity change off the normal| [m/s]",
                          off_normal.norm(), 1e-14);
      }
  }

  {
    std::cout << "=== 3. sliding oblique impact on the floor, friction 0.1"
              << std::endl;
    test::Bed<3>  bed(width, height, depth, cells);
    DEMParameters prm                    = ref;
    prm.contact_law.friction_coefficient = 0.1;
    DEMSolver<3> dem(bed.tria, bed.mapping, bed.geometry, prm, Tensor<1, 3>(), 20.);
    const double mu = 0.1, v_n = 1., v_t0 = 2.;
    Tensor<1, 3> t_hat, n, z_cross_t;
    t_hat[0]     = 0.6;
    t_hat[1]     = 0.8;
    n[2]         = -1.;
    z_cross_t[0] = -0.8;
    z_cross_t[1] = 0.6;
    ParticleSeed<3> s;
    s.position      = Point<3>(0.03, 0.01, r + 1e-3);
    s.velocity      = v_t0 * t_hat;
    s.velocity[2]   = -v_n;
    s.density_class = 0;
    dem.insert_particles({s});
    const double I      = m * prm.diameter * prm.diameter / 10.;
    const auto   q_of   = [&](const Tensor<1, 3> &w, const Tensor<1, 3> &v) {
      return I * w - m * r * cross_product_3d(n, v);
    };
    const Tensor<1, 3> q0      = q_of(Tensor<1, 3>(), s.velocity);
    double             q_error = 0.;
    while (dem.time() < 2e-3)
      {
        test::step_once(dem);
        q_error = std::max(q_error, (q_of(dem.angular_velocities()[0],
                                          dem.velocities()[0]) -
                                     q0)
                                        .norm() /
                                      q0.norm());
      }
    const Tensor<1, 3> &v  = dem.velocities()[0];
    const Tensor<1, 3> &w  = dem.angular_velocities()[0];
    const double        dv = mu * (1. + e) * v_n;
    Tensor<1, 3>        v_t_ref = (v_t0 - dv) * t_hat;
    Tensor<1, 3>        v_t     = v;
    v_t[2]                      = 0.;
    test::check_vector("tangential velocity [m/s]", v_t, v_t_ref, 2e-2);
    test::check_vector("r omega [m/s]", r * w, 2.5 * dv * z_cross_t, 2e-2);
    test::check_bound("relative change of I omega - m r (n x v)", q_error, 1e-12);
  }

  {
    std::cout << "=== 4. random insertion" << std::endl;
    test::Bed<3>  bed(width, height, depth, cells, 0.02);
    DEMParameters prm      = ref;
    prm.densities          = {1400., 2700.};
    prm.number_per_density = 30;
    const auto   seeds     = random_particle_seeds<3>(bed.geometry, prm);
    const double layer =
      std::max(60. * 4. / 3. * M_PI * r * r * r /
                 (width * depth * prm.insertion_volume_fraction),
               2. * prm.diameter);
    std::array<unsigned int, 2> count{{0, 0}};
    double                      min_dist = 1e300;
    bool                        inside   = true;
    for (unsigned int a = 0; a < seeds.size(); ++a)
      {
        ++count[seeds[a].density_class];
        const Point<3> &p = seeds[a].position;
        inside = inside && p[0] >= r && p[0] <= width - r && p[1] >= r &&
                 p[1] <= depth - r && p[2] >= 0.02 + r && p[2] <= 0.02 + layer - r;
        for (unsigned int b = 0; b < a; ++b)
          min_dist = std::min(min_dist, (p - seeds[b].position).norm());
      }
    std::cout << "layer height " << std::setprecision(6) << layer << " m" << std::endl;
    test::report("30 particles per class", count[0] == 30 && count[1] == 30);
    test::check_bound("smallest centre distance / d", min_dist / prm.diameter, 1.,
                      false, 6);
    test::report("all inside the layer above the static bed", inside);
    Tensor<1, 3> g;
    g[2] = -9.81;
    DEMSolver<3> dem(bed.tria, bed.mapping, bed.geometry, prm, g, 20.);
    dem.insert_particles(seeds);
    dem.advance_to(0.01);
    test::report("all in the DEM after 0.01 s of fall", dem.n_particles() == 60);
  }

  std::cout << (test::n_failed() == 0 ? "all checks passed" : "SOME CHECKS FAILED")
            << std::endl;
  return test::n_failed() == 0 ? 0 : 1;
}

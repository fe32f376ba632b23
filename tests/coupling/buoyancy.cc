// Buoyancy is the emulsion's weight (doc/theory/momentum_budget.md): three
// coarse particles (3 mm, 2500 kg/m^3, about as dense as the emulsion, so
// they hardly move) in the gently fluidized column of
// tests/continuum/uniform_emulsion on 10 mm cells, at 1.5 cells above the
// distributor, at 6 cm and at 12 cm. Over 0.3-0.8 s the mean pressure force
// on each (-V grad p averaged with the deposit kernel, doc/theory/coupling.md)
// must equal the local mixture density over rho_p,
// (eps_m rho_m + eps_g rho_g + eps_p rho_p)/rho_p, times its weight within
// 2 %, with the mean fractions at the particle: the pressure gradient of a
// suspension carries the weight of the mixture. (The particle's own eps_p
// belongs in it: the particle displaces the medium around itself, by some
// 2 % here, but not the pressure gradient, which the surrounding emulsion
// sets.)

#include <deal.II/numerics/vector_tools.h>

#include "coupling_test_tools.h"

int
main(int argc, char **argv)
{
  using namespace dealii;
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const std::vector<double> heights = {0.015, 0.06, 0.12};
  std::vector<flotsam::dem::ParticleSeed<2>> seeds;
  for (unsigned int k = 0; k < heights.size(); ++k)
    seeds.push_back({Point<2>(0.025 * (k + 1), heights[k]), Tensor<1, 2>(), {}, 0});
  test::CoupledBed<2> bed(test::gently_fluidized_emulsion(10) + R"(
    subsection particles
      set diameter           = 3e-3
      set densities          = 2500
      set number per density = 0
      set slab thickness     = 3e-3
    end
  )",
                          seeds);
  const double rho_p = 2500., rho_m = bed.prm.fluid.medium.density,
               rho_g = bed.prm.fluid.gas.density;
  const double weight = rho_p * M_PI * std::pow(3e-3, 3) / 6. * 9.81;

  std::map<unsigned long long, double> force_sum, expected_sum, start_height;
  double duration = 0., dt = 2e-4;
  while (bed.time < 0.8 - 1e-12)
    {
      dt = bed.step(std::min(dt, 0.8 - bed.time));
      if (bed.time > 0.3)
        {
          for (unsigned int i = 0; i < bed.dem->n_local(); ++i)
            {
              const auto   id = bed.dem->ids()[i];
              const auto  &x  = bed.dem->positions()[i];
              const double em = VectorTools::point_value(
                bed.continuum->scalar_dof_handler(), bed.continuum->medium_fraction(), x);
              const double ep = VectorTools::point_value(
                bed.continuum->scalar_dof_handler(),
                bed.continuum->particle_sources().eps_p, x);
              force_sum[id] += bed.coupling->particle_forces().at(id).pressure[1] * dt;
              expected_sum[id] +=
                (em * rho_m + (1. - em - ep) * rho_g + ep * rho_p) / rho_p * dt;
              if (!start_height.count(id))
                start_height[id] = x[1];
            }
          duration += dt;
        }
      dt = std::min(dt * 1.2, 1e-3);
    }
  for (unsigned int i = 0; i < bed.dem->n_local(); ++i)
    {
      const auto id = bed.dem->ids()[i];
      test::out() << "particle at y = " << std::setprecision(3)
                  << start_height[id] << " m at 0.3 s, " << bed.dem->positions()[i][1]
                  << " m at 0.8 s" << std::endl;
      test::check_relative("  mean pressure force / weight vs mixture density / rho_p",
                           force_sum[id] / duration / weight,
                           expected_sum[id] / duration, 0.02);
    }
  return test::exit_code();
}

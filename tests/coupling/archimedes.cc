// Archimedes check (doc/verification.md, coupling): in a gently fluidized
// medium (4200 kg/m^3 at eps_m ~ 0.5, an emulsion of about 2100 kg/m^3), a
// coal particle of 1400 kg/m^3 rises and one of 3500 kg/m^3 sinks. Both
// start at rest at mid-height of the bed, side by side. The buoyancy is
// the pressure force -V grad p of (M12): the gas pressure gradient carries
// the weight of the fluidized medium. Checked: after 1 s the light one is
// at least 1 cm higher than it started and the heavy one at least 1 cm
// lower. (A 2700 kg/m^3 particle, only ~10 % heavier than this barely
// fluidized emulsion, rose 2 cm in 1.5 s with the circulating medium.)

#include "coupling_test_tools.h"

int
main(int argc, char **argv)
{
  using namespace dealii;
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const double y0 = 0.07, T = 1.;
  test::CoupledBed<2> bed(
    test::gently_fluidized_column + R"(
    subsection particles
      set diameter           = 6.7e-3
      set densities          = 1400, 3500
      set number per density = 0
      set slab thickness     = 6.7e-3
    end
  )",
    {{Point<2>(0.03, y0), Tensor<1, 2>(), {}, 0}, {Point<2>(0.07, y0), Tensor<1, 2>(), {}, 1}});

  double dt = 2e-4;
  while (bed.time < T - 1e-12)
    dt = std::min(bed.step(std::min(dt, T - bed.time)) * 1.2, 1e-3);

  double height[2] = {0., 0.};
  for (unsigned int i = 0; i < bed.dem->n_local(); ++i)
    height[bed.dem->density_classes()[i]] = bed.dem->positions()[i][1];
  for (double &h : height)
    h = Utilities::MPI::sum(h, MPI_COMM_WORLD);
  test::out() << std::setprecision(2) << "heights after " << T << " s [m]: 1400 kg/m^3 " << height[0]
              << ", 3500 kg/m^3 " << height[1] << " (start " << y0 << ")" << std::endl;
  test::check_above("rise of the 1400 kg/m^3 particle [m]", height[0] - y0, 0.01, 1);
  test::check_above("fall of the 3500 kg/m^3 particle [m]", y0 - height[1], 0.01, 1);
  return test::exit_code();
}

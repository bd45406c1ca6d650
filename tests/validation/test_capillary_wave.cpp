// The capillary wave of VALIDATION.md "Flow", inviscid (inputs/validation/capillary_wave_2d.opts):
// a0 = 0.01, wavelength 1 on a liquid layer in a 2 x 2 box, rho 1 / 1, gamma 1, 32 cells per
// wavelength, two periods. The interface meets the side walls: fits there see the particles'
// mirror images (region_surfaces.cpp); without them the wave's ends drove flow along the
// walls and the run blew up within two periods (kinetic energy 1.0 J/m against 2e-3).
//
// Asserted: inviscid flow cannot gain energy; the total (energy.csv) may rise by no more than
// a quarter of the wave's energy E_osc = gamma L (a0 k)^2 / 4 (L = 2 the box width), as for
// the oscillating drop. Printed: the RMS error of the mode amplitude a(t) = integral of
// eta cos(k x) dx over the box (eta from the smoothed liquid fraction of each column) against
// a0 cos(omega0 t), omega0^2 = gamma k^3 / (rho1 + rho2), in units of a0. Basilisk's viscous
// figures against Prosperetti's solution (0.0069 at 32 points per wavelength) are the bar of
// VALIDATION.md; ours, inviscid, is 0.070 here (0.097 with the fits' curvature bias and
// smoothing left on) and stays open (issue 5).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "mlsls/app/simulation.hpp"
#include "support/test_support.hpp"

namespace mlsls {
namespace {

// a(t): the cos(k x) mode of the liquid layer's height over the box.
double wave_amplitude(const Simulation& simulation, long liquid) {
  const Grid& grid = simulation.grid();
  const std::vector<double> chi = testing::gather_natural(grid.cell_dm(), simulation.chi());
  const std::vector<double> phi = testing::gather_natural(grid.cell_dm(), simulation.phi());
  const long nx = grid.cells()[0], ny = grid.cells()[1];
  const double h = grid.h(), eps = 1.5 * h, width = nx * h;
  double amplitude = 0.0;
  for (long i = 0; i < nx; ++i) {
    double height = 0.0;  // liquid height of the column above the bottom wall
    for (long j = 0; j < ny; ++j) {
      const long c = j * nx + i;
      const double s = std::lround(chi[c]) == liquid ? phi[c] : -phi[c];  // signed distance
      height += smoothed_heaviside(-s, eps) * h;
    }
    const double eta = height - 0.5 * ny * h;  // the layer fills the lower half
    amplitude += 2.0 / width * eta * std::cos(2.0 * M_PI * (i + 0.5) * h) * h;
  }
  return amplitude;
}

TEST(CapillaryWave, InviscidWaveGainsNoEnergy2D) {
  const double a0 = 0.01, k = 2.0 * M_PI, gamma = 1.0, width = 2.0;
  const double omega = std::sqrt(gamma * k * k * k / 2.0);
  const Parameters p = testing::parameters_from(
      "-options_file " MLSLS_SOURCE_DIR
      "/inputs/validation/capillary_wave_2d.opts -output_every 0 -output_dir " +
      testing::scratch_directory("capillary_wave"));
  Simulation simulation(PETSC_COMM_WORLD, p);
  simulation.initialize();
  long liquid = -1;
  for (const Region& r : simulation.regions().rows())
    if (r.phase == Phase::liquid) liquid = r.id;
  ASSERT_GE(liquid, 0);
  const double oscillation = gamma * width * (a0 * k) * (a0 * k) / 4.0;
  const double initial = simulation.energy().total();
  double largest_gain = -1e300, squared_error = 0.0;
  long samples = 0;
  while (simulation.time() < p.end_time * (1.0 - 1e-12)) {
    simulation.step();
    largest_gain = std::max(largest_gain, simulation.energy().total() - initial);
    const double error = wave_amplitude(simulation, liquid) - a0 * std::cos(omega * simulation.time());
    squared_error += error * error;
    ++samples;
  }
  const double rms = std::sqrt(squared_error / static_cast<double>(samples)) / a0;
  PetscPrintf(PETSC_COMM_WORLD,
              "capillary wave 2D, 32 cells per wavelength, %d steps to t = %.3f s: wave energy "
              "%.4e J/m, largest gain %+.4e (%+.3f E_osc); amplitude RMS error %.4f a0 against "
              "a0 cos(omega0 t)\n",
              static_cast<int>(simulation.step_index()), simulation.time(), oscillation,
              largest_gain, largest_gain / oscillation, rms);
  EXPECT_LT(largest_gain, 0.25 * oscillation);
}

}  // namespace
}  // namespace mlsls

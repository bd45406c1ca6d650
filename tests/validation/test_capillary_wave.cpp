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
// VALIDATION.md, which the viscous wave below is measured against; inviscid, against the
// cosine, it is 0.070 here (0.097 with the fits' curvature bias and smoothing left on).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "mlsls/app/simulation.hpp"
#include "mlsls/scene/capillary_wave.hpp"
#include "support/test_support.hpp"

namespace mlsls {
namespace {

// The wave's liquid layer (-1 if none).
long liquid_region(const Simulation& simulation) {
  for (const Region& r : simulation.regions().rows())
    if (r.phase == Phase::liquid) return r.id;
  return -1;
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
  const long liquid = liquid_region(simulation);
  ASSERT_GE(liquid, 0);
  const double oscillation = gamma * width * (a0 * k) * (a0 * k) / 4.0;
  const double initial = simulation.energy().total();
  double largest_gain = -1e300, squared_error = 0.0;
  long samples = 0;
  while (simulation.time() < p.end_time * (1.0 - 1e-12)) {
    simulation.step();
    largest_gain = std::max(largest_gain, simulation.energy().total() - initial);
    const double error =
        capillary_wave_mode(simulation.grid(), simulation.chi(), simulation.phi(), liquid, k) -
        a0 * std::cos(omega * simulation.time());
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

// The reference itself: released from rest (a(0) = a0, a'(0) = 0), and the inviscid wave
// as the viscosity vanishes; the Faddeeva function against Abramowitz & Stegun's table 7.9
// (w(1 + i)) and its reflection below the real axis.
TEST(CapillaryWave, ProsperettisSolutionStartsFromRestAndTendsToTheInviscidWave) {
  const std::complex<double> w = faddeeva({1.0, 1.0});
  EXPECT_NEAR(w.real(), 0.30474420525691, 1e-13);
  EXPECT_NEAR(w.imag(), 0.20821893820283, 1e-13);
  const std::complex<double> z(0.3, -0.7), reflected = 2.0 * std::exp(-z * z) - faddeeva(-z);
  EXPECT_NEAR(std::abs(faddeeva(z) - reflected), 0.0, 1e-13);
  const double k = 2.0 * M_PI, omega = std::sqrt(k * k * k / 2.0);
  const CapillaryWave viscous{k, 0.0182571749236, 1.0, 1.0, 1.0};
  EXPECT_NEAR(capillary_wave_amplitude(viscous, 0.0), 1.0, 1e-12);
  const double dt = 1e-6;  // a(dt) - a(0) = a''(0) dt^2 / 2 from rest
  EXPECT_NEAR(capillary_wave_amplitude(viscous, dt) - 1.0, 0.0, omega * omega * dt * dt);
  // Viscosity damps: after 25 radians the wave lies well inside the inviscid one.
  const double t = 2.2426211256;
  const double a = capillary_wave_amplitude(viscous, t);
  EXPECT_LT(std::fabs(a), std::fabs(std::cos(omega * t)));
  // The vortex layer between the two fluids damps as sqrt(nu): a - cos(omega0 t) = -18.75
  // sqrt(nu) at omega0 t = 25 (2e-5 at nu = 1e-12), so the limit is taken at nu = 1e-16.
  const CapillaryWave faint{k, 1e-16, 1.0, 1.0, 1.0};
  for (double s : {0.1, 0.5, 1.0, 2.2426211256})
    EXPECT_NEAR(capillary_wave_amplitude(faint, s), std::cos(omega * s), 1e-6) << "t " << s;
}

// The viscous wave of inputs/validation/capillary_wave_viscous_2d.opts (Basilisk's capwave
// set-up, Crank-Nicolson viscosity) to omega0 t = 25 at 16 and 32 points per wavelength, the
// mode amplitude after every step against Prosperetti's solution: RMS 0.0152 and 0.0067 a0
// measured (2 ranks here), within Basilisk's 0.024 and 0.0069, the bars (VALIDATION.md).
struct ViscousWaveCase {
  long points_per_wavelength;
  double basilisk_rms;
};

TEST(CapillaryWave, ViscousWaveFollowsProsperettisSolutionWithinBasilisksError2D) {
  const double a0 = 0.01, k = 2.0 * M_PI;
  for (const ViscousWaveCase& c : {ViscousWaveCase{16, 0.024}, ViscousWaveCase{32, 0.0069}}) {
    const Parameters p = testing::parameters_from(
        "-options_file " MLSLS_SOURCE_DIR
        "/inputs/validation/capillary_wave_viscous_2d.opts "
        "-grid_cells " +
        std::to_string(2 * c.points_per_wavelength) + " -output_every 0 -output_dir " +
        testing::scratch_directory("capillary_wave_viscous"));
    const CapillaryWave exact{k, p.liquid_viscosity / p.liquid_density, p.surface_tension,
                              p.liquid_density, p.gas_density};
    Simulation simulation(PETSC_COMM_WORLD, p);
    simulation.initialize();
    const long liquid = liquid_region(simulation);
    ASSERT_GE(liquid, 0);
    CapillaryWaveError error(exact, liquid, a0);
    simulation.run([&](Simulation& s) { error.sample(s.grid(), s.chi(), s.phi(), s.time()); });
    const double rms = error.rms();
    PetscPrintf(PETSC_COMM_WORLD,
                "viscous capillary wave 2D, %ld points per wavelength, %d steps to t = %.4f s: "
                "amplitude RMS error %.4f a0 against Prosperetti (Basilisk %.4f)\n",
                c.points_per_wavelength, static_cast<int>(simulation.step_index()),
                simulation.time(), rms, c.basilisk_rms);
    EXPECT_LT(rms, c.basilisk_rms) << c.points_per_wavelength << " points per wavelength";
  }
}

}  // namespace
}  // namespace mlsls

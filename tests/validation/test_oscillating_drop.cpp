// The mode-2 oscillation of an inviscid 2D drop (VALIDATION.md "Flow"), from
// inputs/validation/oscillating_drop_2d.opts: r = R (1 + 0.05 cos 2 theta), R 0.1, gamma 1,
// D/h 12.8, density 1 inside and 1e-3 outside, for three periods; and at D/h 6.4 (last test).
//
// Asserted: inviscid flow cannot gain energy. The total E = kinetic + gamma * length
// (energy.csv) may only fall, through the scheme's damping; it may rise by no more than a
// quarter of the oscillation's energy E_osc (the surface energy above that of the circle of
// equal area), a little over twice the step-to-step noise of the marching-squares length.
// Clamped MacCormack (-velocity_limiter clamp) or curvature fits of radius 2
// (-curvature_mls_radius 2) gain several E_osc here and fail.
//
// Asserted too: the frequency within 1% of Lamb's omega^2 = (n^3 - n) gamma /
// ((rho_in + rho_out) R^3) (VALIDATION.md's bar at this D/h; Basilisk -0.42%), the period
// taken from the zero crossings of the drop's second moment, the integral of x^2 - y^2.
// It is +0.54% with the step's settle run to its tolerance (at most 8 passes, 1.9 a step);
// one pass a step once left it -2.2% slow (simulation.cpp, track_interfaces).
//
// Asserted last: the damping. The kinetic energy peaks twice a period; the rate fitted to
// the logarithm of its peaks (five in three periods) must stay below Basilisk's energy
// damping rate at this D/h, 0.91 per second (VALIDATION.md). Here it is -0.25 (-0.007 before
// the fit offset took the curvature's variation along the arc, grid_to_particles.cpp); with
// -velocity_extension 0 (one velocity for both phases, flow/velocity_extension.hpp) 3.37.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "mlsls/app/simulation.hpp"
#include "support/test_support.hpp"

namespace mlsls {
namespace {

// Integral of (x - c)^2 - (y - c)^2 over the drop (region 1): its mode-2 amplitude. Each
// cell counts H(-s), s the signed distance to the drop (phi_G inside it, -phi_G outside), H
// the smoothed Heaviside of half-width 1.5 h, as the region table's volumes do.
double second_moment(const Simulation& simulation) {
  const Grid& grid = simulation.grid();
  const std::vector<double> chi = testing::gather_natural(grid.cell_dm(), simulation.chi());
  const std::vector<double> phi = testing::gather_natural(grid.cell_dm(), simulation.phi());
  const long n = grid.cells()[0];
  const double h = grid.h(), eps = 1.5 * h;
  double moment = 0.0;
  for (long j = 0; j < n; ++j)
    for (long i = 0; i < n; ++i) {
      const long c = j * n + i;
      const double s = std::lround(chi[c]) == 1 ? phi[c] : -phi[c];
      const double heaviside = smoothed_heaviside(-s, eps);
      const double dx = (i + 0.5) * h - 0.5, dy = (j + 0.5) * h - 0.5;
      moment += heaviside * (dx * dx - dy * dy) * h * h;
    }
  return moment;
}

struct Oscillation {
  double energy = 0.0;        // E_osc, J/m
  double largest_gain = 0.0;  // largest rise of the total energy, J/m
  size_t crossings = 0;       // zero crossings of the second moment
  double omega_error = 0.0;   // omega / Lamb's - 1, from the crossings
  size_t peaks = 0;           // kinetic-energy peaks
  double damping = 0.0;       // fitted decay rate of the peaks, 1/s
};

// Three periods of the input's drop on `cells`^2 (D/h = 0.2 cells).
Oscillation oscillate(int cells, const std::string& name) {
  const double radius = 0.1, gamma = 1.0, rho_in = 1.0, rho_out = 1e-3, epsilon = 0.05;
  const double omega =
      std::sqrt(6.0 * gamma / ((rho_in + rho_out) * radius * radius * radius));
  const double period = 2.0 * M_PI / omega;
  const Parameters p = testing::parameters_from(
      "-options_file " MLSLS_SOURCE_DIR
      "/inputs/validation/oscillating_drop_2d.opts -output_every 0 -grid_cells " +
      std::to_string(cells) + " -end_time " +
      std::to_string(3.0 * period) + " -output_dir " +
      testing::scratch_directory(name));
  Simulation simulation(PETSC_COMM_WORLD, p);
  simulation.initialize();
  const Energy initial = simulation.energy();
  // The oscillation's energy: r = R (1 + eps cos 2 theta) has length 2 pi R (1 + eps^2) and
  // the area of a circle of radius R (1 + eps^2 / 4), so gamma 2 pi R (3/4) eps^2 to O(eps^4).
  // (Marching squares measure the initial length 0.15% short, about this much again: only
  // changes of E are compared.)
  const double oscillation = gamma * 2.0 * M_PI * radius * 0.75 * epsilon * epsilon;
  double largest_gain = -1e300;
  std::vector<double> times, moments, kinetic;
  times.push_back(0.0);
  moments.push_back(second_moment(simulation));
  kinetic.push_back(initial.kinetic);
  while (simulation.time() < p.end_time * (1.0 - 1e-12)) {
    simulation.step();
    const Energy energy = simulation.energy();
    largest_gain = std::max(largest_gain, energy.total() - initial.total());
    times.push_back(simulation.time());
    moments.push_back(second_moment(simulation));
    kinetic.push_back(energy.kinetic);
  }
  // Kinetic-energy peaks: the largest value in each half period, centred on the expected
  // peaks at (k + 1/2) half periods, refined by the parabola through it and its neighbours;
  // then the least-squares slope of log(peak) against time.
  std::vector<double> peak_times, log_peaks;
  for (double centre = 0.25 * period; centre + 0.25 * period <= times.back(); centre += 0.5 * period) {
    size_t best = 0;
    for (size_t i = 1; i + 1 < times.size(); ++i)
      if (std::fabs(times[i] - centre) < 0.25 * period && (best == 0 || kinetic[i] > kinetic[best]))
        best = i;
    if (best == 0) continue;
    const double t0 = times[best - 1], t1 = times[best], t2 = times[best + 1];
    const double k0 = kinetic[best - 1], k1 = kinetic[best], k2 = kinetic[best + 1];
    // Parabola through the three points (Lagrange form), its vertex.
    const double d01 = (k1 - k0) / (t1 - t0), d12 = (k2 - k1) / (t2 - t1);
    const double a = (d12 - d01) / (t2 - t0), b = d01 - a * (t0 + t1);
    const double vertex = a < 0.0 ? std::clamp(-b / (2.0 * a), t0, t2) : t1;
    const double value = a < 0.0 ? k1 + d01 * (vertex - t1) + a * (vertex - t0) * (vertex - t1) : k1;
    peak_times.push_back(vertex);
    log_peaks.push_back(std::log(value));
  }
  double damping = 0.0;
  {
    const double n = static_cast<double>(peak_times.size());
    double st = 0, sl = 0, stt = 0, stl = 0;
    for (size_t i = 0; i < peak_times.size(); ++i) {
      st += peak_times[i], sl += log_peaks[i];
      stt += peak_times[i] * peak_times[i], stl += peak_times[i] * log_peaks[i];
    }
    damping = -(n * stl - st * sl) / (n * stt - st * st);
  }
  const Energy final_energy = simulation.energy();
  // Zero crossings of the moment about its mean, linearly interpolated.
  double mean = 0.0;
  for (double m : moments) mean += m / static_cast<double>(moments.size());
  std::vector<double> crossings;
  for (size_t i = 0; i + 1 < moments.size(); ++i) {
    const double a = moments[i] - mean, b = moments[i + 1] - mean;
    if (a * b < 0.0) crossings.push_back(times[i] + (times[i + 1] - times[i]) * a / (a - b));
  }
  const double measured_period =
      crossings.size() >= 2
          ? 2.0 * (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1)
          : 0.0;
  Oscillation result;
  result.energy = oscillation;
  result.largest_gain = largest_gain;
  result.crossings = crossings.size();
  result.omega_error = period / measured_period - 1.0;  // inf without two crossings
  result.peaks = peak_times.size();
  result.damping = damping;
  PetscPrintf(PETSC_COMM_WORLD,
              "oscillating drop 2D, D/h %.1f, ratio 1000, %d steps to t = %.4f s: oscillation energy "
              "%.4e J/m, largest gain %+.4e (%+.3f E_osc), final change %+.4e (%+.3f E_osc); "
              "%zu zero crossings, period %.5f s against Lamb's %.5f s (omega error %+.2f%%); "
              "kinetic-energy peaks %zu, damping %.3f /s\n",
              0.2 * cells, static_cast<int>(simulation.step_index()), simulation.time(), oscillation,
              largest_gain, largest_gain / oscillation, final_energy.total() - initial.total(),
              (final_energy.total() - initial.total()) / oscillation, crossings.size(),
              measured_period, period, 100.0 * result.omega_error, peak_times.size(), damping);
  return result;
}

TEST(OscillatingDrop, InviscidModeTwoGainsNoEnergyAtRatio1000_2D) {
  const Oscillation r = oscillate(64, "oscillating_drop");  // D/h 12.8, the input's
  EXPECT_LT(r.largest_gain, 0.25 * r.energy);
  ASSERT_GE(r.crossings, 5u);  // it oscillates: about six crossings in three periods
  EXPECT_LT(std::fabs(r.omega_error), 0.01);
  ASSERT_GE(r.peaks, 5u);
  EXPECT_LT(r.damping, 0.91);  // Basilisk's at D/h 12.8
}

// At D/h 6.4 the drop is 3.2 cells in radius and the bar is Basilisk's damping there, 1.99
// per second (VALIDATION.md; no frequency bar there: Basilisk is +1.4% off, this +3.6%).
// Measured 0.48 on 1, 2 and 4 ranks; 5.62 before the settle's fit offset took the curvature's
// variation along the arc (grid_to_particles.cpp). The frequency is held within 5% of
// Lamb's, a loose guard: +3.6% measured.
TEST(OscillatingDrop, InviscidModeTwoDampsLessThanBasiliskAtDOverH6_4) {
  const Oscillation r = oscillate(32, "oscillating_drop_coarse");
  EXPECT_LT(r.largest_gain, 0.25 * r.energy);
  ASSERT_GE(r.crossings, 5u);
  EXPECT_LT(std::fabs(r.omega_error), 0.05);
  ASSERT_GE(r.peaks, 5u);
  EXPECT_LT(r.damping, 1.99);
}

}  // namespace
}  // namespace mlsls

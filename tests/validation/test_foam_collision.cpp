// The default scene's four soap bubbles (inputs/four_bubbles_2d.opts, 128^2) with water's
// surface tension, 0.0728 N/m per side, and air's viscosity, 1.8e-5 Pa s, collided to t = 1 s.
// Inviscid, as the scene runs by default, this collision does not hold: the films tear at the
// outer junctions from t ~ 0.33 s, the total energy doubles (0.591 to 1.18 J/m by t = 0.98 s)
// and bubble 2 ends 9.7% over its volume (1 rank here, 2026-12-24). Air's viscosity smooths
// the vortex sheet along each film, as it smooths the capillary wave's (README).
//
// Asserted, from physics: a viscous flow with surface tension only loses energy, so the
// total (kinetic + surface, energy.csv) never rises above its start (measured: it falls from
// 0.591 to 0.510 J/m), a tenth of a percent allowed for the divergence control's work; and
// each bubble ends within VALIDATION.md's 0.1% volume drift of its target (measured: within
// 0.043%, the worst of any step 0.17% as the films form at t = 0.32 s).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mlsls/app/simulation.hpp"
#include "support/test_support.hpp"

namespace mlsls {
namespace {

constexpr double kEnergyRoundOff = 1e-3;  // relative
constexpr double kVolumeDriftBar = 1e-3;  // VALIDATION.md: drift below 0.1%

TEST(FourBubbles, WatersTensionWithAirsViscosityCollidesWithoutTearing2D) {
  const Parameters p = testing::parameters_from(
      "-options_file " MLSLS_SOURCE_DIR
      "/inputs/four_bubbles_2d.opts -surface_tension 0.0728 -gas_viscosity 1.8e-5 "
      "-output_every 0 -output_dir " +
      testing::scratch_directory("four_bubbles_water"));
  Simulation simulation(PETSC_COMM_WORLD, p);
  simulation.initialize();
  const double initial = simulation.energy().total();
  double highest = initial;
  while (simulation.time() < p.end_time * (1.0 - 1e-12)) {
    simulation.step();
    highest = std::max(highest, simulation.energy().total());
  }
  double worst_drift = 0.0;
  int bubbles = 0;
  for (const Region& r : simulation.regions().rows()) {
    if (r.id == 0) continue;  // the ambient
    ++bubbles;
    worst_drift = std::max(worst_drift, std::fabs(r.volume / r.target_volume - 1.0));
  }
  PetscPrintf(PETSC_COMM_WORLD,
              "four bubbles 2D, 128^2, gamma 0.0728, air's viscosity, %d steps to t = %.3f s: "
              "energy %.4f -> %.4f J/m (highest %.4f), %d bubbles, volumes within %.3f%%\n",
              static_cast<int>(simulation.step_index()), simulation.time(), initial,
              simulation.energy().total(), highest, bubbles, 100 * worst_drift);
  EXPECT_EQ(bubbles, 4);
  EXPECT_LE(highest, initial * (1.0 + kEnergyRoundOff));
  EXPECT_LT(worst_drift, kVolumeDriftBar);
}

}  // namespace
}  // namespace mlsls

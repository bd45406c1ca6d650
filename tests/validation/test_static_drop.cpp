// The static drop and bubble of VALIDATION.md "Flow" through the whole flow stage (-flow):
// MacCormack advection, surface-tension jumps from the MLS curvature, the variable-density
// projection, and the tracking moving with the computed velocity. A liquid drop (or a gas bubble in
// liquid) of radius R at D/h 25.6,
// density ratio 1000, no gravity, 200 steps. Bars: the Laplace jump gamma / R within 1%
// (VALIDATION.md, D/h 25.6), the drop's area kept within 0.1% (the volume drift bar
// over 1000 steps), and spurious currents bounded by what the curvature error explains, not
// growing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mlsls/app/simulation.hpp"
#include "mlsls/core/error.hpp"
#include "support/test_support.hpp"

namespace mlsls {
namespace {

// inside: the phase of the circle (liquid: a drop; gas: a bubble in liquid).
void check_static(const std::string& inside, const std::string& outside, const char* name) {
  const double radius = 0.2, gamma = 0.07, rho_liquid = 1000.0;
  const Parameters p = testing::parameters_from(
      "-flow -dim 2 -grid_cells 64 -scene primitives -scene_spheres 0.5,0.5,0.2 "
      "-scene_sphere_phase " +
      inside + " -scene_ambient_phase " + outside +
      " -liquid_density 1000 -gas_density 1 -surface_tension 0.07 -max_steps 200 -end_time 100 "
      "-output_every 0 -output_dir " +
      testing::scratch_directory(std::string("static_") + name));
  Simulation simulation(PETSC_COMM_WORLD, p);
  simulation.initialize();
  const double initial_area = simulation.regions()[1].volume;
  const double capillary_velocity = std::sqrt(gamma / (rho_liquid * radius));
  double first_half = 0.0, second_half = 0.0;  // largest |u| in each half of the run
  for (int step = 0; step < 200; ++step) {
    simulation.step();
    PetscReal speed = 0.0;
    MLSLS_CALL(VecNorm(simulation.face_velocity(), NORM_INFINITY, &speed));
    double& worst = step < 100 ? first_half : second_half;
    worst = std::max(worst, static_cast<double>(speed));
  }
  simulation.run();  // final output: refreshes the region table
  const std::vector<double> pressure =
      testing::gather_natural(simulation.grid().cell_dm(), simulation.pressure());
  const long n = 64;
  const double jump = pressure[(n / 2) * n + n / 2] - pressure[0];
  const double laplace_error = jump / (gamma / radius) - 1.0;
  const double area_change = simulation.regions()[1].volume / initial_area - 1.0;
  PetscPrintf(PETSC_COMM_WORLD,
              "static %s with -flow, 2D D/h 25.6, ratio 1000, 200 steps (t = %.2f s, %.3f "
              "capillary times): Laplace jump error %+.3e, area change %+.3e, max |u| %.3e / "
              "%.3e u_cap (first / second hundred steps)\n",
              name, simulation.time(),
              simulation.time() / std::sqrt(rho_liquid * radius * radius * radius / gamma),
              laplace_error, area_change, first_half / capillary_velocity,
              second_half / capillary_velocity);
  EXPECT_LT(std::fabs(laplace_error), 1e-2);
  EXPECT_LT(std::fabs(area_change), 1e-3);
  // Spurious currents: the Bernoulli speed sqrt(2 gamma dkappa / rho) of the pressure imbalance
  // left by a curvature error dkappa / kappa = 0.25% (the MLS fits' RMS error at D/h 25.6,
  // mlsls-bench curvature) is sqrt(0.005) = 0.071 u_cap.
  EXPECT_LT(second_half, std::sqrt(2.0 * 0.0025) * capillary_velocity);
  EXPECT_LT(second_half, 2.0 * first_half + 1e-12);  // bounded, not growing
}

TEST(StaticDrop, KeepsTheLaplaceJumpAndStaysAtRest2D) {
  check_static("liquid", "gas", "drop");
}

TEST(StaticBubble, KeepsTheLaplaceJumpAndStaysAtRest2D) {
  check_static("gas", "liquid", "bubble");
}

}  // namespace
}  // namespace mlsls

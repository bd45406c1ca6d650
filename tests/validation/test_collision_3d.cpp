// Two 3D soap bubbles meeting head-on, the 3D four bubbles' hard case (VALIDATION.md "Flow"): r =
// 0.15 m at 32^3 (4.8 cells), 0.5 m/s each, inviscid, through the forming of their film and their
// rebound to t = 1 s. A bubble's volume is conserved; the divergence control holds it within a few
// percent through the collision at this resolution (at worst 1.96% on 1 rank, 2026-12-23; the
// collision amplifies round-off, and 5.4%, 3.9% and 3.7% on 1, 2 and 4 ranks were seen before).
// The bar is 10%, so that this sensitivity does not decide it: before the gas regions' inside
// values were capped by the last step's indicator (levelset/particles_to_grid), the ambient's
// collapsed gap claimed the bubbles' cells and one bubble flooded the other, 3.3 times its volume
// at t = 0.67 s, 22 at 1 s.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "mlsls/app/simulation.hpp"
#include "support/test_support.hpp"

namespace mlsls {
namespace {

TEST(Collision3D, HeadOnBubblesKeepTheirVolumes) {
  const Parameters p = testing::parameters_from(
      "-dim 3 -grid_cells 32 -gas_density 1.2 -surface_tension 0.025 -scene primitives "
      "-scene_spheres 0.32,0.5,0.5,0.15,0.68,0.5,0.5,0.15 "
      "-scene_sphere_velocities 0.5,0,0,-0.5,0,0 -end_time 1 -output_every 0");
  Simulation simulation(PETSC_COMM_WORLD, p);
  simulation.initialize();
  double worst = 0.0, worst_time = 0.0;
  long worst_region = -1;
  while (simulation.time() < p.end_time * (1.0 - 1e-12)) {
    simulation.step();
    // The flow step refreshes the volumes for the divergence control.
    for (const Region& r : simulation.regions().rows()) {
      if (r.origin == "ambient") continue;
      const double error = std::fabs(r.volume / r.target_volume - 1.0);
      if (error > worst) worst = error, worst_time = simulation.time(), worst_region = r.id;
    }
  }
  int ranks = 1;
  MPI_Comm_size(PETSC_COMM_WORLD, &ranks);
  std::printf("3D bubbles head-on at 0.5 m/s, 32^3, %d ranks: %lld steps to t = %g s, worst "
              "bubble volume %+.2f%% off its target (region %ld, t = %.3f s)\n",
              ranks, static_cast<long long>(simulation.step_index()), simulation.time(),
              100.0 * worst, worst_region, worst_time);
  EXPECT_EQ(simulation.regions().size(), 3u);
  EXPECT_LT(worst, 0.10);
}

}  // namespace
}  // namespace mlsls

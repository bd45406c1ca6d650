// Hysing et al. (2009) rising bubble, case 1 (VALIDATION.md "With optional viscosity"):
// inputs/validation/rising_bubble_case1.opts at h = 1/40, the coarsest grid of the
// benchmark, to t = 3. The bars are widened to what h = 1/40 meets, about twice our error
// there (2 ranks here: c_min +0.61%, V_max -0.74% at t 0.934, y_c(3) +0.57%); h = 1/80
// meets the issue's own bars (0.5%, 0.5%, 0.3%), shown by `mlsls-bench rising_bubble`.
//   c_min within 1.2% of 0.9013, V_max within 1.5% of 0.2417 at t within 0.04 of 0.9213,
//   y_c(3) within 1.2% of 1.0813, and the bubble's volume within 0.1% (VALIDATION.md's
//   volume drift bar).
#include <gtest/gtest.h>

#include <cmath>

#include "mlsls/app/simulation.hpp"
#include "support/test_support.hpp"

namespace mlsls {
namespace {

TEST(RisingBubble, HysingCase1AtOneFortiethMeetsTheCoarseGridBars) {
  const Parameters p = testing::parameters_from(
      "-options_file " MLSLS_SOURCE_DIR
      "/inputs/validation/rising_bubble_case1.opts -grid_cells 40,80 -bubble_csv 0 "
      "-output_every 0 -output_dir " +
      testing::scratch_directory("rising_bubble_case1"));
  Simulation simulation(PETSC_COMM_WORLD, p);
  simulation.initialize();
  const double start = MPI_Wtime();
  const double volume0 = simulation.gas_body().volume;
  double c_min = 2.0, t_c_min = 0.0, v_max = -1.0, t_v_max = 0.0;
  GasBody body;
  while (simulation.time() < p.end_time * (1 - 1e-12)) {
    simulation.step();
    body = simulation.gas_body();
    if (body.circularity < c_min) c_min = body.circularity, t_c_min = simulation.time();
    if (body.velocity[1] > v_max) v_max = body.velocity[1], t_v_max = simulation.time();
  }
  const double c_error = c_min / 0.9013 - 1.0, v_error = v_max / 0.2417 - 1.0;
  const double y_error = body.centroid[1] / 1.0813 - 1.0, drift = body.volume / volume0 - 1.0;
  if (testing::rank() == 0)
    std::printf("Hysing case 1, h = 1/40, %d ranks: %lld steps in %.1f s; c_min %.5f at t %.3f "
                "(%+.2f%%), V_max %.5f at t %.3f (%+.2f%%), y_c(3) %.5f (%+.2f%%), volume "
                "%+.3f%%\n",
                testing::size(), static_cast<long long>(simulation.step_index()),
                MPI_Wtime() - start, c_min, t_c_min, 100 * c_error, v_max, t_v_max,
                100 * v_error, body.centroid[1], 100 * y_error, 100 * drift);
  EXPECT_NEAR(simulation.time(), 3.0, 1e-9);
  EXPECT_LT(std::fabs(c_error), 0.012);
  EXPECT_LT(std::fabs(v_error), 0.015);
  EXPECT_LT(std::fabs(t_v_max - 0.9213), 0.04);
  EXPECT_LT(std::fabs(y_error), 0.012);
  EXPECT_LT(std::fabs(drift), 1e-3);
}

}  // namespace
}  // namespace mlsls

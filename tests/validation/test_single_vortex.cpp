// LeVeque's single vortex (VALIDATION.md "Geometry"), inputs/validation/single_vortex.opts as
// a user runs it: a disk r 0.15 at (0.5, 0.75) in psi = sin^2(pi x) sin^2(pi y) cos(pi t / T)
// / pi, T = 8, 128^2. The disk winds into a spiral whose tail thins below a cell by t = T / 2,
// then unwinds; at t = T the exact shape is the initial disk. Bars: area change below 1%, the
// regions agreeing again once the disk is back (no vacuum or overlap cell at t = T), on 1, 2
// and 4 ranks (the fits sum in one order on any rank count, so all three runs are the same
// run; test_tracking checks that bitwise on the early stretch).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "mlsls/app/simulation.hpp"
#include "mlsls/scene/scene.hpp"
#include "mlsls/scene/shape_error.hpp"
#include "support/test_support.hpp"

namespace mlsls {
namespace {

// L1 shape error guard, in cells: 1.5 x ours at the time of writing (0.13 h: symmetric
// difference / perimeter, Enright et al. 2002). A regression guard, not a published bar.
constexpr double kShapeErrorGuard = 0.2;

TEST(SingleVortex, FullPeriodKeepsAreaWithinOnePercent) {
  const Parameters p = testing::parameters_from(
      "-options_file " MLSLS_SOURCE_DIR
      "/inputs/validation/single_vortex.opts -output_every 0 -output_dir " +
      testing::scratch_directory("single_vortex"));
  const Scene scene = make_scene(p);
  ASSERT_EQ(scene.primitives.size(), 1u);
  const Primitive& disk = scene.primitives[0];
  const ExactShape exact = [&](const std::array<double, 3>& x) {
    return disk.signed_distance(x, 2);
  };
  Simulation simulation(PETSC_COMM_WORLD, p);
  simulation.initialize();
  const double start = MPI_Wtime();
  const double initial_area = sharp_volume(simulation.grid(), simulation.chi(),
                                           simulation.level_sets()->view(), 1, 16);
  long long worst_vacuum = 0, worst_overlap = 0;
  while (simulation.time() < p.end_time * (1 - 1e-12)) {
    simulation.step();
    worst_vacuum = std::max(worst_vacuum, simulation.tracking_stats().vacuum_cells);
    worst_overlap = std::max(worst_overlap, simulation.tracking_stats().overlap_cells);
  }
  const TrackingStats& last = simulation.tracking_stats();
  const double final_area = sharp_volume(simulation.grid(), simulation.chi(),
                                         simulation.level_sets()->view(), 1, 16);
  const double difference = symmetric_difference(
      simulation.grid(), simulation.chi(), simulation.level_sets()->view(), 1, exact, 16);
  const double h = simulation.grid().h();
  const double shape_error = difference / boundary_measure(disk, 2);
  const double area_change = final_area / initial_area - 1.0;
  if (testing::rank() == 0)
    std::printf(
        "single vortex 128^2, %d ranks: %lld steps in %.1f s; sharp area %.6g -> %.6g (%+.3e); "
        "L1 shape error %.4g h; vacuum / overlap cells at t = T %lld / %lld, worst during the "
        "run %lld / %lld; %lld particles\n",
        testing::size(), static_cast<long long>(simulation.step_index()), MPI_Wtime() - start,
        initial_area, final_area, area_change, shape_error / h, last.vacuum_cells,
        last.overlap_cells, worst_vacuum, worst_overlap, last.particles);
  EXPECT_LT(std::fabs(area_change), 1e-2);  // VALIDATION.md: area change < 1%
  EXPECT_LT(shape_error, kShapeErrorGuard * h);
  EXPECT_EQ(last.vacuum_cells, 0);
  EXPECT_EQ(last.overlap_cells, 0);
}

}  // namespace
}  // namespace mlsls

// Zalesak's slotted disk (VALIDATION.md "Geometry"), inputs/validation/zalesak.opts as a user
// runs it: one full turn of solid rotation at 100^2, after which the exact shape is the
// initial one. Area kept within the 0.5% bar, the L1 shape error of Enright et al. (2002)
// (symmetric-difference area / initial perimeter) within a particle level set's, no vacuum
// or overlap cells, on 1, 2 and 4 ranks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "mlsls/app/simulation.hpp"
#include "mlsls/scene/scene.hpp"
#include "mlsls/scene/shape_error.hpp"
#include "support/test_support.hpp"

namespace mlsls {
namespace {

// L1 shape error bar, in cells: 1.5 x ours at the time of writing (0.036 h: a symmetric
// difference of 5.2 cell areas, of which 1.1 is already in the t = 0 level set), i.e. 7.9
// cell areas over the 144 h perimeter. Particle level sets at 100^2 (Enright et al. 2002)
// leave a few cell areas too; confirm against their table before treating this as a bar to
// beat rather than a regression guard.
constexpr double kShapeErrorBar = 0.055;

struct ZalesakRun {
  double initial_area = 0, final_area = 0, perimeter = 0, h = 1;
  double initial_difference = 0, final_difference = 0;  // symmetric differences, m^2
  long long worst_overlap = 0, worst_vacuum = 0, lost = 0, disagreeing = 0, particles = 0;
  PetscInt steps = 0;
  double seconds = 0;
};

// The disk's symmetric difference with the exact (initial) shape; after whole turns the
// rotation is the identity.
double difference_from_exact(const Simulation& simulation, const Primitive& disk) {
  const ExactShape exact = [&](const std::array<double, 3>& x) {
    return disk.signed_distance(x, 2);
  };
  return symmetric_difference(simulation.grid(), simulation.chi(), simulation.level_sets()->view(),
                              1, exact, 16);
}

ZalesakRun run(const std::string& options) {
  const Parameters p = testing::parameters_from(options);
  const Scene scene = make_scene(p);
  EXPECT_EQ(scene.primitives.size(), 1u);
  const Primitive& disk = scene.primitives[0];
  Simulation simulation(PETSC_COMM_WORLD, p);
  simulation.initialize();
  ZalesakRun result;
  const double start = MPI_Wtime();
  result.initial_area = simulation.regions()[1].volume;
  result.perimeter = boundary_measure(disk, 2);
  result.h = simulation.grid().h();
  result.initial_difference = difference_from_exact(simulation, disk);
  while (simulation.time() < p.end_time * (1 - 1e-12)) {
    simulation.step();
    const TrackingStats& s = simulation.tracking_stats();
    result.worst_overlap = std::max(result.worst_overlap, s.overlap_cells);
    result.worst_vacuum = std::max(result.worst_vacuum, s.vacuum_cells);
    result.lost += s.lost;
    result.disagreeing += s.disagreeing;
    result.particles = s.particles;
  }
  simulation.write_output();  // the last step's, which refreshes the region table
  result.final_area = simulation.regions()[1].volume;
  result.final_difference = difference_from_exact(simulation, disk);
  result.steps = simulation.step_index();
  result.seconds = MPI_Wtime() - start;
  return result;
}

TEST(Zalesak, OneTurnKeepsAreaAndShape) {
  const ZalesakRun r = run("-options_file " MLSLS_SOURCE_DIR
                           "/inputs/validation/zalesak.opts -output_every 0 -output_dir " +
                           testing::scratch_directory("zalesak"));
  const double area_change = r.final_area / r.initial_area - 1.0;
  const double shape_error = r.final_difference / r.perimeter;  // m, Enright's L1 error
  if (testing::rank() == 0)
    std::printf(
        "zalesak 100^2, %d ranks: %d steps in %.1f s; area %.6g -> %.6g (%+.3e); perimeter %.4g; "
        "symmetric difference %.4g (t = 0: %.4g) = %.3g cell areas; L1 shape error %.4g h; "
        "worst vacuum %lld, overlap %lld; lost %lld, disagreeing %lld; %lld particles\n",
        testing::size(), static_cast<int>(r.steps), r.seconds, r.initial_area, r.final_area,
        area_change, r.perimeter, r.final_difference, r.initial_difference,
        r.final_difference / (r.h * r.h), shape_error / r.h, r.worst_vacuum, r.worst_overlap,
        r.lost, r.disagreeing, r.particles);
  // The exact perimeter: arcs 15 (2 pi - 2 asin(2.5/15)), slot sides 2 (85 - 75 +
  // sqrt(15^2 - 2.5^2)) and top 5.
  const double exact_perimeter = 15 * (2 * M_PI - 2 * std::asin(2.5 / 15)) +
                                 2 * (85 - 75 + std::sqrt(15.0 * 15 - 2.5 * 2.5)) + 5;
  EXPECT_NEAR(r.perimeter, exact_perimeter, 1e-4 * exact_perimeter);
  EXPECT_LT(std::fabs(area_change), 5e-3);  // VALIDATION.md: area change < 0.5%
  // The t = 0 level set (exact distances at cell centres, bilinear between them) already
  // rounds the four slot corners: this is the floor any tracker starts from.
  EXPECT_LT(r.initial_difference / r.perimeter, 0.0125 * r.h);  // 0.008 h: 1.1 cell areas
  EXPECT_LT(shape_error, kShapeErrorBar * r.h);
  EXPECT_EQ(r.worst_overlap, 0);
  // Issue 4's bar. The count includes cells at the band's outer edge that hold a single slot
  // with phi ~ +r_N (the other region's |phi| fell just beyond the band): no region is
  // missing there, yet each counts as vacuum (1 or 2 such cells, in one step of eight).
  EXPECT_EQ(r.worst_vacuum, 0);
  EXPECT_EQ(r.lost, 0);
}

}  // namespace
}  // namespace mlsls

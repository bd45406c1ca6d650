// Soap-film equilibria (VALIDATION.md "Flow"): the Plateau junctions of the default scene
// (four soap bubbles in air, every junction angle within 2% of 120 degrees; the paper's
// Table 2 reaches 5.25%) and the double bubble (the wall's curvature within 2% of
// 1/r3 = 1/r2 - 1/r1, 120 degrees at the rim), measured by levelset/film_geometry.
//
// The runs (app/foam_equilibria): the four bubbles of inputs/four_bubbles_2d.opts collide
// inviscid to t = 1 s, then settle from that checkpoint with -gas_viscosity 0.005 Pa s (shape
// modes decay at about 4 nu / R^2 = 0.7 per second); the double bubbles of
// inputs/validation/double_bubble_2d.opts start at rest. Angles and curvatures are averaged
// from t = 2 s to 3 s every 20 steps.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "mlsls/app/foam_equilibria.hpp"
#include "mlsls/levelset/film_geometry.hpp"
#include "support/test_support.hpp"

namespace mlsls {
namespace {

constexpr double kAngleBar = 0.02;  // VALIDATION.md: every angle within 2% of 120 degrees
constexpr double kWallBar = 0.02;   // VALIDATION.md: the wall's curvature within 2%
// The double bubble's input takes the curvature fits' own bias on circles off
// (-curvature_remove_fit_bias; it is not in the equilibrium): its rim at 128^2 (small bubble
// 11.5 cells in radius) is then 1.15% (unequal) and 1.05% (equal) off 120 degrees, within the
// 2% bar; with the bias (the default elsewhere) 2.35% and 2.51%, first order in h.

// The standard 2D double bubble of outer radii r1 >= r2 centred in [0,1]^2 on an n^2 grid:
// bubble 2 bulges into bubble 1 through a wall of radius r3 = r1 r2 / (r1 - r2), the three
// arcs meeting at 120 degrees (centre distance d^2 = r1^2 + r2^2 - r1 r2). Particles every
// h/8 on each region's boundary arcs; chi from the cell centres.
struct ExactDoubleBubble {
  double r1, r2, r3;  // r3 infinite for equal bubbles
  InterfaceSnapshot snapshot;
};

ExactDoubleBubble exact_double_bubble(double r1, double r2, PetscInt n) {
  ExactDoubleBubble b{r1, r2, r1 == r2 ? INFINITY : r1 * r2 / (r1 - r2), {}};
  InterfaceSnapshot& s = b.snapshot;
  s.h = 1.0 / n;
  s.cells = {n, n};
  const double d = std::sqrt(r1 * r1 + r2 * r2 - r1 * r2);
  const std::array<double, 2> c1 = {0.5 - 0.5 * d, 0.5}, c2 = {0.5 + 0.5 * d, 0.5};
  const double px = c1[0] + (d * d + r1 * r1 - r2 * r2) / (2 * d);  // the junctions' x
  const double py = std::sqrt(r1 * r1 - (px - c1[0]) * (px - c1[0]));
  const double c3 = std::isinf(b.r3) ? 0.0 : px + std::sqrt(b.r3 * b.r3 - py * py);
  auto inside = [](const std::array<double, 2>& c, double r, double x, double y) {
    return std::hypot(x - c[0], y - c[1]) < r;
  };
  auto beyond_wall = [&](double x, double y) {  // bubble 2's side of the wall
    return std::isinf(b.r3) ? x > px : std::hypot(x - c3, y - 0.5) < b.r3;
  };
  for (PetscInt j = 0; j < n; ++j)
    for (PetscInt i = 0; i < n; ++i) {
      const double x = (i + 0.5) * s.h, y = (j + 0.5) * s.h;
      int region = 0;
      if (inside(c1, r1, x, y) && !beyond_wall(x, y)) region = 1;
      if (inside(c2, r2, x, y) && beyond_wall(x, y)) region = 2;
      s.chi.push_back(region);
    }
  auto add = [&](double x, double y, std::initializer_list<int> regions) {
    for (int r : regions) {
      s.point.push_back({x, y});
      s.region.push_back(r);
    }
  };
  const double step = s.h / 8;
  // Bubble 1's outer arc (left of the junctions), bubble 2's (right), and the wall.
  const double a1 = std::atan2(py, px - c1[0]), a2 = std::atan2(py, px - c2[0]);
  for (double a = a1; a < 2 * M_PI - a1; a += step / r1)
    add(c1[0] + r1 * std::cos(a), c1[1] + r1 * std::sin(a), {0, 1});
  for (double a = -a2; a < a2; a += step / r2)
    add(c2[0] + r2 * std::cos(a), c2[1] + r2 * std::sin(a), {0, 2});
  if (std::isinf(b.r3)) {
    for (double y = 0.5 - py; y < 0.5 + py; y += step) add(px, y, {1, 2});
  } else {
    const double a3 = std::atan2(py, px - c3);
    for (double a = a3; a < 2 * M_PI - a3; a += step / b.r3)
      add(c3 + b.r3 * std::cos(a), 0.5 + b.r3 * std::sin(a), {1, 2});
  }
  return b;
}

// The measurement itself reads exact geometry far inside the 2% bars: junction angles within
// 0.05 degrees (0.04% of 120; the bar is 2.4 degrees) and the arcs' radii within 0.1%.
TEST(FilmGeometry, ReadsTheExactDoubleBubble) {
  for (const double r2 : {0.1, 0.2}) {
    const ExactDoubleBubble exact = exact_double_bubble(0.2, r2, 128);
    const std::vector<Junction> junctions = plateau_junctions(exact.snapshot);
    ASSERT_EQ(junctions.size(), 2u) << "r2 " << r2;
    for (const Junction& j : junctions) {
      EXPECT_EQ(j.regions, (std::array<int, 3>{0, 1, 2}));
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(j.angle_degrees[k], 120.0, 0.05) << "r2 " << r2;
    }
    const CircleFit outer1 = fit_film_circle(exact.snapshot, 0, 1, junctions);
    const CircleFit outer2 = fit_film_circle(exact.snapshot, 0, 2, junctions);
    const CircleFit wall = fit_film_circle(exact.snapshot, 1, 2, junctions);
    EXPECT_NEAR(outer1.radius / exact.r1, 1.0, 1e-3);
    EXPECT_NEAR(outer2.radius / exact.r2, 1.0, 1e-3);
    EXPECT_NEAR(wall.curvature * exact.r1, exact.r1 / exact.r3, 1e-3);  // 0 when flat
  }
}

// Prints every averaged junction and asserts `expected` of them in every sample, each angle
// within `bar` of 120 degrees.
void check_junctions(const JunctionAverage& junctions, size_t expected, double bar,
                     const char* scene) {
  EXPECT_EQ(junctions.fewest_junctions(), expected) << scene;
  EXPECT_EQ(junctions.entries().size(), expected) << scene;
  for (const JunctionAverage::Entry& e : junctions.entries()) {
    EXPECT_EQ(e.samples, junctions.samples()) << scene;
    for (int k = 0; k < 3; ++k) {
      const double angle = e.mean_angle(k);
      if (testing::rank() == 0)
        std::printf("%s: junction (%.3f, %.3f) regions %d-%d-%d: region %d %.2f deg (%+.2f%%)\n",
                    scene, e.point[0], e.point[1], e.regions[0], e.regions[1], e.regions[2],
                    e.regions[k], angle, 100 * (angle / 120.0 - 1.0));
      EXPECT_LT(std::fabs(angle / 120.0 - 1.0), bar)
          << scene << ": region " << e.regions[k] << " at the junction of " << e.regions[0]
          << "-" << e.regions[1] << "-" << e.regions[2];
    }
  }
}

// The case's options with `extra`, writing to a fresh scratch directory (made once: the
// four bubbles' second leg restarts from the first one's checkpoint there).
CaseParameters case_parameters(const std::string& options, const std::string& scratch) {
  const std::string directory = testing::scratch_directory(scratch);
  return [=](const std::string& extra) {
    return testing::parameters_from(options + " -output_every 0 -output_dir " + directory + " " +
                                    extra);
  };
}

TEST(Plateau, SettledFourBubblesMeetAtOneHundredTwentyDegrees) {
  const SettledFoam foam = settle_four_bubbles(
      case_parameters("-options_file " MLSLS_SOURCE_DIR "/inputs/four_bubbles_2d.opts -flow",
                      "plateau_four_bubbles"),
      FoamTimes{});
  // Four outer junctions and four around the ambient pocket, each in every sample.
  check_junctions(foam.junctions, 8, kAngleBar, "four bubbles");
  if (testing::rank() == 0)
    std::printf("four bubbles settled, %d ranks: %d samples from t = 2 to 3 s, worst mean "
                "angle %.2f%% off 120 degrees, volumes within %.3f%%\n",
                testing::size(), foam.junctions.samples(), 100 * foam.junctions.worst_error(),
                100 * foam.worst_volume_drift);
  EXPECT_LT(foam.worst_volume_drift, 1e-3);  // VALIDATION.md: drift < 0.1%
}

SettledFoam double_bubble(const std::string& radii, const char* name) {
  const SettledFoam foam = settle_double_bubble(
      case_parameters("-options_file " MLSLS_SOURCE_DIR
                      "/inputs/validation/double_bubble_2d.opts -scene_double_bubble " + radii,
                      name),
      FoamTimes{});
  check_junctions(foam.junctions, 2, kAngleBar, name);
  if (testing::rank() == 0)
    std::printf("%s, %d ranks: %d samples from t = 2 to 3 s: kappa1 %.4f, kappa2 %.4f, kappa3 "
                "%.4f (kappa2 - kappa1 %.4f) 1/m; worst rim angle %.2f%% off 120 degrees, "
                "volumes within %.3f%%\n",
                name, testing::size(), foam.junctions.samples(), foam.kappa[0], foam.kappa[1],
                foam.kappa[2], foam.kappa[1] - foam.kappa[0], 100 * foam.junctions.worst_error(),
                100 * foam.worst_volume_drift);
  EXPECT_LT(foam.worst_volume_drift, 1e-3);
  return foam;
}

// Unequal bubbles (0.2 and 0.1 m, the wall flat at first): the wall bends to the pressure
// difference, 1/r3 = 1/r2 - 1/r1, within 2% of kappa3.
TEST(DoubleBubble, UnequalWallCurvatureIsTheDifferenceOfTheBubbles) {
  const SettledFoam foam = double_bubble("0.2,0.1", "double_bubble_unequal");
  const std::array<double, 3>& k = foam.kappa;
  EXPECT_LT(std::fabs((k[1] - k[0]) / k[2] - 1.0), kWallBar);
}

// Equal bubbles (0.15 m, at their equilibrium from the start): the wall stays flat, its
// curvature within 2% of the bubbles'.
TEST(DoubleBubble, EqualWallStaysFlat) {
  const SettledFoam foam = double_bubble("0.15,0.15", "double_bubble_equal");
  const std::array<double, 3>& k = foam.kappa;
  EXPECT_LT(k[2] / k[0], kWallBar);
  EXPECT_NEAR(k[1] / k[0], 1.0, kWallBar);
}

}  // namespace
}  // namespace mlsls

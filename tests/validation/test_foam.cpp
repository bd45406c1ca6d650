// Plateau junctions of the default scene (VALIDATION.md "Flow": four soap bubbles in air,
// every junction angle within 2% of 120 degrees; the paper's Table 2 reaches 5.25%).
//
// The four bubbles of inputs/four_bubbles_2d.opts collide inviscid to t = 1 s, as in the
// paper; by then their films and 8 junctions have formed, but the cluster still oscillates
// (angles off by up to 20%). A restart from that checkpoint with a settling viscosity
// (-gas_viscosity 0.005 Pa s: the shape modes decay at about 4 nu / R^2 = 0.7 per second)
// brings it to rest, and the angles are averaged from t = 2 s to 3 s over the outputs every
// 20 steps (the resting cluster still jitters by about 1.5 degrees with its spurious
// currents). Viscosity does not enter the equilibrium: Young-Laplace with equal film
// tensions gives 120 degrees whatever the path to rest.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "mlsls/app/simulation.hpp"
#include "mlsls/levelset/film_geometry.hpp"
#include "support/test_support.hpp"

namespace mlsls {
namespace {

constexpr double kAngleBar = 0.02;  // VALIDATION.md: every angle within 2% of 120 degrees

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

struct AveragedJunction {
  std::array<double, 2> point;
  std::array<int, 3> regions;
  std::array<double, 3> angle_sum = {0.0, 0.0, 0.0};
  int samples = 0;
};

TEST(Plateau, SettledFourBubblesMeetAtOneHundredTwentyDegrees) {
  const std::string directory = testing::scratch_directory("plateau_four_bubbles");
  const std::string scene = "-options_file " MLSLS_SOURCE_DIR
                            "/inputs/four_bubbles_2d.opts -flow -output_every 0 -output_dir " +
                            directory;
  std::string checkpoint;
  {
    Simulation collision(PETSC_COMM_WORLD, testing::parameters_from(scene + " -end_time 1"));
    collision.initialize();
    collision.run();
    char name[64];
    std::snprintf(name, sizeof name, "/checkpoint_%06lld.h5",
                  static_cast<long long>(collision.step_index()));
    checkpoint = directory + name;
  }
  const Parameters p = testing::parameters_from(
      scene + " -gas_viscosity 0.005 -end_time 3 -restart " + checkpoint);
  Simulation settling(PETSC_COMM_WORLD, p);
  settling.initialize();

  std::vector<AveragedJunction> junctions;
  int samples = 0;
  size_t fewest_junctions = 100;
  while (settling.time() < p.end_time * (1 - 1e-12)) {
    settling.step();
    if (settling.time() < 2.0 || settling.step_index() % 20 != 0) continue;
    const InterfaceSnapshot snapshot =
        gather_interfaces(settling.grid(), settling.chi(), settling.particles());
    const std::vector<Junction> found = plateau_junctions(snapshot);
    fewest_junctions = std::min(fewest_junctions, found.size());
    ++samples;
    for (const Junction& j : found) {
      AveragedJunction* match = nullptr;  // the same junction at an earlier sample
      for (AveragedJunction& a : junctions)
        if (a.regions == j.regions && std::hypot(a.point[0] - j.point[0],
                                                 a.point[1] - j.point[1]) < 4 * snapshot.h)
          match = &a;
      if (!match) {
        junctions.push_back({j.point, j.regions});
        match = &junctions.back();
      }
      for (int k = 0; k < 3; ++k) match->angle_sum[k] += j.angle_degrees[k];
      ++match->samples;
    }
  }

  // Four outer junctions and four around the ambient pocket, each in every sample.
  EXPECT_EQ(fewest_junctions, 8u);
  EXPECT_EQ(junctions.size(), 8u);
  double worst = 0.0;
  for (const AveragedJunction& a : junctions) {
    EXPECT_EQ(a.samples, samples);
    for (int k = 0; k < 3; ++k) {
      const double angle = a.angle_sum[k] / a.samples;
      const double error = std::fabs(angle / 120.0 - 1.0);
      worst = std::max(worst, error);
      if (testing::rank() == 0)
        std::printf("junction (%.3f, %.3f) regions %d-%d-%d: region %d %.2f deg (%+.2f%%)\n",
                    a.point[0], a.point[1], a.regions[0], a.regions[1], a.regions[2],
                    a.regions[k], angle, 100 * (angle / 120.0 - 1.0));
      EXPECT_LT(error, kAngleBar) << "region " << a.regions[k] << " at the junction of "
                                  << a.regions[0] << "-" << a.regions[1] << "-" << a.regions[2];
    }
  }
  if (testing::rank() == 0)
    std::printf("four bubbles settled, %d ranks: %d samples from t = 2 to 3 s, worst mean "
                "angle %.2f%% off 120 degrees\n",
                testing::size(), samples, 100 * worst);
  // The bubbles keep their volumes (divergence control; VALIDATION.md: drift < 0.1%).
  settling.run();  // at the end time already: the final output refreshes the region table
  for (size_t r = 1; r < settling.regions().size(); ++r)
    EXPECT_NEAR(settling.regions()[r].volume / settling.regions()[r].target_volume, 1.0, 1e-3)
        << "region " << r;
}

}  // namespace
}  // namespace mlsls

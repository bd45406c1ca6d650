// Scenes: chi and phi from primitives against closed-form distances, identical fields on any
// rank count, reproducible random packs, sphere files, and scenes that cannot be built.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <cmath>
#include <fstream>
#include <limits>

#include "mlsls/app/simulation.hpp"
#include "mlsls/core/error.hpp"
#include "mlsls/scene/scene.hpp"
#include "support/test_support.hpp"

namespace mlsls {
namespace {

struct SceneFields {
  std::vector<double> chi, phi, velocity;
  size_t regions = 0;
};

// Builds the scene of `options` on `comm` and returns its fields in natural order.
SceneFields build(const std::string& options, MPI_Comm comm) {
  const Parameters p = testing::parameters_from(options, comm);
  Grid grid(comm, p);
  Vec chi, phi, u;
  DMCreateGlobalVector(grid.cell_dm(), &chi);
  DMCreateGlobalVector(grid.cell_dm(), &phi);
  DMCreateGlobalVector(grid.face_dm(), &u);
  RegionTable regions;
  build_scene(make_scene(p), p, grid, regions, chi, phi, u);
  SceneFields f{testing::gather_natural(grid.cell_dm(), chi),
                testing::gather_natural(grid.cell_dm(), phi),
                testing::gather_natural(grid.face_dm(), u), regions.size()};
  VecDestroy(&chi);
  VecDestroy(&phi);
  VecDestroy(&u);
  return f;
}

std::string input_error(const std::string& options) {
  try {
    build(options, PETSC_COMM_WORLD);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Scene, FourBubblesLevelSetIsTheExactDistance) {
  const int n = 64;
  const SceneFields f = build("-grid_cells 64", PETSC_COMM_WORLD);
  ASSERT_EQ(f.regions, 5u);
  // The same four circles, computed here by brute force: centres 0.5 +- 0.18, radius 0.15.
  const double h = 1.0 / n, r = 0.15;
  const double centres[4][2] = {{0.32, 0.32}, {0.68, 0.32}, {0.32, 0.68}, {0.68, 0.68}};
  double worst = 0.0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = (i + 0.5) * h, y = (j + 0.5) * h;
      int inside = 0;
      double nearest = std::numeric_limits<double>::infinity();
      for (int b = 0; b < 4; ++b) {
        const double d = std::hypot(x - centres[b][0], y - centres[b][1]) - r;
        if (d < 0) inside = b + 1;
        nearest = std::min(nearest, d);
      }
      const double expected = inside ? nearest : -nearest;  // phi <= 0 in every region
      ASSERT_EQ(f.chi[j * n + i], inside) << "cell " << i << "," << j;
      worst = std::max(worst, std::fabs(f.phi[j * n + i] - expected));
    }
  EXPECT_LT(worst, 1e-14);
}

TEST(Scene, TankBoxAndBubbleDistances) {
  // Liquid below y = 0.5 with a bubble in it and a liquid box (drop) above it.
  const int n = 40;
  const SceneFields f = build(
      "-grid_cells 40 -scene primitives -scene_liquid_below 0.5 -scene_boxes 0.1,0.7,0.3,0.9 "
      "-scene_spheres 0.5,0.25,0.1",
      PETSC_COMM_WORLD);
  ASSERT_EQ(f.regions, 4u);  // ambient, tank, box, bubble
  const double h = 1.0 / n;
  double worst = 0.0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = (i + 0.5) * h, y = (j + 0.5) * h;
      const double bubble = std::hypot(x - 0.5, y - 0.25) - 0.1;
      const double dx = std::max({0.1 - x, x - 0.3, 0.0}), dy = std::max({0.7 - y, y - 0.9, 0.0});
      const double box_outside = std::hypot(dx, dy);
      const bool in_box = x > 0.1 && x < 0.3 && y > 0.7 && y < 0.9;
      int region = 0;
      double expected = 0.0;
      if (bubble < 0) {
        region = 3;
        expected = bubble;
      } else if (in_box) {
        region = 2;
        expected = -std::min({x - 0.1, 0.3 - x, y - 0.7, 0.9 - y});
      } else if (y < 0.5) {
        region = 1;
        expected = -std::min(0.5 - y, bubble);
      } else {
        expected = -std::min(y - 0.5, box_outside);
      }
      ASSERT_EQ(f.chi[j * n + i], region) << "cell " << i << "," << j;
      worst = std::max(worst, std::fabs(f.phi[j * n + i] - expected));
    }
  EXPECT_LT(worst, 1e-14);
}

// The same scene built on all ranks and on rank 0 alone must agree exactly.
void check_rank_independence(const std::string& options) {
  const SceneFields parallel = build(options, PETSC_COMM_WORLD);
  if (testing::rank() == 0) {
    const SceneFields serial = build(options, PETSC_COMM_SELF);
    EXPECT_EQ(parallel.chi, serial.chi) << options;
    EXPECT_EQ(parallel.phi, serial.phi) << options;
    EXPECT_EQ(parallel.velocity, serial.velocity) << options;
  }
}

TEST(Scene, FieldsDoNotDependOnTheRankCount) {
  check_rank_independence("-grid_cells 48");
  check_rank_independence("-dim 3 -grid_cells 20");
  check_rank_independence(
      "-dim 3 -grid_cells 24 -scene random_pack -scene_bubbles 40 -scene_radius_min 0.04 "
      "-scene_radius_max 0.08 -scene_liquid_below 0.8");
}

// A face between a cell of a moving liquid disk and one of the gas at rest starts with its
// two cells' momentum, theta rho_l v / (theta rho_l + (1 - theta) rho_g), theta the lower
// cell's share of the face by the exact distances (the projection's density mixing); faces
// with both cells on one side take that side's velocity. Fails with the velocity at the face
// centre, which gave the interface faces outside the disk the gas's zero (the translating
// drop started 2% slow). The same on any rank count.
TEST(Scene, InterfaceFacesStartWithTheirCellsMomentum) {
  const int n = 32;
  const double r = 0.2, v[2] = {0.3, -0.7}, rho_l = 1000.0, rho_g = 1.2, h = 1.0 / n;
  const std::string options =
      "-grid_cells 32 -scene primitives -scene_spheres 0.5,0.5,0.2 "
      "-scene_sphere_velocities 0.3,-0.7 -scene_sphere_phase liquid -scene_ambient_phase gas "
      "-liquid_density 1000 -gas_density 1.2";
  const SceneFields f = build(options, PETSC_COMM_WORLD);
  ASSERT_EQ(f.velocity.size(), 2u * (n + 1) * (n + 1));
  // Signed distance to the circle at cell (i, j)'s centre, < 0 inside.
  auto distance = [&](int i, int j) {
    return std::hypot((i + 0.5) * h - 0.5, (j + 0.5) * h - 0.5) - r;
  };
  double worst = 0.0;
  int mixed = 0;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      for (int c = 0; c < 2; ++c) {
        const int index[2] = {i, j};
        if (index[1 - c] == n) continue;                  // no face there
        if (index[c] == 0 || index[c] == n) continue;     // walls: zero normal velocity
        const int li = c == 0 ? i - 1 : i, lj = c == 1 ? j - 1 : j;
        const double d_L = distance(li, lj), d_U = distance(i, j);
        double expected = 0.0;
        if ((d_L < 0) == (d_U < 0)) {
          expected = d_L < 0 ? v[c] : 0.0;
        } else {
          ++mixed;
          const double theta = std::fabs(d_L) / (std::fabs(d_L) + std::fabs(d_U));
          const double m_L = theta * (d_L < 0 ? rho_l : rho_g);
          const double m_U = (1.0 - theta) * (d_U < 0 ? rho_l : rho_g);
          expected = ((d_L < 0 ? m_L : m_U) * v[c]) / (m_L + m_U);
        }
        worst = std::max(worst, std::fabs(f.velocity[2 * (i + (n + 1) * j) + c] - expected));
      }
  EXPECT_GT(mixed, 40);  // the interface crosses about (2 pi r / h) (4 / pi) = 51 faces (48)
  EXPECT_LT(worst, 1e-12);
  check_rank_independence(options);
}

TEST(Scene, RandomPackIsReproducibleAndNonOverlapping) {
  const std::array<double, 3> lo = {0, 0, 0}, hi = {1, 1, 1};
  const double gap = 0.002;
  const auto a = random_pack(3, 2000, 42, 0.01, 0.03, gap, lo, hi, Phase::gas);
  const auto b = random_pack(3, 2000, 42, 0.01, 0.03, gap, lo, hi, Phase::gas);
  const auto c = random_pack(3, 2000, 43, 0.01, 0.03, gap, lo, hi, Phase::gas);
  ASSERT_EQ(a.size(), 2000u);
  EXPECT_NE(a[0].centre, c[0].centre);
  double least_gap = std::numeric_limits<double>::infinity();
  for (size_t s = 0; s < a.size(); ++s) {
    EXPECT_EQ(a[s].centre, b[s].centre);
    EXPECT_EQ(a[s].radius, b[s].radius);
    for (int d = 0; d < 3; ++d) {
      EXPECT_GE(a[s].centre[d] - a[s].radius, gap - 1e-15);
      EXPECT_LE(a[s].centre[d] + a[s].radius, 1.0 - gap + 1e-15);
    }
    for (size_t t = s + 1; t < a.size(); ++t) {
      const double d = std::sqrt(std::pow(a[s].centre[0] - a[t].centre[0], 2) +
                                 std::pow(a[s].centre[1] - a[t].centre[1], 2) +
                                 std::pow(a[s].centre[2] - a[t].centre[2], 2));
      least_gap = std::min(least_gap, d - a[s].radius - a[t].radius);
    }
  }
  EXPECT_GE(least_gap, gap);
  EXPECT_THROW(random_pack(2, 1000, 1, 0.1, 0.1, 0.0, lo, hi, Phase::gas), InputError);
}

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = "test_output/" + name + "_np" + std::to_string(testing::size());
  if (testing::rank() == 0) {
    mkdir("test_output", 0755);
    std::ofstream(path) << text;
  }
  MPI_Barrier(PETSC_COMM_WORLD);
  return path;
}

TEST(Scene, SphereFile) {
  const std::string good = write_file("spheres.csv",
                                      "x,y,r,phase,vx,vy\n# two bubbles\n0.3,0.3,0.1,gas,1,0\n"
                                      "0.7, 0.7, 0.1 , liquid, 0, -1\n\n0.3,0.7,0.05\n");
  const std::vector<Primitive> spheres = read_sphere_file(good, 2, Phase::gas);
  ASSERT_EQ(spheres.size(), 3u);
  EXPECT_EQ(spheres[1].phase, Phase::liquid);
  EXPECT_DOUBLE_EQ(spheres[1].velocity[1], -1.0);
  EXPECT_DOUBLE_EQ(spheres[2].radius, 0.05);
  const SceneFields f =
      build("-grid_cells 32 -scene primitives -scene_sphere_file " + good, PETSC_COMM_WORLD);
  EXPECT_EQ(f.regions, 4u);

  const std::string bad_number = write_file("bad_number.csv", "0.3,0.3,0.1\n0.5,abc,0.1\n");
  const std::string bad_count = write_file("bad_count.csv", "0.3,0.3\n");
  const std::string bad_phase = write_file("bad_phase.csv", "0.3,0.3,0.1,plasma\n");
  auto message = [&](const std::string& path) {
    try {
      read_sphere_file(path, 2, Phase::gas);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(bad_number).find(bad_number + ":2"), std::string::npos) << message(bad_number);
  EXPECT_NE(message(bad_number).find("abc"), std::string::npos);
  EXPECT_NE(message(bad_count).find(":1"), std::string::npos);
  EXPECT_NE(message(bad_phase).find("plasma"), std::string::npos);
  EXPECT_NE(message("no/such/file.csv").find("no/such/file.csv"), std::string::npos);
}

TEST(Scene, ScenesThatCannotBeBuilt) {
  EXPECT_NE(input_error("-scene primitives -scene_spheres 0.9,0.5,0.2").find("outside the domain"),
            std::string::npos);
  EXPECT_NE(input_error("-scene primitives -scene_boxes 0.5,0.5,1.5,0.9").find("outside"),
            std::string::npos);
  EXPECT_NE(input_error("-scene primitives -scene_spheres 0.4,0.5,0.1,0.5,0.5,0.1").find("overlap"),
            std::string::npos);
  EXPECT_NE(input_error("-scene primitives -scene_liquid_below 1.5").find("-scene_liquid_below"),
            std::string::npos);
  EXPECT_EQ(input_error("-scene primitives -scene_spheres 0.3,0.5,0.1,0.7,0.5,0.1"), "");
  // A cut makes room only where it removes what the spheres share: this one (a thin slot
  // through both, across their overlap) leaves most of it.
  EXPECT_NE(input_error("-scene primitives -scene_spheres 0.4,0.5,0.1,0.5,0.5,0.1 "
                        "-scene_sphere_cuts 0.3,0.49,0.6,0.51")
                .find("overlap"),
            std::string::npos);
}

TEST(Scene, SlottedDiskIsTheDiskMinusTheBox) {
  // Zalesak's disk on the unit square: r 0.15 at (0.5, 0.75), slot x in [0.475, 0.525] from
  // the bottom of the disk up to y = 0.85.
  const int n = 80;
  const SceneFields f = build(
      "-grid_cells 80 -scene primitives -scene_spheres 0.5,0.75,0.15 "
      "-scene_sphere_cuts 0.475,0.6,0.525,0.85",
      PETSC_COMM_WORLD);
  ASSERT_EQ(f.regions, 2u);
  const double h = 1.0 / n, r = 0.15;
  // The boundary, densely sampled: the arc outside the slot and the slot's edges inside the
  // disk, for the true distance from the ambient side.
  std::vector<std::array<double, 2>> boundary;
  auto in_slot = [](double x, double y) { return x > 0.475 && x < 0.525 && y > 0.6 && y < 0.85; };
  auto in_disk = [&](double x, double y) { return std::hypot(x - 0.5, y - 0.75) < r; };
  for (int m = 0; m < 5000; ++m) {
    const double a = 2 * M_PI * (m + 0.5) / 5000;
    const double x = 0.5 + r * std::cos(a), y = 0.75 + r * std::sin(a);
    if (!in_slot(x, y)) boundary.push_back({x, y});
    const double t = (m + 0.5) / 5000;
    const std::array<double, 2> edges[3] = {
        {0.475, 0.6 + 0.25 * t}, {0.525, 0.6 + 0.25 * t}, {0.475 + 0.05 * t, 0.85}};
    for (const auto& e : edges)
      if (in_disk(e[0], e[1])) boundary.push_back(e);
  }
  double worst_inside = 0.0, worst_excess = 0.0;
  int slot_cells = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = (i + 0.5) * h, y = (j + 0.5) * h;
      const bool inside = in_disk(x, y) && !in_slot(x, y);
      ASSERT_EQ(f.chi[j * n + i], inside ? 1 : 0) << "cell " << i << "," << j;
      if (in_disk(x, y) && in_slot(x, y)) ++slot_cells;
      if (inside) {
        // Exact inside: the nearer of the circle and the slot.
        const double dx = std::max({0.475 - x, x - 0.525, 0.0});
        const double dy = std::max({0.6 - y, y - 0.85, 0.0});
        const double expected = -std::min(r - std::hypot(x - 0.5, y - 0.75), std::hypot(dx, dy));
        worst_inside = std::max(worst_inside, std::fabs(f.phi[j * n + i] - expected));
      } else if (f.phi[j * n + i] > -0.1) {
        // Outside, a lower bound on the true distance (exact away from the slot's mouth);
        // sampling the boundary can only overestimate the true distance.
        double nearest = 1e300;
        for (const auto& b : boundary) nearest = std::min(nearest, std::hypot(x - b[0], y - b[1]));
        worst_excess = std::max(worst_excess, -f.phi[j * n + i] - nearest);
      }
    }
  EXPECT_EQ(slot_cells, 4 * 20);  // the slot, 0.05 x 0.25 at h = 1/80: 4 x 20 cell centres
  EXPECT_LT(worst_inside, 1e-14);
  EXPECT_LE(worst_excess, 1e-15);
  check_rank_independence(
      "-grid_cells 40 -scene primitives -scene_spheres 0.5,0.75,0.15 "
      "-scene_sphere_cuts 0.475,0.6,0.525,0.85");
}

TEST(Scene, SphereCutsThatCannotBeBuilt) {
  const std::string disk = "-scene primitives -scene_spheres 0.5,0.75,0.15 -scene_sphere_cuts ";
  auto says = [&](const std::string& options, const std::string& text) {
    const std::string message = input_error(options);
    EXPECT_NE(message.find(text), std::string::npos) << options << ": " << message;
  };
  says(disk + "0.475,0.6,0.525", "-scene_sphere_cuts: need 2*dim = 4 values per box");
  says(
      "-dim 3 -grid_cells 16 -scene primitives -scene_spheres 0.5,0.5,0.5,0.2 "
      "-scene_sphere_cuts 0.45,0.3,0.55,0.6",
      "-scene_sphere_cuts: need 2*dim = 6 values per box");
  says(disk + "0.475,0.6,0.525,1.2", "-scene_sphere_cuts: box 1");
  says(disk + "0.475,0.6,0.525,1.2", "falls outside the domain");
  says(disk + "0.525,0.6,0.475,0.85", "is empty in direction 0");
  says(disk + "0.475,0.6,0.525,0.85,0.1,0.1,0.2,0.2",
       "box 2 (0.1, 0.1) - (0.2, 0.2) meets no sphere");
  says(disk + "0.3,0.55,0.7,0.95", "removes all of sphere 1 of -scene_spheres");
  says("-scene primitives -scene_sphere_cuts 0.1,0.1,0.2,0.2", "none is given");
  EXPECT_EQ(input_error(disk + "0.475,0.6,0.525,0.85"), "");
  EXPECT_EQ(input_error("-dim 3 -grid_cells 16 -scene primitives -scene_spheres 0.5,0.5,0.5,0.2 "
                        "-scene_sphere_cuts 0.45,0.3,0.45,0.55,0.6,0.55"),
            "");
}

// -scene double_bubble: the bigger disk (r1 = 0.2, given second) left of the plane x = w
// through the circles' intersection, the smaller right of it, at the standard double bubble's
// centre distance d^2 = r1^2 + r2^2 - r1 r2; phi is each region's exact distance; the ambient
// seeds no particle on the wall (its cut faces border the other bubble, not the ambient).
TEST(Scene, DoubleBubbleIsTwoCutDisksJoinedByAFlatWall) {
  const int n = 128;
  const SceneFields f =
      build("-grid_cells 128 -scene double_bubble -scene_double_bubble 0.1,0.2", PETSC_COMM_WORLD);
  ASSERT_EQ(f.regions, 3u);
  const double h = 1.0 / n, r1 = 0.2, r2 = 0.1, d = std::sqrt(r1 * r1 + r2 * r2 - r1 * r2);
  const double c1 = 0.5 - 0.5 * d, c2 = 0.5 + 0.5 * d, w = c1 + (d * d + r1 * r1 - r2 * r2) / (2 * d);
  double worst = 0.0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = (i + 0.5) * h, y = (j + 0.5) * h;
      const double d1 = std::hypot(x - c1, y - 0.5) - r1, d2 = std::hypot(x - c2, y - 0.5) - r2;
      int region = 0;
      if (d1 < 0 && x < w) region = 1;
      if (d2 < 0 && x > w) region = 2;
      ASSERT_EQ(f.chi[j * n + i], region) << "cell " << i << "," << j;
      if (region == 1) worst = std::max(worst, std::fabs(f.phi[j * n + i] - std::max(d1, x - w)));
      if (region == 2) worst = std::max(worst, std::fabs(f.phi[j * n + i] - std::max(d2, w - x)));
    }
  EXPECT_LT(worst, 1e-14);

  const Parameters p = testing::parameters_from(
      "-grid_cells 128 -scene double_bubble -output_every 0 -output_dir " +
      testing::scratch_directory("double_bubble_scene"));
  Simulation simulation(PETSC_COMM_WORLD, p);
  simulation.initialize();
  const double rim = std::sqrt(r1 * r1 - (w - c1) * (w - c1));  // junctions at y = 0.5 +- rim
  long on_wall[3] = {0, 0, 0};
  const Particles& particles = simulation.particles();
  for (size_t k = 0; k < particles.owned; ++k)
    if (std::fabs(particles.position[0][k] - w) < 0.5 * h &&
        std::fabs(particles.position[1][k] - 0.5) < rim - 3 * h)
      ++on_wall[particles.region[k]];
  MPI_Allreduce(MPI_IN_PLACE, on_wall, 3, MPI_LONG, MPI_SUM, PETSC_COMM_WORLD);
  EXPECT_EQ(on_wall[0], 0);
  const double wall_cells = 2 * (rim - 3 * h) / h;  // n_seed 8 a cell along them, both sides
  EXPECT_GT(on_wall[1], 0.9 * 8 * wall_cells);
  EXPECT_GT(on_wall[2], 0.9 * 8 * wall_cells);

  EXPECT_NE(input_error("-scene double_bubble -scene_double_bubble 0.2").find("two radii"),
            std::string::npos);
  EXPECT_NE(input_error("-scene_double_bubble 0.2,0.1").find("-scene double_bubble only"),
            std::string::npos);
}

TEST(Scene, RegionSmallerThanACellIsRejected) {
  // A sphere of radius h/10 centred on a grid node contains no cell centre.
  const Parameters p = testing::parameters_from(
      "-grid_cells 16 -scene primitives -scene_spheres 0.5,0.5,0.00625 -output_dir " +
      testing::scratch_directory("tiny_region"));
  Simulation simulation(PETSC_COMM_WORLD, p);
  try {
    simulation.initialize();
    FAIL() << "a region without cells was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("covers no cell"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mlsls

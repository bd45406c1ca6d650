// Interior redistancing (paper 4.2.2): fast sweeping from a narrow band of exact distances
// against closed-form distances, band cells untouched, exact planes, a cap, and the same bits
// on any rank count as on one rank.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "mlsls/core/error.hpp"
#include "mlsls/grid/grid.hpp"
#include "mlsls/levelset/redistance.hpp"
#include "support/test_support.hpp"

namespace mlsls {
namespace {

using Point = std::array<double, 3>;
using Distance = std::function<double(const Point&)>;  // unsigned distance to the interface

// What the interior cells hold before redistancing: far-away or values just below -band.
enum class Garbage { far_away, near_band };

struct Result {
  std::vector<double> input, output, exact;  // natural order
  std::vector<Point> centres;
  std::vector<double> again;  // output of a second redistance_interior on the output
  RedistanceStats stats;
  double h = 0.0, band = 0.0, seconds = 0.0;
};

// Sets phi = -distance in the band (distance < band_cells * h) and garbage elsewhere, runs
// redistance_interior on `comm`, and gathers everything in natural order.
Result run(const std::string& options, MPI_Comm comm, const Distance& distance,
           double band_cells = 4.0, Garbage garbage = Garbage::far_away,
           const RedistanceOptions& redistance_options = {}, bool again = false) {
  const Parameters p = testing::parameters_from(options, comm);
  Grid grid(comm, p);
  Result r;
  r.h = grid.h();
  r.band = band_cells * grid.h();
  Vec phi = nullptr, exact = nullptr;
  MLSLS_CALL(DMCreateGlobalVector(grid.cell_dm(), &phi));
  MLSLS_CALL(VecDuplicate(phi, &exact));
  PetscScalar *value = nullptr, *exact_value = nullptr;
  MLSLS_CALL(VecGetArray(phi, &value));
  MLSLS_CALL(VecGetArray(exact, &exact_value));
  const CellRange& owned = grid.owned();
  PetscInt c = 0;
  for (PetscInt k = owned.begin[2]; k < owned.end[2]; ++k)
    for (PetscInt j = owned.begin[1]; j < owned.end[1]; ++j)
      for (PetscInt i = owned.begin[0]; i < owned.end[0]; ++i, ++c) {
        const double dist = distance(grid.cell_centre(i, j, k));
        exact_value[c] = -dist;
        if (dist < r.band)
          value[c] = -dist;
        else if (garbage == Garbage::far_away)
          value[c] = -1e30;
        else
          value[c] = -r.band * (1.0 + 0.1 * static_cast<double>((3 * i + 5 * j + 7 * k) % 4));
      }
  MLSLS_CALL(VecRestoreArray(exact, &exact_value));
  MLSLS_CALL(VecRestoreArray(phi, &value));
  r.input = testing::gather_natural(grid.cell_dm(), phi);
  MPI_Barrier(comm);
  const double started = MPI_Wtime();
  r.stats = redistance_interior(grid, phi, r.band, redistance_options);
  r.seconds = MPI_Wtime() - started;
  MPI_Allreduce(MPI_IN_PLACE, &r.seconds, 1, MPI_DOUBLE, MPI_MAX, comm);
  r.output = testing::gather_natural(grid.cell_dm(), phi);
  if (again) {
    redistance_interior(grid, phi, r.band, redistance_options);
    r.again = testing::gather_natural(grid.cell_dm(), phi);
  }
  r.exact = testing::gather_natural(grid.cell_dm(), exact);
  const PetscInt nz = grid.dim() == 3 ? grid.cells()[2] : 1;
  for (PetscInt k = 0; k < nz; ++k)
    for (PetscInt j = 0; j < grid.cells()[1]; ++j)
      for (PetscInt i = 0; i < grid.cells()[0]; ++i) r.centres.push_back(grid.cell_centre(i, j, k));
  MLSLS_CALL(VecDestroy(&exact));
  MLSLS_CALL(VecDestroy(&phi));
  return r;
}

// |r - |x - c||: distance to a circle (2D) or sphere (3D), on both sides.
Distance sphere(int dim, Point centre, double radius) {
  return [=](const Point& x) {
    double s = 0.0;
    for (int a = 0; a < dim; ++a) s += (x[a] - centre[a]) * (x[a] - centre[a]);
    return std::fabs(radius - std::sqrt(s));
  };
}

struct Errors {
  double interior_max = 0.0, interior_mean = 0.0;
  size_t band_changed = 0, interior = 0, not_finite = 0;
};

Errors errors(const Result& r) {
  Errors e;
  for (size_t c = 0; c < r.output.size(); ++c) {
    if (!std::isfinite(r.output[c]) || r.output[c] > 0.0) ++e.not_finite;
    if (r.input[c] > -r.band) {
      // Bitwise: memcmp-like equality of doubles (no -0/+0 or NaN in the inputs).
      if (!(r.output[c] == r.input[c])) ++e.band_changed;
      continue;
    }
    ++e.interior;
    const double err = std::fabs(r.output[c] - r.exact[c]);
    e.interior_max = std::max(e.interior_max, err);
    e.interior_mean += err;
  }
  if (e.interior) e.interior_mean /= static_cast<double>(e.interior);
  return e;
}

// Error bounds. First-order Godunov upwinding is exact for planes but not for curved fronts:
// the measured max interior error, in units of h, grows by about 0.19 per halving of h
// (2D circle r = 0.3: 0.44, 0.65, 0.84, 1.02 at 32..256 cells; 3D sphere: 0.26, 0.65, 1.00 at
// 16..64), i.e. err = O(h log(1/h)) as for first-order Eikonal solvers with diverging
// characteristics, while the mean stays near 0.1 h. The bounds below are the measured value at
// the tested resolution plus about 25%, so a wrong upwind choice (an O(h) jump of 1 h or more)
// or a missed sweep direction fails them.
void expect_close_to_sphere(const Result& r, double max_in_h, double mean_in_h) {
  const Errors e = errors(r);
  EXPECT_EQ(e.band_changed, 0u);
  EXPECT_EQ(e.not_finite, 0u);
  EXPECT_GT(e.interior, 0u);
  EXPECT_LT(e.interior_max, max_in_h * r.h);
  EXPECT_LT(e.interior_mean, mean_in_h * r.h);
  EXPECT_EQ(r.stats.unreached_cells, 0);
  EXPECT_EQ(static_cast<size_t>(r.stats.interior_cells), e.interior);
  // Gauss-Seidel first sets cells from upwind values that are not final yet, then lowers them.
  EXPECT_GT(r.stats.max_change, 0.0);
}

TEST(Redistance, CircleInteriorDistance) {
  const Result r = run("-grid_cells 64", PETSC_COMM_WORLD, sphere(2, {0.5, 0.5, 0}, 0.3));
  expect_close_to_sphere(r, 0.8, 0.11);  // measured 0.650 h and 0.087 h
  EXPECT_EQ(r.stats.sweeps, 4 * r.stats.iterations);
  EXPECT_GE(r.stats.iterations, 2);  // at least one round that changes something, one that not
}

TEST(Redistance, SphereInteriorDistance) {
  const Result r = run("-dim 3 -grid_cells 32", PETSC_COMM_WORLD, sphere(3, {0.5, 0.5, 0.5}, 0.3));
  expect_close_to_sphere(r, 0.8, 0.17);  // measured 0.653 h and 0.134 h
  EXPECT_EQ(r.stats.sweeps, 8 * r.stats.iterations);
}

TEST(Redistance, CircleErrorConverges) {
  // Absolute max error at 128 cells vs 64: measured ratio 0.64 (first order less a log).
  const Distance circle = sphere(2, {0.5, 0.5, 0}, 0.3);
  const double coarse = errors(run("-grid_cells 64", PETSC_COMM_WORLD, circle)).interior_max;
  const double fine = errors(run("-grid_cells 128", PETSC_COMM_WORLD, circle)).interior_max;
  EXPECT_LT(fine, 0.75 * coarse);
}

// Distance to the plane n.x = offset (n a unit vector), both sides.
Distance plane(Point normal, double offset) {
  return [=](const Point& x) {
    return std::fabs(normal[0] * x[0] + normal[1] * x[1] + normal[2] * x[2] - offset);
  };
}

double max_error(const Result& r) {
  double worst = 0.0;
  for (size_t c = 0; c < r.output.size(); ++c)
    worst = std::max(worst, std::fabs(r.output[c] - r.exact[c]));
  return worst;
}

TEST(Redistance, AxisAlignedPlanesAreExact) {
  // The Godunov update x = a + h is exact for a distance linear along one axis; the only error
  // is round-off accumulated along ~n cells. Offsets are off the cell centres and faces.
  for (int axis = 0; axis < 2; ++axis) {
    Point n = {0, 0, 0};
    n[axis] = 1.0;
    const Result r = run("-grid_cells 64", PETSC_COMM_WORLD, plane(n, 0.3137));
    EXPECT_LT(max_error(r), 1e-12) << "axis " << axis;
    EXPECT_EQ(errors(r).band_changed, 0u);
  }
  const Result r3 = run("-dim 3 -grid_cells 24", PETSC_COMM_WORLD, plane({0, 0, 1}, 0.6421));
  EXPECT_LT(max_error(r3), 1e-12);
}

TEST(Redistance, DiagonalPlaneIsExactToo) {
  // Any linear distance n.x solves the 2-axis Godunov quadratic exactly:
  // (n0 h)^2 + (n1 h)^2 = h^2. Only where the upwind neighbour lies beyond a wall (its
  // characteristic leaves the domain) does the one-sided update differ. With the plane
  // x + y = 1 (the anti-diagonal), the characteristics from the band run towards the corners
  // (0,0) and (1,1) and stay inside, so the whole field is exact to round-off.
  const double s = 1.0 / std::sqrt(2.0);
  const Result r = run("-grid_cells 64", PETSC_COMM_WORLD, plane({s, s, 0}, s));
  EXPECT_LT(max_error(r), 1e-12);
}

TEST(Redistance, GarbageInTheInteriorDoesNotMatter) {
  const Distance circle = sphere(2, {0.45, 0.55, 0}, 0.3);
  const Result far = run("-grid_cells 64", PETSC_COMM_WORLD, circle, 4.0, Garbage::far_away);
  const Result near = run("-grid_cells 64", PETSC_COMM_WORLD, circle, 4.0, Garbage::near_band);
  EXPECT_EQ(far.output, near.output);
}

TEST(Redistance, RedistancingTwiceChangesNothing) {
  const Result r = run("-dim 3 -grid_cells 20", PETSC_COMM_WORLD, sphere(3, {0.4, 0.5, 0.6}, 0.25),
                       4.0, Garbage::far_away, {}, true);
  EXPECT_EQ(r.output, r.again);
}

// Bubbles of two radii crossing the rank boundaries, plus the ambient region: phi_G is minus
// the distance to the nearest of the two interfaces.
Distance two_bubbles(int dim) {
  const Distance a = sphere(dim, {0.3, 0.35, 0.4}, 0.15), b = sphere(dim, {0.7, 0.6, 0.55}, 0.2);
  return [=](const Point& x) { return std::min(a(x), b(x)); };
}

void expect_rank_independent(const std::string& options, const Distance& distance,
                             const RedistanceOptions& redistance_options = {}) {
  // The parallel run starts from other garbage than the serial one, too.
  const Result parallel =
      run(options, PETSC_COMM_WORLD, distance, 4.0, Garbage::near_band, redistance_options);
  if (testing::rank() == 0) {
    const Result serial =
        run(options, PETSC_COMM_SELF, distance, 4.0, Garbage::far_away, redistance_options);
    // Bitwise equal: a converged Godunov fixed point is unique (see redistance.cpp).
    EXPECT_EQ(parallel.output, serial.output) << options;
    EXPECT_EQ(parallel.stats.interior_cells, serial.stats.interior_cells);
  }
}

TEST(Redistance, ResultDoesNotDependOnTheRankCount) {
  expect_rank_independent("-grid_cells 64", two_bubbles(2));
  expect_rank_independent("-grid_cells 64", sphere(2, {0.5, 0.5, 0}, 0.3));
  expect_rank_independent("-dim 3 -grid_cells 32", sphere(3, {0.5, 0.5, 0.5}, 0.3));
  expect_rank_independent("-dim 3 -grid_cells 24", two_bubbles(3));
  // An interface in one corner only: the distance reaches the other ranks through the ghosts.
  expect_rank_independent("-grid_cells 64", sphere(2, {0.15, 0.2, 0}, 0.1));
  expect_rank_independent("-dim 3 -grid_cells 24", sphere(3, {0.2, 0.2, 0.25}, 0.12));
  RedistanceOptions capped;
  capped.max_distance = 0.1;  // at least the band, 4 h = 0.0625
  expect_rank_independent("-grid_cells 64", two_bubbles(2), capped);
  capped.max_distance = 0.2;  // 4 h = 0.167
  expect_rank_independent("-dim 3 -grid_cells 24", two_bubbles(3), capped);
}

TEST(Redistance, CapIsTheMinimumWithTheUncappedSolution) {
  const Distance bubbles = two_bubbles(2);
  RedistanceOptions capped;
  capped.max_distance = 0.1;
  const Result full = run("-grid_cells 64", PETSC_COMM_WORLD, bubbles);
  const Result cap =
      run("-grid_cells 64", PETSC_COMM_WORLD, bubbles, 4.0, Garbage::far_away, capped);
  size_t at_cap = 0;
  for (size_t c = 0; c < full.output.size(); ++c) {
    ASSERT_EQ(cap.output[c], std::max(full.output[c], -0.1)) << "cell " << c;
    at_cap += cap.output[c] == -0.1;
  }
  EXPECT_GT(at_cap, 0u);
  EXPECT_LE(cap.stats.iterations, full.stats.iterations);
}

TEST(Redistance, WithoutBandCellsNothingIsReached) {
  const Distance far = [](const Point&) { return 1.0; };  // no interface within the band
  const Result r = run("-grid_cells 32", PETSC_COMM_WORLD, far);
  EXPECT_EQ(r.output, r.input);
  EXPECT_EQ(r.stats.unreached_cells, 32 * 32);
  RedistanceOptions capped;
  capped.max_distance = 0.5;
  const Result c = run("-grid_cells 32", PETSC_COMM_WORLD, far, 4.0, Garbage::far_away, capped);
  for (double v : c.output) ASSERT_EQ(v, -0.5);
  EXPECT_EQ(c.stats.unreached_cells, 0);
}

TEST(Redistance, BadArgumentsAreInputErrors) {
  const Distance circle = sphere(2, {0.5, 0.5, 0}, 0.3);
  EXPECT_THROW(run("-grid_cells 16", PETSC_COMM_WORLD, circle, 0.0), InputError);
  RedistanceOptions capped;
  capped.max_distance = 0.01;  // below the band of 4 h = 0.25
  EXPECT_THROW(run("-grid_cells 16", PETSC_COMM_WORLD, circle, 4.0, Garbage::far_away, capped),
               InputError);
}

// Not run by default: --gtest_also_run_disabled_tests --gtest_filter='*Disabled*:*DISABLED*'.
TEST(Redistance, DISABLED_ConvergenceAndTiming) {
  auto report = [](const std::string& options, int dim) {
    const Result r = run(options, PETSC_COMM_WORLD, sphere(dim, {0.5, 0.5, 0.5}, 0.3));
    const Errors e = errors(r);
    if (testing::rank() == 0)
      printf("%-24s ranks %d: max %.3f h, mean %.3f h, %d rounds, %.4f s\n", options.c_str(),
             testing::size(), e.interior_max / r.h, e.interior_mean / r.h, r.stats.iterations,
             r.seconds);
  };
  for (int n : {32, 64, 128, 256, 512}) report("-grid_cells " + std::to_string(n), 2);
  for (int n : {16, 32, 64, 96}) report("-dim 3 -grid_cells " + std::to_string(n), 3);
}

}  // namespace
}  // namespace mlsls

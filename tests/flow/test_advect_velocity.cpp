// Velocity advection (paper 5.3 step 5, MacCormack of Selle et al. 2008): linear fields are
// advected exactly, a shear flow stays steady, MacCormack converges at second order and
// semi-Lagrangian at first, the limiter creates no extrema, free-slip walls keep second
// order, and the result is the same on any rank count; the velocity extension continues a
// linear field exactly and leaves the walls alone, and its normal part goes to the gas faces
// normal to the interface only.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "mlsls/core/error.hpp"
#include "mlsls/flow/advect_velocity.hpp"
#include "mlsls/flow/velocity_extension.hpp"
#include "mlsls/grid/grid.hpp"
#include "mlsls/grid/regions.hpp"
#include "support/test_support.hpp"

namespace mlsls {
namespace {

const double kPi = 3.14159265358979323846;

// A face field by component from the face centre's position.
using FaceField = std::function<double(int component, const std::array<double, 3>& x)>;

// Applies f(component, point, value&) to every real owned face (not the unused points past
// the last cell in another axis).
void for_each_face(const Grid& grid, Vec v,
                   const std::function<void(int, const std::array<PetscInt, 3>&, double&)>& f) {
  PetscInt s[3] = {0, 0, 0}, m[3] = {1, 1, 1};
  DMDAGetCorners(grid.face_dm(), &s[0], &s[1], &s[2], &m[0], &m[1], &m[2]);
  if (grid.dim() == 2) s[2] = 0, m[2] = 1;
  PetscScalar* a = nullptr;
  VecGetArray(v, &a);
  long n = 0;
  for (PetscInt k = s[2]; k < s[2] + m[2]; ++k)
    for (PetscInt j = s[1]; j < s[1] + m[1]; ++j)
      for (PetscInt i = s[0]; i < s[0] + m[0]; ++i, ++n)
        for (int c = 0; c < grid.dim(); ++c) {
          const std::array<PetscInt, 3> p = {i, j, k};
          bool outside = false;
          for (int e = 0; e < grid.dim(); ++e) outside |= e != c && p[e] == grid.cells()[e];
          if (!outside) f(c, p, a[grid.dim() * n + c]);
        }
  VecRestoreArray(v, &a);
}

void fill(const Grid& grid, Vec v, const FaceField& field) {
  VecSet(v, 0.0);
  for_each_face(grid, v, [&](int c, const auto& p, double& value) {
    value = field(c, grid.face_centre(c, p[0], p[1], p[2]));
  });
}

// Norms of v - field over the faces: max and mean absolute (the L1 norm per face).
struct Error {
  double max = 0.0, mean = 0.0;
};
Error error_to(const Grid& grid, Vec v, const FaceField& field) {
  double sums[2] = {0.0, 0.0}, worst = 0.0;
  for_each_face(grid, v, [&](int c, const auto& p, double& value) {
    const double e = std::fabs(value - field(c, grid.face_centre(c, p[0], p[1], p[2])));
    worst = std::max(worst, e);
    sums[0] += e;
    sums[1] += 1.0;
  });
  MPI_Allreduce(MPI_IN_PLACE, &worst, 1, MPI_DOUBLE, MPI_MAX, grid.comm());
  MPI_Allreduce(MPI_IN_PLACE, sums, 2, MPI_DOUBLE, MPI_SUM, grid.comm());
  return {worst, sums[0] / sums[1]};
}

// Largest and smallest value over the real faces.
std::array<double, 2> range_of(const Grid& grid, Vec v) {
  double high = -1e300, low = 1e300;
  for_each_face(grid, v, [&](int, const auto&, double& value) {
    high = std::max(high, value);
    low = std::min(low, value);
  });
  MPI_Allreduce(MPI_IN_PLACE, &high, 1, MPI_DOUBLE, MPI_MAX, grid.comm());
  MPI_Allreduce(MPI_IN_PLACE, &low, 1, MPI_DOUBLE, MPI_MIN, grid.comm());
  return {low, high};
}

// A grid with its face velocity u and advected face field q, destroyed with it.
struct Problem {
  Problem(const std::string& options, MPI_Comm comm = PETSC_COMM_WORLD)
      : grid(comm, testing::parameters_from(options, comm)) {
    DMCreateGlobalVector(grid.face_dm(), &u);
    DMCreateGlobalVector(grid.face_dm(), &q);
  }
  ~Problem() {
    VecDestroy(&u);
    VecDestroy(&q);
  }
  Problem(const Problem&) = delete;
  Problem& operator=(const Problem&) = delete;
  Grid grid;
  Vec u = nullptr, q = nullptr;
};

AdvectionParameters scheme(AdvectionScheme s, AdvectionLimiter l,
                           FaceBoundary b = FaceBoundary::linear_extrapolation) {
  AdvectionParameters p;
  p.scheme = s;
  p.limiter = l;
  p.boundary = b;
  return p;
}
// The defaults but for the boundary: these fields ignore the walls.
const AdvectionParameters kMacCormack =
    scheme(AdvectionScheme::maccormack, AdvectionLimiter::clamp);
const AdvectionParameters kMacCormackWalls = AdvectionParameters{};

// 1. A uniform velocity advected by itself stays uniform to round-off, each trace reaching
// 1.7 cells (past the neighbouring rank's first ghost layer).
void check_uniform(const std::string& options) {
  Problem problem(options);
  const std::array<double, 3> velocity = {1.3, -0.7, 0.4};
  const FaceField uniform = [&](int c, const auto&) { return velocity[c]; };
  fill(problem.grid, problem.u, uniform);
  const double dt = 1.7 * problem.grid.h() / 1.3;
  AdvectionStats stats;
  for (int step = 0; step < 3; ++step)
    stats = advect_velocity(problem.grid, kMacCormack, dt, problem.u);
  const Error e = error_to(problem.grid, problem.u, uniform);
  PetscPrintf(PETSC_COMM_WORLD, "  uniform %s: 3 steps at %.2f cells, max error %.2e\n",
              options.c_str(), stats.cfl_cells, e.max);
  EXPECT_NEAR(stats.cfl_cells, 1.7, 1e-12);
  EXPECT_LT(e.max, 1e-13);
}

TEST(AdvectVelocity, UniformFieldIsExact2d) {
  check_uniform("-dim 2 -grid_cells 32");
}
TEST(AdvectVelocity, UniformFieldIsExact3d) {
  check_uniform("-dim 3 -grid_cells 16");
}

// 2. Shear u = (a y (+ b z), 0 (, 0)): u.grad u = u_x d/dx (u) = 0, a steady solution of
// u_t + u.grad u = 0, and linear, so bilinear/trilinear interpolation keeps it to round-off.
void check_shear(const std::string& options) {
  Problem problem(options);
  const double a = 2.0, b = -1.5;
  const FaceField shear = [&](int c, const auto& x) {
    return c == 0 ? a * (x[1] - 0.3) + (x[2] - 0.5) * b : 0.0;
  };
  fill(problem.grid, problem.u, shear);
  const double dt = 0.9 * problem.grid.h();
  for (int step = 0; step < 5; ++step) advect_velocity(problem.grid, kMacCormack, dt, problem.u);
  const Error e = error_to(problem.grid, problem.u, shear);
  PetscPrintf(PETSC_COMM_WORLD, "  shear %s: 5 steps, max error %.2e\n", options.c_str(), e.max);
  EXPECT_LT(e.max, 1e-13);
}

TEST(AdvectVelocity, ShearFlowIsSteady2d) {
  check_shear("-dim 2 -grid_cells 32");
}
TEST(AdvectVelocity, ShearFlowIsSteady3d) {
  check_shear("-dim 3 -grid_cells 16");
}

// 3. Order: a smooth face field q (one C^3 bump per component) advected by the frozen
// solid-body rotation u = omega e_z x (x - x_c) through a quarter turn; the exact solution
// is q rotated back, q_c(R(-omega t)(x - x_c) + x_c). dt proportional to h (1.1 cells at
// the corners), so semi-Lagrangian's O(h^2) error per step sums to O(h), MacCormack's to
// O(h^2).
double bump(const std::array<double, 3>& x, const std::array<double, 3>& centre, int dim) {
  double r2 = 0.0;
  for (int d = 0; d < dim; ++d) r2 += (x[d] - centre[d]) * (x[d] - centre[d]);
  const double radius = 0.28, r = std::sqrt(r2);
  if (r >= radius) return 0.0;
  const double c = std::cos(0.5 * kPi * r / radius);
  return c * c * c * c;
}

FaceField rotated_bumps(double angle, int dim) {
  return [=](int c, const std::array<double, 3>& x) {
    // Departure point of x: rotate by -angle about the centre (0.5, 0.5) in the xy plane.
    const double dx = x[0] - 0.5, dy = x[1] - 0.5;
    const std::array<double, 3> y = {0.5 + std::cos(angle) * dx + std::sin(angle) * dy,
                                     0.5 - std::sin(angle) * dx + std::cos(angle) * dy, x[2]};
    const std::array<std::array<double, 3>, 3> centres = {
        {{0.5, 0.7, 0.5}, {0.35, 0.5, 0.45}, {0.6, 0.35, 0.55}}};
    const double amplitude[3] = {1.0, -0.5, 0.8};
    return amplitude[c] * bump(y, centres[c], dim);
  };
}

const double kOmega = 2.0 * kPi;  // one turn per second
const FaceField kRotation = [](int c, const std::array<double, 3>& x) {
  return c == 0 ? -kOmega * (x[1] - 0.5) : (c == 1 ? kOmega * (x[0] - 0.5) : 0.0);
};

// Advects the bumps for `time` (a turn per second) in `steps` steps; returns the error
// and the faces limited in all steps.
Error rotate(const std::string& options, const AdvectionParameters& parameters, double time,
             PetscInt steps, PetscInt* limited = nullptr) {
  Problem problem(options);
  const int dim = problem.grid.dim();
  fill(problem.grid, problem.u, kRotation);
  fill(problem.grid, problem.q, rotated_bumps(0.0, dim));
  PetscInt total = 0;
  for (PetscInt step = 0; step < steps; ++step)
    total += advect_face_field(problem.grid, parameters, time / steps, problem.u, problem.q)
                 .limited_faces;
  if (limited) *limited = total;
  return error_to(problem.grid, problem.q, rotated_bumps(kOmega * time, dim));
}

struct Convergence {
  std::vector<Error> errors;
  double order(size_t i, bool max) const {
    const Error &coarse = errors[i], &fine = errors[i + 1];
    return std::log2(max ? coarse.max / fine.max : coarse.mean / fine.mean);
  }
};

// dt = 1 / (4 n): 1.1 cells at the corners, 0.35 to 0.85 cells across the bumps.
Convergence converge(int dim, const std::vector<int>& cells, const AdvectionParameters& p,
                     double time, const char* name) {
  Convergence result;
  for (int n : cells) {
    PetscInt limited = 0;
    const std::string options = "-dim " + std::to_string(dim) + " -grid_cells " + std::to_string(n);
    result.errors.push_back(rotate(options, p, time, std::lround(4 * n * time), &limited));
    const Error& e = result.errors.back();
    PetscPrintf(PETSC_COMM_WORLD, "  %dD %-22s %4d cells: max error %.3e, mean %.3e", dim, name, n,
                e.max, e.mean);
    if (result.errors.size() > 1)
      PetscPrintf(PETSC_COMM_WORLD, ", order max %.2f mean %.2f",
                  result.order(result.errors.size() - 2, true),
                  result.order(result.errors.size() - 2, false));
    PetscPrintf(PETSC_COMM_WORLD, ", limited %d face steps\n", int(limited));
  }
  return result;
}

const AdvectionParameters kSemiLagrangian =
    scheme(AdvectionScheme::semi_lagrangian, AdvectionLimiter::none);
const AdvectionParameters kUnlimited = scheme(AdvectionScheme::maccormack, AdvectionLimiter::none);
const AdvectionParameters kReverted =
    scheme(AdvectionScheme::maccormack, AdvectionLimiter::revert_to_semi_lagrangian);

// A quarter turn at 32, 64, 128 cells. Semi-Lagrangian is still approaching its first
// order from below (0.79, 0.88); reverting to it at the bump's smooth peak costs the
// max norm its second order (1.2, 1.3) but not the mean; clamping keeps both.
TEST(AdvectVelocity, OrderOfAccuracy2d) {
  const std::vector<int> cells = {32, 64, 128};
  const Convergence semi = converge(2, cells, kSemiLagrangian, 0.25, "semi-Lagrangian");
  const Convergence plain = converge(2, cells, kUnlimited, 0.25, "MacCormack");
  const Convergence clamped = converge(2, cells, kMacCormack, 0.25, "MacCormack clamp");
  const Convergence reverted = converge(2, cells, kReverted, 0.25, "MacCormack revert");
  for (size_t i = 0; i + 1 < cells.size(); ++i) {
    EXPECT_GT(semi.order(i, false), 0.75);
    EXPECT_LT(semi.order(i, false), 1.2);
    for (const Convergence* c : {&plain, &clamped}) {
      EXPECT_GE(c->order(i, true), 1.8);
      EXPECT_GE(c->order(i, false), 1.8);
    }
    EXPECT_GE(reverted.order(i, false), 1.8);
  }
}

// 3D, the bumps as balls, a sixteenth of a turn (16 steps at 64^3) to keep the test short.
TEST(AdvectVelocity, OrderOfAccuracy3d) {
  const std::vector<int> cells = {16, 32, 64};
  const Convergence semi = converge(3, cells, kSemiLagrangian, 1.0 / 16, "semi-Lagrangian");
  const Convergence clamped = converge(3, cells, kMacCormack, 1.0 / 16, "MacCormack clamp");
  EXPECT_GT(semi.order(1, false), 0.75);
  EXPECT_LT(semi.order(1, false), 1.2);
  EXPECT_GE(clamped.order(1, true), 1.8);
  EXPECT_GE(clamped.order(1, false), 1.8);
}

// 4. The limiter creates no extrema: a step function (a square of 1 in 0 for u_x, a disc
// of -1 in 0 for u_y) rotated a quarter turn stays within [min, max] of its start, while
// unlimited MacCormack over- and undershoots.
TEST(AdvectVelocity, LimiterCreatesNoExtrema) {
  const char* names[] = {"none", "clamp", "revert"};
  for (const AdvectionLimiter limiter :
       {AdvectionLimiter::clamp, AdvectionLimiter::revert_to_semi_lagrangian,
        AdvectionLimiter::none}) {
    Problem problem("-dim 2 -grid_cells 64");
    fill(problem.grid, problem.u, kRotation);
    fill(problem.grid, problem.q, [](int c, const auto& x) {
      if (c == 0) return std::fabs(x[0] - 0.5) < 0.15 && std::fabs(x[1] - 0.72) < 0.15 ? 1.0 : 0.0;
      return std::hypot(x[0] - 0.3, x[1] - 0.5) < 0.15 ? -1.0 : 0.0;
    });
    const std::array<double, 2> before = range_of(problem.grid, problem.q);
    const AdvectionParameters p = scheme(AdvectionScheme::maccormack, limiter);
    for (int step = 0; step < 64; ++step)
      advect_face_field(problem.grid, p, 0.25 / 64, problem.u, problem.q);
    const std::array<double, 2> after = range_of(problem.grid, problem.q);
    PetscPrintf(PETSC_COMM_WORLD,
                "  step function, limiter %-6s: range [%.15f, %.15f] -> [%.15f, %.15f]\n",
                names[int(limiter)], before[0], before[1], after[0], after[1]);
    if (limiter == AdvectionLimiter::none) {
      EXPECT_GT(after[1], before[1] + 1e-2);
      EXPECT_LT(after[0], before[0] - 1e-2);
    } else {
      EXPECT_LE(after[1], before[1] + 1e-14);
      EXPECT_GE(after[0], before[0] - 1e-14);
    }
  }
}

// 5. Free-slip walls: the cellular flow u = (sin(pi x) cos(pi y), -cos(pi x) sin(pi y))
// (and w = 0 in 3D) has u.n = 0 on the walls of the unit box and is odd/even about them as
// the ghost fill assumes. One self-advection step is u - dt u.grad u + O(dt^2), with
// u.grad u = (pi/2) (sin(2 pi x), sin(2 pi y)); at dt = h/2 every error is O(h^2), including
// the faces next to the walls (zero ghosts would give O(h) there).
FaceField cellular(double dt) {
  return [=](int c, const std::array<double, 3>& x) {
    const double sx = std::sin(kPi * x[0]), cx = std::cos(kPi * x[0]);
    const double sy = std::sin(kPi * x[1]), cy = std::cos(kPi * x[1]);
    if (c == 0) return sx * cy - dt * 0.5 * kPi * std::sin(2 * kPi * x[0]);
    if (c == 1) return -cx * sy - dt * 0.5 * kPi * std::sin(2 * kPi * x[1]);
    return 0.0;
  };
}

void check_walls(int dim, const std::vector<int>& cells) {
  std::vector<double> errors;
  for (int n : cells) {
    Problem problem("-dim " + std::to_string(dim) + " -grid_cells " + std::to_string(n));
    const double dt = 0.5 * problem.grid.h();
    fill(problem.grid, problem.u, cellular(0.0));
    advect_velocity(problem.grid, kMacCormackWalls, dt, problem.u);
    errors.push_back(error_to(problem.grid, problem.u, cellular(dt)).max);
    double wall = 0.0;  // largest normal velocity on a wall face
    for_each_face(problem.grid, problem.u, [&](int c, const auto& p, double& value) {
      if (p[c] == 0 || p[c] == problem.grid.cells()[c]) wall = std::max(wall, std::fabs(value));
    });
    MPI_Allreduce(MPI_IN_PLACE, &wall, 1, MPI_DOUBLE, MPI_MAX, PETSC_COMM_WORLD);
    PetscPrintf(PETSC_COMM_WORLD, "  %dD walls %4d cells: max error %.3e", dim, n, errors.back());
    if (errors.size() > 1)
      PetscPrintf(PETSC_COMM_WORLD, ", order %.2f",
                  std::log2(errors[errors.size() - 2] / errors.back()));
    PetscPrintf(PETSC_COMM_WORLD, ", max|u.n| on walls %.1e\n", wall);
    EXPECT_EQ(wall, 0.0);
  }
  for (size_t i = 0; i + 1 < errors.size(); ++i)
    EXPECT_GE(std::log2(errors[i] / errors[i + 1]), 1.8);
}

TEST(AdvectVelocity, FreeSlipWallsKeepSecondOrder2d) {
  check_walls(2, {32, 64, 128});
}
TEST(AdvectVelocity, FreeSlipWallsKeepSecondOrder3d) {
  check_walls(3, {16, 32});
}

// 6. The same field on this rank count as on one rank, to round-off: the bumps rotated with
// closed walls (the cellular flow's wall ghosts cross rank boundaries too).
TEST(AdvectVelocity, SameResultOnAnyRankCount) {
  for (const char* options : {"-dim 2 -grid_cells 32", "-dim 3 -grid_cells 16"}) {
    const AdvectionParameters walls;  // the defaults: closed walls, clamp
    std::vector<double> results[2];
    const MPI_Comm comms[2] = {PETSC_COMM_WORLD, PETSC_COMM_SELF};
    for (int r = 0; r < 2; ++r) {
      Problem problem(options, comms[r]);
      fill(problem.grid, problem.u, [](int c, const auto& x) {
        return cellular(0.0)(c, x) + 0.3 * kRotation(c, x) * std::sin(kPi * x[c]);
      });
      fill(problem.grid, problem.q, rotated_bumps(0.0, problem.grid.dim()));
      for (int step = 0; step < 4; ++step) {
        advect_face_field(problem.grid, walls, 0.4 * problem.grid.h(), problem.u, problem.q);
        advect_velocity(problem.grid, walls, 0.4 * problem.grid.h(), problem.u);
      }
      results[r] = testing::gather_natural(problem.grid.face_dm(), problem.q);
      const std::vector<double> u = testing::gather_natural(problem.grid.face_dm(), problem.u);
      results[r].insert(results[r].end(), u.begin(), u.end());
    }
    ASSERT_EQ(results[0].size(), results[1].size());
    double difference = 0.0;
    for (size_t i = 0; i < results[0].size(); ++i)
      difference = std::max(difference, std::fabs(results[0][i] - results[1][i]));
    PetscPrintf(PETSC_COMM_WORLD, "  %s on %d ranks vs 1: max difference %.2e\n", options,
                testing::size(), difference);
    EXPECT_LT(difference, 1e-13);
  }
}

// A time step whose traces reach past the ghost layers is refused with the reason.
TEST(AdvectVelocity, TimeStepBeyondGhostLayersThrows) {
  Problem problem("-dim 2 -grid_cells 32");
  fill(problem.grid, problem.u, [](int c, const auto&) { return c == 0 ? 2.0 : 0.0; });
  const double dt = 3.2 * problem.grid.h() / 2.0;  // 3.2 cells, ghost width 3
  try {
    advect_velocity(problem.grid, kMacCormack, dt, problem.u);
    ADD_FAILURE() << "no RunError";
  } catch (const RunError& e) {
    PetscPrintf(PETSC_COMM_WORLD, "  refused: %s\n", e.what());
    EXPECT_NE(std::string(e.what()).find("ghost layers"), std::string::npos);
  }
  // Exactly the ghost width is still within reach.
  EXPECT_NO_THROW(
      advect_velocity(problem.grid, kMacCormack, 3.0 * problem.grid.h() / 2.0, problem.u));
}

// Gravity adds dt g to the faces of its axes only, and nothing when g = 0.
TEST(AdvectVelocity, GravityAddsToItsAxis) {
  Problem problem("-dim 3 -grid_cells 16");
  fill(problem.grid, problem.u, kRotation);
  VecCopy(problem.u, problem.q);
  add_gravity(problem.grid, {0.0, 0.0, 0.0}, 0.1, problem.u);
  PetscBool same = PETSC_FALSE;
  VecEqual(problem.u, problem.q, &same);
  EXPECT_TRUE(same);
  add_gravity(problem.grid, {0.0, 0.0, -9.81}, 0.1, problem.u);
  const Error e = error_to(problem.grid, problem.u, [](int c, const auto& x) {
    return kRotation(c, x) + (c == 2 ? -0.981 : 0.0);
  });
  EXPECT_LT(e.max, 1e-15);
}

}  // namespace
}  // namespace mlsls

namespace mlsls {
namespace {

// Velocity extension (flow/velocity_extension.hpp) from the faces left of x = 0.5, which
// lies on a rank border on 2 and 4 ranks: linear extrapolation continues a linear field
// exactly over both layers, constant extrapolation copies the neighbour one cell back, the
// faces beyond the layers and the walls' faces keep their values.
TEST(VelocityExtension, ContinuesALinearFieldOverItsLayers) {
  for (const Extrapolation extrapolation : {Extrapolation::linear, Extrapolation::constant}) {
    Problem problem("-dim 2 -grid_cells 16");
    const Grid& grid = problem.grid;
    const double h = grid.h(), untouched = 99.0;
    const FaceField linear = [](int c, const auto& x) { return 1.0 + c + 2.0 * x[0] - 3.0 * x[1]; };
    auto known_side = [](const std::array<double, 3>& x) { return x[0] < 0.5; };
    VecSet(problem.q, 0.0);
    for_each_face(grid, problem.u, [&](int c, const auto& p, double& value) {
      const std::array<double, 3> x = grid.face_centre(c, p[0], p[1], p[2]);
      value = known_side(x) ? linear(c, x) : untouched;
    });
    for_each_face(grid, problem.q, [&](int c, const auto& p, double& value) {
      value = known_side(grid.face_centre(c, p[0], p[1], p[2])) ? 1.0 : 0.0;
    });
    extend_face_velocity(grid, 2, extrapolation, problem.q, problem.u);
    double worst = 0.0;
    long wrong = 0;
    for_each_face(grid, problem.u, [&](int c, const auto& p, double& value) {
      const std::array<double, 3> x = grid.face_centre(c, p[0], p[1], p[2]);
      const bool wall = p[c] == 0 || p[c] == grid.cells()[c];
      if (known_side(x)) return;
      if (wall || x[0] >= 0.5 + 2.0 * h - 1e-12) {
        wrong += value != untouched;
        return;
      }
      const int layer = x[0] < 0.5 + h - 1e-12 ? 1 : 2;
      std::array<double, 3> from = x;
      from[0] -= layer * h;  // constant: the last known face along x
      const double expected =
          extrapolation == Extrapolation::linear ? linear(c, x) : linear(c, from);
      worst = std::max(worst, std::fabs(value - expected));
    });
    MPI_Allreduce(MPI_IN_PLACE, &worst, 1, MPI_DOUBLE, MPI_MAX, grid.comm());
    MPI_Allreduce(MPI_IN_PLACE, &wrong, 1, MPI_LONG, MPI_SUM, grid.comm());
    EXPECT_LT(worst, 1e-12) << (extrapolation == Extrapolation::linear ? "linear" : "constant");
    EXPECT_EQ(wrong, 0);
  }
}

// The normal part of an extension (add_normal_part_of_extension): liquid left of x = 0.5 (a
// rank border on 2 and 4 ranks), gas right of it, so n = (1, 0). The gas x-faces next to the
// liquid (x = 0.5 + h) and y-faces (the first gas column) are "extended" by (1, 2): the
// x-faces, normal to the interface, take the whole of their change, the y-faces, along it,
// keep the gas's value; every other face is left alone.
TEST(VelocityExtension, GasFacesTakeTheNormalPartOfTheLiquidsExtrapolation) {
  Problem problem("-dim 2 -grid_cells 16");
  const Grid& grid = problem.grid;
  const double h = grid.h();
  RegionTable regions;
  regions.rows().resize(2);
  regions[0].id = 0, regions[0].phase = Phase::gas;
  regions[1].id = 1, regions[1].phase = Phase::liquid;
  Vec phi = nullptr, chi = nullptr, extended = nullptr;
  MLSLS_CALL(DMCreateGlobalVector(grid.cell_dm(), &phi));
  MLSLS_CALL(DMCreateGlobalVector(grid.cell_dm(), &chi));
  MLSLS_CALL(VecDuplicate(problem.u, &extended));
  {
    PetscInt s[3] = {0, 0, 0}, m[3] = {1, 1, 1};
    MLSLS_CALL(DMDAGetCorners(grid.cell_dm(), &s[0], &s[1], &s[2], &m[0], &m[1], &m[2]));
    PetscScalar *f = nullptr, *r = nullptr;
    MLSLS_CALL(VecGetArray(phi, &f));
    MLSLS_CALL(VecGetArray(chi, &r));
    for (PetscInt j = 0, n = 0; j < m[1]; ++j)
      for (PetscInt i = 0; i < m[0]; ++i, ++n) {
        const double x = (s[0] + i + 0.5) * h;
        f[n] = -std::fabs(x - 0.5);  // phi_G <= 0 on both sides
        r[n] = x < 0.5 ? 1.0 : 0.0;
      }
    MLSLS_CALL(VecRestoreArray(phi, &f));
    MLSLS_CALL(VecRestoreArray(chi, &r));
  }
  const FaceField gas = [](int c, const auto&) { return c == 0 ? 0.3 : 0.7; };
  auto next_to_liquid = [&](int c, const std::array<double, 3>& x) {
    return c == 0 ? std::fabs(x[0] - (0.5 + h)) < 1e-9 : std::fabs(x[0] - (0.5 + 0.5 * h)) < 1e-9;
  };
  fill(grid, problem.u, gas);
  for_each_face(grid, extended, [&](int c, const auto& p, double& value) {
    const std::array<double, 3> x = grid.face_centre(c, p[0], p[1], p[2]);
    const bool wall = p[c] == 0 || p[c] == grid.cells()[c];
    value = gas(c, x) + (next_to_liquid(c, x) && !wall ? (c == 0 ? 1.0 : 2.0) : 0.0);
  });
  add_normal_part_of_extension(grid, regions, phi, chi, extended, problem.u);
  const Error e = error_to(grid, problem.u, [&](int c, const std::array<double, 3>& x) {
    return gas(c, x) + (c == 0 && next_to_liquid(c, x) ? 1.0 : 0.0);
  });
  EXPECT_LT(e.max, 1e-12);
  for (Vec* v : {&phi, &chi, &extended}) MLSLS_CALL(VecDestroy(v));
}

// A liquid left of x = 0.5 moves one cell to the right in the lower half (rows j < 8): the
// faces it takes over there (centres in [0.5, 0.5 + h), y < 0.5) start from its velocity
// (1, 2); in the upper half the same faces, extended over but still gas, keep the gas's
// (0.3, 0.7), as do all other gas faces; wall faces keep their condition. Fails if the taken
// faces keep the gas's velocity (the translating drop's slowdown) or if any other face changes.
TEST(VelocityExtension, FacesTheLiquidTakesOverStartFromItsVelocity) {
  Problem problem("-dim 2 -grid_cells 16");
  const Grid& grid = problem.grid;
  const double h = grid.h();
  const double liquid_class = static_cast<double>(Phase::liquid),
               gas_class = static_cast<double>(Phase::gas);
  Vec before = nullptr, now = nullptr;
  MLSLS_CALL(VecDuplicate(problem.u, &before));
  MLSLS_CALL(VecDuplicate(problem.u, &now));
  MLSLS_CALL(VecSet(before, -1.0));  // as compute_face_density: -1 where no face is
  MLSLS_CALL(VecSet(now, -1.0));
  auto moved = [&](const std::array<double, 3>& x) { return x[1] < 0.5 - 1e-9; };
  auto liquid_left_of = [&](bool advanced) {
    return [&, advanced](int c, const auto& p, double& value) {
      const std::array<double, 3> x = grid.face_centre(c, p[0], p[1], p[2]);
      const double edge = advanced && moved(x) ? 0.5 + h : 0.5;
      value = x[0] < edge - 1e-9 ? liquid_class : gas_class;
    };
  };
  for_each_face(grid, before, liquid_left_of(false));
  for_each_face(grid, now, liquid_left_of(true));
  const std::array<double, 2> liquid = {1.0, 2.0}, gas = {0.3, 0.7};
  auto initial = [&](int c, const std::array<double, 3>& x) {
    return x[0] < 0.5 - 1e-9 ? liquid[c] : gas[c];
  };
  fill(grid, problem.u, initial);
  start_taken_faces_from_their_class(grid, before, now, static_cast<int>(Phase::liquid),
                                     problem.u);
  double worst = 0.0;
  long long taken = 0;
  for_each_face(grid, problem.u, [&](int c, const auto& p, double& value) {
    const std::array<double, 3> x = grid.face_centre(c, p[0], p[1], p[2]);
    const bool wall = p[c] == 0 || p[c] == grid.cells()[c];
    const bool is_taken = !wall && moved(x) && x[0] > 0.5 - 1e-9 && x[0] < 0.5 + h - 1e-9;
    taken += is_taken;
    worst = std::max(worst, std::fabs(value - (is_taken ? liquid[c] : initial(c, x))));
  });
  long long total = taken;
  MPI_Allreduce(MPI_IN_PLACE, &total, 1, MPI_LONG_LONG, MPI_SUM, PETSC_COMM_WORLD);
  MPI_Allreduce(MPI_IN_PLACE, &worst, 1, MPI_DOUBLE, MPI_MAX, PETSC_COMM_WORLD);
  EXPECT_EQ(total, 8 + 7);  // x-faces on x = 0.5 and y-faces right of it, below y = 0.5
  EXPECT_LT(worst, 1e-14);
  for (Vec* v : {&before, &now}) MLSLS_CALL(VecDestroy(v));
}

}  // namespace
}  // namespace mlsls

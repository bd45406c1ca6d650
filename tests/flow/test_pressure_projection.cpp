// Pressure projection (paper eq. 5, 5.1): a projected field is divergence-free; hydrostatic
// layers and a static drop with a constant pressure jump stay at rest (balanced force) with
// the exact pressure; the same pressure on any rank count.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "mlsls/app/simulation.hpp"
#include "mlsls/core/error.hpp"
#include "mlsls/flow/pressure_projection.hpp"
#include "mlsls/grid/grid.hpp"
#include "support/test_support.hpp"

namespace mlsls {
namespace {

// Uniform in [-1, 1) from a global face (axis, i, j, k): the same field on any rank count.
double random_of_face(int axis, PetscInt i, PetscInt j, PetscInt k) {
  std::uint64_t x = (static_cast<std::uint64_t>(axis) << 60) ^
                    (static_cast<std::uint64_t>(i) << 40) ^ (static_cast<std::uint64_t>(j) << 20) ^
                    static_cast<std::uint64_t>(k);
  x += 0x9e3779b97f4a7c15ULL;  // splitmix64
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  x ^= x >> 31;
  return 2.0 * static_cast<double>(x >> 11) / 9007199254740992.0 - 1.0;
}

using CellFunction = std::function<double(const std::array<PetscInt, 3>&)>;
using FaceFunction = std::function<double(int axis, const std::array<PetscInt, 3>&)>;

void fill_cells(const Grid& grid, Vec v, const CellFunction& value) {
  PetscScalar* a = nullptr;
  VecGetArray(v, &a);
  const CellRange& o = grid.owned();
  long n = 0;
  for (PetscInt k = o.begin[2]; k < o.end[2]; ++k)
    for (PetscInt j = o.begin[1]; j < o.end[1]; ++j)
      for (PetscInt i = o.begin[0]; i < o.end[0]; ++i) a[n++] = value({i, j, k});
  VecRestoreArray(v, &a);
}

void fill_faces(const Grid& grid, Vec v, const FaceFunction& value) {
  PetscInt s[3] = {0, 0, 0}, m[3] = {1, 1, 1};
  DMDAGetCorners(grid.face_dm(), &s[0], &s[1], &s[2], &m[0], &m[1], &m[2]);
  if (grid.dim() == 2) s[2] = 0, m[2] = 1;
  PetscScalar* a = nullptr;
  VecGetArray(v, &a);
  long n = 0;
  for (PetscInt k = s[2]; k < s[2] + m[2]; ++k)
    for (PetscInt j = s[1]; j < s[1] + m[1]; ++j)
      for (PetscInt i = s[0]; i < s[0] + m[0]; ++i, ++n)
        for (int d = 0; d < grid.dim(); ++d) a[grid.dim() * n + d] = value(d, {i, j, k});
  VecRestoreArray(v, &a);
}

// random_of_face on every face but the walls' (zero there, as the projection keeps them).
void fill_random_interior_faces(const Grid& grid, Vec v) {
  fill_faces(grid, v, [&](int d, const auto& q) {
    return q[d] == 0 || q[d] == grid.cells()[d] ? 0.0 : random_of_face(d, q[0], q[1], q[2]);
  });
}

// Largest |div u| over the cells, counting wall faces as they are stored.
double max_divergence(const Grid& grid, Vec face_velocity, Vec target = nullptr) {
  const int dim = grid.dim();
  Vec local = nullptr;
  DMGetLocalVector(grid.face_dm(), &local);
  VecSet(local, 0.0);
  DMGlobalToLocalBegin(grid.face_dm(), face_velocity, INSERT_VALUES, local);
  DMGlobalToLocalEnd(grid.face_dm(), face_velocity, INSERT_VALUES, local);
  PetscInt s[3] = {0, 0, 0}, m[3] = {1, 1, 1};
  DMDAGetGhostCorners(grid.face_dm(), &s[0], &s[1], &s[2], &m[0], &m[1], &m[2]);
  if (dim == 2) s[2] = 0, m[2] = 1;
  auto index = [&](PetscInt i, PetscInt j, PetscInt k) {
    return ((k - s[2]) * m[1] + (j - s[1])) * m[0] + (i - s[0]);
  };
  const PetscScalar* u = nullptr;
  VecGetArrayRead(local, &u);
  const PetscScalar* s_target = nullptr;
  if (target) VecGetArrayRead(target, &s_target);
  PetscInt owned_index = 0;
  double worst = 0.0;
  const CellRange& o = grid.owned();
  for (PetscInt k = o.begin[2]; k < o.end[2]; ++k)
    for (PetscInt j = o.begin[1]; j < o.end[1]; ++j)
      for (PetscInt i = o.begin[0]; i < o.end[0]; ++i) {
        const PetscInt c = index(i, j, k);
        const PetscInt up[3] = {index(i + 1, j, k), index(i, j + 1, k), index(i, j, k + 1)};
        double divergence = 0.0;
        for (int d = 0; d < dim; ++d) divergence += u[dim * up[d] + d] - u[dim * c + d];
        divergence /= grid.h();
        if (target) divergence -= s_target[owned_index];
        ++owned_index;
        worst = std::max(worst, std::fabs(divergence));
      }
  if (target) VecRestoreArrayRead(target, &s_target);
  VecRestoreArrayRead(local, &u);
  DMRestoreLocalVector(grid.face_dm(), &local);
  MPI_Allreduce(MPI_IN_PLACE, &worst, 1, MPI_DOUBLE, MPI_MAX, grid.comm());
  return worst;
}

double max_abs(Vec v) {
  PetscReal norm = 0.0;
  VecNorm(v, NORM_INFINITY, &norm);
  return norm;
}

// A drop (region 1, liquid, rho 1000) of radius R in gas (region 0, rho 1): chi, the exact
// phi_G = -|distance to the circle| and the face densities from them.
struct Drop {
  std::array<double, 3> centre = {0.5, 0.5, 0.5};
  double radius = 0.3;
  double distance(const Grid& grid, const std::array<PetscInt, 3>& c) const {
    const std::array<double, 3> x = grid.cell_centre(c[0], c[1], c[2]);
    double r2 = 0.0;
    for (int d = 0; d < grid.dim(); ++d) r2 += (x[d] - centre[d]) * (x[d] - centre[d]);
    return std::sqrt(r2) - radius;
  }
  bool inside(const Grid& grid, const std::array<PetscInt, 3>& c) const {
    return distance(grid, c) < 0.0;
  }
};

// Fields of one projection problem, destroyed with it.
struct Fields {
  explicit Fields(const Grid& grid) {
    DMCreateGlobalVector(grid.cell_dm(), &phi);
    DMCreateGlobalVector(grid.cell_dm(), &chi);
    DMCreateGlobalVector(grid.cell_dm(), &pressure);
    DMCreateGlobalVector(grid.face_dm(), &velocity);
    DMCreateGlobalVector(grid.face_dm(), &density);
    DMCreateGlobalVector(grid.face_dm(), &jump);
  }
  ~Fields() {
    for (Vec* v : {&phi, &chi, &pressure, &velocity, &density, &jump}) VecDestroy(v);
  }
  Fields(const Fields&) = delete;
  Fields& operator=(const Fields&) = delete;
  Vec phi = nullptr, chi = nullptr, pressure = nullptr, velocity = nullptr, density = nullptr,
      jump = nullptr;
};

const std::vector<double> kGasAndLiquid = {1.0, 1000.0};  // kg/m^3, regions 0 and 1

void set_drop(const Grid& grid, const Drop& drop, Fields& f) {
  fill_cells(grid, f.chi, [&](const auto& c) { return drop.inside(grid, c) ? 1.0 : 0.0; });
  fill_cells(grid, f.phi, [&](const auto& c) { return -std::fabs(drop.distance(grid, c)); });
  compute_face_density(grid, f.phi, f.chi, kGasAndLiquid, f.density);
}

double drop_or_gas(const Grid& grid, const std::array<PetscInt, 3>& c, double drop, double gas) {
  return Drop{}.inside(grid, c) ? drop : gas;
}

// 1. A random face field, projected, is divergence-free in the max norm, relative to its
// divergence before. CG stops at ||h^2 div u||_2 <= 1e-10 ||h^2 div u*||_2, so the max norm
// is below 1e-10 sqrt(cells) <= 1e-8 at these sizes.
void check_random_projection(const std::string& options) {
  Grid grid(PETSC_COMM_WORLD, testing::parameters_from(options));
  Fields f(grid);
  set_drop(grid, Drop{}, f);
  fill_faces(grid, f.velocity,
             [](int d, const auto& p) { return random_of_face(d, p[0], p[1], p[2]); });
  // Zero the wall faces first, so that "before" measures what the projection sees.
  fill_faces(grid, f.jump, [&](int d, const auto& p) {
    return p[d] == 0 || p[d] == grid.cells()[d] ? 0.0 : 1.0;
  });
  VecPointwiseMult(f.velocity, f.velocity, f.jump);
  VecSet(f.jump, 0.0);
  const double before = max_divergence(grid, f.velocity);
  PressureProjection projection(grid);
  projection.set_face_density(f.density);
  const PressureSolveStats stats = projection.project(1e-3, f.velocity, f.pressure);
  const double after = max_divergence(grid, f.velocity);
  PetscPrintf(PETSC_COMM_WORLD,
              "  random field %s: max|div u| %.3e -> %.3e (relative %.2e), %d iterations, "
              "residual %.2e of %.2e\n",
              options.c_str(), before, after, after / before, int(stats.iterations),
              stats.residual_norm, stats.rhs_norm);
  EXPECT_GT(before, 1.0);
  EXPECT_LT(after / before, 1e-8);
}

// 1b. With a target divergence per region (divergence control), div u = s: the drop
// shrinks at s_1 = -0.3 /s and the gas takes up the difference (zero total in a closed box).
TEST(PressureProjection, MeetsATargetDivergencePerRegion) {
  Grid grid(PETSC_COMM_WORLD, testing::parameters_from("-dim 2 -grid_cells 48"));
  Fields f(grid);
  set_drop(grid, Drop{}, f);
  PetscReal inside = 0.0;
  VecSum(f.chi, &inside);
  const double cells = 48.0 * 48.0, s_drop = -0.3, s_gas = -s_drop * inside / (cells - inside);
  Vec target = nullptr;
  DMCreateGlobalVector(grid.cell_dm(), &target);
  fill_cells(grid, target, [&](const auto& c) { return drop_or_gas(grid, c, s_drop, s_gas); });
  VecSet(f.velocity, 0.0);
  PressureProjection projection(grid);
  projection.set_face_density(f.density);
  projection.project(1e-3, f.velocity, f.pressure, nullptr, target);
  const double error = max_divergence(grid, f.velocity, target);
  PetscPrintf(PETSC_COMM_WORLD, "  target divergence: max|div u - s| = %.3e (|s| = 0.3)\n", error);
  EXPECT_LT(error, 1e-8 * 0.3);
  EXPECT_GT(max_abs(f.velocity), 1e-3);  // the drop does shrink
  VecDestroy(&target);
}

TEST(PressureProjection, RandomFieldBecomesDivergenceFree2d) {
  check_random_projection("-dim 2 -grid_cells 48");
}
TEST(PressureProjection, RandomFieldBecomesDivergenceFree3d) {
  check_random_projection("-dim 3 -grid_cells 16");
}

// Cell value of a natural-order gathered cell vector.
double at(const Grid& grid, const std::vector<double>& natural, PetscInt i, PetscInt j,
          PetscInt k) {
  const auto& n = grid.cells();
  return natural[i + n[0] * (j + n[1] * k)];
}

// 2. Hydrostatics: liquid (rho 1000) below `level`, gas (rho 1) above, gravity g along the
// last axis added to u* as dt g. The balanced state is u = 0 with p_U - p_L = h rho_f g on
// every vertical face, so p(top cell) - p(bottom cell) = g h sum_f rho_f. For a flat
// interface and exact phi the mixed face density integrates rho exactly over its face, so
// that sum equals g * integral of rho from the bottom to the top cell centre; a wrong theta
// would be off by up to (rho_l - rho_g) |g| h (8% of the difference at 32 cells).
void check_hydrostatic(const std::string& options, bool open_top = false) {
  Grid grid(PETSC_COMM_WORLD, testing::parameters_from(options));
  const int top = grid.dim() - 1;
  const double level = 0.4137, g = -9.81, dt = 1e-2, h = grid.h();
  Fields f(grid);
  auto height = [&](const auto& c) { return grid.cell_centre(c[0], c[1], c[2])[top]; };
  fill_cells(grid, f.chi, [&](const auto& c) { return height(c) < level ? 1.0 : 0.0; });
  fill_cells(grid, f.phi, [&](const auto& c) { return -std::fabs(height(c) - level); });
  compute_face_density(grid, f.phi, f.chi, kGasAndLiquid, f.density);
  fill_faces(grid, f.velocity, [&](int d, const auto&) { return d == top ? dt * g : 0.0; });
  PressureProjectionParameters parameters;
  parameters.open_top = open_top;
  PressureProjection projection(grid, parameters);
  projection.set_face_density(f.density);
  const PressureSolveStats stats = projection.project(dt, f.velocity, f.pressure);
  const double speed = max_abs(f.velocity);
  const std::vector<double> p = testing::gather_natural(grid.cell_dm(), f.pressure);
  const PetscInt last = grid.cells()[top] - 1;
  const double difference = grid.dim() == 2 ? at(grid, p, 0, last, 0) - at(grid, p, 0, 0, 0)
                                            : at(grid, p, 0, 0, last) - at(grid, p, 0, 0, 0);
  const double integral = g * (1000.0 * (level - 0.5 * h) + 1.0 * (1.0 - 0.5 * h - level));
  // Horizontal uniformity: every column holds the same pressure.
  double spread = 0.0;
  const auto& n = grid.cells();
  for (size_t c = 0; c < p.size(); ++c) {
    const PetscInt i = c % n[0], j = (c / n[0]) % n[1], k = c / (n[0] * n[1]);
    const double column0 = grid.dim() == 2 ? at(grid, p, 0, j, 0) : at(grid, p, 0, 0, k);
    (void)i;
    spread = std::max(spread, std::fabs(p[c] - column0));
  }
  PetscPrintf(PETSC_COMM_WORLD,
              "  hydrostatic %s%s: max|u| %.2e (dt g %.2e), p_top - p_bottom %.10e, "
              "integral of rho g %.10e, relative %.2e, column spread %.2e, %d iterations\n",
              options.c_str(), open_top ? " open top" : "", speed, std::fabs(dt * g), difference,
              integral, std::fabs(difference - integral) / std::fabs(integral), spread,
              int(stats.iterations));
  EXPECT_LT(speed, 1e-10);
  EXPECT_LT(std::fabs(difference - integral), 1e-9 * std::fabs(integral));
  EXPECT_LT(spread, 1e-9 * std::fabs(integral));
  if (open_top) {
    // p = 0 on the top wall, half a cell of gas above the top cell centre.
    const double top_cell = grid.dim() == 2 ? at(grid, p, 0, last, 0) : at(grid, p, 0, 0, last);
    EXPECT_NEAR(top_cell, -g * 1.0 * 0.5 * h, 1e-9 * std::fabs(integral));
  }
}

TEST(PressureProjection, HydrostaticLayerStaysAtRest2d) {
  check_hydrostatic("-dim 2 -grid_cells 32");
}
TEST(PressureProjection, HydrostaticLayerStaysAtRest3d) {
  check_hydrostatic("-dim 3 -grid_cells 16");
}
// Open top: no null space, the pressure is fixed by the Dirichlet wall.
TEST(PressureProjection, HydrostaticLayerUnderOpenTop2d) {
  check_hydrostatic("-dim 2 -grid_cells 32", true);
}
TEST(PressureProjection, HydrostaticLayerUnderOpenTop3d) {
  check_hydrostatic("-dim 3 -grid_cells 16", true);
}

// Jump J = p(upper) - p(lower) = s (inside(U) - inside(L)) on the faces crossing the drop's
// surface, s = sigma / R (2D) or 2 sigma / R (3D): the Laplace pressure of eq. (2).
void set_laplace_jump(const Grid& grid, const Drop& drop, double jump, Vec face_jump) {
  fill_faces(grid, face_jump, [&](int d, const auto& q) {
    for (int e = 0; e < grid.dim(); ++e)
      if (q[e] >= grid.cells()[e] || (e == d && q[e] == 0)) return 0.0;
    std::array<PetscInt, 3> lower = q;
    lower[d] -= 1;
    return jump * ((drop.inside(grid, q) ? 1.0 : 0.0) - (drop.inside(grid, lower) ? 1.0 : 0.0));
  });
}

// 3. A static drop (rho 1000 in rho 1) with the Laplace jump s on its faces and u* = 0:
// p = s inside, 0 outside (plus a constant) balances the jump exactly, so u stays zero and
// p_inside - p_outside = s to solver tolerance: the balanced-force property.
void check_static_drop(const std::string& options) {
  Grid grid(PETSC_COMM_WORLD, testing::parameters_from(options));
  const double sigma = 0.0728, dt = 1e-3;
  const Drop drop;
  const double laplace = (grid.dim() - 1) * sigma / drop.radius;
  Fields f(grid);
  set_drop(grid, drop, f);
  set_laplace_jump(grid, drop, laplace, f.jump);
  VecSet(f.velocity, 0.0);
  PressureProjection projection(grid);
  projection.set_face_density(f.density);
  const PressureSolveStats stats = projection.project(dt, f.velocity, f.pressure, f.jump);
  const double speed = max_abs(f.velocity);
  const std::vector<double> p = testing::gather_natural(grid.cell_dm(), f.pressure);
  double inside_min = 1e300, inside_max = -1e300, outside_min = 1e300, outside_max = -1e300;
  const auto& n = grid.cells();
  for (size_t c = 0; c < p.size(); ++c) {
    const std::array<PetscInt, 3> cell = {PetscInt(c % n[0]), PetscInt((c / n[0]) % n[1]),
                                          PetscInt(c / (n[0] * n[1]))};
    if (drop.inside(grid, cell)) {
      inside_min = std::min(inside_min, p[c]);
      inside_max = std::max(inside_max, p[c]);
    } else {
      outside_min = std::min(outside_min, p[c]);
      outside_max = std::max(outside_max, p[c]);
    }
  }
  const double difference = 0.5 * (inside_min + inside_max) - 0.5 * (outside_min + outside_max);
  PetscPrintf(PETSC_COMM_WORLD,
              "  static drop %s: max|u| %.2e, p_in - p_out %.12e (jump %.12e, relative %.2e), "
              "spread in %.2e out %.2e, %d iterations\n",
              options.c_str(), speed, difference, laplace,
              std::fabs(difference - laplace) / laplace, inside_max - inside_min,
              outside_max - outside_min, int(stats.iterations));
  EXPECT_LT(speed, 1e-10);
  EXPECT_LT(std::fabs(difference - laplace), 1e-9 * laplace);
  EXPECT_LT(inside_max - inside_min, 1e-9 * laplace);
  EXPECT_LT(outside_max - outside_min, 1e-9 * laplace);
}

TEST(PressureProjection, StaticDropKeepsBalancedForce2d) {
  check_static_drop("-dim 2 -grid_cells 48");
}
TEST(PressureProjection, StaticDropKeepsBalancedForce3d) {
  check_static_drop("-dim 3 -grid_cells 16");
}

// Everything at once: random u*, gravity, drop densities and Laplace jump.
struct Solution {
  std::vector<double> pressure, velocity;
};
Solution solve_mixed(const std::string& options, MPI_Comm comm) {
  Grid grid(comm, testing::parameters_from(options, comm));
  const Drop drop;
  Fields f(grid);
  set_drop(grid, drop, f);
  set_laplace_jump(grid, drop, 0.5, f.jump);
  const int top = grid.dim() - 1;
  fill_faces(grid, f.velocity, [&](int d, const auto& q) {
    return random_of_face(d, q[0], q[1], q[2]) + (d == top ? -9.81e-2 : 0.0);
  });
  PressureProjection projection(grid);
  projection.set_face_density(f.density);
  projection.project(1e-2, f.velocity, f.pressure, f.jump);
  return {testing::gather_natural(grid.cell_dm(), f.pressure),
          testing::gather_natural(grid.face_dm(), f.velocity)};
}

double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double worst = 0.0;
  for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::fabs(a[i] - b[i]));
  return worst;
}
double max_of(const std::vector<double>& a) {
  double worst = 0.0;
  for (double x : a) worst = std::max(worst, std::fabs(x));
  return worst;
}

// 4. The same pressure and velocity on this rank count as on one rank, to solver tolerance.
TEST(PressureProjection, SamePressureOnAnyRankCount) {
  for (const char* options : {"-dim 2 -grid_cells 48", "-dim 3 -grid_cells 16"}) {
    const Solution parallel = solve_mixed(options, PETSC_COMM_WORLD);
    const Solution serial = solve_mixed(options, PETSC_COMM_SELF);
    ASSERT_EQ(parallel.pressure.size(), serial.pressure.size());
    const double dp = max_difference(parallel.pressure, serial.pressure) / max_of(serial.pressure);
    const double du = max_difference(parallel.velocity, serial.velocity) / max_of(serial.velocity);
    PetscPrintf(PETSC_COMM_WORLD, "  %s on %d ranks vs 1: pressure %.2e, velocity %.2e relative\n",
                options, testing::size(), dp, du);
    EXPECT_LT(dp, 1e-8);
    EXPECT_LT(du, 1e-8);
  }
}

// The operator and preconditioner are kept while the densities stay; the same u* again
// from the last pressure converges at once (warm start).
TEST(PressureProjection, ReusesOperatorAndWarmStarts) {
  Grid grid(PETSC_COMM_WORLD, testing::parameters_from("-dim 2 -grid_cells 32"));
  Fields f(grid);
  set_drop(grid, Drop{}, f);
  Vec start = nullptr;
  DMCreateGlobalVector(grid.face_dm(), &start);
  fill_faces(grid, start, [](int d, const auto& q) { return random_of_face(d, q[0], q[1], q[2]); });
  PressureProjection projection(grid);
  projection.set_face_density(f.density);
  VecCopy(start, f.velocity);
  const PressureSolveStats first = projection.project(1e-3, f.velocity, f.pressure);
  projection.set_face_density(f.density);
  VecCopy(start, f.velocity);
  const PressureSolveStats again = projection.project(1e-3, f.velocity, f.pressure);
  VecScale(f.density, 2.0);
  projection.set_face_density(f.density);
  VecCopy(start, f.velocity);
  const PressureSolveStats changed = projection.project(1e-3, f.velocity, f.pressure);
  PetscPrintf(PETSC_COMM_WORLD,
              "  reuse: first %d iterations (set-up %.2e s, solve %.2e s), warm %d, "
              "doubled density %d\n",
              int(first.iterations), first.setup_seconds, first.solve_seconds,
              int(again.iterations), int(changed.iterations));
  EXPECT_TRUE(first.operator_rebuilt);
  EXPECT_FALSE(again.operator_rebuilt);
  EXPECT_TRUE(changed.operator_rebuilt);
  EXPECT_LE(again.iterations, 1);
  VecDestroy(&start);
}

// A warm start far from the new pressure: CG starts from zero instead when zero is closer.
// In 3D (PCMG with BoomerAMG on its coarsest level), density ratio 1000, the second
// right-hand side is 1e-6 of the first and the first pressure would be its warm start,
// ||b - A p|| = 1e6 ||b||: PETSc's dtol (1e5) called the solve diverged before its first
// iteration (DIVERGED_DTOL). At 76 ||b||, step 4 of life_cycle_of_a_bubble_3d.opts at 64^3
// (density ratio 830) asked CG for a reduction below round-off and it ended with
// DIVERGED_INDEFINITE_PC. From zero, the field's divergence falls by rtol as in test 1.
TEST(PressureProjection, WarmStartFarFromTheNewPressureConverges) {
  Grid grid(PETSC_COMM_WORLD, testing::parameters_from("-dim 3 -grid_cells 32"));
  Fields f(grid);
  set_drop(grid, Drop{}, f);
  Vec start = nullptr;
  DMCreateGlobalVector(grid.face_dm(), &start);
  fill_random_interior_faces(grid, start);
  PressureProjection projection(grid);
  projection.set_face_density(f.density);
  VecCopy(start, f.velocity);
  projection.project(1e-3, f.velocity, f.pressure);  // a large pressure: the warm start
  VecCopy(start, f.velocity);
  VecScale(f.velocity, 1e-6);
  const double before = max_divergence(grid, f.velocity);
  PressureSolveStats stats;
  ASSERT_NO_THROW(stats = projection.project(1e-3, f.velocity, f.pressure));
  const double after = max_divergence(grid, f.velocity);
  PetscPrintf(PETSC_COMM_WORLD,
              "  far warm start: started from %s, ||b|| %.3e, %d iterations to %.3e; "
              "max|div u| %.3e -> %.3e (relative %.2e)\n",
              stats.warm_start ? "the last pressure" : "zero", stats.rhs_norm,
              int(stats.iterations), stats.residual_norm, before, after, after / before);
  EXPECT_FALSE(stats.warm_start);
  EXPECT_LT(stats.residual_norm, 1e-9 * stats.rhs_norm);
  EXPECT_LT(after / before, 1e-8);
  VecDestroy(&start);
}

// At density ratio 1e8 (3D, 32^3, a drop of rho 1000 in gas of 1e-5) the round-off floor of
// CG with PCMG lies above rtol 1e-10: CG ends with DIVERGED_INDEFINITE_PC after 7 iterations
// at a true residual of 1.2e-10 ||b||. Within 100 rtol ||b|| that counts as converged, said
// so in the stats, as step 1 of the 3D life cycle of a bubble at 128^3 (density ratio 830)
// needed: it stopped so at 4e-10 ||b||.
TEST(PressureProjection, StopAtTheRoundOffFloorCountsAsConverged) {
  Grid grid(PETSC_COMM_WORLD, testing::parameters_from("-dim 3 -grid_cells 32"));
  Fields f(grid);
  set_drop(grid, Drop{}, f);
  fill_random_interior_faces(grid, f.velocity);
  compute_face_density(grid, f.phi, f.chi, {1e-5, 1000.0}, f.density);
  PressureProjection projection(grid);
  projection.set_face_density(f.density);
  PressureSolveStats stats;
  ASSERT_NO_THROW(stats = projection.project(1e-3, f.velocity, f.pressure));
  PetscPrintf(PETSC_COMM_WORLD,
              "  round-off floor: %d iterations, residual %.3e of ||b|| %.3e (%.1e), "
              "stopped at round-off: %s\n",
              int(stats.iterations), stats.residual_norm, stats.rhs_norm,
              stats.residual_norm / stats.rhs_norm, stats.round_off_stop ? "yes" : "no");
  EXPECT_TRUE(stats.round_off_stop);
  EXPECT_LE(stats.residual_norm, 1e-8 * stats.rhs_norm);
}

// A solve that stops short is an error naming the reason, not a silent wrong pressure.
TEST(PressureProjection, DivergedSolveThrows) {
  Grid grid(PETSC_COMM_WORLD, testing::parameters_from("-dim 2 -grid_cells 32"));
  Fields f(grid);
  set_drop(grid, Drop{}, f);
  fill_faces(grid, f.velocity,
             [](int d, const auto& q) { return random_of_face(d, q[0], q[1], q[2]); });
  testing::ScopedOptions options("-pressure_ksp_max_it 1 -pressure_pc_type jacobi");
  PressureProjection projection(grid);
  projection.set_face_density(f.density);
  try {
    projection.project(1e-3, f.velocity, f.pressure);
    ADD_FAILURE() << "no RunError";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("DIVERGED_ITS"), std::string::npos) << e.what();
  }
}

// A closed box makes the pressure matrix singular (constants). On the life cycle scene's
// bubble under a liquid surface (density ratio 830) with water's and air's viscosities,
// hypre's Gaussian elimination on that singular coarsest level made the preconditioner
// indefinite: CG stopped at step 3 with DIVERGED_INDEFINITE_PC. Ten steps must now pass.
TEST(PressureProjection, SingularClosedBoxAtDensityRatio830Converges) {
  const Parameters p = testing::parameters_from(
      "-options_file " MLSLS_SOURCE_DIR
      "/inputs/life_cycle_of_a_bubble_2d.opts -liquid_viscosity 1e-3 -gas_viscosity 1.8e-5 "
      "-output_every 0 -output_dir " +
      testing::scratch_directory("singular_closed_box"));
  Simulation simulation(PETSC_COMM_WORLD, p);
  simulation.initialize();
  for (int step = 1; step <= 10; ++step) {
    SCOPED_TRACE("step " + std::to_string(step));
    ASSERT_NO_THROW(simulation.step());
  }
}

}  // namespace
}  // namespace mlsls

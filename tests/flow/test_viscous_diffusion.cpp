// Viscous diffusion (flow/viscous_diffusion): one backward-Euler step of
//   rho u - dt div(2 mu D(u)) = rho u*
// against exact answers. A divergence-free box mode with free-slip walls is an eigenvector
// of the discrete operator (2D and 3D), so it decays by exactly 1 / (1 + dt nu lambda_h)
// (Crank-Nicolson: (1 - dt nu lambda_h / 2) / (1 + dt nu lambda_h / 2));
// with no-slip walls the operator matches mu times the Laplacian to second order; a rigid
// rotation (D(u) = 0) feels no stress across a viscosity jump of 100 (2D and 3D); the matrix
// is symmetric. Same answers on any rank count.
#include <gtest/gtest.h>

#include <petscdmda.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "mlsls/core/error.hpp"
#include "mlsls/flow/viscous_diffusion.hpp"
#include "mlsls/grid/dmda_arrays.hpp"
#include "mlsls/grid/grid.hpp"
#include "support/test_support.hpp"

namespace mlsls {
namespace {

using Field = std::function<double(int component, const std::array<double, 3>& x)>;

// The fields of one test: grid, region map, densities and a face velocity.
struct ViscousCase {
  explicit ViscousCase(const std::string& options)
      : parameters(testing::parameters_from(options)), grid(PETSC_COMM_WORLD, parameters) {
    MLSLS_CALL(DMCreateGlobalVector(grid.cell_dm(), &chi));
    MLSLS_CALL(DMCreateGlobalVector(grid.face_dm(), &density));
    MLSLS_CALL(DMCreateGlobalVector(grid.face_dm(), &velocity));
    MLSLS_CALL(VecSet(chi, 0.0));
  }
  ~ViscousCase() {
    VecDestroy(&chi);
    VecDestroy(&density);
    VecDestroy(&velocity);
  }
  // Calls visit(component, face index, position, array entry) on every owned face that is
  // an unknown of the system: not on a wall of its own axis, not past the last cell.
  template <typename Visit>
  void for_each_face(Vec v, Visit visit) {
    const int dim = grid.dim();
    const ArrayBox faces = owned_box(grid.face_dm(), dim);
    PetscScalar* a = nullptr;
    MLSLS_CALL(VecGetArray(v, &a));
    PetscInt q[3];
    for (q[2] = faces.start[2]; q[2] < faces.start[2] + faces.size[2]; ++q[2])
      for (q[1] = faces.start[1]; q[1] < faces.start[1] + faces.size[1]; ++q[1])
        for (q[0] = faces.start[0]; q[0] < faces.start[0] + faces.size[0]; ++q[0])
          for (int c = 0; c < dim; ++c) {
            double& value = a[dim * faces.index(q) + c];
            bool unknown = q[c] > 0 && q[c] < grid.cells()[c];
            for (int e = 0; e < dim; ++e) unknown &= e == c || q[e] < grid.cells()[e];
            if (!unknown) {
              value = 0.0;
              continue;
            }
            visit(c, q, grid.face_centre(c, q[0], q[1], q[2]), value);
          }
    MLSLS_CALL(VecRestoreArray(v, &a));
  }
  void set_velocity(const Field& u) {
    for_each_face(velocity, [&](int c, const PetscInt*, const std::array<double, 3>& x,
                                double& value) { value = u(c, x); });
  }
  void set_density(double rho) { MLSLS_CALL(VecSet(density, rho)); }
  // Largest |u_f - expected(f)| over the unknown faces, all ranks; faces within `margin`
  // cells of a wall are skipped.
  double worst_difference(const Field& expected, int margin = 0) {
    double worst = 0.0;
    const double h = grid.h();
    for_each_face(velocity, [&](int c, const PetscInt*, const std::array<double, 3>& x,
                                double& value) {
      for (int d = 0; d < grid.dim(); ++d)
        if (x[d] - grid.lower()[d] < margin * h - 1e-12 ||
            grid.upper()[d] - x[d] < margin * h - 1e-12)
          return;
      worst = std::max(worst, std::fabs(value - expected(c, x)));
    });
    MPI_Allreduce(MPI_IN_PLACE, &worst, 1, MPI_DOUBLE, MPI_MAX, PETSC_COMM_WORLD);
    return worst;
  }

  Parameters parameters;
  Grid grid;
  Vec chi = nullptr, density = nullptr, velocity = nullptr;
};

std::array<WallSlip, 6> all_walls(WallSlip slip) { return {slip, slip, slip, slip, slip, slip}; }

// u = (a sin(pi x) cos(pi y) cos(pi z), b cos(pi x) sin(pi y) cos(pi z), c cos cos sin) with
// a + b + c = 0 (2D: a = 1, b = -1, no z factor) is divergence-free, zero normal velocity and
// zero tangential shear on the walls of the unit box, and its MAC samples are an
// eigenvector of the discrete operator with lambda_h = dim (4 / h^2) sin^2(pi h / 2).
void check_free_slip_mode(int dim, int cells, bool crank_nicolson = false) {
  ViscousCase s("-dim " + std::to_string(dim) + " -grid_cells " + std::to_string(cells));
  const double rho = 2.0, mu = 0.5, dt = 0.01, h = s.grid.h();
  const double amplitude[3] = {1.0, dim == 2 ? -1.0 : 1.0, dim == 2 ? 0.0 : -2.0};
  const Field mode = [&](int c, const std::array<double, 3>& x) {
    double value = amplitude[c];
    for (int d = 0; d < dim; ++d)
      value *= d == c ? std::sin(M_PI * x[d]) : std::cos(M_PI * x[d]);
    return value;
  };
  s.set_velocity(mode);
  s.set_density(rho);
  ViscousDiffusion viscous(s.grid, all_walls(WallSlip::free_slip));
  const ViscousSolveStats stats =
      viscous.diffuse(dt, s.density, s.chi, {mu}, s.velocity, crank_nicolson);
  const double lambda = dim * 4.0 / (h * h) * std::pow(std::sin(M_PI * h / 2.0), 2);
  const double rate = dt * mu / rho * lambda;
  const double factor =
      crank_nicolson ? (1.0 - 0.5 * rate) / (1.0 + 0.5 * rate) : 1.0 / (1.0 + rate);
  const double error = s.worst_difference(
      [&](int c, const std::array<double, 3>& x) { return factor * mode(c, x); });
  if (testing::rank() == 0)
    std::printf("free-slip box mode %dD %d cells, %s, %d ranks: decay %.6f (exact %.6f), worst "
                "face error %.2e, %d CG iterations\n",
                dim, cells, crank_nicolson ? "Crank-Nicolson" : "backward Euler", testing::size(),
                factor, std::exp(-dt * mu / rho * dim * M_PI * M_PI),
                error, static_cast<int>(stats.iterations));
  EXPECT_LT(error, 1e-8);  // the solver's tolerance: the mode is exact for the scheme
}

TEST(ViscousDiffusion, FreeSlipBoxModeDecaysByItsDiscreteFactor2D) { check_free_slip_mode(2, 32); }

TEST(ViscousDiffusion, FreeSlipBoxModeDecaysByItsDiscreteFactor3D) { check_free_slip_mode(3, 16); }

TEST(ViscousDiffusion, CrankNicolsonDecaysTheBoxModeByItsDiscreteFactor2D) {
  check_free_slip_mode(2, 32, true);
}

TEST(ViscousDiffusion, CrankNicolsonDecaysTheBoxModeByItsDiscreteFactor3D) {
  check_free_slip_mode(3, 16, true);
}

// With no-slip walls: u = curl psi, psi = sin^2(pi x) sin^2(pi y) (zero velocity on every
// wall), taken from psi at the cell corners so that it is discretely divergence-free. Over a
// tiny step, (u - u*) / dt = nu Laplacian(u*) to O(h^2): the error falls 4x per halving.
double no_slip_operator_error(int cells) {
  ViscousCase s("-dim 2 -grid_cells " + std::to_string(cells));
  // dt so small that the step's second-order term, dt^2 L^2 u, which is large next to the
  // walls (L u does not vanish there), stays far below dt L u.
  const double rho = 1.0, mu = 1.0, dt = 1e-8, h = s.grid.h();
  auto psi = [](double x, double y) {
    return std::pow(std::sin(M_PI * x), 2) * std::pow(std::sin(M_PI * y), 2);
  };
  // Faces: u_x at (x, y) spans corners (x, y -+ h/2); u_y at (x, y) spans (x -+ h/2, y).
  const Field velocity = [&](int c, const std::array<double, 3>& x) {
    if (c == 0) return (psi(x[0], x[1] + h / 2) - psi(x[0], x[1] - h / 2)) / h;
    return -(psi(x[0] + h / 2, x[1]) - psi(x[0] - h / 2, x[1])) / h;
  };
  const Field laplacian = [&](int c, const std::array<double, 3>& x) {
    const double pi2 = M_PI * M_PI;
    if (c == 0)
      return M_PI * std::sin(2 * M_PI * x[1]) *
             (2 * pi2 * std::cos(2 * M_PI * x[0]) - 4 * pi2 * std::pow(std::sin(M_PI * x[0]), 2));
    return -M_PI * std::sin(2 * M_PI * x[0]) *
           (2 * pi2 * std::cos(2 * M_PI * x[1]) - 4 * pi2 * std::pow(std::sin(M_PI * x[1]), 2));
  };
  s.set_velocity(velocity);
  s.set_density(rho);
  ViscousDiffusion viscous(s.grid, all_walls(WallSlip::no_slip));
  // The change over the step is 1e-6 of u: the solve must be far tighter than the default.
  MLSLS_CALL(KSPSetTolerances(viscous.ksp(), 1e-14, PETSC_DEFAULT, PETSC_DEFAULT, 10000));
  viscous.diffuse(dt, s.density, s.chi, {mu}, s.velocity);
  // (u - u*) / dt - nu Lap u*: compare u with u* + dt nu Lap u*.
  const double error = s.worst_difference([&](int c, const std::array<double, 3>& x) {
    return velocity(c, x) + dt * mu / rho * laplacian(c, x);
  });

  return error / (dt * mu / rho * 8 * M_PI * M_PI * M_PI);  // relative to max |Lap u| ~ 8 pi^3
}

TEST(ViscousDiffusion, NoSlipWallsGiveTheLaplacianToSecondOrder) {
  const double coarse = no_slip_operator_error(32), fine = no_slip_operator_error(64);
  if (testing::rank() == 0)
    std::printf("no-slip operator against nu Laplacian: relative error %.3e (32^2), %.3e "
                "(64^2), ratio %.2f\n",
                coarse, fine, coarse / fine);
  EXPECT_LT(fine, 5e-3);
  EXPECT_GT(coarse / fine, 3.0);  // second order: 4 per halving
}

// A rigid rotation about the box centre has D(u) = 0: no viscous stress wherever mu is, here
// 1 outside and 100 inside a disk (sphere in 3D; region 1) of radius 0.25. In 3D the axis is
// (1, 2, 3), so that every pair of components meets on the edges. Over a step of dt = 1e-8,
// faces farther than 4 cells from the walls (whose zero normal velocity the rotation
// violates) must not move by more than 1e-3 of what a unit strain rate would give,
// dt mu_max / h^2 * |u|.
void check_rigid_rotation(int dim, int cells) {
  ViscousCase s("-dim " + std::to_string(dim) + " -grid_cells " + std::to_string(cells));
  const double dt = 1e-8, h = s.grid.h(), mu_in = 100.0;
  {
    PetscScalar* a = nullptr;
    MLSLS_CALL(VecGetArray(s.chi, &a));
    const CellRange& o = s.grid.owned();
    long n = 0;
    for (PetscInt k = o.begin[2]; k < o.end[2]; ++k)
      for (PetscInt j = o.begin[1]; j < o.end[1]; ++j)
        for (PetscInt i = o.begin[0]; i < o.end[0]; ++i) {
          const auto x = s.grid.cell_centre(i, j, k);
          double r2 = 0.0;
          for (int d = 0; d < dim; ++d) r2 += (x[d] - 0.5) * (x[d] - 0.5);
          a[n++] = std::sqrt(r2) < 0.25 ? 1.0 : 0.0;
        }
    MLSLS_CALL(VecRestoreArray(s.chi, &a));
  }
  const double w[3] = {dim == 3 ? 1.0 : 0.0, dim == 3 ? 2.0 : 0.0, dim == 3 ? 3.0 : 1.0};
  const Field rotation = [&](int c, const std::array<double, 3>& x) {
    const double r[3] = {x[0] - 0.5, x[1] - 0.5, dim == 3 ? x[2] - 0.5 : 0.0};
    const double u[3] = {w[1] * r[2] - w[2] * r[1], w[2] * r[0] - w[0] * r[2],
                         w[0] * r[1] - w[1] * r[0]};
    return u[c];
  };
  s.set_velocity(rotation);
  s.set_density(1.0);
  ViscousDiffusion viscous(s.grid, all_walls(WallSlip::no_slip));
  viscous.diffuse(dt, s.density, s.chi, {1.0, mu_in}, s.velocity);
  const double moved = s.worst_difference(rotation, 4);
  const double scale = dt * mu_in / (h * h) * 0.5;
  if (testing::rank() == 0)
    std::printf("rigid rotation %dD across mu 1 | 100: largest change %.2e of the strain scale "
                "%.2e\n",
                dim, moved, scale);
  EXPECT_LT(moved, 1e-3 * scale);
  Mat A = nullptr;
  MLSLS_CALL(KSPGetOperators(viscous.ksp(), &A, nullptr));
  PetscBool symmetric = PETSC_FALSE;
  MLSLS_CALL(MatIsSymmetric(A, 1e-12, &symmetric));
  EXPECT_TRUE(symmetric);
}

TEST(ViscousDiffusion, RigidRotationFeelsNoStressAcrossAViscosityJump2D) {
  check_rigid_rotation(2, 32);
}

TEST(ViscousDiffusion, RigidRotationFeelsNoStressAcrossAViscosityJump3D) {
  check_rigid_rotation(3, 16);
}

}  // namespace
}  // namespace mlsls

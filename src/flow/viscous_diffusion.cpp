// Variable-viscosity diffusion on the MAC grid (see the header). For component c on face q
// (between cells q - e_c and q), with h the cell size,
//   [div(2 mu D(u))]_c = (tau_cc(q) - tau_cc(q - e_c)) / h
//                        + sum_{d != c} (tau_cd(edge above) - tau_cd(edge below)) / h,
//   tau_cc(cell) = 2 mu_cell (u_c(upper face) - u_c(lower face)) / h,
//   tau_cd(edge) = mu_edge (d u_c / d x_d + d u_d / d x_c) at the cell edge between the two
//                  c-faces, both derivatives by the difference of the two faces around it.
// This is the variation of sum mu (2 D : D) over cells and edges, so the matrix is symmetric.
// Walls: normal velocity zero (rows of the identity). On a wall edge d u_d / d x_c = 0;
// no-slip takes the ghost u_c = -u_c (zero on the wall), free-slip zero shear stress.
#include "mlsls/flow/viscous_diffusion.hpp"

#include <petscdmda.h>

#include <cmath>
#include <string>

#include "mlsls/core/error.hpp"
#include "mlsls/core/parameters.hpp"
#include "mlsls/grid/dmda_arrays.hpp"

namespace mlsls {

ViscousDiffusion::ViscousDiffusion(const Grid& grid, const std::array<WallSlip, 6>& walls)
    : grid_(grid), walls_(walls) {
  const int dim = grid.dim();
  const PetscInt* ranges[3] = {nullptr, nullptr, nullptr};
  MLSLS_CALL(DMDAGetOwnershipRanges(grid.face_dm(), &ranges[0], &ranges[1], &ranges[2]));
  PetscInt points[3] = {1, 1, 1}, ranks[3] = {1, 1, 1};
  MLSLS_CALL(DMDAGetInfo(grid.face_dm(), nullptr, &points[0], &points[1], &points[2], &ranks[0],
                         &ranks[1], &ranks[2], nullptr, nullptr, nullptr, nullptr, nullptr,
                         nullptr));
  // The face points of grid.face_dm() with the same ownership, so that its global vectors
  // serve as this system's; a box stencil of width 1 holds the cross-derivative couplings.
  const DMBoundaryType none = DM_BOUNDARY_NONE;
  if (dim == 2) {
    MLSLS_CALL(DMDACreate2d(grid.comm(), none, none, DMDA_STENCIL_BOX, points[0], points[1],
                            ranks[0], ranks[1], dim, 1, ranges[0], ranges[1], &dm_));
  } else {
    MLSLS_CALL(DMDACreate3d(grid.comm(), none, none, none, DMDA_STENCIL_BOX, points[0], points[1],
                            points[2], ranks[0], ranks[1], ranks[2], dim, 1, ranges[0], ranges[1],
                            ranges[2], &dm_));
  }
  MLSLS_CALL(DMSetUp(dm_));
  MLSLS_CALL(DMCreateMatrix(dm_, &operator_));
  MLSLS_CALL(MatSetOption(operator_, MAT_SYMMETRIC, PETSC_TRUE));
  // Each rank sets only its own rows: assembly then skips the exchange of off-rank entries.
  MLSLS_CALL(MatSetOption(operator_, MAT_NO_OFF_PROC_ENTRIES, PETSC_TRUE));
  MLSLS_CALL(DMCreateGlobalVector(dm_, &rhs_));
  MLSLS_CALL(KSPCreate(grid.comm(), &ksp_));
  MLSLS_CALL(KSPSetOptionsPrefix(ksp_, "viscous_"));
  // Defaults only (-viscous_ksp_type, -viscous_pc_type... replace them): CG with Jacobi. The
  // system is rho_f / dt plus the viscous operator, near diagonal dominance at the steps that
  // surface tension and advection allow, so the set-up of a multigrid does not pay: Hysing
  // case 2 at h = 1/80, 2 ranks, took 20.9 s with Jacobi (about 40 iterations a step),
  // 16.0 s with -viscous_pc_type sor and 48 s with hypre.
  MLSLS_CALL(KSPSetType(ksp_, KSPCG));
  PC pc = nullptr;
  MLSLS_CALL(KSPGetPC(ksp_, &pc));
  MLSLS_CALL(PCSetType(pc, PCJACOBI));
  MLSLS_CALL(KSPSetNormType(ksp_, KSP_NORM_UNPRECONDITIONED));
  MLSLS_CALL(KSPSetTolerances(ksp_, 1e-10, PETSC_DEFAULT, PETSC_DEFAULT, 1000));
  MLSLS_CALL(KSPSetInitialGuessNonzero(ksp_, PETSC_TRUE));  // from u*
  MLSLS_CALL(KSPSetFromOptions(ksp_));
  claim_solve_time_options("viscous_");
}

ViscousDiffusion::~ViscousDiffusion() {
  KSPDestroy(&ksp_);
  VecDestroy(&rhs_);
  VecDestroy(&applied_);
  MatDestroy(&operator_);
  DMDestroy(&dm_);
}

void ViscousDiffusion::assemble(double dt, Vec face_density, Vec chi,
                                const std::vector<double>& viscosity, Vec face_velocity) {
  const int dim = grid_.dim();
  const double h = grid_.h();
  const auto& n = grid_.cells();
  LocalCopy local_chi(grid_.cell_dm(), chi, -1.0);
  const ArrayBox cells = ghosted_box(grid_.cell_dm(), dim);
  const ArrayBox faces = owned_box(grid_.face_dm(), dim);
  // mu of cell p, or -1 outside the domain.
  auto mu_of = [&](const PetscInt (&p)[3]) {
    for (int d = 0; d < dim; ++d)
      if (p[d] < 0 || p[d] >= n[d]) return -1.0;
    const long region = std::lround(local_chi.values()[cells.index(p)]);
    if (region < 0 || region >= static_cast<long>(viscosity.size()))
      throw RunError("viscous diffusion: region " + std::to_string(region) +
                     " has no viscosity (" + std::to_string(viscosity.size()) + " regions)");
    return viscosity[region];
  };
  // Mean mu of the cells around the edge at x_c = corner[c] h, x_d = corner[d] h (cell
  // centres elsewhere): the cells corner - {0, e_c} - {0, e_d} inside the domain.
  auto edge_mu = [&](const PetscInt (&corner)[3], int c, int d) {
    double sum = 0.0;
    int count = 0;
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) {
        PetscInt p[3] = {corner[0], corner[1], corner[2]};
        p[c] -= a;
        p[d] -= b;
        const double mu = mu_of(p);
        if (mu >= 0.0) sum += mu, ++count;
      }
    return count > 0 ? sum / count : 0.0;
  };
  // Unknown faces: interior faces of their component (wall-normal and outside points are 0).
  auto unknown = [&](const PetscInt (&q)[3], int c) {
    for (int e = 0; e < dim; ++e)
      if (q[e] < 0 || (e == c ? (q[e] == 0 || q[e] >= n[e]) : q[e] >= n[e])) return false;
    return true;
  };
  const PetscScalar* rho = nullptr;
  const PetscScalar* u = nullptr;
  PetscScalar* b = nullptr;
  MLSLS_CALL(VecGetArrayRead(face_density, &rho));
  MLSLS_CALL(VecGetArrayRead(face_velocity, &u));
  MLSLS_CALL(VecGetArray(rhs_, &b));
  MLSLS_CALL(MatZeroEntries(operator_));
  constexpr int kMaxEntries = 1 + 2 * 3 + 4 * 2 * 2;  // diagonal, c-neighbours, shear terms
  PetscInt q[3];
  for (q[2] = faces.start[2]; q[2] < faces.start[2] + faces.size[2]; ++q[2])
    for (q[1] = faces.start[1]; q[1] < faces.start[1] + faces.size[1]; ++q[1])
      for (q[0] = faces.start[0]; q[0] < faces.start[0] + faces.size[0]; ++q[0])
        for (int c = 0; c < dim; ++c) {
          const PetscInt f = dim * faces.index(q) + c;
          MatStencil row{};
          row.i = q[0], row.j = q[1], row.k = q[2], row.c = c;
          MatStencil columns[kMaxEntries]{};
          PetscScalar values[kMaxEntries] = {0};
          if (!unknown(q, c)) {  // u = 0: a row of the identity
            values[0] = 1.0;
            MLSLS_CALL(MatSetValuesStencil(operator_, 1, &row, 1, &row, values, INSERT_VALUES));
            b[f] = 0.0;
            continue;
          }
          columns[0] = row;
          values[0] = PetscRealPart(rho[f]);
          int count = 1;
          // a * u_component(p) in -dt [div(2 mu D(u))]: a column unless p is a zero face.
          auto add = [&](const PetscInt (&p)[3], int component, double coefficient) {
            if (!unknown(p, component)) return;
            const double a = -dt * coefficient;
            for (int e = 0; e < count; ++e)
              if (columns[e].i == p[0] && columns[e].j == p[1] && columns[e].k == p[2] &&
                  columns[e].c == component) {
                values[e] += a;
                return;
              }
            columns[count].i = p[0], columns[count].j = p[1], columns[count].k = p[2];
            columns[count].c = component;
            values[count++] = a;
          };
          const double scale = 1.0 / (h * h);
          // Normal stress: the cells above (q) and below (q - e_c) the face.
          PetscInt below[3] = {q[0], q[1], q[2]}, next[3] = {q[0], q[1], q[2]},
                   previous[3] = {q[0], q[1], q[2]};
          below[c] -= 1;
          next[c] += 1;
          previous[c] -= 1;
          const double mu_above = mu_of(q), mu_below = mu_of(below);
          add(next, c, 2.0 * mu_above * scale);
          add(q, c, -2.0 * (mu_above + mu_below) * scale);
          add(previous, c, 2.0 * mu_below * scale);
          // Shear stress on the edges above and below along each other axis d.
          for (int d = 0; d < dim; ++d) {
            if (d == c) continue;
            for (int side : {1, -1}) {
              PetscInt corner[3] = {q[0], q[1], q[2]};  // edge at x_d = corner[d] h
              if (side > 0) corner[d] += 1;
              const double mu = edge_mu(corner, c, d);
              const bool wall = corner[d] == 0 || corner[d] == n[d];
              // tau = mu (u_c(beyond) - u_c(q)) side / h + mu (u_d(corner) - u_d(corner - e_c)) / h
              // enters as side * tau / h.
              if (wall) {
                const int index = 2 * d + (side > 0 ? 1 : 0);
                if (walls_[index] == WallSlip::no_slip) add(q, c, -2.0 * mu * scale);
                continue;
              }
              PetscInt beyond[3] = {q[0], q[1], q[2]};
              beyond[d] += side;
              add(beyond, c, mu * scale);
              add(q, c, -mu * scale);
              PetscInt across[3] = {corner[0], corner[1], corner[2]};
              across[c] -= 1;
              add(corner, d, side * mu * scale);
              add(across, d, -side * mu * scale);
            }
          }
          MLSLS_CALL(
              MatSetValuesStencil(operator_, 1, &row, count, columns, values, INSERT_VALUES));
          b[f] = PetscRealPart(rho[f]) * PetscRealPart(u[f]);
        }
  MLSLS_CALL(VecRestoreArray(rhs_, &b));
  MLSLS_CALL(VecRestoreArrayRead(face_velocity, &u));
  MLSLS_CALL(VecRestoreArrayRead(face_density, &rho));
  MLSLS_CALL(MatAssemblyBegin(operator_, MAT_FINAL_ASSEMBLY));
  MLSLS_CALL(MatAssemblyEnd(operator_, MAT_FINAL_ASSEMBLY));
}

ViscousSolveStats ViscousDiffusion::diffuse(double dt, Vec face_density, Vec chi,
                                            const std::vector<double>& region_viscosity,
                                            Vec face_velocity, bool crank_nicolson) {
  ViscousSolveStats stats;
  assemble(crank_nicolson ? 0.5 * dt : dt, face_density, chi, region_viscosity, face_velocity);
  if (crank_nicolson) {  // b = rho u* becomes 2 rho u* - A u* (wall rows: 0 - u* = 0)
    if (!applied_) MLSLS_CALL(VecDuplicate(rhs_, &applied_));
    MLSLS_CALL(MatMult(operator_, face_velocity, applied_));
    MLSLS_CALL(VecAXPBY(rhs_, -1.0, 2.0, applied_));
  }
  MLSLS_CALL(KSPSetOperators(ksp_, operator_, operator_));
  MLSLS_CALL(KSPSolve(ksp_, rhs_, face_velocity));
  KSPConvergedReason reason = KSP_CONVERGED_ITERATING;
  MLSLS_CALL(KSPGetConvergedReason(ksp_, &reason));
  MLSLS_CALL(KSPGetIterationNumber(ksp_, &stats.iterations));
  if (reason < 0)
    throw StepFailure(std::string("viscous solve diverged: ") + KSPConvergedReasons[reason] +
                      " after " + std::to_string(stats.iterations) + " iterations");
  return stats;
}

}  // namespace mlsls

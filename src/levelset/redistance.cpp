// Interior redistancing by parallel fast sweeping (Zhao 2005, Math. Comp. 74; parallel form
// Zhao 2007). The paper runs fast marching inside each region; fast marching visits cells in
// one global order of increasing distance kept in a heap, which has no parallel form short of
// serialising across ranks. Fast sweeping is a Gauss-Seidel iteration of the same upwind
// (Godunov) discretisation: each rank sweeps its own cells in the 2^dim diagonal orders with
// its ghost values frozen, then the ghosts are exchanged, until no value changes on any rank.
//
// Why the result is rank independent (bitwise): the update G(d)_c below is a fixed function of
// the neighbour values of cell c, computed in the same floating-point operations whichever rank
// owns c, and it reads only neighbours whose value is below the result (the others enter only
// through comparisons `x <= a`). Values fall from +inf (or the cap), and the iteration stops
// when one whole round changes nothing on any rank, i.e. at d = G(d) exactly. Two such fixed
// points agree at the cell of least value where they could differ (its smaller neighbours
// agree, its larger ones stay larger), so by induction they agree everywhere. The same
// causality (a value depends only on smaller ones) makes the iteration terminate.
#include "mlsls/levelset/redistance.hpp"

#include <petscdmda.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "mlsls/core/error.hpp"

namespace mlsls {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Godunov upwind solution x of sum_axes max(x - a_axis, 0)^2 = h^2, a_axis the smaller
// neighbour value along each axis (+inf where both are missing or unknown). With the a sorted
// ascending, try 1, 2, 3 axes: x = a0 + h while x <= a1, else the quadratic in two axes,
// (x - a0)^2 + (x - a1)^2 = h^2, while x <= a2, else the quadratic in three.
inline double godunov_update(double a0, double a1, double a2, int dim, double h) {
  if (a1 < a0) std::swap(a0, a1);
  if (dim == 3) {
    if (a2 < a1) std::swap(a1, a2);
    if (a1 < a0) std::swap(a0, a1);
  }
  double x = a0 + h;
  if (x > a1) {
    const double d01 = a0 - a1;
    // Discriminant 2h^2 - (a0 - a1)^2 > h^2 here, since a1 - a0 < h.
    x = 0.5 * (a0 + a1 + std::sqrt(2.0 * h * h - d01 * d01));
    if (dim == 3 && x > a2) {
      const double d02 = a0 - a2, d12 = a1 - a2;
      // s^2 - 3 (sum a^2 - h^2) written as 3h^2 - sum of squared differences (no cancellation);
      // it is >= 0 whenever the two-axis x exceeds a2, up to round-off.
      const double discriminant = 3.0 * h * h - (d01 * d01 + d02 * d02 + d12 * d12);
      x = (a0 + a1 + a2 + std::sqrt(std::max(discriminant, 0.0))) / 3.0;
    }
  }
  return x;
}

// The ghosted local box and the owned box of this rank, for flat indexing of local arrays.
struct Boxes {
  int dim;
  PetscInt cells[3];  // global cells per direction
  PetscInt ghost_begin[3], ghost_size[3];
  PetscInt begin[3], end[3];  // owned cells
  PetscInt local(PetscInt i, PetscInt j, PetscInt k) const {
    return ((k - ghost_begin[2]) * ghost_size[1] + (j - ghost_begin[1])) * ghost_size[0] +
           (i - ghost_begin[0]);
  }
  PetscInt owned(PetscInt i, PetscInt j, PetscInt k) const {
    return ((k - begin[2]) * (end[1] - begin[1]) + (j - begin[1])) * (end[0] - begin[0]) +
           (i - begin[0]);
  }
};

struct SweepResult {
  PetscInt updates = 0;
  double max_change = 0.0;
};

// One Gauss-Seidel sweep over the owned cells; bit a of `order` reverses axis a. Only the
// interior (non-fixed) cells are updated, each to min(G(d), cap). Assigned, not min(d, G(d)):
// rounding makes G not exactly monotone, so a min could stop 1 ulp below G(d), at a state that
// depends on the visiting order; assigning stops only at the exact fixed point d = G(d).
void sweep(const Boxes& box, const std::vector<unsigned char>& fixed, double h, double cap,
           int order, double* d, SweepResult& result) {
  const PetscInt stride[3] = {1, box.ghost_size[0], box.ghost_size[0] * box.ghost_size[1]};
  const PetscInt n[3] = {box.end[0] - box.begin[0], box.end[1] - box.begin[1],
                         box.end[2] - box.begin[2]};
  // Smaller in-domain neighbour along `axis`; ghosts beyond a wall are not sources.
  auto upwind = [&](PetscInt at, PetscInt index, int axis) {
    const double below = index > 0 ? d[at - stride[axis]] : kInfinity;
    const double above = index < box.cells[axis] - 1 ? d[at + stride[axis]] : kInfinity;
    return std::min(below, above);
  };
  for (PetscInt kk = 0; kk < n[2]; ++kk) {
    const PetscInt k = (order & 4) ? box.end[2] - 1 - kk : box.begin[2] + kk;
    for (PetscInt jj = 0; jj < n[1]; ++jj) {
      const PetscInt j = (order & 2) ? box.end[1] - 1 - jj : box.begin[1] + jj;
      for (PetscInt ii = 0; ii < n[0]; ++ii) {
        const PetscInt i = (order & 1) ? box.end[0] - 1 - ii : box.begin[0] + ii;
        if (fixed[box.owned(i, j, k)]) continue;
        const PetscInt at = box.local(i, j, k);
        const double az = box.dim == 3 ? upwind(at, k, 2) : kInfinity;
        const double x =
            std::min(godunov_update(upwind(at, i, 0), upwind(at, j, 1), az, box.dim, h), cap);
        if (x != d[at]) {
          if (d[at] < kInfinity)
            result.max_change = std::max(result.max_change, std::fabs(d[at] - x));
          d[at] = x;
          ++result.updates;
        }
      }
    }
  }
}

}  // namespace

RedistanceStats redistance_interior(const Grid& grid, Vec phi, double band,
                                    const RedistanceOptions& options) {
  if (!(band > 0.0)) throw InputError("redistance: band must be positive");
  if (!(options.max_distance >= band))
    throw InputError("redistance: max_distance must be at least the band width");
  const DM dm = grid.cell_dm();
  const int dim = grid.dim();
  const double h = grid.h();
  // Interior cells start at the cap (+inf by default) and fall towards the solution.
  const double start = options.max_distance;

  Boxes box{};
  box.dim = dim;
  for (int a = 0; a < 3; ++a) box.cells[a] = a < dim ? grid.cells()[a] : 1;
  MLSLS_CALL(DMDAGetGhostCorners(dm, &box.ghost_begin[0], &box.ghost_begin[1], &box.ghost_begin[2],
                                 &box.ghost_size[0], &box.ghost_size[1], &box.ghost_size[2]));
  for (int a = 0; a < 3; ++a) {
    box.begin[a] = grid.owned().begin[a];
    box.end[a] = grid.owned().end[a];
  }
  if (dim == 2) {
    box.ghost_begin[2] = 0;
    box.ghost_size[2] = 1;
  }

  // d = -phi in the band (sources, always below band <= start), `start` elsewhere; ghosts are
  // converted alike, so each ghost starts equal to its owner's value.
  Vec local = nullptr, exchange = nullptr;
  MLSLS_CALL(DMGetLocalVector(dm, &local));
  MLSLS_CALL(DMGetGlobalVector(dm, &exchange));
  MLSLS_CALL(DMGlobalToLocalBegin(dm, phi, INSERT_VALUES, local));
  MLSLS_CALL(DMGlobalToLocalEnd(dm, phi, INSERT_VALUES, local));
  PetscInt local_size = 0;
  MLSLS_CALL(VecGetLocalSize(local, &local_size));
  PetscScalar* d = nullptr;
  MLSLS_CALL(VecGetArray(local, &d));
  for (PetscInt c = 0; c < local_size; ++c) d[c] = d[c] > -band ? -d[c] : start;
  std::vector<unsigned char> fixed(static_cast<size_t>(grid.owned().count()), 0);
  RedistanceStats stats;
  PetscInt counts[2] = {0, 0};  // interior, unreached
  for (PetscInt k = box.begin[2]; k < box.end[2]; ++k)
    for (PetscInt j = box.begin[1]; j < box.end[1]; ++j)
      for (PetscInt i = box.begin[0]; i < box.end[0]; ++i) {
        fixed[box.owned(i, j, k)] = d[box.local(i, j, k)] < band;
        counts[0] += !fixed[box.owned(i, j, k)];
      }
  MLSLS_CALL(VecRestoreArray(local, &d));

  const int orders = 1 << dim;
  for (;;) {
    if (stats.iterations == options.max_iterations) {
      DMRestoreLocalVector(dm, &local);
      DMRestoreGlobalVector(dm, &exchange);
      throw RunError("redistance: no convergence in " + std::to_string(options.max_iterations) +
                     " sweep rounds");
    }
    SweepResult round;
    MLSLS_CALL(VecGetArray(local, &d));
    for (int order = 0; order < orders; ++order) sweep(box, fixed, h, start, order, d, round);
    MLSLS_CALL(VecRestoreArray(local, &d));
    ++stats.iterations;
    stats.sweeps += orders;
    // One reduction: the largest update count (zero on every rank means converged) and change.
    double reduced[2] = {static_cast<double>(round.updates), round.max_change};
    MLSLS_CALL(MPI_Allreduce(MPI_IN_PLACE, reduced, 2, MPI_DOUBLE, MPI_MAX, grid.comm()));
    stats.max_change = std::max(stats.max_change, reduced[1]);
    if (reduced[0] == 0.0) break;
    // Ghost exchange: owned values to the global vector, then back out to the ghosts.
    MLSLS_CALL(DMLocalToGlobal(dm, local, INSERT_VALUES, exchange));
    MLSLS_CALL(DMGlobalToLocal(dm, exchange, INSERT_VALUES, local));
  }

  // phi = -d in the interior; cells no source reached (d = +inf) keep their input value.
  const PetscScalar* result = nullptr;
  PetscScalar* out = nullptr;
  MLSLS_CALL(VecGetArrayRead(local, &result));
  MLSLS_CALL(VecGetArray(phi, &out));
  for (PetscInt k = box.begin[2]; k < box.end[2]; ++k)
    for (PetscInt j = box.begin[1]; j < box.end[1]; ++j)
      for (PetscInt i = box.begin[0]; i < box.end[0]; ++i) {
        const PetscInt o = box.owned(i, j, k);
        if (fixed[o]) continue;
        const double value = result[box.local(i, j, k)];
        if (value < kInfinity)
          out[o] = -value;
        else
          ++counts[1];
      }
  MLSLS_CALL(VecRestoreArray(phi, &out));
  MLSLS_CALL(VecRestoreArrayRead(local, &result));
  MLSLS_CALL(DMRestoreLocalVector(dm, &local));
  MLSLS_CALL(DMRestoreGlobalVector(dm, &exchange));
  MLSLS_CALL(MPI_Allreduce(MPI_IN_PLACE, counts, 2, MPIU_INT, MPI_SUM, grid.comm()));
  stats.interior_cells = counts[0];
  stats.unreached_cells = counts[1];
  return stats;
}

}  // namespace mlsls

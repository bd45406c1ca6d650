// Grid: three DMDAs sharing one decomposition. The face DMDA has one extra point per
// direction, given to the last rank in that direction, so cell (i,j,k) and its lower faces
// live on the same rank.
#include "mlsls/grid/grid.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "mlsls/core/error.hpp"

namespace mlsls {

Grid::Grid(MPI_Comm comm, const Parameters& p)
    : comm_(comm),
      dim_(static_cast<int>(p.dim)),
      h_(cell_size(p, 0)),
      cells_(p.cells),
      lower_(p.lower),
      upper_(p.upper),
      ghost_width_(p.ghost_width) {
  const DMBoundaryType ghosted = DM_BOUNDARY_GHOSTED;  // walls: ghosts filled by BCs
  const PetscInt w = ghost_width_;
  // PETSc picks the decomposition; a first DMDA with one ghost layer tells us which, so a
  // grid too small for the rank count is an input error rather than a PETSc failure.
  auto create_cells = [&](PetscInt width, const PetscInt* lx, const PetscInt* ly,
                          const PetscInt* lz, PetscInt m, PetscInt n, PetscInt q, DM* dm) {
    if (dim_ == 2) {
      MLSLS_CALL(DMDACreate2d(comm, ghosted, ghosted, DMDA_STENCIL_BOX, cells_[0], cells_[1], m, n,
                              1, width, lx, ly, dm));
    } else {
      MLSLS_CALL(DMDACreate3d(comm, ghosted, ghosted, ghosted, DMDA_STENCIL_BOX, cells_[0],
                              cells_[1], cells_[2], m, n, q, 1, width, lx, ly, lz, dm));
    }
  };
  DM probe = nullptr;
  create_cells(1, nullptr, nullptr, nullptr, PETSC_DECIDE, PETSC_DECIDE, PETSC_DECIDE, &probe);
  MLSLS_CALL(DMSetFromOptions(probe));
  MLSLS_CALL(DMSetUp(probe));
  PetscInt probe_ranks[3] = {1, 1, 1};
  MLSLS_CALL(DMDAGetInfo(probe, nullptr, nullptr, nullptr, nullptr, &probe_ranks[0],
                         &probe_ranks[1], &probe_ranks[2], nullptr, nullptr, nullptr, nullptr,
                         nullptr, nullptr));
  const PetscInt* probe_ranges[3] = {nullptr, nullptr, nullptr};
  MLSLS_CALL(DMDAGetOwnershipRanges(probe, &probe_ranges[0], &probe_ranges[1], &probe_ranges[2]));
  std::vector<PetscInt> cell_ranges[3];
  for (int d = 0; d < dim_; ++d) {
    cell_ranges[d].assign(probe_ranges[d], probe_ranges[d] + probe_ranks[d]);
    const PetscInt narrowest = *std::min_element(cell_ranges[d].begin(), cell_ranges[d].end());
    if (narrowest < w) {
      int size = 1;
      MPI_Comm_size(comm, &size);
      DMDestroy(&probe);
      throw InputError("-grid_cells: " + std::to_string(cells_[d]) + " cells in direction " +
                       std::to_string(d) + " split over " + std::to_string(probe_ranks[d]) +
                       " of " + std::to_string(size) + " ranks leaves " +
                       std::to_string(narrowest) + " per rank, fewer than the " +
                       std::to_string(w) + " ghost layers; use more cells or fewer ranks");
    }
  }
  MLSLS_CALL(DMDestroy(&probe));
  create_cells(w, cell_ranges[0].data(), cell_ranges[1].data(),
               dim_ == 3 ? cell_ranges[2].data() : nullptr, probe_ranks[0], probe_ranks[1],
               probe_ranks[2], &cell_dm_);
  MLSLS_CALL(DMSetUp(cell_dm_));

  for (int d = 0; d < 3; ++d) {
    ranks_[d] = probe_ranks[d];
    cell_ranges_[d] = d < dim_ ? cell_ranges[d] : std::vector<PetscInt>{1};
  }
  face_dm_ = create_aligned_dm(dim_, true);
  cell_vector_dm_ = create_aligned_dm(3, false);

  const char* axis_names[3] = {"x", "y", "z"};
  for (int d = 0; d < dim_; ++d) {
    MLSLS_CALL(DMDASetFieldName(face_dm_, d, (std::string("u") + axis_names[d]).c_str()));
  }
  // Uniform coordinates of cell centres, so that PETSc viewers know the geometry.
  MLSLS_CALL(DMDASetUniformCoordinates(cell_dm_, lower_[0] + 0.5 * h_, upper_[0] - 0.5 * h_,
                                       lower_[1] + 0.5 * h_, upper_[1] - 0.5 * h_,
                                       lower_[2] + 0.5 * h_, upper_[2] - 0.5 * h_));

  PetscInt xs = 0, ys = 0, zs = 0, xm = 1, ym = 1, zm = 1;
  MLSLS_CALL(DMDAGetCorners(cell_dm_, &xs, &ys, &zs, &xm, &ym, &zm));
  owned_.begin = {xs, ys, dim_ == 3 ? zs : 0};
  owned_.end = {xs + xm, ys + ym, dim_ == 3 ? zs + zm : 1};
}

DM Grid::create_aligned_dm(PetscInt dof, bool faces) const {
  // Faces: one more point per direction, owned by the last rank in that direction.
  std::vector<PetscInt> ranges[3];
  for (int d = 0; d < dim_; ++d) {
    ranges[d] = cell_ranges_[d];
    if (faces) ranges[d].back() += 1;
  }
  const PetscInt extra = faces ? 1 : 0;
  const DMBoundaryType ghosted = DM_BOUNDARY_GHOSTED;
  DM dm = nullptr;
  if (dim_ == 2) {
    MLSLS_CALL(DMDACreate2d(comm_, ghosted, ghosted, DMDA_STENCIL_BOX, cells_[0] + extra,
                            cells_[1] + extra, ranks_[0], ranks_[1], dof, ghost_width_,
                            ranges[0].data(), ranges[1].data(), &dm));
  } else {
    MLSLS_CALL(DMDACreate3d(comm_, ghosted, ghosted, ghosted, DMDA_STENCIL_BOX, cells_[0] + extra,
                            cells_[1] + extra, cells_[2] + extra, ranks_[0], ranks_[1], ranks_[2],
                            dof, ghost_width_, ranges[0].data(), ranges[1].data(), ranges[2].data(),
                            &dm));
  }
  MLSLS_CALL(DMSetUp(dm));
  return dm;
}

Grid::~Grid() {
  DMDestroy(&cell_vector_dm_);
  DMDestroy(&face_dm_);
  DMDestroy(&cell_dm_);
}

}  // namespace mlsls

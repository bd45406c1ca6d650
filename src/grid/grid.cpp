// Grid: three DMDAs sharing one decomposition. The face DMDA has one extra point per
// direction, given to the last rank in that direction, so cell (i,j,k) and its lower faces
// live on the same rank.
#include "mlsls/grid/grid.hpp"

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
  if (dim_ == 2) {
    MLSLS_CALL(DMDACreate2d(comm, ghosted, ghosted, DMDA_STENCIL_BOX, cells_[0], cells_[1],
                            PETSC_DECIDE, PETSC_DECIDE, 1, w, nullptr, nullptr, &cell_dm_));
  } else {
    MLSLS_CALL(DMDACreate3d(comm, ghosted, ghosted, ghosted, DMDA_STENCIL_BOX, cells_[0],
                            cells_[1], cells_[2], PETSC_DECIDE, PETSC_DECIDE, PETSC_DECIDE, 1, w,
                            nullptr, nullptr, nullptr, &cell_dm_));
  }
  MLSLS_CALL(DMSetFromOptions(cell_dm_));
  MLSLS_CALL(DMSetUp(cell_dm_));

  PetscInt ranks[3] = {1, 1, 1};
  MLSLS_CALL(DMDAGetInfo(cell_dm_, nullptr, nullptr, nullptr, nullptr, &ranks[0], &ranks[1],
                         &ranks[2], nullptr, nullptr, nullptr, nullptr, nullptr, nullptr));
  const PetscInt* ranges[3] = {nullptr, nullptr, nullptr};
  MLSLS_CALL(DMDAGetOwnershipRanges(cell_dm_, &ranges[0], &ranges[1], &ranges[2]));
  std::vector<PetscInt> face_ranges[3];
  for (int d = 0; d < dim_; ++d) {
    face_ranges[d].assign(ranges[d], ranges[d] + ranks[d]);
    face_ranges[d].back() += 1;
  }

  auto create_like = [&](PetscInt dof, bool faces, DM* dm) {
    const PetscInt extra = faces ? 1 : 0;
    const PetscInt* lx = faces ? face_ranges[0].data() : ranges[0];
    const PetscInt* ly = faces ? face_ranges[1].data() : ranges[1];
    if (dim_ == 2) {
      MLSLS_CALL(DMDACreate2d(comm, ghosted, ghosted, DMDA_STENCIL_BOX, cells_[0] + extra,
                              cells_[1] + extra, ranks[0], ranks[1], dof, w, lx, ly, dm));
    } else {
      const PetscInt* lz = faces ? face_ranges[2].data() : ranges[2];
      MLSLS_CALL(DMDACreate3d(comm, ghosted, ghosted, ghosted, DMDA_STENCIL_BOX,
                              cells_[0] + extra, cells_[1] + extra, cells_[2] + extra, ranks[0],
                              ranks[1], ranks[2], dof, w, lx, ly, lz, dm));
    }
    MLSLS_CALL(DMSetUp(*dm));
  };
  create_like(dim_, true, &face_dm_);
  create_like(3, false, &cell_vector_dm_);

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

Grid::~Grid() {
  DMDestroy(&cell_vector_dm_);
  DMDestroy(&face_dm_);
  DMDestroy(&cell_dm_);
}

}  // namespace mlsls

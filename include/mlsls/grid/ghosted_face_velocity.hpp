// A ghosted copy of the MAC face velocity with its FaceVelocityView, for stencils that reach
// past this rank's faces (particle advection, cell-centred velocities). Ghosts beyond the
// domain walls are zero.
#pragma once

#include <petscdmda.h>

#include "mlsls/core/error.hpp"
#include "mlsls/grid/face_interpolation.hpp"
#include "mlsls/grid/grid.hpp"

namespace mlsls {

class GhostedFaceVelocity {
 public:
  GhostedFaceVelocity(const Grid& grid, Vec face_velocity) : dm_(grid.face_dm()) {
    MLSLS_CALL(DMGetLocalVector(dm_, &local_));
    MLSLS_CALL(VecSet(local_, 0.0));
    MLSLS_CALL(DMGlobalToLocalBegin(dm_, face_velocity, INSERT_VALUES, local_));
    MLSLS_CALL(DMGlobalToLocalEnd(dm_, face_velocity, INSERT_VALUES, local_));
    PetscInt s[3] = {0, 0, 0}, m[3] = {1, 1, 1};
    MLSLS_CALL(DMDAGetGhostCorners(dm_, &s[0], &s[1], &s[2], &m[0], &m[1], &m[2]));
    if (grid.dim() == 2) {
      s[2] = 0;
      m[2] = 1;
    }
    MLSLS_CALL(VecGetArrayRead(local_, &array_));
    view_.data = array_;
    view_.dim = grid.dim();
    view_.h = grid.h();
    for (int d = 0; d < 3; ++d) {
      view_.start[d] = static_cast<int>(s[d]);
      view_.size[d] = static_cast<int>(m[d]);
      view_.lower[d] = grid.lower()[d];
    }
  }
  ~GhostedFaceVelocity() {
    VecRestoreArrayRead(local_, &array_);
    DMRestoreLocalVector(dm_, &local_);
  }
  GhostedFaceVelocity(const GhostedFaceVelocity&) = delete;
  GhostedFaceVelocity& operator=(const GhostedFaceVelocity&) = delete;

  const FaceVelocityView& view() const { return view_; }

 private:
  DM dm_;
  Vec local_ = nullptr;
  const PetscScalar* array_ = nullptr;
  FaceVelocityView view_{};
};

}  // namespace mlsls

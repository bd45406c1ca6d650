// Flat indexing of DMDA arrays (owned or ghosted boxes) and ghosted read-only copies of
// global vectors, shared by the modules that walk cells and faces.
#pragma once

#include <petscdmda.h>

#include "mlsls/core/error.hpp"

namespace mlsls {

// Index box of a DMDA array, owned or ghosted; the third axis is [0, 1) in 2D.
struct ArrayBox {
  PetscInt start[3] = {0, 0, 0};
  PetscInt size[3] = {1, 1, 1};
  PetscInt index(PetscInt i, PetscInt j, PetscInt k) const {
    return ((k - start[2]) * size[1] + (j - start[1])) * size[0] + (i - start[0]);
  }
  PetscInt index(const PetscInt (&p)[3]) const { return index(p[0], p[1], p[2]); }
};

inline ArrayBox owned_box(DM dm, int dim) {
  ArrayBox box;
  MLSLS_CALL(DMDAGetCorners(dm, &box.start[0], &box.start[1], &box.start[2], &box.size[0],
                            &box.size[1], &box.size[2]));
  if (dim == 2) box.start[2] = 0, box.size[2] = 1;
  return box;
}

inline ArrayBox ghosted_box(DM dm, int dim) {
  ArrayBox box;
  MLSLS_CALL(DMDAGetGhostCorners(dm, &box.start[0], &box.start[1], &box.start[2], &box.size[0],
                                 &box.size[1], &box.size[2]));
  if (dim == 2) box.start[2] = 0, box.size[2] = 1;
  return box;
}

// A ghosted local copy of a global vector of `dm`, restored on destruction.
class LocalCopy {
 public:
  // Ghosts the global vector does not cover (beyond DM_BOUNDARY_GHOSTED walls) read `fill`.
  LocalCopy(DM dm, Vec global, PetscScalar fill = 0.0) : dm_(dm) {
    MLSLS_CALL(DMGetLocalVector(dm_, &local_));
    MLSLS_CALL(VecSet(local_, fill));
    MLSLS_CALL(DMGlobalToLocalBegin(dm_, global, INSERT_VALUES, local_));
    MLSLS_CALL(DMGlobalToLocalEnd(dm_, global, INSERT_VALUES, local_));
    MLSLS_CALL(VecGetArrayRead(local_, &values_));
  }
  ~LocalCopy() {
    VecRestoreArrayRead(local_, &values_);
    DMRestoreLocalVector(dm_, &local_);
  }
  LocalCopy(const LocalCopy&) = delete;
  LocalCopy& operator=(const LocalCopy&) = delete;
  const PetscScalar* values() const { return values_; }

 private:
  DM dm_;
  Vec local_ = nullptr;
  const PetscScalar* values_ = nullptr;
};

}  // namespace mlsls

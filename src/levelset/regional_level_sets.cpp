#include "mlsls/levelset/regional_level_sets.hpp"

#include "mlsls/core/error.hpp"

namespace mlsls {

namespace {

// Every cell of a slot vector (global or local) empty.
void clear_all_slots(Vec slots) {
  PetscScalar* a = nullptr;
  PetscInt n = 0;
  MLSLS_CALL(VecGetLocalSize(slots, &n));
  MLSLS_CALL(VecGetArray(slots, &a));
  for (PetscInt c = 0; c < n / kSlotDofs; ++c) clear_slots(&a[c * kSlotDofs]);
  MLSLS_CALL(VecRestoreArray(slots, &a));
}

}  // namespace

RegionalLevelSets::RegionalLevelSets(const Grid& grid)
    : grid_(grid), slots_(slots_for_dimension(grid.dim())) {
  dm_ = grid.create_aligned_dm(kSlotDofs, false);
  MLSLS_CALL(DMCreateGlobalVector(dm_, &global_));
  MLSLS_CALL(PetscObjectSetName(reinterpret_cast<PetscObject>(global_), "level_set_slots"));
  MLSLS_CALL(DMCreateLocalVector(dm_, &local_));
  MLSLS_CALL(DMCreateGlobalVector(grid.cell_dm(), &correction_));
  MLSLS_CALL(DMCreateLocalVector(grid.cell_dm(), &local_correction_));
  MLSLS_CALL(VecSet(correction_, 0.0));
  // Empty slots everywhere.
  clear_all_slots(global_);
  update_ghosts();
}

RegionalLevelSets::~RegionalLevelSets() {
  if (local_array_) VecRestoreArrayRead(local_, &local_array_);
  if (local_correction_array_) VecRestoreArrayRead(local_correction_, &local_correction_array_);
  VecDestroy(&local_correction_);
  VecDestroy(&correction_);
  VecDestroy(&local_);
  VecDestroy(&global_);
  DMDestroy(&dm_);
}

SlotView RegionalLevelSets::update_ghosts() {
  if (local_array_) MLSLS_CALL(VecRestoreArrayRead(local_, &local_array_));
  local_array_ = nullptr;
  // Ghosts beyond the domain walls stay empty.
  clear_all_slots(local_);
  MLSLS_CALL(DMGlobalToLocalBegin(dm_, global_, INSERT_VALUES, local_));
  MLSLS_CALL(DMGlobalToLocalEnd(dm_, global_, INSERT_VALUES, local_));
  MLSLS_CALL(VecGetArrayRead(local_, &local_array_));
  if (local_correction_array_)
    MLSLS_CALL(VecRestoreArrayRead(local_correction_, &local_correction_array_));
  MLSLS_CALL(VecSet(local_correction_, 0.0));
  MLSLS_CALL(DMGlobalToLocalBegin(grid_.cell_dm(), correction_, INSERT_VALUES, local_correction_));
  MLSLS_CALL(DMGlobalToLocalEnd(grid_.cell_dm(), correction_, INSERT_VALUES, local_correction_));
  MLSLS_CALL(VecGetArrayRead(local_correction_, &local_correction_array_));
  return view();
}

SlotView RegionalLevelSets::view() const {
  SlotView v;
  v.data = local_array_;
  v.correction = local_correction_array_;
  v.dim = grid_.dim();
  PetscInt s[3] = {0, 0, 0}, m[3] = {1, 1, 1};
  DMDAGetGhostCorners(dm_, &s[0], &s[1], &s[2], &m[0], &m[1], &m[2]);
  if (v.dim == 2) {
    s[2] = 0;
    m[2] = 1;
  }
  for (int d = 0; d < 3; ++d) {
    v.start[d] = static_cast<int>(s[d]);
    v.size[d] = static_cast<int>(m[d]);
    v.lower[d] = grid_.lower()[d];
  }
  v.h = grid_.h();
  return v;
}

}  // namespace mlsls

// The regional narrow-band level sets phi_i (paper 4.2.2) in sparse slots (level_set_slots.hpp)
// on a DMDA aligned with the cells, with a ghosted copy for stencils that cross rank borders.
#pragma once

#include <petscdmda.h>

#include "mlsls/grid/grid.hpp"
#include "mlsls/grid/level_set_slots.hpp"

namespace mlsls {

class RegionalLevelSets {
 public:
  explicit RegionalLevelSets(const Grid& grid);
  ~RegionalLevelSets();
  RegionalLevelSets(const RegionalLevelSets&) = delete;
  RegionalLevelSets& operator=(const RegionalLevelSets&) = delete;

  DM dm() const { return dm_; }
  Vec global() const { return global_; }  // owned cells, kSlotDofs each
  int slots() const { return slots_; }
  // Refreshes the ghosted copy from the owned slots (collective) and returns its view.
  SlotView update_ghosts();
  SlotView view() const;  // of the last update_ghosts()
  Vec local() const { return local_; }
  Vec correction() const { return correction_; }  // owned cells, one value each

 private:
  const Grid& grid_;
  int slots_;
  DM dm_ = nullptr;
  Vec global_ = nullptr;
  Vec local_ = nullptr;
  const PetscScalar* local_array_ = nullptr;
  Vec correction_ = nullptr;
  Vec local_correction_ = nullptr;
  const PetscScalar* local_correction_array_ = nullptr;
};

}  // namespace mlsls

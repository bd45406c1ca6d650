// PETSc log stages by name: one per pipeline stage, registered once per process however
// many Simulation objects are made, so -log_view reads like the time step.
#pragma once

#include <petsclog.h>

#include "mlsls/core/error.hpp"

namespace mlsls {

inline PetscLogStage log_stage(const char* name) {
  PetscLogStage stage = -1;
  MLSLS_CALL(PetscLogStageGetId(name, &stage));
  if (stage < 0) MLSLS_CALL(PetscLogStageRegister(name, &stage));
  return stage;
}

}  // namespace mlsls

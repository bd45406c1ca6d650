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

// A PETSc log event by name (registered once per process), for work inside a stage that
// -log_view should show by itself: the MLS fit batches, on the CPU or the GPU.
inline PetscLogEvent log_event(const char* name) {
  static PetscClassId classid = 0;
  if (classid == 0) MLSLS_CALL(PetscClassIdRegister("mlsls", &classid));
  PetscLogEvent event = -1;
  MLSLS_CALL(PetscLogEventGetId(name, &event));
  if (event < 0) MLSLS_CALL(PetscLogEventRegister(name, classid, &event));
  return event;
}

}  // namespace mlsls

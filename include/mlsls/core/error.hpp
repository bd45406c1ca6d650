// Errors: input errors (a bad option, file or scene) and PETSc failures become exceptions that
// main() turns into one clear message and a non-zero exit.
#pragma once

#include <petscsys.h>

#include <stdexcept>
#include <string>

namespace mlsls {

// The user's input is wrong: the message names the option, file or scene element at fault.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
};

// The run cannot continue (a NaN, a diverged solver, an I/O failure).
class RunError : public std::runtime_error {
 public:
  explicit RunError(const std::string& what) : std::runtime_error(what) {}
};

// A step failed on every rank alike (a non-finite field, a diverged pressure solve): the run
// stops after writing the state of the last good step, and every rank knows it.
class StepFailure : public RunError {
 public:
  explicit StepFailure(const std::string& what) : RunError(what) {}
};

// A PETSc call returned an error code; PETSc has already printed its own trace.
class PetscFailure : public std::runtime_error {
 public:
  PetscFailure(PetscErrorCode code, const char* file, int line)
      : std::runtime_error("PETSc error " + std::to_string(static_cast<int>(code)) + " at " + file +
                           ":" + std::to_string(line)),
        code(code) {}
  PetscErrorCode code;
};

}  // namespace mlsls

// Wrap every PETSc call in C++ code: MLSLS_CALL(VecSet(x, 0.0));
#define MLSLS_CALL(...)                                                                           \
  do {                                                                                            \
    PetscErrorCode mlsls_ierr_ = (__VA_ARGS__);                                                   \
    if (PetscUnlikely(mlsls_ierr_)) throw ::mlsls::PetscFailure(mlsls_ierr_, __FILE__, __LINE__); \
  } while (0)

// mlsls-bench: accuracy against cost, one JSON object per line (cases grow with the issues).
//   mlsls-bench curvature [-dim 2|3] ...
#include <petscsys.h>

#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "mlsls/core/error.hpp"

static const char kHelp[] = "mlsls-bench: accuracy and timing benchmarks of mlsls.\n"
                            "Usage: mlsls-bench CASE [options]; cases: (none built yet)\n\n";

int main(int argc, char** argv) {
  PetscErrorCode ierr = PetscInitialize(&argc, &argv, nullptr, kHelp);
  if (ierr) return 2;
  int status = 0;
  const std::string which = argc > 1 ? argv[1] : "";
  PetscPrintf(PETSC_COMM_WORLD, "mlsls-bench: unknown case '%s'\n", which.c_str());
  status = 2;
  PetscFinalize();
  return status;
}

// Helpers shared by the MPI tests: options scoped to one test, gathering DMDA vectors in
// natural order, and a scratch directory.
#pragma once

#include <gtest/gtest.h>
#include <petscdmda.h>

#include <string>
#include <vector>

#include "mlsls/core/parameters.hpp"

namespace mlsls::testing {

// Installs a fresh options database for the lifetime of the object, holding `options`
// (e.g. "-dim 3 -grid_cells 16"), so tests never see each other's options.
class ScopedOptions {
 public:
  explicit ScopedOptions(const std::string& options) {
    PetscOptionsCreate(&options_);
    PetscOptionsInsertString(options_, options.c_str());
    PetscOptionsPush(options_);
  }
  ~ScopedOptions() {
    PetscOptionsPop();
    PetscOptionsDestroy(&options_);
  }
  ScopedOptions(const ScopedOptions&) = delete;
  ScopedOptions& operator=(const ScopedOptions&) = delete;

 private:
  PetscOptions options_ = nullptr;
};

// Parameters as `mlsls OPTIONS` would read them.
inline Parameters parameters_from(const std::string& options, MPI_Comm comm = PETSC_COMM_WORLD) {
  ScopedOptions scope(options);
  Parameters p;
  read_parameters(comm, p);
  return p;
}

// The whole of a DMDA vector, in natural (i fastest) order, on every rank.
inline std::vector<double> gather_natural(DM dm, Vec v) {
  Vec natural = nullptr, all = nullptr;
  DMDACreateNaturalVector(dm, &natural);
  DMDAGlobalToNaturalBegin(dm, v, INSERT_VALUES, natural);
  DMDAGlobalToNaturalEnd(dm, v, INSERT_VALUES, natural);
  VecScatter scatter = nullptr;
  VecScatterCreateToAll(natural, &scatter, &all);
  VecScatterBegin(scatter, natural, all, INSERT_VALUES, SCATTER_FORWARD);
  VecScatterEnd(scatter, natural, all, INSERT_VALUES, SCATTER_FORWARD);
  PetscInt n = 0;
  VecGetSize(all, &n);
  const PetscScalar* a = nullptr;
  VecGetArrayRead(all, &a);
  std::vector<double> values(a, a + n);
  VecRestoreArrayRead(all, &a);
  VecScatterDestroy(&scatter);
  VecDestroy(&all);
  VecDestroy(&natural);
  return values;
}

inline int rank() {
  int r = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &r);
  return r;
}
inline int size() {
  int s = 1;
  MPI_Comm_size(PETSC_COMM_WORLD, &s);
  return s;
}

// A scratch directory unique to this test and rank count, emptied first (collective).
std::string scratch_directory(const std::string& name);

}  // namespace mlsls::testing

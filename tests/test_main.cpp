// GoogleTest main for MPI tests: PETSc is initialised once; only rank 0 prints, and the test
// fails everywhere if it failed on any rank.
#include <gtest/gtest.h>
#include <petscsys.h>

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (PetscInitialize(&argc, &argv, nullptr, nullptr)) return 1;
  int rank = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  ::testing::TestEventListeners& listeners = ::testing::UnitTest::GetInstance()->listeners();
  if (rank != 0) delete listeners.Release(listeners.default_result_printer());
  int failed = RUN_ALL_TESTS() != 0 ? 1 : 0;
  MPI_Allreduce(MPI_IN_PLACE, &failed, 1, MPI_INT, MPI_MAX, PETSC_COMM_WORLD);
  PetscFinalize();
  return failed;
}

#include <cstdlib>
#include <string>

#include "support/test_support.hpp"

namespace mlsls::testing {

std::string scratch_directory(const std::string& name) {
  const std::string dir = std::string("test_output/") + name + "_np" + std::to_string(size());
  if (rank() == 0) {
    const std::string command = "rm -rf '" + dir + "' && mkdir -p '" + dir + "'";
    if (std::system(command.c_str()) != 0) ADD_FAILURE() << "cannot create " << dir;
  }
  MPI_Barrier(PETSC_COMM_WORLD);
  return dir;
}

}  // namespace mlsls::testing

// mlsls: set up a scene from the PETSc options database and run it.
//   mpirun -n 2 mlsls -options_file inputs/four_bubbles_2d.opts
#include <petscsys.h>

#include <cstdio>
#include <exception>

#include "mlsls/app/simulation.hpp"
#include "mlsls/core/error.hpp"
#include "mlsls/core/parameters.hpp"

static const char kHelp[] =
    "mlsls: Moving Least-Squares/Level-Set particle solver for bubble and foam flow.\n"
    "Every setting is an option (below, with its default); an options file is read with\n"
    "-options_file FILE. With no options it runs the built-in scene of four 2D soap bubbles.\n\n";

int main(int argc, char** argv) {
  PetscErrorCode ierr = PetscInitialize(&argc, &argv, nullptr, kHelp);
  if (ierr) {
    std::fprintf(stderr, "mlsls: error: could not start (bad command line or -options_file)\n");
    return 2;
  }
  int status = 0;
  try {
    mlsls::Parameters parameters;
    if (mlsls::read_parameters(PETSC_COMM_WORLD, parameters)) {
      mlsls::Simulation simulation(PETSC_COMM_WORLD, parameters);
      mlsls::require_no_unused_options();
      simulation.initialize();
      simulation.run();
    }
  } catch (const mlsls::InputError& e) {
    // Input errors are found identically on every rank: report once and end cleanly.
    PetscPrintf(PETSC_COMM_WORLD, "mlsls: error: %s\n", e.what());
    status = 2;
  } catch (const mlsls::StepFailure& e) {
    // A step failed on every rank alike, after its last good state was written.
    PetscPrintf(PETSC_COMM_WORLD, "mlsls: error: %s\n", e.what());
    status = 3;
  } catch (const std::exception& e) {
    // Possibly on some ranks only: report from this rank and abort the job.
    int rank = 0;
    MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
    std::fprintf(stderr, "mlsls: error on rank %d: %s\n", rank, e.what());
    std::fflush(stderr);
    MPI_Abort(PETSC_COMM_WORLD, 3);
  }
  PetscFinalize();
  return status;
}

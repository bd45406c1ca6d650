// Redistancing the region interiors (paper 4.2.2): once phi_G = min_i phi_i is rebuilt in the
// narrow band, the cells deeper than the band get phi_G = -(distance to the nearest interface)
// by solving the Eikonal equation |grad phi| = 1 with the band cells held fixed.
#pragma once

#include <petscvec.h>

#include <limits>

#include "mlsls/grid/grid.hpp"

namespace mlsls {

struct RedistanceOptions {
  // Distances beyond this are not computed: such cells get phi = -max_distance. The capped
  // discrete solution is min(d, max_distance) of the uncapped one, on any rank count.
  double max_distance = std::numeric_limits<double>::infinity();
  // Sweep rounds (2^dim sweeps and one ghost exchange each) before giving up with a RunError.
  int max_iterations = 10000;
};

struct RedistanceStats {
  int iterations = 0;            // sweep rounds, the last of which changed nothing
  int sweeps = 0;                // iterations * 2^dim
  double max_change = 0.;        // largest finite change of d in one update, over all rounds
  PetscInt interior_cells = 0;   // cells recomputed (phi <= -band on input), all ranks
  PetscInt unreached_cells = 0;  // interior cells no band cell reaches: input value kept
};

// phi: a global cell vector of grid.cell_dm() holding phi_G <= 0. Cells with phi > -band are
// the narrow band: their values are sources and are left bitwise unchanged. Every other cell
// is overwritten with -d, d the first-order Godunov solution of |grad d| = 1 (parallel fast
// sweeping). Domain walls are not sources. Collective; the result does not depend on the rank
// count or on the input values of the interior cells.
RedistanceStats redistance_interior(const Grid& grid, Vec phi, double band,
                                    const RedistanceOptions& options = {});

}  // namespace mlsls

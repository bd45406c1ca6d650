// Analytic velocity fields in place of the flow solver (geometry validation, VALIDATION.md).
// Face velocities come from a stream function psi, u = d psi/dy, v = -d psi/dx, differenced
// across each face, so the discrete divergence of every cell is zero to round-off.
#pragma once

#include <petscvec.h>

#include "mlsls/core/parameters.hpp"
#include "mlsls/grid/grid.hpp"

namespace mlsls {

// Sets the face velocities to the prescribed field at time t. 3D solid rotation turns about
// the z axis through the domain centre; the single vortex is 2D only (LeVeque 1996).
void set_prescribed_velocity(const Grid& grid, const Parameters& parameters, double time,
                             Vec face_velocity);

}  // namespace mlsls

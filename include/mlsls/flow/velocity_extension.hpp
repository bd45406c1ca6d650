// Extension of the MAC face velocity from one phase's faces over the faces next to them
// (the ghost-fluid treatment of the velocity, Fedkiw et al. 1999). Across a liquid-gas
// interface the inviscid tangential velocity jumps: a mode-2 drop's inner and outer potential
// flows meet with opposite tangential velocities. Interpolated across the interface, u then
// mixes the two, and a face the interface sweeps keeps the other phase's velocity. On the
// inviscid mode-2 drop at density ratio 1000 (D/h 12.8) this made the kinetic-energy peaks
// decay at 3.6 per second; Basilisk's rate there is 0.91. Three places of an inviscid scene's
// step use the extension (with a viscosity the velocity is continuous across the interface):
//   - the faces the liquid took over since the last step start from its velocity
//     (start_taken_faces_from_their_class);
//   - advect_velocity_by_class advects each phase with its own velocity, extended over the
//     faces its traces read;
//   - after the projection the particles move through the liquid's linear extrapolation over
//     the gas faces next to it, so that they carry the liquid's velocity; those gas faces
//     take only the extrapolation's normal part (add_normal_part_of_extension), the gas
//     keeping its own tangential velocity. Taking the whole of it, as these faces did before,
//     held the gas next to the liquid to the liquid's tangential velocity every step, a
//     no-slip wall in an inviscid gas: each step shed vorticity into it, and the air around a
//     water drop translating at 0.5 m/s (2D, R = 20 cells) sped up from 0.73 to 2.45 m/s in
//     0.02 s while the drop slowed from 0.49 to 0.44 m/s
//     (tests/validation/test_translating_drop).
#pragma once

#include <petscvec.h>

#include "mlsls/grid/grid.hpp"
#include "mlsls/grid/regions.hpp"

namespace mlsls {

enum class Extrapolation {
  constant,  // the mean of the known lattice neighbours of the same component
  linear,    // per neighbour q (and the next one q' beyond it, when known): 2 u_q - u_q'
};

// known: a global vector of grid.face_dm(), 1 on the faces whose value stands and 0
// elsewhere. Each of `layers` passes gives every unknown face next to a known one (its
// component's lattice neighbours along each axis) the mean of their extrapolations and
// marks it known. One pass per ghost exchange, reading only the last pass's values, so the
// result does not depend on the decomposition. The points past the last cell (no face) stay
// unknown, and the faces on the domain's walls keep their values (u.n = 0 on a closed wall).
void extend_face_velocity(const Grid& grid, int layers, Extrapolation extrapolation, Vec known,
                          Vec face_velocity);

// face_velocity += (Delta . n) n_c on each face where Delta = extended - face_velocity is not
// zero: of an extension over the gas faces next to the liquid, only the part along the
// interface's normal n (the gradient of the signed distance, phi_G with the gas's sign turned,
// by central differences at the face; one-sided at walls). Delta's other components at a face
// are the mean of the changed faces of that component on the face's two cells. Both vectors
// are global vectors of grid.face_dm(); phi and chi global vectors of grid.cell_dm().
void add_normal_part_of_extension(const Grid& grid, const RegionTable& regions, Vec phi, Vec chi,
                                  Vec extended, Vec face_velocity);

// known = 1 where face_class (a global vector of grid.face_dm()) holds the class c, else 0.
void mark_faces_of_class(Vec face_class, int c, Vec known);

// The faces that class c took over since class_before was set (class_now == c, class_before
// != c: the liquid's faces ahead of its moving interface) start from class c's own velocity,
// face_velocity extended constant by one layer over the faces of class_before's other
// classes. Left as they were, they carried the other phase's tangential velocity into
// their first advection (at a translating drop's flanks the air's -U in the lab frame, the
// drop's +U), and the water drop of test_translating_drop slowed by 5% in 0.02 s. Constant,
// not linear: the linear extrapolation's noise, fed into the liquid a cell at a time, grew
// kicks at 256^2 (8.8 U, pieces shed). class_before and class_now: global vectors of
// grid.face_dm() as mark_faces_of_class reads them; face_velocity updated in place.
void start_taken_faces_from_their_class(const Grid& grid, Vec class_before, Vec class_now, int c,
                                        Vec face_velocity);

}  // namespace mlsls

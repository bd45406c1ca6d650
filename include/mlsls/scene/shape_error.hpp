// How far a tracked region is from an exact shape (VALIDATION.md "Geometry"): the area (3D:
// volume) of their symmetric difference, and the exact boundary measure that Enright et al.
// (2002) divide it by for the L1 shape error E = (1/L) * integral |H(-phi_exact) - H(-phi)|.
#pragma once

#include <petscvec.h>

#include <array>
#include <functional>

#include "mlsls/grid/grid.hpp"
#include "mlsls/grid/level_set_slots.hpp"
#include "mlsls/scene/primitives.hpp"

namespace mlsls {

// Signed distance of the exact shape (negative inside); only its sign is used.
using ExactShape = std::function<double(const std::array<double, 3>&)>;

// Area (3D: volume) of region `region` minus the exact shape plus the exact shape minus the
// region (collective, the same on every rank). The region is {phi_region < 0} from its
// regional level set `slots` (ghosted, bilinear/trilinear between cell centres, as the
// particles see it) where the cell holds a slot for it, else {chi = region}. Cells near
// either interface are sampled at `samples_per_axis`^dim points (midpoint rule), the others
// count whole.
double symmetric_difference(const Grid& grid, Vec chi, const SlotView& slots, int region,
                            const ExactShape& exact, int samples_per_axis);

// Sharp area (3D: volume) of region `region`, {phi_region < 0} sampled as above (the region
// table's volume smooths H over 1.5 h instead, which on a disk a few cells across is biased
// by a few percent, and by a different amount once phi is no longer an exact distance).
double sharp_volume(const Grid& grid, Vec chi, const SlotView& slots, int region,
                    int samples_per_axis);

// Length (3D: area) of a primitive's boundary: 2 pi r or 4 pi r^2 for a sphere, and for a 2D
// sphere with cuts the arcs outside the cuts plus the cut edges inside the disk (sampled, to
// about 1e-6 relative). NaN for what it cannot measure (3D cuts, boxes, half spaces).
double boundary_measure(const Primitive& primitive, int dim);

// The exact shape of `primitive` after a rigid rotation by `angle` (radians, counter-
// clockwise in the x-y plane) about `centre`: its signed distance at the point rotated back.
ExactShape rotated_shape(const Primitive& primitive, int dim, const std::array<double, 3>& centre,
                         double angle);

}  // namespace mlsls

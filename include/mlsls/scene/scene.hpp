// A scene: an ambient region 0 plus one region per primitive. A cell belongs to the last
// primitive (in the order tank, boxes, spheres) that contains its centre.
#pragma once

#include <petscvec.h>

#include <vector>

#include "mlsls/core/parameters.hpp"
#include "mlsls/grid/grid.hpp"
#include "mlsls/grid/regions.hpp"
#include "mlsls/levelset/regional_level_sets.hpp"
#include "mlsls/scene/primitives.hpp"

namespace mlsls {

struct Scene {
  Phase ambient_phase = Phase::gas;
  std::vector<Primitive> primitives;  // region i+1 is primitives[i]
};

// The scene the options ask for (presets, primitives, sphere file, random pack). Throws
// InputError when it cannot be built: primitives outside the domain, overlapping spheres.
Scene make_scene(const Parameters& parameters);

// Fills the indicator chi (region index per cell), the global level set phi (negative
// distance to the boundary of the cell's own region, paper 4.1.2) and the face velocities
// (each face takes the initial velocity of the region at its centre), and the region table.
// Throws InputError for a region that covers no cell.
void build_scene(const Scene& scene, const Parameters& parameters, const Grid& grid,
                 RegionTable& regions, Vec chi, Vec phi, Vec face_velocity);

// The regional level sets phi_i of the scene in a band |phi_i| < band around each region's
// boundary (paper 4.2.2), from the primitives' signed distances combined as set
// differences: region k = P_k minus the later primitives, phi_k = max(d_k, -d_l, ...);
// the ambient region's phi_0 = max over primitives of -d_l. Box faces on the domain walls
// are walls, not interfaces.
void initial_regional_level_sets(const Scene& scene, const Grid& grid, double band,
                                 RegionalLevelSets& level_sets);

}  // namespace mlsls

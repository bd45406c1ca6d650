// Topological evolution (paper 4.2.4, the fourth stage of the geometric evolution): the
// connected components of every region on the indicator chi_G.
//   - Splitting: a region in several pieces keeps its largest; each other piece becomes a
//     new region of the same phase, with its share of the region's target volume, and the
//     particles and level-set slots nearest to it.
//   - Fragments too small to resolve (equivalent radius below -tracking_min_fragment_radius
//     cells; a ball that small is narrower than the MLS fits, and its curvature, of order
//     1/h, drives spurious pressure spikes) join the region around them instead, with their
//     particles and those of the surrounding region's boundary next to them dropped. Target
//     volumes stay: divergence control conserves each region's volume through the loss.
//   - A gas piece that films bound (other gas regions around it: the ambient pocket that
//     colliding bubbles close around) never becomes a region of its own. Below an equivalent
//     radius of -tracking_min_pocket_radius cells (0 by default; 4.5 in the 3D four bubbles'
//     input) it drains into the region around it, as a fragment does; above it, it stays a
//     piece of its region.
//   - A piece that its own particles no longer bound (they were dropped, as on a filament
//     thinner than a cell, while the cells beyond every band kept their region) joins the
//     region around it too, whatever its size, unless it is its region's largest.
//   - Merging: liquid regions whose cells touch become one, the smallest index of the group
//     (gas regions never merge: the film between two bubbles stays).
//   - A region split off earlier that has no cell left (its last cells went to its
//     neighbours) hands its target volume back to its nearest ancestor of the same phase that
//     still has cells: otherwise divergence control would shrink the region that took the
//     piece's fluid back to a target that no longer counts it.
#pragma once

#include <petscvec.h>

#include <string>
#include <vector>

#include "mlsls/core/parameters.hpp"
#include "mlsls/grid/grid.hpp"
#include "mlsls/grid/regions.hpp"
#include "mlsls/levelset/regional_level_sets.hpp"
#include "mlsls/particles/particles.hpp"

namespace mlsls {

struct TopologyEvent {
  enum class Kind { split, absorbed, merged, vanished } kind = Kind::split;
  int region = 0;        // the region that lost the piece (merged: the region merged away)
  int into = 0;          // split: the new region; absorbed, merged: the region that took it;
                         // vanished: the ancestor its target returned to (-1: none)
  long long cells = 0;   // cells of the piece (0 for merged)
  bool unbound = false;  // absorbed: the piece's own particles no longer bound it
};

struct TopologyStats {
  std::vector<TopologyEvent> events;  // identical on all ranks, in component order
  long long particles_dropped = 0;    // by merges, stale cells and absorbed fragments
  long long unbound_cells = 0;        // stale cells that took the region around them
};

// Collective; the result does not depend on the rank count. chi, the slots of `level_sets`
// (ghosts refreshed) and the owned `particles` are updated; new regions are appended to
// `regions`.
TopologyStats evolve_topology(const Grid& grid, const TrackingParameters& tracking,
                              RegionTable& regions, Vec chi, RegionalLevelSets& level_sets,
                              Particles& particles);

// Vanishing (see above): every region with a positive target and no cell (cells[r] == 0)
// returns its target to its nearest ancestor (Region::parent, followed) of the same phase
// with cells, or, without one, drops it; one `vanished` event each. Pure bookkeeping on the
// replicated table, so identical on all ranks.
void return_vanished_targets(RegionTable& regions, const std::vector<long long>& cells,
                             std::vector<TopologyEvent>& events);

// One line per event, e.g. "region 0 (ambient): 17 cells joined region 2 (sphere 2)".
std::string describe(const TopologyEvent& event, const RegionTable& regions);

}  // namespace mlsls

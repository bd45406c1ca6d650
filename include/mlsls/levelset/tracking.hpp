// The geometric evolution of paper 4.2, one stage a file:
//   advect_particles   (src/particles/advect_particles.cpp)   4.2.1
//   particles_to_grid  (src/levelset/particles_to_grid.cpp)   4.2.2, Algorithm 1
//   grid_to_particles  (src/levelset/grid_to_particles.cpp)   4.2.3, eq. (4), reseeding
//   seed_particles     (src/particles/seed_particles.cpp)     initial particles
#pragma once

#include <petscvec.h>

#include <cstdint>

#include "mlsls/core/parameters.hpp"
#include "mlsls/grid/grid.hpp"
#include "mlsls/grid/regions.hpp"
#include "mlsls/levelset/regional_level_sets.hpp"
#include "mlsls/particles/particles.hpp"

namespace mlsls {

// What a tracking step did, summed over ranks.
struct TrackingStats {
  long long particles = 0;       // owned particles after the stage
  long long band_cells = 0;      // cells holding at least one slot
  long long overlap_cells = 0;   // two regions both claim the cell by more than h/2
  long long vacuum_cells = 0;    // no region claims the cell by more than h/2
  long long fallback_fits = 0;   // Algorithm 1 fell back to the closest particle
  long long beyond_edge = 0;     // band values skipped: the cell lies off a particle curve's end
  long long capped = 0;          // gas inside values bounded by the last step's indicator
  long long reseeded_cells = 0;  // (cell, region) pairs refilled
  long long removed = 0;         // particles removed as too close to a neighbour
  long long lost = 0;            // particles that left their region's band and were dropped
  long long disagreeing = 0;     // particles dropped where two regions disagree by over h/2
  long long subcell = 0;         // particles dropped on a feature thinner than a cell
  long long inverted = 0;        // gas particles dropped whose inside their region's phi_i
                                 // puts outside (a crossed sheet of a closing film)
  int settle_passes = 0;         // passes of the step's settle onto the MLS surfaces
  double settle_rms = 0.0;       // RMS distance its last pass moved the particles (cells)
};

// Smallest cosine (60 degrees) between a particle's normal and the MLS normal fitted at it,
// or between a reseeded particle's fitted normal and its closest particle's: a larger turn
// within one step means the fit is not a graph over the tangent plane (an under-resolved tip).
constexpr double kNormalAgreement = 0.5;

// Deterministic id of the k-th particle seeded in a cell's slot at a step: unique, and the
// same whichever rank seeds it.
std::int64_t seed_id(std::int64_t step, std::int64_t cell, int slot, int k, std::int64_t cells);

// Projects x onto phi_i = 0 by `iterations` Newton steps x -= phi grad phi / |grad phi|^2
// (eq. 4), writing the unit normal grad phi / |grad phi|; false if x leaves the band.
bool project_to_interface(const SlotView& view, int region, double x[3], double normal[3],
                          int iterations);

// Whether phi_i = 0 passes through cell (i, j, k), from phi_i and its gradient at the centre
// (the plane test |phi| <= h/2 sum_d |n_d|).
bool interface_crosses_cell(const Grid& grid, const SlotView& view, PetscInt i, PetscInt j,
                            PetscInt k, int region);

// A point of the cell around `centre` drawn from the particle id alone (any rank draws the
// same).
void random_point_in_cell(std::int64_t id, const std::array<double, 3>& centre, double h, int dim,
                          double x[3]);

// Seeds n_seed particles of `region` (slot `slot` of owned cell i, j, k) projected onto
// phi_i = 0, appended to `particles`.
void seed_cell(const Grid& grid, const TrackingParameters& tracking, const SlotView& view,
               std::int64_t step, PetscInt i, PetscInt j, PetscInt k, int slot, int region,
               Particles& particles);

// Seeds n_seed particles in every owned cell that phi_i = 0 crosses, for each region i in its
// slots, projected onto phi_i = 0 (paper 4.2.3); those landing outside the cell are
// dropped. Uses the ghosted slots `view`.
void seed_particles(const Grid& grid, const TrackingParameters& tracking, const SlotView& view,
                    std::int64_t step, Particles& particles);

// Moves owned particles through the face velocity (RK3, the field frozen over the step) and
// advances normals by dn/dt = -(grad u)^T n (paper 4.2.1).
void advect_particles(const Grid& grid, Vec face_velocity, double dt, Particles& particles);

// Rebuilds the regional level sets from the particles (owned + halo) by Algorithm 1 in the
// band, corrects overlap and vacuum, and sets phi_G = min_i phi_i and chi_G = argmin in the
// band. Cells outside every band keep chi and get phi_G = -band (redistanced afterwards).
// Owned particles get the normal of their region's MLS surface at their foot. step_travel:
// the most cells an interface moved this step (the CFL number), which bounds how deep a gas
// region's values reach into cells it did not hold (see the file).
TrackingStats particles_to_grid(const Grid& grid, const TrackingParameters& tracking,
                                Particles& particles, const RegionTable& regions,
                                double step_travel, RegionalLevelSets& level_sets, Vec chi,
                                Vec phi);

// Moves particles onto the corrected phi_i = 0 (eq. 4, see the file), reseeds
// thin cells and removes crowded particles (paper 4.2.3). Leaves owned particles only.
// The regions' phases decide which sheet ends keep their particles (see the file).
TrackingStats grid_to_particles(const Grid& grid, const TrackingParameters& tracking,
                                const SlotView& view, std::int64_t step,
                                const RegionTable& regions, const ParticleExchange& exchange,
                                Particles& particles);

// Moves every owned particle to the foot of its region's MLS surface (Algorithm 1 at the
// particle), `passes` times. Seeded particles lie on the (bi/tri)linear interpolant of the
// initial level set, whose zero set wiggles at the cell scale by about h^2 kappa / 8: small
// in position, but a 2% bias in the MLS curvature of a D/h 25.6 circle. Collective; leaves
// owned particles only.
// Given `offset_removal`, each foot on a liquid-gas interface moves back by the quadratic
// fit's own offset from a surface of its curvature (c kappa^3 r^4 outside a convex one, plus
// c kappa_ss r^4 / 3 in 2D for the curvature's variation along the arc;
// grid_to_particles.cpp). The settle of every step needs it there: the offset adds up pass
// after pass (the mode-2 drop at D/h 12.8 grew by 2.7e-5 of its area a pass, and divergence
// control's source against that growth raised its frequency). Gas-gas films keep the fitted
// feet: their curvature is low (the offset below 2e-5 h a pass at 128^2), and taking it off
// there unsettled the foam tests' junctions (the four bubbles lost pieces of 969 cells by
// t = 3 s; the unequal double bubble's wall went from 0.7% to 2.3% off 1/r2 - 1/r1). So does
// the initial settle (nullptr), a one-off offset below 1e-4 h (removed there too, the single
// vortex's area at T moved from -0.91% to -1.94%: a sensitivity of that test, not a gain).
struct FitOffsetRemoval {
  SlotView level_sets;         // which regions meet near a particle
  const RegionTable* regions;  // and their phases
};
// Passes stop after `max_passes`, or once a pass moved the particles by less than `tolerance`
// cells RMS (0: every pass), the RMS taken about each region's mean normal move: a uniform
// growth or shrink of a region is no roughness. A pass is a Jacobi sweep: it takes off most
// of the roughness left by advection and reseeding, and what it moves decays to a floor
// where the fit's own bias stays; each pass beyond that smooths the shape (the mode-2 drop
// at D/h 6.4; grid_to_particles.cpp). Given `offset_removal`, passes after the first move
// only the particles of liquid-gas sheets, where the offset comes off, and
// the tolerance is theirs: elsewhere each pass adds the offset again (8 passes a step, the
// four bubbles' films shed pieces and the equal double bubble's wall bent 2.6%). The RMS is
// summed over the ranks, so the number of passes can differ between rank counts only where
// a pass's RMS lies within round-off of the tolerance.
struct SettleStats {
  int passes = 0;         // passes made
  double rms_step = 0.0;  // RMS of the last pass's moves about each region's mean (cells)
};
SettleStats settle_onto_mls_surfaces(const Grid& grid, const TrackingParameters& tracking,
                                     int region_count, const ParticleExchange& exchange,
                                     Particles& particles, int max_passes, double tolerance,
                                     const FitOffsetRemoval* offset_removal);

// Halo width that every MLS query of particles_to_grid needs: closest particle within r_N,
// and its neighbours within 1.25 r_mls.
double tracking_halo_width(const Grid& grid, const TrackingParameters& tracking);

}  // namespace mlsls

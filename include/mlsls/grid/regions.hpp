// The region table (DESIGN.md section 3): one row per region Omega_i, replicated and kept
// identical on all ranks. Statistics are recomputed collectively from the grid fields.
#pragma once

#include <petscvec.h>

#include <array>
#include <string>
#include <vector>

#include "mlsls/core/parameters.hpp"
#include "mlsls/grid/grid.hpp"
#include "mlsls/grid/level_set_slots.hpp"

namespace mlsls {

// Smoothed Heaviside of half-width eps: 0 below -eps, 1 above eps (the volume fraction a cell
// at signed distance -x inside a region counts to it, see update_statistics).
double smoothed_heaviside(double x, double eps);

struct Region {
  PetscInt id = 0;
  Phase phase = Phase::gas;
  double density = 1.0;                        // kg/m^3
  double target_volume = 0.0;                  // m^3 (2D: m^2); volume at creation
  double volume = 0.0;                         // m^3 (2D: m^2); current
  std::array<double, 3> centroid = {0, 0, 0};  // m
  std::array<double, 3> velocity = {0, 0, 0};  // m/s; volume-averaged
  double divergence_control = 0.0;             // integral of the volume error (Kim 2007)
  long long cells = 0;                         // cells with chi = id
  double area = 0.0;     // m^2 (2D: m); length/area of the extracted surface, 0 without tracking
  std::string origin;    // what created it, e.g. "sphere 3" or "ambient"
  PetscInt parent = -1;  // the region it split from (paper 4.2.4); -1 for the scene's own
};

class RegionTable {
 public:
  std::vector<Region>& rows() { return rows_; }
  const std::vector<Region>& rows() const { return rows_; }
  size_t size() const { return rows_.size(); }
  const Region& operator[](size_t i) const { return rows_[i]; }
  Region& operator[](size_t i) { return rows_[i]; }
  // Each region's density, in region order (compute_face_density's argument).
  std::vector<double> densities() const;

  // Volume, centroid and mean velocity of every region, collective and identical on all
  // ranks. Without level sets a cell counts wholly to region chi (first order in h). With
  // them (`slots`, the ghosted regional level sets) a cell holding a slot for region i
  // counts H(-phi_i) to it, H the smoothed Heaviside of half-width 1.5 h, which is second
  // order for smooth interfaces; cells deeper inside still count wholly to chi.
  void update_statistics(const Grid& grid, Vec chi, Vec cell_velocity,
                         const SlotView* slots = nullptr);

  // Flat encoding for checkpoints: kFieldsPerRegion numbers per region.
  static constexpr int kFieldsPerRegion = 13;
  std::vector<double> pack() const;
  void unpack(const std::vector<double>& values);
  // The regions' origins, one line each (pack() holds numbers only), and their inverse:
  // a restarted run names its regions as the first run did.
  std::string pack_origins() const;
  void unpack_origins(const std::string& lines);

 private:
  std::vector<Region> rows_;
};

// The first region holding more than `factor` times its target volume, among those whose
// target is at least `min_volume` (a few cells' worth: a tiny region's measure moves by a
// cell); -1 if none.
long runaway_region(const RegionTable& regions, double factor, double min_volume);

// Whether `region` is a row of the table with that phase (false for -1 and unknown ids).
inline bool has_phase(const RegionTable& regions, long region, Phase phase) {
  return region >= 0 && region < static_cast<long>(regions.size()) &&
         regions[static_cast<size_t>(region)].phase == phase;
}

}  // namespace mlsls

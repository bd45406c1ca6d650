#include "mlsls/levelset/region_surfaces.hpp"

#include <algorithm>

namespace mlsls {

RegionSurfaces::RegionSurfaces(const Grid& grid, const TrackingParameters& t,
                               const Particles& particles, int region_count) {
  origin_.resize(particles.size());
  for (size_t p = 0; p < origin_.size(); ++p) origin_[p] = p;
  std::sort(origin_.begin(), origin_.end(), [&](size_t a, size_t b) {
    return particles.region[a] != particles.region[b] ? particles.region[a] < particles.region[b]
                                                      : particles.id[a] < particles.id[b];
  });
  for (size_t p : origin_) sorted_.append(particles, p);
  start_ = sorted_.region_starts(region_count);
  params_.fit_radius = t.mls_radius * grid.h();
  params_.closest_radius = t.band * grid.h();
  cell_lists_.resize(region_count);
  for (int region = 0; region < region_count; ++region) {
    cell_lists_[region] = std::make_unique<mls::CellList>();
    if (!has_particles(region)) continue;
    cell_lists_[region]->build_around_particles(grid.dim(), params_.fit_radius,
                                                sorted_.view(begin(region), end(region)));
  }
}

}  // namespace mlsls

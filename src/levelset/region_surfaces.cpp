#include "mlsls/levelset/region_surfaces.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "mlsls/core/log_stage.hpp"
#include "mlsls/levelset/tracking.hpp"

namespace mlsls {

RegionSurfaces::RegionSurfaces(const Grid& grid, const TrackingParameters& t,
                               const Particles& particles, int region_count) {
  // Mirror images across the domain walls: where an interface meets a free-slip wall it
  // meets it at 90 degrees, so its reflection continues it, and fits near the wall see a
  // surface on both sides instead of extrapolating a one-sided quadratic (which bent the
  // capillary wave's ends and drove flow along the walls). Every particle within the fits'
  // reach of a wall gets one image per nonempty set of the walls it is near (corners get
  // the double reflection too). Images are never written back: origin() is kImage.
  Particles all = particles;
  std::vector<size_t> source(particles.size());
  for (size_t p = 0; p < source.size(); ++p) source[p] = p;
  const double reach = tracking_halo_width(grid, t);
  const int dim = grid.dim();
  for (size_t p = 0; p < particles.size(); ++p) {
    // Wall index 2 d (lower) or 2 d + 1 (upper). A domain narrower than twice the reach
    // puts a particle near both walls of an axis: up to 2 dim walls (3 overflowed on a
    // 12-cell 3D box and crashed the run).
    int walls[6], count = 0;
    for (int d = 0; d < dim; ++d) {
      if (particles.position[d][p] - grid.lower()[d] < reach) walls[count++] = 2 * d;
      if (grid.upper()[d] - particles.position[d][p] < reach) walls[count++] = 2 * d + 1;
    }
    for (int mask = 1; mask < (1 << count); ++mask) {
      double x[3], n[3];
      std::int64_t code = 0;
      for (int d = 0; d < 3; ++d) x[d] = particles.position[d][p], n[d] = particles.normal[d][p];
      for (int w = 0; w < count; ++w) {
        if (!(mask & (1 << w))) continue;
        const int d = walls[w] / 2;
        const double wall = walls[w] % 2 ? grid.upper()[d] : grid.lower()[d];
        x[d] = 2.0 * wall - x[d];
        n[d] = -n[d];
        code |= std::int64_t{1} << walls[w];
      }
      all.push_back(x, n, particles.region[p], -(particles.id[p] * 64 + code) - 1);
      source.push_back(kImage);
    }
  }
  origin_.resize(all.size());
  for (size_t p = 0; p < origin_.size(); ++p) origin_[p] = p;
  std::sort(origin_.begin(), origin_.end(), [&](size_t a, size_t b) {
    return all.region[a] != all.region[b] ? all.region[a] < all.region[b] : all.id[a] < all.id[b];
  });
  for (size_t p : origin_) sorted_.append(all, p);
  for (size_t& p : origin_) p = source[p];
  start_ = sorted_.region_starts(region_count);
  dim_ = grid.dim();
  gpu_ = t.gpu;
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

RegionSurfaces::~RegionSurfaces() = default;

std::vector<mls::SurfaceResult> RegionSurfaces::query_batch(
    int region, const std::vector<double>& points) const {
  const size_t count = points.size() / static_cast<size_t>(dim_);
  std::vector<mls::SurfaceResult> results(count);
  if (count == 0) return results;
  if (!has_particles(region)) {  // as query() on an empty region: no particle in range
    for (mls::SurfaceResult& r : results) {
      r = mls::SurfaceResult{};
      r.closest_particle = -1;
      r.status = static_cast<int>(mls::SurfaceStatus::no_particle_in_range);
    }
    return results;
  }
  // Structure of arrays, as the batch kernels read the points.
  std::vector<double> coordinates(points.size());
  for (size_t q = 0; q < count; ++q)
    for (int d = 0; d < dim_; ++d) coordinates[d * count + q] = points[q * dim_ + d];
  mls::QueryPoints queries;
  queries.count = static_cast<int>(count);
  for (int d = 0; d < dim_; ++d) queries.coordinate[d] = coordinates.data() + d * count;
  static const PetscLogEvent event = log_event("MLSFitBatch");
  MLSLS_CALL(PetscLogEventBegin(event, 0, 0, 0, 0));
#ifdef MLSLS_HAVE_CUDA
  if (gpu_) {
    if (!device_) {  // every region's particles and cell list, once
      static const PetscLogEvent upload_event = log_event("MLSGpuUpload");
      MLSLS_CALL(PetscLogEventBegin(upload_event, 0, 0, 0, 0));
      device_ = std::make_unique<mls::GpuSurfaceSet>(dim_, sorted_.view(0, sorted_.size()));
      device_slice_.assign(static_cast<size_t>(region_count()), -1);
      for (int r = 0; r < region_count(); ++r)
        if (has_particles(r))
          device_slice_[r] = device_->add_slice(cell_lists_[r]->view(), static_cast<int>(begin(r)),
                                                static_cast<int>(end(r) - begin(r)));
      MLSLS_CALL(PetscLogEventEnd(upload_event, 0, 0, 0, 0));
    }
    device_->query(device_slice_[region], queries, params_, results.data());
    MLSLS_CALL(PetscLogEventEnd(event, 0, 0, 0, 0));
    return results;
  }
#endif
  mls::fit_and_project_batch(dim_, cell_lists_[region]->view(),
                             sorted_.view(begin(region), end(region)), queries, params_,
                             results.data());
  MLSLS_CALL(PetscLogEventEnd(event, 0, 0, 0, 0));
  return results;
}

std::vector<double> curvatures_along_arc_2d(const RegionSurfaces& surfaces, int region,
                                            const std::vector<mls::SurfaceResult>& fits,
                                            const std::vector<char>& wanted, double h) {
  std::vector<size_t> at;      // the fits taken, in order
  std::vector<double> points;  // foot - h t, foot + h t of each
  for (size_t f = 0; f < fits.size(); ++f) {
    if (!wanted[f] || !mls::has_surface_geometry(static_cast<mls::SurfaceStatus>(fits[f].status)))
      continue;
    at.push_back(f);
    for (const double side : {-1.0, 1.0}) {
      points.push_back(fits[f].foot[0] - side * h * fits[f].normal[1]);
      points.push_back(fits[f].foot[1] + side * h * fits[f].normal[0]);
    }
  }
  const std::vector<mls::SurfaceResult> sides = surfaces.query_batch(region, points);
  std::vector<double> kappa_ss(fits.size(), 0.0);
  for (size_t a = 0; a < at.size(); ++a) {
    const mls::SurfaceResult& centre = fits[at[a]];
    double slope_sum = 0.0, span = 0.0;  // sum of (kappa_side - kappa) / d_side, d_- + d_+
    bool usable = true;
    for (int side = 0; side < 2 && usable; ++side) {
      const mls::SurfaceResult& fit = sides[2 * a + side];
      const double distance =
          std::hypot(fit.foot[0] - centre.foot[0], fit.foot[1] - centre.foot[1]);
      usable = mls::has_surface_geometry(static_cast<mls::SurfaceStatus>(fit.status)) &&
               fit.normal[0] * centre.normal[0] + fit.normal[1] * centre.normal[1] >= 0.9 &&
               distance >= 0.5 * h;
      if (!usable) break;
      slope_sum += (fit.curvature - centre.curvature) / distance;
      span += distance;
    }
    if (usable) kappa_ss[at[a]] = 2.0 * slope_sum / span;
  }
  return kappa_ss;
}

}  // namespace mlsls

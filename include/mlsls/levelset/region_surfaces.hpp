// Each region's MLS surface, ready for Algorithm 1 queries: the particles (owned + halo) in a
// canonical (region, id) order, so that every fit is the same on any rank count, with one
// cell list per region.
#pragma once

#include <memory>
#include <vector>

#include "mlsls/core/parameters.hpp"
#include "mlsls/grid/grid.hpp"
#include "mlsls/mls/batch.hpp"
#include "mlsls/mls/gpu.hpp"
#include "mlsls/mls/signed_distance.hpp"
#include "mlsls/particles/particles.hpp"

namespace mlsls {

class RegionSurfaces {
 public:
  RegionSurfaces(const Grid& grid, const TrackingParameters& tracking, const Particles& particles,
                 int region_count);
  ~RegionSurfaces();

  int region_count() const { return static_cast<int>(start_.size()) - 1; }
  bool has_particles(int region) const { return start_[region + 1] > start_[region]; }
  // Sorted particles of `region`: [begin, end) of sorted().
  size_t begin(int region) const { return start_[region]; }
  size_t end(int region) const { return start_[region + 1]; }
  const Particles& sorted() const { return sorted_; }
  // Index in the particles given to the constructor of sorted particle k, or kImage for a
  // mirror image across a wall (larger than any index: callers skip it like a halo copy).
  static constexpr size_t kImage = static_cast<size_t>(-1);
  size_t origin(size_t k) const { return origin_[k]; }
  const mls::SurfaceParams& params() const { return params_; }
  // The cell list of `region`'s particles (any query radius works; cells are r_mls wide).
  mls::CellListView cells(int region) const { return cell_lists_[region]->view(); }

  // Algorithm 1 at x on `region`'s particles (status no_particle_in_range if none near).
  template <int Dim>
  mls::SurfaceSample<Dim> query(int region, const mls::Vec<Dim>& x) const {
    return mls::query_surface(cell_lists_[region]->view(), sorted_.view(begin(region), end(region)),
                              x, params_);
  }

  // Algorithm 1 at every point of `points` (x, y[, z] of each, in order) on `region`'s
  // particles: the same answers as query(), on the GPU with -mls_backend gpu (the
  // particles and cell lists go to the device at the first batch), else in a CPU loop.
  std::vector<mls::SurfaceResult> query_batch(int region, const std::vector<double>& points) const;

 private:
  Particles sorted_;
  std::vector<size_t> origin_;
  std::vector<size_t> start_;
  std::vector<std::unique_ptr<mls::CellList>> cell_lists_;
  mls::SurfaceParams params_;
  int dim_ = 2;
  bool gpu_ = false;
#ifdef MLSLS_HAVE_CUDA
  // Device copies for query_batch, made at its first GPU call; slice of each region.
  mutable std::unique_ptr<mls::GpuSurfaceSet> device_;
  mutable std::vector<int> device_slice_;
#endif
};

// kappa_ss, the second derivative of the curvature along the arc, at the foot of every fit
// of `fits` (region's own, from query_batch) that `wanted` marks and that has a surface: the
// three-point second difference of the fitted curvature over the feet of foot +- h t (t the
// tangent; their distances from the foot, a little under h on a curve), the side fits in
// one batch. 0 elsewhere, and where either side fit fails or turns (normals more than 25
// degrees apart: a tip or the end of a sheet, where the series says nothing).
std::vector<double> curvatures_along_arc_2d(const RegionSurfaces& surfaces, int region,
                                            const std::vector<mls::SurfaceResult>& fits,
                                            const std::vector<char>& wanted, double h);

}  // namespace mlsls

// Uniform buckets of sphere centres: which sphere contains a point, and the distance from a
// point outside all spheres to the nearest sphere surface, in O(1) per query for packs of
// thousands of bubbles. Private to the scene module.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "mlsls/scene/primitives.hpp"

namespace mlsls {

class SphereIndex {
 public:
  SphereIndex(const std::vector<const Primitive*>& spheres, int dim,
              const std::array<double, 3>& lower, const std::array<double, 3>& upper)
      : spheres_(spheres), dim_(dim), lower_(lower) {
    double radius_max = 0.0;
    for (const Primitive* s : spheres_) radius_max = std::max(radius_max, s->outer_radius());
    radius_max_ = radius_max;
    // Buckets at least one diameter wide, about one sphere per bucket.
    double extent = 0.0, volume = 1.0;
    for (int d = 0; d < dim_; ++d) {
      extent = std::max(extent, upper[d] - lower[d]);
      volume *= upper[d] - lower[d];
    }
    const double per_sphere =
        spheres_.empty() ? extent : std::pow(volume / spheres_.size(), 1.0 / dim_);
    bucket_ = std::max({2.0 * radius_max, per_sphere, 1e-12 * extent});
    for (int d = 0; d < 3; ++d)
      counts_[d] =
          d < dim_ ? std::max(1, static_cast<int>(std::ceil((upper[d] - lower[d]) / bucket_))) : 1;
    start_.assign(static_cast<size_t>(counts_[0]) * counts_[1] * counts_[2] + 1, 0);
    std::vector<int> bucket_of(spheres_.size());
    for (size_t s = 0; s < spheres_.size(); ++s) {
      bucket_of[s] = flat(bucket_coords(spheres_[s]->centre));
      ++start_[bucket_of[s] + 1];
    }
    for (size_t b = 1; b < start_.size(); ++b) start_[b] += start_[b - 1];
    members_.resize(spheres_.size());
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (size_t s = 0; s < spheres_.size(); ++s)
      members_[fill[bucket_of[s]]++] = static_cast<int>(s);
  }

  // Index (into the list given) of the sphere containing x, or -1.
  int containing(const std::array<double, 3>& x) const {
    int found = -1;
    visit_ring_box(x, 1, [&](int s) {
      if (spheres_[s]->signed_distance(x, dim_) < 0.0) found = std::max(found, s);
    });
    return found;
  }

  // Whether two spheres, one of them cut, still share a point: sampled on a lattice of
  // spacing min(r_a, r_b) / 32 over their bounding boxes' overlap (a thinner overlap is
  // below any grid that resolves them).
  bool cut_spheres_meet(const Primitive& a, const Primitive& b) const {
    const double spacing = std::min(a.outer_radius(), b.outer_radius()) / 32.0;
    std::array<double, 3> lower = {0, 0, 0}, upper = {0, 0, 0};
    std::array<long, 3> count = {1, 1, 1};
    for (int d = 0; d < dim_; ++d) {
      lower[d] = std::max(a.centre[d] - a.outer_radius(), b.centre[d] - b.outer_radius());
      upper[d] = std::min(a.centre[d] + a.outer_radius(), b.centre[d] + b.outer_radius());
      if (upper[d] <= lower[d]) return false;
      count[d] = static_cast<long>(std::ceil((upper[d] - lower[d]) / spacing));
    }
    std::array<double, 3> x = {0, 0, 0};
    for (long k = 0; k < count[2]; ++k)
      for (long j = 0; j < count[1]; ++j)
        for (long i = 0; i < count[0]; ++i) {
          const long index[3] = {i, j, k};
          for (int d = 0; d < dim_; ++d)
            x[d] = lower[d] + (index[d] + 0.5) * (upper[d] - lower[d]) / count[d];
          if (a.signed_distance(x, dim_) < 0 && b.signed_distance(x, dim_) < 0) return true;
        }
    return false;
  }

  // The first pair (i < j) of spheres that overlap, or {-1, -1}. Overlapping centres are
  // closer than two largest radii, so they sit in neighbouring buckets.
  std::pair<int, int> first_overlap() const {
    for (size_t s = 0; s < spheres_.size(); ++s) {
      const Primitive& a = *spheres_[s];
      int partner = -1;
      visit_ring_box(a.centre, 1, [&](int t) {
        if (t <= static_cast<int>(s) || partner >= 0) return;
        const Primitive& b = *spheres_[t];
        double dist2 = 0.0;
        for (int d = 0; d < dim_; ++d)
          dist2 += (a.centre[d] - b.centre[d]) * (a.centre[d] - b.centre[d]);
        const double reach = a.outer_radius() + b.outer_radius();
        if (dist2 < reach * reach && ((a.cuts.empty() && b.cuts.empty()) || cut_spheres_meet(a, b)))
          partner = t;
      });
      if (partner >= 0) return {static_cast<int>(s), partner};
    }
    return {-1, -1};
  }

  // Calls f(sphere) for every sphere whose surface may lie within `radius` of x (and some
  // farther ones).
  template <class F>
  void visit_near(const std::array<double, 3>& x, double radius, F&& f) const {
    const int rings = static_cast<int>(std::ceil((radius + radius_max_) / bucket_)) + 1;
    visit_ring_box(x, rings, f);
  }

  // min over spheres of their signed distance at x (for x outside all spheres: the
  // distance to the nearest surface); +infinity without spheres.
  double nearest_surface(const std::array<double, 3>& x) const {
    double best = std::numeric_limits<double>::infinity();
    if (spheres_.empty()) return best;
    const int max_ring = std::max({counts_[0], counts_[1], counts_[2]});
    for (int ring = 0; ring <= max_ring; ++ring) {
      // Spheres in ring `ring` have centres at least (ring - 1) buckets away.
      if (ring >= 1 && (ring - 1) * bucket_ - radius_max_ > best) break;
      visit_ring(x, ring,
                 [&](int s) { best = std::min(best, spheres_[s]->signed_distance(x, dim_)); });
    }
    return best;
  }

 private:
  std::array<int, 3> bucket_coords(const std::array<double, 3>& x) const {
    std::array<int, 3> b = {0, 0, 0};
    for (int d = 0; d < dim_; ++d)
      b[d] =
          std::clamp(static_cast<int>(std::floor((x[d] - lower_[d]) / bucket_)), 0, counts_[d] - 1);
    return b;
  }
  int flat(const std::array<int, 3>& b) const {
    return (b[2] * counts_[1] + b[1]) * counts_[0] + b[0];
  }

  // Calls f(sphere) for spheres in buckets at Chebyshev distance <= ring from x's bucket.
  template <class F>
  void visit_ring_box(const std::array<double, 3>& x, int ring, F&& f) const {
    for (int r = 0; r <= ring; ++r) visit_ring(x, r, f);
  }
  // Calls f(sphere) for spheres in buckets at Chebyshev distance exactly `ring`.
  template <class F>
  void visit_ring(const std::array<double, 3>& x, int ring, F&& f) const {
    const std::array<int, 3> c = bucket_coords(x);
    const int rz = dim_ == 3 ? ring : 0;
    for (int dz = -rz; dz <= rz; ++dz)
      for (int dy = -ring; dy <= ring; ++dy)
        for (int dx = -ring; dx <= ring; ++dx) {
          if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) != ring) continue;
          const std::array<int, 3> b = {c[0] + dx, c[1] + dy, c[2] + dz};
          if (b[0] < 0 || b[1] < 0 || b[2] < 0 || b[0] >= counts_[0] || b[1] >= counts_[1] ||
              b[2] >= counts_[2])
            continue;
          const int id = flat(b);
          for (int m = start_[id]; m < start_[id + 1]; ++m) f(members_[m]);
        }
  }

  std::vector<const Primitive*> spheres_;
  int dim_;
  std::array<double, 3> lower_;
  double radius_max_ = 0.0;
  double bucket_ = 1.0;
  std::array<int, 3> counts_ = {1, 1, 1};
  std::vector<int> start_;
  std::vector<int> members_;
};

}  // namespace mlsls

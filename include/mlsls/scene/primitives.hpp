// Scene primitives and their signed distance functions (negative inside).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "mlsls/core/parameters.hpp"

namespace mlsls {

// Signed distance from x to the axis-aligned box [lower, upper], negative inside: exact
// outside (distance to the nearest point) and inside (distance to the nearest face).
inline double box_signed_distance(const std::array<double, 3>& lower,
                                  const std::array<double, 3>& upper,
                                  const std::array<double, 3>& x, int dim) {
  double outside2 = 0.0, inside = -1e300;
  for (int d = 0; d < dim; ++d) {
    const double q = std::max(lower[d] - x[d], x[d] - upper[d]);
    if (q > 0) outside2 += q * q;
    inside = std::max(inside, q);
  }
  return outside2 > 0 ? std::sqrt(outside2) : inside;
}

// A box cut out of a sphere (-scene_sphere_cuts), e.g. the slot of Zalesak's disk.
struct CutBox {
  std::array<double, 3> lower = {0, 0, 0};
  std::array<double, 3> upper = {0, 0, 0};
};

struct Primitive {
  enum class Kind { sphere, box, half_space };
  Kind kind = Kind::sphere;
  Phase phase = Phase::gas;
  std::array<double, 3> centre = {0, 0, 0};    // sphere
  double radius = 0.0;                         // sphere
  std::vector<CutBox> cuts;                    // sphere: boxes removed from it
  // sphere: what the cuts remove lies in other primitives, so the cut faces border them and
  // not the ambient (the double bubble's wall); the ambient sees the uncut sphere.
  bool cuts_border_primitives = false;
  int mode = 0;                                // sphere: shape mode n of -scene_sphere_mode
  double mode_amplitude = 0.0;                 // sphere: its relative amplitude epsilon
  std::array<double, 3> lower = {0, 0, 0};     // box
  std::array<double, 3> upper = {0, 0, 0};     // box
  int axis = 1;                                // half space: the region x[axis] < height
  double height = 0.0;                         // half space
  double wave_amplitude = 0.0;                 // half space: height + a cos(2 pi x / lambda)
  double wave_length = 1.0;                    // half space: lambda
  std::array<double, 3> velocity = {0, 0, 0};  // initial velocity of the region, m/s
  std::string label;                           // for messages: "sphere 3 (line 7 of f.csv)"

  // Largest distance of the sphere's surface from its centre.
  double outer_radius() const { return radius * (1.0 + std::fabs(mode_amplitude)); }

  // Signed distance from x: negative inside, exact for spheres and half spaces, exact
  // outside and inside for boxes. `dim` 2 ignores the third coordinate.
  //
  // A sphere with a shape mode n (-scene_sphere_mode) has the surface
  //   r(theta) = R (1 + epsilon cos(n theta))   (2D, theta from the x axis)
  //   r(theta) = R (1 + epsilon P_n(cos theta)) (3D, theta from the z axis, P_n Legendre),
  // and d = |x - c| - r(theta): its zero set is exact, its gradient within O(n epsilon) of 1.
  //
  // A sphere S with cuts B_1..B_m is S minus their union: d = max(d_S, -d_B1, ..., -d_Bm).
  // Inside it this is exact: -d is the least of the distances to S's outside and to each
  // box. Outside it is a lower bound, exact except near the mouth of a cut, where the point
  // it measures to is not on the region's boundary: inside the cut, where the nearest box
  // face lies outside S (Zalesak's slot: its open bottom face), and outside S, where the
  // nearest point of S was cut away. The zero set is exact everywhere.
  double signed_distance(const std::array<double, 3>& x, int dim) const {
    switch (kind) {
      case Kind::sphere: {
        double distance = uncut_sphere_distance(x, dim);
        for (const CutBox& cut : cuts)
          distance = std::max(distance, -box_signed_distance(cut.lower, cut.upper, x, dim));
        return distance;
      }
      case Kind::half_space:  // with a wave, exact on the zero set, |grad| = 1 + O((a k)^2)
        return x[axis] - height -
               wave_amplitude * std::cos(2.0 * M_PI * x[0] / wave_length);
      case Kind::box:
        return box_signed_distance(lower, upper, x, dim);
    }
    return 0.0;
  }

  // Signed distance as the ambient region 0 sees the primitive's boundary: without the cuts
  // where they border other primitives (a cut face there is no boundary of the ambient).
  double ambient_signed_distance(const std::array<double, 3>& x, int dim) const {
    return cuts_border_primitives ? uncut_sphere_distance(x, dim) : signed_distance(x, dim);
  }

 private:
  // The sphere's signed distance without its cuts.
  double uncut_sphere_distance(const std::array<double, 3>& x, int dim) const {
    double r2 = 0.0;
    for (int d = 0; d < dim; ++d) r2 += (x[d] - centre[d]) * (x[d] - centre[d]);
    return std::sqrt(r2) - radius * (1.0 + mode_amplitude * mode_shape(x, dim));
  }

  // cos(n theta) in 2D, P_n(cos theta) in 3D, at x seen from the centre (0 at the centre).
  double mode_shape(const std::array<double, 3>& x, int dim) const {
    if (mode == 0 || mode_amplitude == 0.0) return 0.0;
    const double dx = x[0] - centre[0], dy = x[1] - centre[1];
    if (dim == 2) return dx == 0.0 && dy == 0.0 ? 0.0 : std::cos(mode * std::atan2(dy, dx));
    const double dz = x[2] - centre[2], rho = std::sqrt(dx * dx + dy * dy + dz * dz);
    if (rho == 0.0) return 0.0;
    const double c = dz / rho;
    double p_prev = 1.0, p = c;  // Bonnet: (k+1) P_{k+1} = (2k+1) c P_k - k P_{k-1}
    for (int k = 1; k < mode; ++k) {
      const double next = ((2 * k + 1) * c * p - k * p_prev) / (k + 1);
      p_prev = p;
      p = next;
    }
    return p;
  }
};

// Spheres from a CSV file: x,y[,z],r[,phase[,vx,vy[,vz]]] per line; '#' starts a comment; a
// first line of column names is skipped. Throws InputError naming the file and line.
std::vector<Primitive> read_sphere_file(const std::string& path, int dim, Phase default_phase);

// N non-overlapping spheres with radii uniform in [radius_min, radius_max] inside
// [lower, upper], at least `gap` apart, reproducible from `seed` on any platform.
std::vector<Primitive> random_pack(int dim, long count, unsigned long long seed, double radius_min,
                                   double radius_max, double gap,
                                   const std::array<double, 3>& lower,
                                   const std::array<double, 3>& upper, Phase phase);

}  // namespace mlsls

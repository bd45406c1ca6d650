// Interpolation of MAC face velocities to any point: bilinear (2D) or trilinear (3D) per
// component on that component's own staggered lattice, exact for linear fields.
#pragma once

#include <cmath>

#include "mlsls/core/hostdevice.hpp"

namespace mlsls {

// A read-only view of a ghosted face-velocity array as laid out by a DMDA local vector
// with `dim` dofs: index (((k - start[2]) * size[1] + (j - start[1])) * size[0] + (i -
// start[0])) * dim + component.
struct FaceVelocityView {
  const double* data;
  int dim;
  int start[3];  // first ghosted point index per direction
  int size[3];   // ghosted points per direction
  double lower[3];
  double h;

  MLSLS_INLINE double at(int component, int i, int j, int k) const {
    return data[((static_cast<long>(k - start[2]) * size[1] + (j - start[1])) * size[0] +
                 (i - start[0])) *
                    dim +
                component];
  }
};

// Component `c` of the velocity at point x. Component c lives at x_c = lower + i h in
// direction c and at cell centres lower + (j + 1/2) h in the others. The stencil is clamped
// to the ghosted box, so points farther outside than the ghost layers extrapolate constantly.
MLSLS_INLINE double interpolate_face_component(const FaceVelocityView& v, int c,
                                               const double x[3]) {
  int base[3] = {0, 0, 0};
  double weight[3] = {0.0, 0.0, 0.0};
  for (int d = 0; d < v.dim; ++d) {
    const double offset = (d == c) ? 0.0 : 0.5;
    const double s = (x[d] - v.lower[d]) / v.h - offset;
    int i = static_cast<int>(std::floor(s));
    const int lo = v.start[d];
    const int hi = v.start[d] + v.size[d] - 2;  // base index must leave room for i+1
    double w = s - i;
    if (i < lo) {
      i = lo;
      w = 0.0;
    }
    if (i > hi) {
      i = hi;
      w = 1.0;
    }
    base[d] = i;
    weight[d] = w;
  }
  double value = 0.0;
  const int corners = v.dim == 3 ? 8 : 4;
  for (int corner = 0; corner < corners; ++corner) {
    const int a = corner & 1, b = (corner >> 1) & 1, e = (corner >> 2) & 1;
    double w = (a ? weight[0] : 1.0 - weight[0]) * (b ? weight[1] : 1.0 - weight[1]);
    if (v.dim == 3) w *= e ? weight[2] : 1.0 - weight[2];
    value += w * v.at(c, base[0] + a, base[1] + b, v.dim == 3 ? base[2] + e : base[2]);
  }
  return value;
}

MLSLS_INLINE void interpolate_face_velocity(const FaceVelocityView& v, const double x[3],
                                            double u[3]) {
  u[2] = 0.0;
  for (int c = 0; c < v.dim; ++c) u[c] = interpolate_face_component(v, c, x);
}

}  // namespace mlsls

// Local orthonormal frame R = [e1, n] (2D) or [e1, e2, n] (3D) attached to a surface point.
// The MLS height function is fitted in this frame (paper section 4.1.1, Table 1 "R").
#pragma once

#include "mlsls/core/hostdevice.hpp"
#include "mlsls/mls/small_algebra.hpp"

namespace mlsls::mls {

// Right-handed frame centred at `origin`: local coordinates (s, [t,] w) map to the point
// origin + s e1 [+ t e2] + w n. The normal must be a unit vector.
template <int Dim>
struct Frame {
  Vec<Dim> origin;
  Vec<Dim> tangent[Dim - 1];
  Vec<Dim> normal;
};

// 2D: e1 = (n_y, -n_x), so that e1 x n = +1 (right-handed).
MLSLS_INLINE Frame<2> make_frame(const Vec<2>& origin, const Vec<2>& unit_normal) {
  Frame<2> frame;
  frame.origin = origin;
  frame.normal = unit_normal;
  frame.tangent[0] = Vec<2>{{unit_normal[1], -unit_normal[0]}};
  return frame;
}

// 3D: branchless orthonormal basis of Duff et al., "Building an Orthonormal Basis,
// Revisited" (JCGT 2017), a fix of Frisvad's method that is accurate for every unit normal
// including n_z = -1. e1 x e2 = n.
MLSLS_INLINE Frame<3> make_frame(const Vec<3>& origin, const Vec<3>& unit_normal) {
  Frame<3> frame;
  frame.origin = origin;
  frame.normal = unit_normal;
  const double x = unit_normal[0], y = unit_normal[1], z = unit_normal[2];
  const double sign = copysign(1.0, z);
  const double a = -1.0 / (sign + z);
  const double b = x * y * a;
  frame.tangent[0] = Vec<3>{{1.0 + sign * x * x * a, sign * b, -sign * x}};
  frame.tangent[1] = Vec<3>{{b, sign + y * y * a, -y}};
  return frame;
}

// Global point -> local coordinates (tangential components first, normal component last).
template <int Dim>
MLSLS_INLINE Vec<Dim> to_local(const Frame<Dim>& frame, const Vec<Dim>& point) {
  const Vec<Dim> d = point - frame.origin;
  Vec<Dim> local;
  for (int k = 0; k < Dim - 1; ++k) local[k] = dot(d, frame.tangent[k]);
  local[Dim - 1] = dot(d, frame.normal);
  return local;
}

// Local direction -> global direction (no translation).
template <int Dim>
MLSLS_INLINE Vec<Dim> direction_to_global(const Frame<Dim>& frame, const Vec<Dim>& local) {
  Vec<Dim> v = local[Dim - 1] * frame.normal;
  for (int k = 0; k < Dim - 1; ++k) v = v + local[k] * frame.tangent[k];
  return v;
}

// Local coordinates -> global point.
template <int Dim>
MLSLS_INLINE Vec<Dim> to_global(const Frame<Dim>& frame, const Vec<Dim>& local) {
  return frame.origin + direction_to_global(frame, local);
}

}  // namespace mlsls::mls

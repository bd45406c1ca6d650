// Closest-point projection onto a fitted height function and the surface geometry at the foot
// point (paper Algorithm 1 lines 7-9, section 4.1.1: signed distance, normal, mean curvature,
// metric tensor).
//
// Conventions (local frame [e1, (e2,) n], height w = h(s, t)):
//   unit normal    N = (-h_s, -h_t, 1) / sqrt(1 + |grad h|^2), on the side of the frame normal
//   mean curvature kappa = div N = -div( grad h / sqrt(1 + |grad h|^2) )
//                  2D: kappa = -h'' / (1 + h'^2)^(3/2)
//                  3D: kappa = -[(1 + h_t^2) h_ss - 2 h_s h_t h_st + (1 + h_s^2) h_tt]
//                              / (1 + h_s^2 + h_t^2)^(3/2)
//   so kappa = +1/R for a circle and +2/R for a sphere whose normals point outward (the sum
//   of the principal curvatures, not their mean).
//   metric tensor  g = I + grad h grad h^T (first fundamental form of the graph in (s, t)).
#pragma once

#include "mlsls/core/hostdevice.hpp"
#include "mlsls/mls/fit.hpp"
#include "mlsls/mls/frame.hpp"
#include "mlsls/mls/small_algebra.hpp"

namespace mlsls::mls {

struct ProjectionParams {
  int max_iterations = 30;   // Newton iterations
  double tolerance = 1e-13;  // step size, relative to the fit radius, that ends the iteration
};

// A point on the fitted surface with its geometry.
template <int Dim>
struct SurfacePoint {
  Vec<Dim> foot;               // global position on the fitted surface
  Vec<Dim> normal;             // unit normal at the foot (global)
  double curvature;            // kappa = div N, see the file header
  double metric[3];            // g_ss, g_st, g_tt (2D: g_ss only, others 0)
  double tangential[Dim - 1];  // local (s[, t]) of the foot
  int iterations;              // Newton iterations used
  bool converged;              // Newton step fell below the tolerance
  bool adjusted;               // foot clamped back into the particle cloud (Algorithm 1 line 8)
};

// Geometry of the graph at given tangential coordinates.
template <int Dim>
MLSLS_INLINE SurfacePoint<Dim> surface_point_at(const HeightFunction<Dim>& fit,
                                                const double* tangential) {
  const HeightJet jet = evaluate_height(fit, tangential);
  const double hs = jet.gradient[0], ht = jet.gradient[1];
  const double hss = jet.hessian[0], hst = jet.hessian[1], htt = jet.hessian[2];
  const double gradient_squared = hs * hs + ht * ht;
  const double root = sqrt(1.0 + gradient_squared);

  SurfacePoint<Dim> point;
  Vec<Dim> local_foot;
  Vec<Dim> local_normal;
  for (int k = 0; k < Dim - 1; ++k) {
    point.tangential[k] = tangential[k];
    local_foot[k] = tangential[k];
    local_normal[k] = -jet.gradient[k] / root;
  }
  local_foot[Dim - 1] = jet.value;
  local_normal[Dim - 1] = 1.0 / root;
  point.foot = to_global(fit.frame, local_foot);
  point.normal = direction_to_global(fit.frame, local_normal);
  // kappa = -[(1 + h_t^2) h_ss - 2 h_s h_t h_st + (1 + h_s^2) h_tt] / (1 + |grad h|^2)^(3/2)
  const double numerator = (1.0 + ht * ht) * hss - 2.0 * hs * ht * hst + (1.0 + hs * hs) * htt;
  point.curvature = -numerator / (root * root * root);
  point.metric[0] = 1.0 + hs * hs;
  point.metric[1] = Dim == 3 ? hs * ht : 0.0;
  point.metric[2] = Dim == 3 ? 1.0 + ht * ht : 0.0;
  point.iterations = 0;
  point.converged = true;
  point.adjusted = false;
  return point;
}

// Closest point on the graph to x: minimises f(u) = |u - x_t|^2 / 2 + (h(u) - x_n)^2 / 2 over
// the tangential coordinates u by Newton's method, starting from the tangent-plane
// projection u = x_t.  grad f = (u - x_t) + (h - x_n) grad h,
// Hess f = I + grad h grad h^T + (h - x_n) Hess h; where Hess f is not positive definite
// (far on the concave side) the Gauss-Newton matrix I + grad h grad h^T is used instead.
template <int Dim>
MLSLS_INLINE SurfacePoint<Dim> project_onto_height_function(const HeightFunction<Dim>& fit,
                                                            const Vec<Dim>& point,
                                                            const ProjectionParams& params) {
  const Vec<Dim> local = to_local(fit.frame, point);
  const double normal_offset = local[Dim - 1];
  double u[2] = {0.0, 0.0};  // tangential coordinates of the iterate (u[1] unused in 2D)
  for (int k = 0; k < Dim - 1; ++k) u[k] = local[k];
  const double target[2] = {u[0], u[1]};
  const double max_step = 0.5 * fit.radius;
  const double stop = params.tolerance * fit.radius;
  int iteration = 0;
  bool converged = false;
  while (iteration < params.max_iterations) {
    ++iteration;
    const HeightJet jet = evaluate_height(fit, u);
    const double residual = jet.value - normal_offset;
    double step[2] = {0.0, 0.0};
    if constexpr (Dim == 2) {
      const double gradient = (u[0] - target[0]) + residual * jet.gradient[0];
      const double gauss_newton = 1.0 + jet.gradient[0] * jet.gradient[0];
      double hessian = gauss_newton + residual * jet.hessian[0];
      if (!(hessian > 0.1 * gauss_newton)) hessian = gauss_newton;
      step[0] = -gradient / hessian;
    } else {
      const double g0 = (u[0] - target[0]) + residual * jet.gradient[0];
      const double g1 = (u[1] - target[1]) + residual * jet.gradient[1];
      const double gn00 = 1.0 + jet.gradient[0] * jet.gradient[0];
      const double gn01 = jet.gradient[0] * jet.gradient[1];
      const double gn11 = 1.0 + jet.gradient[1] * jet.gradient[1];
      double a00 = gn00 + residual * jet.hessian[0];
      double a01 = gn01 + residual * jet.hessian[1];
      double a11 = gn11 + residual * jet.hessian[2];
      double determinant = a00 * a11 - a01 * a01;
      const double gn_determinant = gn00 * gn11 - gn01 * gn01;
      if (!(a00 > 0.0 && determinant > 0.1 * gn_determinant)) {
        a00 = gn00;
        a01 = gn01;
        a11 = gn11;
        determinant = gn_determinant;
      }
      step[0] = -(a11 * g0 - a01 * g1) / determinant;
      step[1] = -(a00 * g1 - a01 * g0) / determinant;
    }
    const double step_length = sqrt(step[0] * step[0] + step[1] * step[1]);
    if (step_length > max_step) {  // keep the iterate in the region the fit describes
      step[0] *= max_step / step_length;
      step[1] *= max_step / step_length;
    }
    u[0] += step[0];
    u[1] += step[1];
    if (step_length <= stop) {
      converged = true;
      break;
    }
  }
  SurfacePoint<Dim> result = surface_point_at(fit, u);
  result.iterations = iteration;
  result.converged = converged;
  return result;
}

// Sharp-feature adjustment (Algorithm 1 line 8, Figure 5 right): a foot whose tangential
// coordinates leave the bounding box of the neighbours that carried weight is extrapolating
// the quadratic beyond the particle cloud (e.g. past a corner, where n_p . n_q > 0 removed the
// other side). Such a foot is pulled back to the nearest point of the box and re-evaluated
// on the surface, so it stays next to the particles.
template <int Dim>
MLSLS_INLINE SurfacePoint<Dim> constrain_to_particle_cloud(const HeightFunction<Dim>& fit,
                                                           const SurfacePoint<Dim>& point) {
  double clamped[2] = {0.0, 0.0};
  bool outside = false;
  for (int k = 0; k < Dim - 1; ++k) {
    clamped[k] = fmin(fmax(point.tangential[k], fit.tangential_min[k]), fit.tangential_max[k]);
    outside = outside || clamped[k] != point.tangential[k];
  }
  if (!outside) return point;
  SurfacePoint<Dim> result = surface_point_at(fit, clamped);
  result.iterations = point.iterations;
  result.converged = point.converged;
  result.adjusted = true;
  return result;
}

}  // namespace mlsls::mls

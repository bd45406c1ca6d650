// Weighted least-squares fit of a quadratic height function over a local frame, the local
// MLS surface of the paper (section 4.1.1; Algorithm 1 line 6).
//
// In the frame R = [e1, (e2,) n] centred at the fit origin, the surface is the graph
//   2D: w = h(s)    = c0 + c1 s + c2 s^2
//   3D: w = h(s, t) = c0 + c1 s + c2 t + c3 s^2 + c4 s t + c5 t^2
// and the coefficients minimise  sum_q W(|x_q - origin| / r) (h(s_q, t_q) - w_q)^2  over the
// neighbours q with n_q . n > 0 (section 4.2.2: only particles whose normal agrees with the
// frame normal belong to the local surface). W is the Wendland C2 kernel of support r.
// The unknowns are solved in coordinates scaled by r so that the normal matrix is O(1)
// whatever the grid spacing; a tiny pivot flags collinear (3D) or coincident neighbours.
#pragma once

#include "mlsls/core/hostdevice.hpp"
#include "mlsls/mls/frame.hpp"
#include "mlsls/mls/particle_view.hpp"
#include "mlsls/mls/small_algebra.hpp"

namespace mlsls::mls {

enum class FitStatus : int {
  ok = 0,
  too_few_neighbours = 1,  // fewer weighted neighbours than coefficients
  degenerate = 2,          // neighbours (nearly) collinear/coincident: normal matrix singular
};

// Number of coefficients of the quadratic height function.
template <int Dim>
constexpr int kHeightCoefficients = Dim == 2 ? 3 : 6;

struct FitParams {
  double radius = 0.0;            // kernel support r (length units); 0 is invalid
  double min_pivot_ratio = 1e-9;  // LDL^T pivot ratio below which the fit is degenerate
};

// Wendland C2 kernel W(q) = (1 - q)^4 (1 + 4 q) for q = d / r < 1, else 0. W(0) = 1.
MLSLS_INLINE double wendland_c2(double q) {
  if (q >= 1.0) return 0.0;
  const double a = 1.0 - q;
  const double a2 = a * a;
  return a2 * a2 * (1.0 + 4.0 * q);
}

// A fitted local surface: frame, coefficients in unscaled local coordinates, and the
// tangential bounding box of the neighbours that carried weight (used to keep projected
// points inside the particle cloud, Algorithm 1 line 8).
template <int Dim>
struct HeightFunction {
  Frame<Dim> frame;
  double coefficient[6];
  double radius;
  int neighbours_used;
  double pivot_ratio;
  double tangential_min[Dim - 1];
  double tangential_max[Dim - 1];
};

// Height and its first and second derivatives at tangential coordinates (s[, t]).
struct HeightJet {
  double value;
  double gradient[2];  // h_s, h_t (h_t = 0 in 2D)
  double hessian[3];   // h_ss, h_st, h_tt (only h_ss in 2D)
};

MLSLS_INLINE HeightJet evaluate_height(const HeightFunction<2>& fit, const double* tangential) {
  const double* c = fit.coefficient;
  const double s = tangential[0];
  HeightJet jet;
  jet.value = c[0] + s * (c[1] + s * c[2]);
  jet.gradient[0] = c[1] + 2.0 * c[2] * s;
  jet.gradient[1] = 0.0;
  jet.hessian[0] = 2.0 * c[2];
  jet.hessian[1] = 0.0;
  jet.hessian[2] = 0.0;
  return jet;
}

MLSLS_INLINE HeightJet evaluate_height(const HeightFunction<3>& fit, const double* tangential) {
  const double* c = fit.coefficient;
  const double s = tangential[0], t = tangential[1];
  HeightJet jet;
  jet.value = c[0] + c[1] * s + c[2] * t + c[3] * s * s + c[4] * s * t + c[5] * t * t;
  jet.gradient[0] = c[1] + 2.0 * c[3] * s + c[4] * t;
  jet.gradient[1] = c[2] + c[4] * s + 2.0 * c[5] * t;
  jet.hessian[0] = 2.0 * c[3];
  jet.hessian[1] = c[4];
  jet.hessian[2] = 2.0 * c[5];
  return jet;
}

namespace detail {

// Monomials of the scaled tangential coordinates (u = s / r, v = t / r).
MLSLS_INLINE void height_basis(const Vec<2>& scaled, double (&basis)[3]) {
  const double u = scaled[0];
  basis[0] = 1.0;
  basis[1] = u;
  basis[2] = u * u;
}

MLSLS_INLINE void height_basis(const Vec<3>& scaled, double (&basis)[6]) {
  const double u = scaled[0], v = scaled[1];
  basis[0] = 1.0;
  basis[1] = u;
  basis[2] = v;
  basis[3] = u * u;
  basis[4] = u * v;
  basis[5] = v * v;
}

// Polynomial degree of each basis function, for undoing the scaling: c_k = alpha_k r^(1-deg).
MLSLS_INLINE int basis_degree(int dim, int k) {
  if (k == 0) return 0;
  if (dim == 2) return k;
  return k < 3 ? 1 : 2;
}

}  // namespace detail

// Fits the height function in `frame` (origin and unit normal chosen by the caller) to the
// particles listed in neighbours[0 .. neighbour_count). The origin particle itself may be in
// the list (distance 0, weight 1). On failure `fit` holds the frame but no valid coefficients.
template <int Dim>
MLSLS_INLINE FitStatus fit_height_function(const ParticleView& particles, const int* neighbours,
                                           int neighbour_count, const Frame<Dim>& frame,
                                           const FitParams& params, HeightFunction<Dim>& fit) {
  constexpr int n = kHeightCoefficients<Dim>;
  const double radius = params.radius;
  const double inverse_radius = 1.0 / radius;
  double matrix[n][n];
  double rhs[n];
  for (int i = 0; i < n; ++i) {
    rhs[i] = 0.0;
    for (int j = 0; j < n; ++j) matrix[i][j] = 0.0;
  }
  fit.frame = frame;
  fit.radius = radius;
  fit.neighbours_used = 0;
  fit.pivot_ratio = 0.0;
  for (int k = 0; k < n; ++k) fit.coefficient[k] = 0.0;
  for (int k = 0; k < Dim - 1; ++k) {
    fit.tangential_min[k] = 0.0;
    fit.tangential_max[k] = 0.0;
  }

  for (int m = 0; m < neighbour_count; ++m) {
    const int q = neighbours[m];
    if (!(dot(particle_normal<Dim>(particles, q), frame.normal) > 0.0)) continue;
    const Vec<Dim> local = to_local(frame, particle_position<Dim>(particles, q));
    const double weight = wendland_c2(norm(local) * inverse_radius);
    if (!(weight > 0.0)) continue;
    const Vec<Dim> scaled = inverse_radius * local;
    double basis[n];
    detail::height_basis(scaled, basis);
    const double height = scaled[Dim - 1];
    for (int i = 0; i < n; ++i) {
      rhs[i] += weight * basis[i] * height;
      for (int j = 0; j <= i; ++j) matrix[i][j] += weight * basis[i] * basis[j];
    }
    for (int k = 0; k < Dim - 1; ++k) {
      fit.tangential_min[k] = fmin(fit.tangential_min[k], local[k]);
      fit.tangential_max[k] = fmax(fit.tangential_max[k], local[k]);
    }
    ++fit.neighbours_used;
  }
  if (fit.neighbours_used < n) return FitStatus::too_few_neighbours;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) matrix[i][j] = matrix[j][i];

  double alpha[n];
  const SolveStatus solve = solve_symmetric_positive_definite<n>(
      matrix, rhs, alpha, params.min_pivot_ratio, &fit.pivot_ratio);
  if (solve != SolveStatus::ok) return FitStatus::degenerate;
  for (int k = 0; k < n; ++k) {
    const int degree = detail::basis_degree(Dim, k);
    // scaled: w/r = sum alpha_k (s/r)^deg  =>  c_k = alpha_k r^(1 - deg)
    fit.coefficient[k] =
        degree == 0 ? alpha[k] * radius : (degree == 1 ? alpha[k] : alpha[k] * inverse_radius);
  }
  return FitStatus::ok;
}

}  // namespace mlsls::mls

// Fixed-size vectors and a small symmetric positive definite solver for the MLS kernels.
// Everything here is callable from CUDA device code: no Eigen, no std containers, no
// exceptions, no virtual functions.
#pragma once

#include <math.h>

#include "mlsls/core/hostdevice.hpp"

namespace mlsls::mls {

// A point or direction in Dim dimensions (Dim = 2 or 3).
template <int Dim>
struct Vec {
  double component[Dim];

  MLSLS_INLINE double& operator[](int i) { return component[i]; }
  MLSLS_INLINE const double& operator[](int i) const { return component[i]; }
};

template <int Dim>
MLSLS_INLINE Vec<Dim> zero_vector() {
  Vec<Dim> v;
  for (int i = 0; i < Dim; ++i) v[i] = 0.0;
  return v;
}

template <int Dim>
MLSLS_INLINE Vec<Dim> operator+(const Vec<Dim>& a, const Vec<Dim>& b) {
  Vec<Dim> r;
  for (int i = 0; i < Dim; ++i) r[i] = a[i] + b[i];
  return r;
}

template <int Dim>
MLSLS_INLINE Vec<Dim> operator-(const Vec<Dim>& a, const Vec<Dim>& b) {
  Vec<Dim> r;
  for (int i = 0; i < Dim; ++i) r[i] = a[i] - b[i];
  return r;
}

template <int Dim>
MLSLS_INLINE Vec<Dim> operator*(double s, const Vec<Dim>& a) {
  Vec<Dim> r;
  for (int i = 0; i < Dim; ++i) r[i] = s * a[i];
  return r;
}

template <int Dim>
MLSLS_INLINE double dot(const Vec<Dim>& a, const Vec<Dim>& b) {
  double s = 0.0;
  for (int i = 0; i < Dim; ++i) s += a[i] * b[i];
  return s;
}

template <int Dim>
MLSLS_INLINE double norm(const Vec<Dim>& a) {
  return sqrt(dot(a, a));
}

// a / |a|; the zero vector is returned unchanged (callers check the norm first).
template <int Dim>
MLSLS_INLINE Vec<Dim> normalized(const Vec<Dim>& a) {
  const double length = norm(a);
  return length > 0.0 ? (1.0 / length) * a : a;
}

MLSLS_INLINE Vec<3> cross(const Vec<3>& a, const Vec<3>& b) {
  return Vec<3>{{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}};
}

// The scalar 2D cross product a x b = a_x b_y - a_y b_x.
MLSLS_INLINE double cross(const Vec<2>& a, const Vec<2>& b) {
  return a[0] * b[1] - a[1] * b[0];
}

// Result of factorising a symmetric matrix.
enum class SolveStatus : int {
  ok = 0,
  not_positive_definite = 1,  // a pivot <= 0: the matrix is singular or indefinite
  ill_conditioned = 2,        // smallest pivot / largest diagonal below the tolerance
};

// Solves A x = b for a symmetric positive definite N x N matrix (N <= 6) by a pivot-free
// LDL^T factorisation A = L D L^T. A is given in full row-major storage and is overwritten
// by the factors; b is left intact. The pivot ratio min_i D_i / max_i A_ii is a cheap
// degeneracy measure (for a diagonal matrix it is 1 / cond(A)); it is returned through
// pivot_ratio and compared with min_pivot_ratio. On failure x is left untouched.
template <int N>
MLSLS_INLINE SolveStatus solve_symmetric_positive_definite(double (&matrix)[N][N],
                                                           const double (&rhs)[N],
                                                           double (&solution)[N],
                                                           double min_pivot_ratio,
                                                           double* pivot_ratio = nullptr) {
  double max_diagonal = 0.0;
  for (int i = 0; i < N; ++i) max_diagonal = fmax(max_diagonal, matrix[i][i]);
  if (!(max_diagonal > 0.0)) {
    if (pivot_ratio) *pivot_ratio = 0.0;
    return SolveStatus::not_positive_definite;
  }
  double diagonal[N];
  double min_pivot = max_diagonal;
  for (int j = 0; j < N; ++j) {
    // D_j = A_jj - sum_k L_jk^2 D_k ; L_ij = (A_ij - sum_k L_ik L_jk D_k) / D_j
    double d = matrix[j][j];
    for (int k = 0; k < j; ++k) d -= matrix[j][k] * matrix[j][k] * diagonal[k];
    min_pivot = fmin(min_pivot, d);
    if (!(d > 0.0)) {
      if (pivot_ratio) *pivot_ratio = 0.0;
      return SolveStatus::not_positive_definite;
    }
    diagonal[j] = d;
    for (int i = j + 1; i < N; ++i) {
      double l = matrix[i][j];
      for (int k = 0; k < j; ++k) l -= matrix[i][k] * matrix[j][k] * diagonal[k];
      matrix[i][j] = l / d;
    }
  }
  const double ratio = min_pivot / max_diagonal;
  if (pivot_ratio) *pivot_ratio = ratio;
  if (ratio < min_pivot_ratio) return SolveStatus::ill_conditioned;
  double y[N];
  for (int i = 0; i < N; ++i) {  // L y = b
    double s = rhs[i];
    for (int k = 0; k < i; ++k) s -= matrix[i][k] * y[k];
    y[i] = s;
  }
  for (int i = N - 1; i >= 0; --i) {  // D L^T x = y
    double s = y[i] / diagonal[i];
    for (int k = i + 1; k < N; ++k) s -= matrix[k][i] * solution[k];
    solution[i] = s;
  }
  return SolveStatus::ok;
}

}  // namespace mlsls::mls

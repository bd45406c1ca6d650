// Prosperetti's (1981) viscous capillary wave and the Faddeeva function it needs.
#include "mlsls/scene/capillary_wave.hpp"

#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>
#include <vector>

#include "mlsls/core/error.hpp"
#include "mlsls/grid/regions.hpp"

namespace mlsls {

namespace {

constexpr int kWeidemanTerms = 48;

// Weideman's coefficients a_1..a_N: the cosine transform of f(t) = exp(-t^2) (L^2 + t^2)
// sampled at t = L tan(theta / 2), theta = pi k / M, k = -M + 1 .. M - 1, M = 2 N (his cef.m).
struct WeidemanSeries {
  double L;
  std::vector<double> a;
  WeidemanSeries() : L(std::sqrt(kWeidemanTerms / std::sqrt(2.0))), a(kWeidemanTerms + 1, 0.0) {
    const int M = 2 * kWeidemanTerms;
    std::vector<double> f(2 * M, 0.0);  // f[k + M], k = -M .. M - 1; f(-M) = 0 (t infinite)
    for (int k = -M + 1; k < M; ++k) {
      const double t = L * std::tan(0.5 * M_PI * k / M);
      f[k + M] = std::exp(-t * t) * (L * L + t * t);
    }
    for (int m = 1; m <= kWeidemanTerms; ++m) {
      double sum = 0.0;
      for (int k = -M; k < M; ++k) sum += f[k + M] * std::cos(M_PI * k * m / M);
      a[m] = sum / (2.0 * M);
    }
  }
};

// w(z) for Im z >= 0.
std::complex<double> faddeeva_upper(std::complex<double> z) {
  static const WeidemanSeries series;
  const std::complex<double> i(0.0, 1.0);
  const std::complex<double> denominator = series.L - i * z;
  const std::complex<double> Z = (series.L + i * z) / denominator;
  std::complex<double> p = 0.0;  // sum_{n=0}^{N-1} a_{n+1} Z^n, by Horner
  for (int n = kWeidemanTerms; n >= 1; --n) p = p * Z + series.a[n];
  return 2.0 * p / (denominator * denominator) + 1.0 / (std::sqrt(M_PI) * denominator);
}

}  // namespace

std::complex<double> faddeeva(std::complex<double> z) {
  if (z.imag() >= 0.0) return faddeeva_upper(z);
  return 2.0 * std::exp(-z * z) - faddeeva_upper(-z);  // w(-z) = 2 exp(-z^2) - w(z)
}

double capillary_wave_amplitude(const CapillaryWave& wave, double t) {
  const double k = wave.wavenumber, nu = wave.kinematic_viscosity;
  const double rho1 = wave.density_lower, rho2 = wave.density_upper;
  const double omega0_squared = wave.surface_tension * k * k * k / (rho1 + rho2);
  if (!(nu > 0.0)) return std::cos(std::sqrt(omega0_squared) * t);
  const double beta = rho1 * rho2 / ((rho1 + rho2) * (rho1 + rho2));
  const double nu_k2 = nu * k * k, s = std::sqrt(nu_k2);
  // The quartic's roots: eigenvalues of its companion matrix.
  const std::array<double, 4> c = {(1.0 - 4.0 * beta) * nu_k2 * nu_k2 + omega0_squared,
                                   4.0 * (1.0 - 3.0 * beta) * s * s * s,
                                   2.0 * (1.0 - 6.0 * beta) * nu_k2, -4.0 * beta * s};
  Eigen::Matrix4d companion = Eigen::Matrix4d::Zero();
  for (int r = 1; r < 4; ++r) companion(r, r - 1) = 1.0;
  for (int r = 0; r < 4; ++r) companion(r, 3) = -c[r];
  const Eigen::Vector4cd z = Eigen::EigenSolver<Eigen::Matrix4d>(companion, false).eigenvalues();
  const double one_minus_4beta = 1.0 - 4.0 * beta;
  double a = 4.0 * one_minus_4beta * nu_k2 * nu_k2 /
             (8.0 * one_minus_4beta * nu_k2 * nu_k2 + omega0_squared) *
             std::erfc(std::sqrt(nu_k2 * t));
  const std::complex<double> i(0.0, 1.0);
  std::complex<double> sum = 0.0;
  for (int r = 0; r < 4; ++r) {
    std::complex<double> Z = 1.0;
    for (int q = 0; q < 4; ++q)
      if (q != r) Z *= z[q] - z[r];
    // exp(z^2 t) erfc(z sqrt t) = w(i z sqrt t), which stays bounded where the two do not.
    sum += z[r] / Z * omega0_squared / (z[r] * z[r] - nu_k2) * std::exp(-nu_k2 * t) *
           faddeeva(i * z[r] * std::sqrt(t));
  }
  return a + sum.real();
}

double capillary_wave_mode(const Grid& grid, Vec chi, Vec phi, long liquid, double wavenumber) {
  const double h = grid.h(), eps = 1.5 * h;
  const double width = grid.upper()[0] - grid.lower()[0];
  const PetscScalar *region = nullptr, *distance = nullptr;
  MLSLS_CALL(VecGetArrayRead(chi, &region));
  MLSLS_CALL(VecGetArrayRead(phi, &distance));
  const CellRange& r = grid.owned();
  double sum = 0.0;
  PetscInt local = 0;
  for (PetscInt k = r.begin[2]; k < r.end[2]; ++k)
    for (PetscInt j = r.begin[1]; j < r.end[1]; ++j)
      for (PetscInt i = r.begin[0]; i < r.end[0]; ++i, ++local) {
        const double d = PetscRealPart(distance[local]);
        const double s = std::lround(PetscRealPart(region[local])) == liquid ? d : -d;
        const double x = grid.cell_centre(i, j, k)[0] - grid.lower()[0];
        sum += smoothed_heaviside(-s, eps) * std::cos(wavenumber * x) * h * h;
      }
  MLSLS_CALL(VecRestoreArrayRead(phi, &distance));
  MLSLS_CALL(VecRestoreArrayRead(chi, &region));
  MPI_Allreduce(MPI_IN_PLACE, &sum, 1, MPI_DOUBLE, MPI_SUM, grid.comm());
  return 2.0 / width * sum;
}

void CapillaryWaveError::sample(const Grid& grid, Vec chi, Vec phi, double t) {
  const double error = capillary_wave_mode(grid, chi, phi, liquid_, wave_.wavenumber) / a0_ -
                       capillary_wave_amplitude(wave_, t);
  squared_error_ += error * error;
  ++samples_;
}

double CapillaryWaveError::rms() const {
  return samples_ > 0 ? std::sqrt(squared_error_ / static_cast<double>(samples_)) : NAN;
}

}  // namespace mlsls

// The exact small-amplitude capillary wave between two viscous fluids of equal kinematic
// viscosity (Prosperetti 1981, "Motion of two superposed viscous fluids", Phys. Fluids 24,
// 1217): the initial-value solution for a wave released from rest, the reference that
// Basilisk's capwave test and VALIDATION.md's capillary-wave bar are measured against.
#pragma once

#include <petscvec.h>

#include <complex>

#include "mlsls/grid/grid.hpp"

namespace mlsls {

struct CapillaryWave {
  double wavenumber = 0.0;           // k (1/m)
  double kinematic_viscosity = 0.0;  // nu, the same in both fluids (m^2/s); 0: inviscid
  double surface_tension = 0.0;      // gamma (N/m)
  double density_lower = 0.0, density_upper = 0.0;  // rho_1, rho_2 (kg/m^3)
};

// a(t) / a0 for a wave a0 cos(k x) released from rest at t = 0, no gravity:
//   a / a0 = 4 (1 - 4 beta) nu^2 k^4 / (8 (1 - 4 beta) nu^2 k^4 + omega0^2) erfc(sqrt(nu k^2 t))
//          + sum_i z_i / Z_i omega0^2 / (z_i^2 - nu k^2) exp((z_i^2 - nu k^2) t) erfc(z_i sqrt t)
// beta = rho1 rho2 / (rho1 + rho2)^2, omega0^2 = gamma k^3 / (rho1 + rho2), z_1..4 the roots
// of z^4 - 4 beta sqrt(k^2 nu) z^3 + 2 (1 - 6 beta) k^2 nu z^2 + 4 (1 - 3 beta) (k^2 nu)^(3/2) z
// + (1 - 4 beta) nu^2 k^4 + omega0^2 = 0 and Z_i = prod_{j != i} (z_j - z_i). With nu = 0 it
// is cos(omega0 t).
double capillary_wave_amplitude(const CapillaryWave& wave, double t);

// The Faddeeva function w(z) = exp(-z^2) erfc(-i z) (Weideman 1994, "Computation of the
// complex error function", SIAM J. Numer. Anal. 31, 1497: a rational series in
// (L + i z) / (L - i z), here with 48 terms), everywhere in the complex plane.
std::complex<double> faddeeva(std::complex<double> z);

// The cos(k x) mode of a liquid layer's surface height eta(x) over the whole box (collective,
// the same on every rank to round-off): (2 / W) integral eta cos(k x) dx, the height of each
// column from the liquid's smoothed fraction H_1.5h(-phi) (phi the distance to chi's region,
// negative in `liquid`). Only the height's variation enters: the box holds whole wavelengths.
double capillary_wave_mode(const Grid& grid, Vec chi, Vec phi, long liquid, double wavenumber);

// A run's mode amplitude against Prosperetti's a(t) / a0, sampled after each step: the RMS of
// (capillary_wave_mode / a0 - a(t) / a0), the figure Basilisk's capwave test reports.
class CapillaryWaveError {
 public:
  CapillaryWaveError(const CapillaryWave& wave, long liquid, double initial_amplitude)
      : wave_(wave), liquid_(liquid), a0_(initial_amplitude) {}
  void sample(const Grid& grid, Vec chi, Vec phi, double t);  // collective
  double rms() const;  // in units of a0; NaN before the first sample

 private:
  CapillaryWave wave_;
  long liquid_;
  double a0_;
  double squared_error_ = 0.0;
  long samples_ = 0;
};

}  // namespace mlsls

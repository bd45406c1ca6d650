// Surface-tension pressure jumps on the MAC faces (paper eq. 2 and 5.1 "Surface Tension"):
// on a face whose two cells belong to different regions a (lower) and b (upper),
//   theta = phi_G(x_L) / (phi_G(x_L) + phi_G(x_U)),   x_theta = x_L + theta h e_axis,
//   kappa = (kappa_a - kappa_b) / 2,
// kappa_r the mean curvature div n_r of region r's MLS surface fitted on its own particles
// at x_theta (n_r points out of r), so that the two fits are averaged in a's orientation and
// a triple junction gets the curvature each pair of regions sees. The jump is
//   [p] = p_a - p_b = k gamma kappa,  k = 1 liquid-gas, 2 for a gas-gas film, 0 liquid-liquid,
// stored per face as J = p(upper) - p(lower) = -k gamma kappa, the face jump that
// PressureProjection::project applies in its right-hand side and its velocity update alike.
#pragma once

#include <petscvec.h>

#include "mlsls/core/parameters.hpp"
#include "mlsls/grid/grid.hpp"
#include "mlsls/grid/regions.hpp"
#include "mlsls/particles/particles.hpp"

namespace mlsls {

struct SurfaceTensionStats {
  long long interface_faces = 0;  // faces carrying a jump, all ranks
  long long one_sided = 0;        // faces where only one region's fit gave a curvature
  long long no_curvature = 0;     // faces where neither did (jump 0)
  long long bounded = 0;          // faces whose curvature was cut to the resolvable bound
};

// The tightest curvature a jump may carry, (dim - 1) / (R_min h): the smallest sphere the
// grid resolves (-curvature_min_radius R_min, in cells).
inline double resolvable_curvature(int dim, double min_radius_cells, double h) {
  return (dim - 1) / (min_radius_cells * h);
}

// The curvature from the MLS curvature fit's reading of it. The least-squares quadratic over
// the Wendland kernel of support r takes the height function's quartic term f4 s^4 into its
// s^2 coefficient: c2 = f2 + mu f4, mu = (m0 m6 - m2 m4) / (m0 m4 - m2^2), m_k the kernel's
// k-th moment over the samples. On a circle or sphere that reads
//   kappa_fit = kappa (1 + b (kappa r / (dim - 1))^2),  b = mu / (4 r^2):
// 0.0901 along a line (2D), 0.1140 over a disk (3D). Quadratics fitted to exact circles and
// spheres with r = 3 cells read kappa 8.5% and 10.9% high at a radius of 3.2 cells, 2.0% and
// 2.6% at 6.4, 0.12% and 0.16% at 25.6 (b within 9% of those values down to 3.2 cells); in the
// unequal 3D double bubble at h = 1/48 (small cap 4.8 cells) this bias alone accounts for the
// wall's curvature reading 7.9% off. On a 2D curve f'''' = kappa_ss + 3 kappa^3 at the fit's
// apex (kappa_ss the curvature's second derivative along the arc), so the whole leading term
// is kappa_fit = kappa + b r^2 (kappa^3 + kappa_ss / 3): the fit also smooths curvature
// variations, reading a wave of wavenumber k (kappa_ss = -k^2 kappa) low by b (k r)^2 / 3,
// 1.0% at 32 cells a wavelength. surface_tension_jumps takes that part on 2D liquid-gas
// faces only; in 3D only the sphere's part comes off (kappa_ss unused).
// kappa + c (kappa^3 + s) = kappa_fit is monotone in kappa, so Newton from kappa_fit descends
// to its root.
inline double without_quadratic_fit_bias(int dim, double kappa_fit, double fit_radius,
                                         double kappa_ss = 0.0) {
  const double b = dim == 2 ? 0.0901 : 0.1140;
  const double scale = fit_radius / (dim - 1);
  const double c = b * scale * scale;
  const double variation = dim == 2 ? kappa_ss / 3.0 : 0.0;
  double kappa = kappa_fit;
  for (int iteration = 0; iteration < 8; ++iteration)
    kappa -= (kappa * (1.0 + c * kappa * kappa) + c * variation - kappa_fit) /
             (1.0 + 3.0 * c * kappa * kappa);
  return kappa;
}

// Fills face_jump (a global vector of grid.face_dm()). `particles`: owned particles plus halo
// copies within tracking_halo_width of this rank (their normals from particles_to_grid); chi
// and phi: global cell vectors (chi_G, phi_G <= 0). Collective; the result does not depend
// on the rank count (fits in the canonical particle order).
SurfaceTensionStats surface_tension_jumps(const Grid& grid, const TrackingParameters& tracking,
                                          const Particles& particles, const RegionTable& regions,
                                          Vec chi, Vec phi, double surface_tension,
                                          double max_curvature, Vec face_jump,
                                          bool remove_fit_bias = false);

}  // namespace mlsls

// Analytic test surfaces for the MLS kernels (unit tests and `mlsls-bench curvature`):
// axis-aligned ellipses / ellipsoids (circles and spheres when all semi-axes agree), particle
// sampling on them, exact normals, curvature and signed distance, and the points x_theta
// where grid lines through cell centres cross the surface (where the pressure-jump solver
// evaluates the curvature, paper section 5.1).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "mlsls/mls/particle_view.hpp"

namespace mlsls::mls {

// Surface sum_d ((x_d - centre_d) / semi_axis_d)^2 = 1, normals pointing outward.
struct Ellipsoid {
  int dim = 2;
  double centre[3] = {0.0, 0.0, 0.0};
  double semi_axis[3] = {1.0, 1.0, 1.0};
};

struct SamplingOptions {
  double spacing = 0.5;            // target distance between neighbouring particles
  double tangential_jitter = 0.0;  // random tangential shift, fraction of spacing (uniform +-)
  double normal_noise = 0.0;       // standard deviation of the normal offset (length units)
  std::uint64_t seed = 1;
};

// Owning structure-of-arrays particle storage.
struct ParticleSet {
  int dim = 2;
  std::vector<double> position[3];
  std::vector<double> normal[3];

  int size() const { return static_cast<int>(position[0].size()); }
  ParticleView view() const;
  void add(const double* x, const double* n);
};

// Particles on the surface with exact unit normals. 2D: equal arc length steps with a random
// phase. 3D: a randomly rotated Fibonacci lattice on the unit sphere mapped to the ellipsoid,
// with as many points as a hexagonal lattice of the given spacing needs on the largest axis.
ParticleSet sample_surface(const Ellipsoid& shape, const SamplingOptions& options);

// Exact outward unit normal at (or the direction of the implicit gradient through) x.
void exact_normal(const Ellipsoid& shape, const double* x, double* normal);
// Exact mean curvature kappa = div n (1/R circle, 2/R sphere) at a point x on the surface.
double exact_curvature(const Ellipsoid& shape, const double* x);
// Exact signed distance, positive outside; closest point written to foot when not null.
double exact_signed_distance(const Ellipsoid& shape, const double* x, double* foot = nullptr);

// Crossings of the surface with grid lines through the cell centres origin + (i + 1/2) h.
std::vector<std::array<double, 3>> grid_line_crossings(const Ellipsoid& shape, double spacing,
                                                       const double* origin);
// Cell centres origin + (i + 1/2) h with |phi| < band.
std::vector<std::array<double, 3>> cell_centres_in_band(const Ellipsoid& shape, double spacing,
                                                        const double* origin, double band);

}  // namespace mlsls::mls

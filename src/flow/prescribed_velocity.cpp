#include "mlsls/flow/prescribed_velocity.hpp"

#include <petscdmda.h>

#include <array>
#include <cmath>

#include "mlsls/core/error.hpp"

namespace mlsls {

namespace {

// Stream function at (x, y) in the unit square mapped onto the domain's x-y extent.
double stream_function(const Parameters& p, double x, double y, double time) {
  const double lx = p.upper[0] - p.lower[0], ly = p.upper[1] - p.lower[1];
  const double xc = 0.5 * (p.lower[0] + p.upper[0]), yc = 0.5 * (p.lower[1] + p.upper[1]);
  switch (p.prescribed_velocity) {
    case PrescribedVelocity::solid_rotation: {
      // psi = -omega/2 |x - x_c|^2, omega = 2 pi / T.
      const double omega = 2.0 * M_PI / p.vortex_period;
      return -0.5 * omega * ((x - xc) * (x - xc) + (y - yc) * (y - yc));
    }
    case PrescribedVelocity::single_vortex: {
      // psi = sin^2(pi x) sin^2(pi y) cos(pi t / T) / pi, scaled by the domain size.
      const double sx = std::sin(M_PI * (x - p.lower[0]) / lx);
      const double sy = std::sin(M_PI * (y - p.lower[1]) / ly);
      return lx * sx * sx * sy * sy * std::cos(M_PI * time / p.vortex_period) / M_PI;
    }
    case PrescribedVelocity::enright_deformation:  // not a stream-function field
    case PrescribedVelocity::none:
      break;
  }
  return 0.0;
}

// Enright et al. (2002) deformation in the unit cube mapped onto the domain, component c at
// point x: u = 2 sin^2(pi x) sin(2 pi y) sin(2 pi z), v = -sin(2 pi x) sin^2(pi y) sin(2 pi z),
// w = -sin(2 pi x) sin(2 pi y) sin^2(pi z), all times cos(pi t / T). Divergence-free in the
// continuum; sampled on the faces it is not discretely so.
double enright_component(const Parameters& p, int c, const std::array<double, 3>& x, double time) {
  double s[3], s2[3];
  for (int d = 0; d < 3; ++d) {
    const double unit = (x[d] - p.lower[d]) / (p.upper[d] - p.lower[d]);
    s[d] = std::sin(2.0 * M_PI * unit);
    s2[d] = std::sin(M_PI * unit) * std::sin(M_PI * unit);
  }
  const double scale = (p.upper[0] - p.lower[0]) * std::cos(M_PI * time / p.vortex_period);
  switch (c) {
    case 0:
      return 2.0 * scale * s2[0] * s[1] * s[2];
    case 1:
      return -scale * s[0] * s2[1] * s[2];
    default:
      return -scale * s[0] * s[1] * s2[2];
  }
}

}  // namespace

void set_prescribed_velocity(const Grid& grid, const Parameters& p, double time, Vec u) {
  if (p.prescribed_velocity == PrescribedVelocity::none) return;
  if (p.prescribed_velocity == PrescribedVelocity::single_vortex && grid.dim() != 2)
    throw InputError("-prescribed_velocity single_vortex: 2D only (use -dim 2)");
  const int dim = grid.dim();
  const double h = grid.h();
  PetscInt s[3] = {0, 0, 0}, m[3] = {1, 1, 1};
  MLSLS_CALL(DMDAGetCorners(grid.face_dm(), &s[0], &s[1], &s[2], &m[0], &m[1], &m[2]));
  if (dim == 2) {
    s[2] = 0;
    m[2] = 1;
  }
  PetscScalar* a = nullptr;
  MLSLS_CALL(VecGetArray(u, &a));
  PetscInt local = 0;
  for (PetscInt k = s[2]; k < s[2] + m[2]; ++k)
    for (PetscInt j = s[1]; j < s[1] + m[1]; ++j)
      for (PetscInt i = s[0]; i < s[0] + m[0]; ++i, ++local) {
        if (p.prescribed_velocity == PrescribedVelocity::enright_deformation) {
          double* face = &a[dim * local];
          const PetscInt index[3] = {i, j, k};
          for (int c = 0; c < 3; ++c)
            face[c] = index[c] == 0 || index[c] == grid.cells()[c]
                          ? 0.0
                          : enright_component(p, c, grid.face_centre(c, i, j, k), time);
          continue;
        }
        // Face x_{i-1/2}: u = (psi(x, y_top) - psi(x, y_bottom)) / h at the face's corners.
        const double x = grid.lower()[0] + i * h, y = grid.lower()[1] + j * h;
        double* face = &a[dim * local];
        face[0] = (stream_function(p, x, y + h, time) - stream_function(p, x, y, time)) / h;
        face[1] = -(stream_function(p, x + h, y, time) - stream_function(p, x, y, time)) / h;
        if (dim == 3) face[2] = 0.0;
        // Closed walls: zero normal velocity (psi is constant on the walls for the single
        // vortex, so this changes nothing there; solid rotation is clipped at the walls).
        if (i == 0 || i == grid.cells()[0]) face[0] = 0.0;
        if (j == 0 || j == grid.cells()[1]) face[1] = 0.0;
      }
  MLSLS_CALL(VecRestoreArray(u, &a));
}

}  // namespace mlsls

// advect_particles (paper 4.2.1): positions by third-order TVD Runge-Kutta in the face
// velocity u_G, normals by dn/dt = -(grad u)^T n, renormalised.
#include <algorithm>
#include <cmath>

#include "mlsls/core/error.hpp"
#include "mlsls/grid/ghosted_face_velocity.hpp"
#include "mlsls/levelset/tracking.hpp"

namespace mlsls {

void advect_particles(const Grid& grid, Vec face_velocity, double dt, Particles& particles) {
  const int dim = grid.dim();
  const GhostedFaceVelocity ghosted(grid, face_velocity);
  const FaceVelocityView& velocity = ghosted.view();
  const double h = grid.h();
  for (size_t p = 0; p < particles.owned; ++p) {
    double x0[3], x1[3], x2[3], v[3] = {0, 0, 0};
    for (int d = 0; d < 3; ++d) x0[d] = particles.position[d][p];
    // Shu-Osher RK3: x1 = x0 + dt u(x0); x2 = 3/4 x0 + 1/4 (x1 + dt u(x1));
    // x = 1/3 x0 + 2/3 (x2 + dt u(x2)).
    interpolate_face_velocity(velocity, x0, v);
    for (int d = 0; d < 3; ++d) x1[d] = x0[d] + dt * v[d];
    interpolate_face_velocity(velocity, x1, v);
    for (int d = 0; d < 3; ++d) x2[d] = 0.75 * x0[d] + 0.25 * (x1[d] + dt * v[d]);
    interpolate_face_velocity(velocity, x2, v);
    // Normal: (grad u)^T n at x0 by central differences of the interpolant, step h/2.
    double n[3] = {particles.normal[0][p], particles.normal[1][p], particles.normal[2][p]};
    double change[3] = {0, 0, 0};
    for (int b = 0; b < dim; ++b) {
      double plus[3] = {x0[0], x0[1], x0[2]}, minus[3] = {x0[0], x0[1], x0[2]};
      plus[b] += 0.5 * h;
      minus[b] -= 0.5 * h;
      double up[3], um[3];
      interpolate_face_velocity(velocity, plus, up);
      interpolate_face_velocity(velocity, minus, um);
      for (int a = 0; a < dim; ++a) change[b] += (up[a] - um[a]) / h * n[a];
    }
    double length = 0.0;
    for (int d = 0; d < dim; ++d) {
      n[d] -= dt * change[d];
      length += n[d] * n[d];
    }
    length = std::sqrt(length);
    for (int d = 0; d < dim; ++d) {
      const double x = x0[d] / 3.0 + 2.0 / 3.0 * (x2[d] + dt * v[d]);
      // Walls are closed: keep particles inside the domain.
      particles.position[d][p] =
          std::clamp(x, grid.lower()[d] + 1e-9 * h, grid.upper()[d] - 1e-9 * h);
      if (length > 0) particles.normal[d][p] = n[d] / length;
    }
  }
}

}  // namespace mlsls

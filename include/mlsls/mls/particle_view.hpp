// Non-owning structure-of-arrays view of MLSLS particles (positions and unit normals), the
// form in which the CPU loops and the CUDA kernels read them.
#pragma once

#include "mlsls/core/hostdevice.hpp"
#include "mlsls/mls/small_algebra.hpp"

namespace mlsls::mls {

struct ParticleView {
  int count = 0;
  const double* position[3] = {nullptr, nullptr, nullptr};  // x, y, (z) arrays of `count`
  const double* normal[3] = {nullptr, nullptr, nullptr};    // unit normals, same layout
};

template <int Dim>
MLSLS_INLINE Vec<Dim> particle_position(const ParticleView& particles, int index) {
  Vec<Dim> x;
  for (int d = 0; d < Dim; ++d) x[d] = particles.position[d][index];
  return x;
}

template <int Dim>
MLSLS_INLINE Vec<Dim> particle_normal(const ParticleView& particles, int index) {
  Vec<Dim> n;
  for (int d = 0; d < Dim; ++d) n[d] = particles.normal[d][index];
  return n;
}

}  // namespace mlsls::mls

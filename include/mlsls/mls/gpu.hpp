// CUDA launchers for the batch surface evaluation (cuda/mls_kernels.cu). They run one thread
// per query calling the same inline functions as the CPU loop (batch.hpp), so the answers are
// the CPU's: the kernels are compiled without fused multiply-adds (CMakeLists.txt), and
// Algorithm 1 uses only +, -, *, / and sqrt, which IEEE rounds alike on both.
// Builds without CUDA (MLSLS_HAVE_CUDA undefined) see only mls_gpu_available() == false.
#pragma once

#include <memory>

#include "mlsls/mls/batch.hpp"

namespace mlsls::mls {

#ifdef MLSLS_HAVE_CUDA

// True when the CUDA runtime reports at least one usable device.
bool mls_gpu_available();

// Throws std::runtime_error on a CUDA error (host code only). Copies everything in and out
// per call (the curvature benchmark's one-off batches).
void fit_and_project_batch_gpu(int dim, const CellListView& cells, const ParticleView& particles,
                               const QueryPoints& queries, const SurfaceParams& params,
                               SurfaceResult* results);

// Device copies of one particle set (positions and normals) and of cell lists over slices
// of it, uploaded once and then queried in batches: RegionSurfaces keeps one slice per
// region for the stages that fit every band cell or particle (levelset/).
class GpuSurfaceSet {
 public:
  GpuSurfaceSet(int dim, const ParticleView& all);
  ~GpuSurfaceSet();
  GpuSurfaceSet(const GpuSurfaceSet&) = delete;
  GpuSurfaceSet& operator=(const GpuSurfaceSet&) = delete;

  // Particles [begin, begin + count) of the set with their cell list (indices relative to
  // begin); returns the slice's index for query().
  int add_slice(const CellListView& cells, int begin, int count);
  // results[i]: Algorithm 1 at query i on the particles of `slice`.
  void query(int slice, const QueryPoints& queries, const SurfaceParams& params,
             SurfaceResult* results) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

#else

inline bool mls_gpu_available() {
  return false;
}

#endif

}  // namespace mlsls::mls

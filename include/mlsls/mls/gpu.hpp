// CUDA launcher for the batch surface evaluation (cuda/mls_kernels.cu). Same signature as
// the CPU fit_and_project_batch; host pointers in and out, the launcher copies to the device,
// runs one thread per query calling the same inline functions, and copies the results back.
// Builds without CUDA (MLSLS_HAVE_CUDA undefined) see only mls_gpu_available() == false.
#pragma once

#include "mlsls/mls/batch.hpp"

namespace mlsls::mls {

#ifdef MLSLS_HAVE_CUDA

// True when the CUDA runtime reports at least one usable device.
bool mls_gpu_available();

// Throws std::runtime_error on a CUDA error (host code only).
void fit_and_project_batch_gpu(int dim, const CellListView& cells, const ParticleView& particles,
                               const QueryPoints& queries, const SurfaceParams& params,
                               SurfaceResult* results);

#else

inline bool mls_gpu_available() {
  return false;
}

#endif

}  // namespace mlsls::mls

// Batch evaluation of Algorithm 1 (closest particle, fit, project, adjust, geometry) for many
// query points. The CPU loop is here; gpu.hpp declares the CUDA launcher with the same
// signature. Both call evaluate_query(), so they compute identical formulas.
#pragma once

#include "mlsls/core/hostdevice.hpp"
#include "mlsls/mls/cell_list.hpp"
#include "mlsls/mls/particle_view.hpp"
#include "mlsls/mls/signed_distance.hpp"

namespace mlsls::mls {

// Query points as structure of arrays (coordinate[2] unused in 2D).
struct QueryPoints {
  int count = 0;
  const double* coordinate[3] = {nullptr, nullptr, nullptr};
};

// Per-query output; plain data so it copies to and from the device as is.
struct SurfaceResult {
  double signed_distance;  // phi of Algorithm 1 (> 0 on the side the normals point to)
  double foot[3];          // projected point x_proj
  double normal[3];        // unit normal at x_proj
  double curvature;        // div n at x_proj: 1/R circle, 2/R sphere (outward normals)
  double metric[3];        // first fundamental form g_ss, g_st, g_tt at x_proj
  int closest_particle;    // -1 when none within r_cp
  int status;              // a SurfaceStatus value
};

template <int Dim>
MLSLS_INLINE void store_surface_sample(const SurfaceSample<Dim>& sample, SurfaceResult& result) {
  result.signed_distance = sample.signed_distance;
  for (int d = 0; d < 3; ++d) {
    result.foot[d] = d < Dim ? sample.foot[d] : 0.0;
    result.normal[d] = d < Dim ? sample.normal[d] : 0.0;
    result.metric[d] = sample.metric[d];
  }
  result.curvature = sample.curvature;
  result.closest_particle = sample.closest_particle;
  result.status = static_cast<int>(sample.status);
}

// The per-query body shared by the CPU loop and the CUDA kernel.
template <int Dim>
MLSLS_INLINE void evaluate_query(const CellListView& cells, const ParticleView& particles,
                                 const QueryPoints& queries, int index, const SurfaceParams& params,
                                 SurfaceResult& result) {
  Vec<Dim> x;
  for (int d = 0; d < Dim; ++d) x[d] = queries.coordinate[d][index];
  store_surface_sample(query_surface(cells, particles, x, params), result);
}

// CPU: results[i] for every query i (dim = 2 or 3). Plain serial loop.
void fit_and_project_batch(int dim, const CellListView& cells, const ParticleView& particles,
                           const QueryPoints& queries, const SurfaceParams& params,
                           SurfaceResult* results);

}  // namespace mlsls::mls

// CPU batch loop over query points (Algorithm 1 per point, see signed_distance.hpp).
#include <stdexcept>

#include "mlsls/mls/batch.hpp"

namespace mlsls::mls {

void fit_and_project_batch(int dim, const CellListView& cells, const ParticleView& particles,
                           const QueryPoints& queries, const SurfaceParams& params,
                           SurfaceResult* results) {
  if (dim == 2) {
    for (int i = 0; i < queries.count; ++i)
      evaluate_query<2>(cells, particles, queries, i, params, results[i]);
  } else if (dim == 3) {
    for (int i = 0; i < queries.count; ++i)
      evaluate_query<3>(cells, particles, queries, i, params, results[i]);
  } else {
    throw std::invalid_argument("fit_and_project_batch: dim must be 2 or 3");
  }
}

}  // namespace mlsls::mls

// Neighbour search by cell lists on a uniform grid, stored in CSR form:
//   particles of cell c are sorted_particle[cell_start[c] .. cell_start[c + 1]),
//   cell c = i + nx (j + ny k) for cell (i, j, k) = floor((x - origin) / cell_size).
// Particles outside the grid are binned into the nearest boundary cell; since the same
// clamping is applied to the query range, no particle within the radius is ever missed.
// The list is built on the host (CellList); CellListView is a plain-pointer view usable from
// device code, and the queries below are host-device functions.
#pragma once

#include <vector>

#include "mlsls/core/hostdevice.hpp"
#include "mlsls/mls/particle_view.hpp"
#include "mlsls/mls/small_algebra.hpp"

namespace mlsls::mls {

struct CellListView {
  double origin[3] = {0.0, 0.0, 0.0};    // lower corner of cell (0, 0, 0)
  double cell_size = 1.0;                // edge length of the cubic cells
  int cell_count[3] = {1, 1, 1};         // cells per direction (1 in z for 2D)
  const int* cell_start = nullptr;       // cell_count product + 1 offsets
  const int* sorted_particle = nullptr;  // particle indices grouped by cell
};

// Cell index along direction d of coordinate x, clamped into the grid.
MLSLS_INLINE int clamped_cell_coordinate(const CellListView& cells, int d, double x) {
  const double c = floor((x - cells.origin[d]) / cells.cell_size);
  if (!(c >= 0.0)) return 0;  // also catches NaN
  if (c >= cells.cell_count[d] - 1) return cells.cell_count[d] - 1;
  return static_cast<int>(c);
}

// Inclusive cell box covering the ball of `radius` around x.
template <int Dim>
struct CellRange {
  int low[Dim];
  int high[Dim];
};

template <int Dim>
MLSLS_INLINE CellRange<Dim> cells_covering_ball(const CellListView& cells, const Vec<Dim>& x,
                                                double radius) {
  CellRange<Dim> range;
  for (int d = 0; d < Dim; ++d) {
    range.low[d] = clamped_cell_coordinate(cells, d, x[d] - radius);
    range.high[d] = clamped_cell_coordinate(cells, d, x[d] + radius);
  }
  return range;
}

MLSLS_INLINE int linear_cell_index(const CellListView& cells, int i, int j, int k) {
  return i + cells.cell_count[0] * (j + cells.cell_count[1] * k);
}

// Writes the indices of all particles with |x_q - x| <= radius into neighbours (at most
// capacity of them) and returns how many there are, which may exceed capacity: callers
// compare to detect an overflowing buffer. The order is deterministic (by cell, then index).
template <int Dim>
MLSLS_INLINE int gather_neighbours(const CellListView& cells, const ParticleView& particles,
                                   const Vec<Dim>& x, double radius, int* neighbours,
                                   int capacity) {
  const CellRange<Dim> range = cells_covering_ball(cells, x, radius);
  const double radius_squared = radius * radius;
  const int k_low = Dim == 3 ? range.low[Dim - 1] : 0;
  const int k_high = Dim == 3 ? range.high[Dim - 1] : 0;
  int found = 0;
  for (int k = k_low; k <= k_high; ++k)
    for (int j = range.low[1]; j <= range.high[1]; ++j)
      for (int i = range.low[0]; i <= range.high[0]; ++i) {
        const int cell = linear_cell_index(cells, i, j, k);
        for (int m = cells.cell_start[cell]; m < cells.cell_start[cell + 1]; ++m) {
          const int q = cells.sorted_particle[m];
          const Vec<Dim> d = particle_position<Dim>(particles, q) - x;
          if (dot(d, d) <= radius_squared) {
            if (found < capacity) neighbours[found] = q;
            ++found;
          }
        }
      }
  return found;
}

// Index of the particle closest to x within radius, or -1 if there is none; ties go to the
// smaller index. The distance is written to *distance when a particle is found.
template <int Dim>
MLSLS_INLINE int find_closest_particle(const CellListView& cells, const ParticleView& particles,
                                       const Vec<Dim>& x, double radius, double* distance) {
  const CellRange<Dim> range = cells_covering_ball(cells, x, radius);
  double best_squared = radius * radius;
  int best = -1;
  const int k_low = Dim == 3 ? range.low[Dim - 1] : 0;
  const int k_high = Dim == 3 ? range.high[Dim - 1] : 0;
  for (int k = k_low; k <= k_high; ++k)
    for (int j = range.low[1]; j <= range.high[1]; ++j)
      for (int i = range.low[0]; i <= range.high[0]; ++i) {
        const int cell = linear_cell_index(cells, i, j, k);
        for (int m = cells.cell_start[cell]; m < cells.cell_start[cell + 1]; ++m) {
          const int q = cells.sorted_particle[m];
          const Vec<Dim> d = particle_position<Dim>(particles, q) - x;
          const double squared = dot(d, d);
          const bool closer =
              best < 0 ? squared <= best_squared
                       : (squared < best_squared || (squared == best_squared && q < best));
          if (closer) {
            best_squared = squared;
            best = q;
          }
        }
      }
  if (best >= 0 && distance) *distance = sqrt(best_squared);
  return best;
}

// Host-side owner of the CSR arrays. Rebuild whenever particles move.
class CellList {
 public:
  // Bins particles[0 .. count) of a dim-dimensional view into the given grid.
  void build(int dim, const double origin[3], double cell_size, const int cell_count[3],
             const ParticleView& particles);
  // Grid that covers the particles' bounding box plus one cell on each side.
  void build_around_particles(int dim, double cell_size, const ParticleView& particles);

  CellListView view() const;
  int cell_total() const { return static_cast<int>(cell_start_.size()) - 1; }

 private:
  CellListView layout_;
  std::vector<int> cell_start_;
  std::vector<int> sorted_particle_;
};

}  // namespace mlsls::mls

// Host construction of the CSR cell list (counting sort of particles by cell).
#include "mlsls/mls/cell_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace mlsls::mls {

namespace {

template <int Dim>
int cell_of_particle(const CellListView& cells, const ParticleView& particles, int index) {
  int coordinate[3] = {0, 0, 0};
  for (int d = 0; d < Dim; ++d)
    coordinate[d] = clamped_cell_coordinate(cells, d, particles.position[d][index]);
  return linear_cell_index(cells, coordinate[0], coordinate[1], coordinate[2]);
}

}  // namespace

void CellList::build(int dim, const double origin[3], double cell_size, const int cell_count[3],
                     const ParticleView& particles) {
  if (dim != 2 && dim != 3) throw std::invalid_argument("CellList: dim must be 2 or 3");
  if (!(cell_size > 0.0)) throw std::invalid_argument("CellList: cell_size must be positive");
  long long total = 1;
  for (int d = 0; d < 3; ++d) {
    const int count = d < dim ? cell_count[d] : 1;
    if (count < 1) throw std::invalid_argument("CellList: cell counts must be >= 1");
    layout_.cell_count[d] = count;
    layout_.origin[d] = d < dim ? origin[d] : 0.0;
    total *= count;
  }
  if (total >= std::numeric_limits<int>::max())
    throw std::invalid_argument("CellList: too many cells for int offsets");
  layout_.cell_size = cell_size;

  // Counting sort: histogram, exclusive prefix sum, scatter (stable, so each cell lists its
  // particles in increasing index order).
  const int cells = static_cast<int>(total);
  std::vector<int> cell_of(particles.count);
  cell_start_.assign(cells + 1, 0);
  for (int p = 0; p < particles.count; ++p) {
    cell_of[p] = dim == 2 ? cell_of_particle<2>(layout_, particles, p)
                          : cell_of_particle<3>(layout_, particles, p);
    ++cell_start_[cell_of[p] + 1];
  }
  for (int c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  std::vector<int> next(cell_start_.begin(), cell_start_.end() - 1);
  sorted_particle_.resize(particles.count);
  for (int p = 0; p < particles.count; ++p) sorted_particle_[next[cell_of[p]]++] = p;
}

void CellList::build_around_particles(int dim, double cell_size, const ParticleView& particles) {
  double low[3] = {0.0, 0.0, 0.0};
  double high[3] = {0.0, 0.0, 0.0};
  for (int d = 0; d < dim; ++d) {
    if (particles.count > 0) {
      const double* x = particles.position[d];
      low[d] = *std::min_element(x, x + particles.count);
      high[d] = *std::max_element(x, x + particles.count);
    }
  }
  double origin[3] = {0.0, 0.0, 0.0};
  int cell_count[3] = {1, 1, 1};
  // The cells lie on one lattice anchored at 0, whatever particles this rank holds: every
  // rank then visits a particle's neighbours in the same order (by cell, then index) and
  // the MLS sums agree bitwise, so results do not depend on the rank count.
  for (int d = 0; d < dim; ++d) {
    origin[d] = (std::floor(low[d] / cell_size) - 1.0) * cell_size;
    cell_count[d] = static_cast<int>(std::ceil((high[d] - origin[d]) / cell_size)) + 1;
  }
  build(dim, origin, cell_size, cell_count, particles);
}

// Pointers are taken at call time, so copies and moves of a CellList stay valid.
CellListView CellList::view() const {
  CellListView view = layout_;
  view.cell_start = cell_start_.data();
  view.sorted_particle = sorted_particle_.data();
  return view;
}

}  // namespace mlsls::mls

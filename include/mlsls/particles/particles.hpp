// MLSLS particles E (paper 4.1.1): one particle set per region, all regions stored together
// as a structure of arrays per rank. Particles [0, owned) lie in this rank's cells; those
// from `owned` on are halo copies of neighbours' particles within the MLS search radius of
// this rank's cells, refreshed before every stage that fits MLS surfaces.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "mlsls/grid/grid.hpp"
#include "mlsls/mls/particle_view.hpp"

namespace mlsls {

struct Particles {
  std::array<std::vector<double>, 3> position;  // m
  std::array<std::vector<double>, 3> normal;    // unit, pointing out of the particle's region
  std::vector<int> region;                      // the region whose boundary it samples
  std::vector<std::int64_t> id;                 // unique and rank-count independent
  size_t owned = 0;

  size_t size() const { return region.size(); }
  void clear() {
    resize(0);
    owned = 0;
  }
  void resize(size_t n);
  void push_back(const double x[3], const double n[3], int region_id, std::int64_t particle_id);
  // Copies particle `from` of `source` to the end.
  void append(const Particles& source, size_t from);
  // Keeps the particles whose flag is true, in order (halo copies are dropped too).
  void keep_owned_where(const std::vector<char>& keep);
  // Orders [begin, end) by (region, id): a canonical order that makes every neighbour sum
  // independent of how particles were distributed over ranks.
  void sort_range(size_t begin, size_t end);
  // Start of each region's run in [0, size()) after sort_range(0, size()): region r spans
  // [start[r], start[r + 1]).
  std::vector<size_t> region_starts(int region_count) const;
  mls::ParticleView view(size_t begin, size_t end) const;
};

// Moves particles between ranks: owned particles to the rank owning their cell (migrate),
// copies of owned particles near other ranks' cells to those ranks (exchange_halo).
class ParticleExchange {
 public:
  explicit ParticleExchange(const Grid& grid);
  // Sends every owned particle that left this rank's cells to its owner; drops halo copies.
  void migrate(Particles& particles) const;
  // Appends copies of the other ranks' owned particles lying within `width` of this rank's
  // cells (after migrate). Collective.
  void exchange_halo(Particles& particles, double width) const;
  // Rank owning the cell that contains x (points outside the domain go to the nearest cell).
  int owner_of(const double x[3]) const;

 private:
  void send_receive(Particles& particles, const std::vector<std::vector<size_t>>& outgoing,
                    bool drop_sent) const;
  int rank_coordinate(int axis, PetscInt cell) const;
  const Grid& grid_;
  int rank_ = 0, size_ = 1;
  std::array<PetscInt, 3> ranks_ = {1, 1, 1};
  std::array<std::vector<PetscInt>, 3> range_end_;  // cumulative upper cell bound per rank
};

}  // namespace mlsls

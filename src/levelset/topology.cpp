// Topological evolution (paper 4.2.4), in this order each step: touching liquid regions
// merge; stale cells (a dropped filament's) take the region around them; then the connected
// components of each region on chi_G split into new regions or, when too small to resolve or
// no longer bound by their particles, are absorbed by the region around them.
//
// Components are labelled by the smallest global index of their cells, which no rank count
// changes: union-find inside each rank's cells, then rounds of ghost exchange in which a
// component takes a smaller label from a touching ghost cell of the same region, until no
// label changes anywhere. Cells touch through faces, edges and corners (the 3^dim
// neighbourhood), so that a film one cell thick along a diagonal stays one piece.
#include "mlsls/levelset/topology.hpp"

#include <mpi.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <tuple>
#include <type_traits>
#include <utility>

#include "mlsls/core/error.hpp"
#include "mlsls/grid/dmda_arrays.hpp"

namespace mlsls {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Cell faces two liquid regions must share before they merge: a neck a cell wide that
// flickers between touching and not would otherwise split and merge the region every step
// (the single vortex's tail did, 48 times).
constexpr long long kMergeContactFaces = 3;

// Owned cells of this rank with their ghosted neighbourhood.
class CellWalker {
 public:
  explicit CellWalker(const Grid& grid)
      : grid_(grid), owned_(grid.owned()), ghosted_(ghosted_box(grid.cell_dm(), grid.dim())) {
    for (int d = 0; d < 3; ++d) n_[d] = owned_.end[d] - owned_.begin[d];
  }
  PetscInt count() const { return n_[0] * n_[1] * n_[2]; }
  void cell_of(PetscInt c, PetscInt ijk[3]) const {
    ijk[0] = owned_.begin[0] + c % n_[0];
    ijk[1] = owned_.begin[1] + (c / n_[0]) % n_[1];
    ijk[2] = owned_.begin[2] + c / (n_[0] * n_[1]);
  }
  bool is_owned(PetscInt i, PetscInt j, PetscInt k) const {
    return i >= owned_.begin[0] && i < owned_.end[0] && j >= owned_.begin[1] && j < owned_.end[1] &&
           k >= owned_.begin[2] && k < owned_.end[2];
  }
  PetscInt owned_index(PetscInt i, PetscInt j, PetscInt k) const {
    return ((k - owned_.begin[2]) * n_[1] + (j - owned_.begin[1])) * n_[0] + (i - owned_.begin[0]);
  }
  PetscInt ghosted_index(PetscInt i, PetscInt j, PetscInt k) const {
    return ghosted_.index(i, j, k);
  }
  double global_index(PetscInt i, PetscInt j, PetscInt k) const {
    return static_cast<double>(i) +
           static_cast<double>(grid_.cells()[0]) *
               (static_cast<double>(j) + static_cast<double>(grid_.cells()[1]) * k);
  }
  // f(i, j, k) for each in-domain cell of the 3^dim neighbourhood of (i, j, k), itself excluded.
  template <typename F>
  void neighbours(const PetscInt ijk[3], F f) const {
    const int reach_z = grid_.dim() == 3 ? 1 : 0;
    for (int dk = -reach_z; dk <= reach_z; ++dk)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          if (di == 0 && dj == 0 && dk == 0) continue;
          const PetscInt a = ijk[0] + di, b = ijk[1] + dj, e = ijk[2] + dk;
          if (a < 0 || b < 0 || e < 0 || a >= grid_.cells()[0] || b >= grid_.cells()[1] ||
              (grid_.dim() == 3 && e >= grid_.cells()[2]))
            continue;
          f(a, b, e);
        }
  }
  // Whether a cell of the 3^dim neighbourhood of (i, j, k) in the ghosted `chi` holds a region
  // r with pred(r).
  template <typename Pred>
  bool any_neighbour_region(const PetscScalar* chi, const PetscInt ijk[3], Pred pred) const {
    bool found = false;
    neighbours(ijk, [&](PetscInt a, PetscInt b, PetscInt e) {
      found = found || pred(std::lround(PetscRealPart(chi[ghosted_index(a, b, e)])));
    });
    return found;
  }
  // ... a region other than `own`.
  bool touches_other_region(const PetscScalar* chi, const PetscInt ijk[3], long own) const {
    return any_neighbour_region(chi, ijk, [own](long region) { return region != own; });
  }

 private:
  const Grid& grid_;
  CellRange owned_;
  ArrayBox ghosted_;
  PetscInt n_[3];
};

long region_at(const PetscScalar* values, PetscInt index) {
  return std::lround(PetscRealPart(values[index]));
}

// The owned cell holding owned particle p (clamped: a particle on the rank's upper face).
void owned_cell_of(const Grid& grid, const Particles& particles, size_t p, PetscInt ijk[3]) {
  const CellRange& owned = grid.owned();
  ijk[0] = ijk[1] = ijk[2] = 0;
  for (int d = 0; d < grid.dim(); ++d)
    ijk[d] = std::clamp(static_cast<PetscInt>(
                            std::floor((particles.position[d][p] - grid.lower()[d]) / grid.h())),
                        owned.begin[d], owned.end[d] - 1);
}

// Union-find over the owned cells.
class DisjointSets {
 public:
  explicit DisjointSets(PetscInt n) : parent_(static_cast<size_t>(n)) {
    std::iota(parent_.begin(), parent_.end(), PetscInt{0});
  }
  PetscInt find(PetscInt a) {
    while (parent_[a] != a) a = parent_[a] = parent_[parent_[a]];
    return a;
  }
  void unite(PetscInt a, PetscInt b) {
    a = find(a), b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<PetscInt> parent_;
};

// Label of every owned cell: the smallest global index of its component. Returns a global
// vector of cell_dm (the caller restores it).
Vec label_components(const Grid& grid, const CellWalker& walk, Vec chi) {
  const DM dm = grid.cell_dm();
  const LocalCopy chi_local(dm, chi, -1.0);
  const PetscScalar* region = chi_local.values();
  const PetscInt n = walk.count();
  DisjointSets sets(n);
  std::vector<PetscInt> boundary;  // owned cells with an owned-by-others neighbour
  for (PetscInt c = 0; c < n; ++c) {
    PetscInt ijk[3];
    walk.cell_of(c, ijk);
    const long own = region_at(region, walk.ghosted_index(ijk[0], ijk[1], ijk[2]));
    bool on_boundary = false;
    walk.neighbours(ijk, [&](PetscInt a, PetscInt b, PetscInt e) {
      if (!walk.is_owned(a, b, e)) {
        on_boundary = true;
        return;
      }
      if (region_at(region, walk.ghosted_index(a, b, e)) == own)
        sets.unite(c, walk.owned_index(a, b, e));
    });
    if (on_boundary) boundary.push_back(c);
  }
  // Smallest global index per local set, then across ranks.
  std::vector<double> smallest(static_cast<size_t>(n), 0.0);
  for (PetscInt c = 0; c < n; ++c) {
    PetscInt ijk[3];
    walk.cell_of(c, ijk);
    smallest[c] = walk.global_index(ijk[0], ijk[1], ijk[2]);
  }
  for (PetscInt c = 0; c < n; ++c) {
    const PetscInt root = sets.find(c);
    smallest[root] = std::min(smallest[root], smallest[c]);
  }
  Vec labels = nullptr;
  MLSLS_CALL(DMGetGlobalVector(dm, &labels));
  for (;;) {
    PetscScalar* out = nullptr;
    MLSLS_CALL(VecGetArray(labels, &out));
    for (PetscInt c = 0; c < n; ++c) out[c] = smallest[sets.find(c)];
    MLSLS_CALL(VecRestoreArray(labels, &out));
    int changed = 0;
    {
      const LocalCopy ghosts(dm, labels, -1.0);
      const PetscScalar* label = ghosts.values();
      for (PetscInt c : boundary) {
        PetscInt ijk[3];
        walk.cell_of(c, ijk);
        const long own = region_at(region, walk.ghosted_index(ijk[0], ijk[1], ijk[2]));
        const PetscInt root = sets.find(c);
        walk.neighbours(ijk, [&](PetscInt a, PetscInt b, PetscInt e) {
          if (walk.is_owned(a, b, e)) return;
          const PetscInt g = walk.ghosted_index(a, b, e);
          const double other = PetscRealPart(label[g]);
          if (region_at(region, g) == own && other >= 0.0 && other < smallest[root]) {
            smallest[root] = other;
            changed = 1;
          }
        });
      }
    }
    MLSLS_CALL(MPI_Allreduce(MPI_IN_PLACE, &changed, 1, MPI_INT, MPI_MAX, grid.comm()));
    if (!changed) break;
  }
  return labels;
}

// Sums (key -> value) over ranks; every rank gets the same sorted map. Values travel as
// doubles: exact for counts, and summed in rank order for volumes.
template <typename Key, typename Value>
std::map<Key, Value> sum_over_ranks(MPI_Comm comm, const std::map<Key, Value>& local) {
  constexpr int kWidth = std::tuple_size<Key>::value + 1;
  std::vector<double> packed;
  for (const auto& [key, count] : local) {
    std::apply([&](auto... part) { (packed.push_back(static_cast<double>(part)), ...); }, key);
    packed.push_back(static_cast<double>(count));
  }
  int size = 1;
  MPI_Comm_size(comm, &size);
  int mine = static_cast<int>(packed.size());
  std::vector<int> counts(static_cast<size_t>(size)), offsets(static_cast<size_t>(size), 0);
  MLSLS_CALL(MPI_Allgather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, comm));
  for (int r = 1; r < size; ++r) offsets[r] = offsets[r - 1] + counts[r - 1];
  std::vector<double> all(static_cast<size_t>(offsets.back() + counts.back()));
  MLSLS_CALL(MPI_Allgatherv(packed.data(), mine, MPI_DOUBLE, all.data(), counts.data(),
                            offsets.data(), MPI_DOUBLE, comm));
  std::map<Key, Value> total;
  for (size_t at = 0; at + kWidth <= all.size(); at += kWidth) {
    Key key;
    size_t part = at;
    std::apply(
        [&](auto&... field) {
          ((field = static_cast<std::decay_t<decltype(field)>>(all[part++])), ...);
        },
        key);
    if constexpr (std::is_integral_v<Value>)
      total[key] += std::llround(all[at + kWidth - 1]);
    else
      total[key] += all[at + kWidth - 1];
  }
  return total;
}

// The old region of an absorbed cell as `moved` holds it: the region itself when the
// fragment was enclosed by the region it joined, shifted by kOpenFragment when it was not;
// -1 for cells that were not absorbed.
constexpr double kOpenFragment = 1 << 24;
double moved_value(long region, bool enclosed) {
  return static_cast<double>(region) + (enclosed ? 0.0 : kOpenFragment);
}
struct MovedCell {
  long from = -1;  // the region the cell left; -1: not absorbed
  bool enclosed = true;
};
MovedCell moved_cell(double value) {
  if (value < 0.0) return {};
  const bool enclosed = value < kOpenFragment;
  return {std::lround(enclosed ? value : value - kOpenFragment), enclosed};
}

// What becomes of a component that is not its region's largest.
struct Fate {
  int region = 0;  // its region now
  int into = 0;    // the region it joins, or the new region it becomes
  bool absorbed = false;
  bool unbound = false;  // no particles bound it
  bool enclosed = true;  // only the region it joins lies around it
  long long cells = 0;
};

// Merging (paper 4.2.4): liquid regions whose cells share kMergeContactFaces faces become the
// smallest-index region of their group. phi_ij = min(phi_i, phi_j) in the slots; the particles
// on the boundary between them (their region's outer side, 0.75 h along the normal, lies in
// the other; the paper's r_MRG = 0.75 h) go.
void merge_touching_liquids(const Grid& grid, const CellWalker& walk, RegionTable& regions, Vec chi,
                            RegionalLevelSets& level_sets, Particles& particles,
                            TopologyStats& stats) {
  const DM dm = grid.cell_dm();
  const PetscInt n = walk.count();
  auto liquid = [&](long r) { return has_phase(regions, r, Phase::liquid); };
  std::map<std::tuple<long, long>, long long> local_pairs;
  {
    const LocalCopy chi_local(dm, chi, -1.0);
    for (PetscInt c = 0; c < n; ++c) {
      PetscInt ijk[3];
      walk.cell_of(c, ijk);
      const long own = region_at(chi_local.values(), walk.ghosted_index(ijk[0], ijk[1], ijk[2]));
      if (!liquid(own)) continue;
      // Faces only, each pair once (the +x, +y, +z neighbour).
      for (int d = 0; d < grid.dim(); ++d) {
        PetscInt next[3] = {ijk[0], ijk[1], ijk[2]};
        ++next[d];
        if (next[d] >= grid.cells()[d]) continue;
        const long other =
            region_at(chi_local.values(), walk.ghosted_index(next[0], next[1], next[2]));
        if (other != own && liquid(other))
          ++local_pairs[{std::min(own, other), std::max(own, other)}];
      }
    }
  }
  const auto pairs = sum_over_ranks(grid.comm(), local_pairs);
  std::vector<long> root(regions.size());
  std::iota(root.begin(), root.end(), 0L);
  auto find = [&](long r) {
    while (root[r] != r) r = root[r] = root[root[r]];
    return r;
  };
  bool any = false;
  for (const auto& [pair, count] : pairs) {
    if (count < kMergeContactFaces) continue;
    any = true;
    const long a = find(std::get<0>(pair)), b = find(std::get<1>(pair));
    if (a != b) root[std::max(a, b)] = std::min(a, b);
  }
  if (!any) return;
  std::vector<char> merging(regions.size(), 0);
  for (size_t r = 0; r < regions.size(); ++r) {
    const long group = find(static_cast<long>(r));
    if (group != static_cast<long>(r)) merging[r] = merging[group] = 1;
  }
  // Particles on the boundary between two regions of a group, from the chi before merging.
  {
    const LocalCopy chi_local(dm, chi, -1.0);
    const ArrayBox box = ghosted_box(dm, grid.dim());
    const double h = grid.h();
    std::vector<char> keep(particles.owned, 1);
    for (size_t p = 0; p < particles.owned; ++p) {
      const long region = particles.region[p];
      if (region < 0 || !merging[region]) continue;
      PetscInt ijk[3] = {0, 0, 0};
      bool inside = true;
      for (int d = 0; d < grid.dim(); ++d) {
        const double x = particles.position[d][p] + 0.75 * h * particles.normal[d][p];
        ijk[d] = static_cast<PetscInt>(std::floor((x - grid.lower()[d]) / h));
        inside = inside && ijk[d] >= box.start[d] && ijk[d] < box.start[d] + box.size[d] &&
                 ijk[d] >= 0 && ijk[d] < grid.cells()[d];
      }
      if (!inside) continue;
      const long outer = region_at(chi_local.values(), box.index(ijk[0], ijk[1], ijk[2]));
      if (outer >= 0 && outer != region && find(outer) == find(region)) {
        keep[p] = 0;
        ++stats.particles_dropped;
      }
    }
    particles.keep_owned_where(keep);
    for (size_t p = 0; p < particles.owned; ++p)
      if (particles.region[p] >= 0)
        particles.region[p] = static_cast<int>(find(particles.region[p]));
  }
  // chi, and the slots: a region's slot takes its group's index, the smaller phi kept.
  {
    PetscScalar* chi_array = nullptr;
    PetscScalar* slots = nullptr;
    MLSLS_CALL(VecGetArray(chi, &chi_array));
    MLSLS_CALL(VecGetArray(level_sets.global(), &slots));
    for (PetscInt c = 0; c < n; ++c) {
      const long own = region_at(chi_array, c);
      if (own >= 0) chi_array[c] = static_cast<double>(find(own));
      double* cell = &slots[c * kSlotDofs];
      double kept[kSlotDofs];
      clear_slots(kept);
      for (int s = 0; s < kMaxSlots; ++s) {  // ascending phi: the first of a group is the min
        if (cell[2 * s] == kNoRegion) continue;
        const long group = find(std::lround(cell[2 * s]));
        double existing = 0.0;
        if (!find_regional_phi(kept, static_cast<int>(group), &existing))
          insert_slot(kept, kMaxSlots, static_cast<int>(group), cell[2 * s + 1]);
      }
      std::copy(kept, kept + kSlotDofs, cell);
    }
    MLSLS_CALL(VecRestoreArray(level_sets.global(), &slots));
    MLSLS_CALL(VecRestoreArray(chi, &chi_array));
  }
  level_sets.update_ghosts();
  for (size_t r = 0; r < regions.size(); ++r) {
    const long group = find(static_cast<long>(r));
    if (group == static_cast<long>(r)) continue;
    regions[group].target_volume += regions[r].target_volume;
    regions[r].target_volume = 0.0;
    TopologyEvent event;
    event.kind = TopologyEvent::Kind::merged;
    event.region = static_cast<int>(r);
    event.into = static_cast<int>(group);
    stats.events.push_back(event);
  }
}

// Per owned cell, how many particles of the cell's own region (chi) lie in the cells within
// `reach` of it (reach <= the ghost width): each rank adds its particles into its ghosted
// copy and the ghosts are summed into their owners, so the counts do not depend on the rank
// count.
void count_particles_of_own_region(const Grid& grid, Vec chi, const Particles& particles,
                                   int reach, Vec counts) {
  const DM dm = grid.cell_dm();
  const ArrayBox box = ghosted_box(dm, grid.dim());
  const LocalCopy chi_local(dm, chi, -1.0);
  Vec local = nullptr;
  MLSLS_CALL(DMGetLocalVector(dm, &local));
  MLSLS_CALL(VecSet(local, 0.0));
  PetscScalar* added = nullptr;
  MLSLS_CALL(VecGetArray(local, &added));
  const int reach_z = grid.dim() == 3 ? reach : 0;
  for (size_t p = 0; p < particles.owned; ++p) {
    PetscInt c[3];
    owned_cell_of(grid, particles, p, c);
    for (int dk = -reach_z; dk <= reach_z; ++dk)
      for (int dj = -reach; dj <= reach; ++dj)
        for (int di = -reach; di <= reach; ++di) {
          const PetscInt i = c[0] + di, j = c[1] + dj, k = c[2] + dk;
          if (i < box.start[0] || j < box.start[1] || k < box.start[2] ||
              i >= box.start[0] + box.size[0] || j >= box.start[1] + box.size[1] ||
              k >= box.start[2] + box.size[2])
            continue;
          const PetscInt at = box.index(i, j, k);
          if (region_at(chi_local.values(), at) == particles.region[p]) added[at] += 1.0;
        }
  }
  MLSLS_CALL(VecRestoreArray(local, &added));
  MLSLS_CALL(VecSet(counts, 0.0));
  MLSLS_CALL(DMLocalToGlobalBegin(dm, local, ADD_VALUES, counts));
  MLSLS_CALL(DMLocalToGlobalEnd(dm, local, ADD_VALUES, counts));
  MLSLS_CALL(DMRestoreLocalVector(dm, &local));
}

// Cells of a region that its particles no longer bound (grid_to_particles drops the particles
// of a filament thinner than a cell, while cells beyond every band keep their region): a cell
// of region r touching another region holds a slot of r wherever r's particles are near, so
// one without is stale, and so are the cells of r without a slot of r within r_N + 1 steps of
// it through such cells (a dropped band is at most that deep). Stale cells then take, from
// the outside in, the other region most of their settled neighbours hold (ties to the
// smaller) unless that region's own phi puts the cell outside it, else they stay: a gap in
// a live band stays as it is, a dead filament's cells go to the region around them. Across
// phases only neighbours holding a slot of their own region vote, and within two cells of r's
// particles (where a cell lacks r's slot because the fits skip the cells beyond the open end
// of a particle curve, not because r is gone) the other region needs its own phi to put the
// cell inside it: ahead of the single vortex's tail the ambient's cells went to the slotless
// liquid, a blob of 100 cells in 5 steps. Between gas regions (films) the rule stays as it
// was: with it, the four bubbles' energy doubled by t = 1.5 s. But a gas region takes a stale
// cell of another gas region only where its own level set reaches the cell: the ambient's
// cells over r_N from its particles hold no slot of it and are all unbound, and where a film
// had lost the ambient's particles a bubble took 400-600 of them a step (3D four bubbles at
// 32^3 from t = 1.25 s, 1.8 times its volume by t = 1.3 s). No particle is touched.
long long dissolve_unbound_cells(const Grid& grid, const CellWalker& walk,
                                 const TrackingParameters& tracking, Vec chi,
                                 RegionalLevelSets& level_sets, const Particles& particles,
                                 const RegionTable& regions) {
  auto same_phase = [&](long a, long b) {
    return has_phase(regions, b, regions[static_cast<size_t>(a)].phase);
  };
  auto gas_between = [&](long a, long b) {
    return has_phase(regions, a, Phase::gas) && has_phase(regions, b, Phase::gas);
  };
  const DM dm = grid.cell_dm();
  const PetscInt n = walk.count();
  std::vector<char> unbound(static_cast<size_t>(n), 0);
  int seeds = 0;  // stale cells next to another region: without any, nothing changes
  Vec stale = nullptr;  // the cell's region while stale, -1 otherwise
  MLSLS_CALL(DMGetGlobalVector(dm, &stale));
  {
    const LocalCopy chi_local(dm, chi, -1.0);
    const PetscScalar* slots = nullptr;
    PetscScalar* out = nullptr;
    MLSLS_CALL(VecGetArrayRead(level_sets.global(), &slots));
    MLSLS_CALL(VecGetArray(stale, &out));
    for (PetscInt c = 0; c < n; ++c) {
      PetscInt ijk[3];
      walk.cell_of(c, ijk);
      const long own = region_at(chi_local.values(), walk.ghosted_index(ijk[0], ijk[1], ijk[2]));
      double phi = 0.0;
      unbound[c] =
          own >= 0 && !find_regional_phi(&slots[c * kSlotDofs], static_cast<int>(own), &phi);
      out[c] = unbound[c] && walk.touches_other_region(chi_local.values(), ijk, own)
                   ? static_cast<double>(own)
                   : -1.0;
      seeds = seeds || out[c] >= 0.0;
    }
    MLSLS_CALL(VecRestoreArray(stale, &out));
    MLSLS_CALL(VecRestoreArrayRead(level_sets.global(), &slots));
  }
  MLSLS_CALL(MPI_Allreduce(MPI_IN_PLACE, &seeds, 1, MPI_INT, MPI_MAX, grid.comm()));
  if (!seeds) {
    MLSLS_CALL(DMRestoreGlobalVector(dm, &stale));
    return 0;
  }
  // Spread through the unbound cells of the same region, r_N + 1 steps at most.
  const int depth = static_cast<int>(std::ceil(tracking.band)) + 1;
  for (int step = 0; step < depth; ++step) {
    std::vector<std::pair<PetscInt, double>> grown;
    {
      const LocalCopy ghosts(dm, stale, -1.0);
      const LocalCopy chi_local(dm, chi, -1.0);
      for (PetscInt c = 0; c < n; ++c) {
        if (!unbound[c]) continue;
        PetscInt ijk[3];
        walk.cell_of(c, ijk);
        const PetscInt at = walk.ghosted_index(ijk[0], ijk[1], ijk[2]);
        if (region_at(ghosts.values(), at) >= 0) continue;
        const long own = region_at(chi_local.values(), at);
        bool reached = false;
        walk.neighbours(ijk, [&](PetscInt a, PetscInt b, PetscInt e) {
          reached = reached || region_at(ghosts.values(), walk.ghosted_index(a, b, e)) == own;
        });
        if (reached) grown.emplace_back(c, static_cast<double>(own));
      }
    }
    int changed = grown.empty() ? 0 : 1;
    MLSLS_CALL(MPI_Allreduce(MPI_IN_PLACE, &changed, 1, MPI_INT, MPI_MAX, grid.comm()));
    if (!changed) break;
    PetscScalar* out = nullptr;
    MLSLS_CALL(VecGetArray(stale, &out));
    for (const auto& [c, region] : grown) out[c] = region;
    MLSLS_CALL(VecRestoreArray(stale, &out));
  }
  Vec near_own = nullptr;  // particles of the cell's own region within two cells
  MLSLS_CALL(DMGetGlobalVector(dm, &near_own));
  count_particles_of_own_region(grid, chi, particles, 2, near_own);
  // Peel: each round, stale cells next to settled ones take their majority.
  long long changed_cells = 0;
  const PetscScalar* slots = nullptr;
  const PetscScalar* near = nullptr;
  MLSLS_CALL(VecGetArrayRead(level_sets.global(), &slots));
  MLSLS_CALL(VecGetArrayRead(near_own, &near));
  const SlotView slot_view = level_sets.view();  // ghosted, as of the last update
  for (;;) {
    std::vector<std::pair<PetscInt, double>> settled;
    {
      const LocalCopy ghosts(dm, stale, -1.0);
      const LocalCopy chi_local(dm, chi, -1.0);
      for (PetscInt c = 0; c < n; ++c) {
        PetscInt ijk[3];
        walk.cell_of(c, ijk);
        const PetscInt at = walk.ghosted_index(ijk[0], ijk[1], ijk[2]);
        const long own = region_at(ghosts.values(), at);
        if (own < 0) continue;
        std::map<long, int> votes;
        walk.neighbours(ijk, [&](PetscInt a, PetscInt b, PetscInt e) {
          const PetscInt g = walk.ghosted_index(a, b, e);
          const long other = region_at(chi_local.values(), g);
          const int ia = static_cast<int>(a), ib = static_cast<int>(b), ie = static_cast<int>(e);
          double other_phi = 0.0;
          if (other >= 0 && region_at(ghosts.values(), g) < 0 &&
              (same_phase(own, other) ||
               (slot_view.contains(ia, ib, ie) &&
                find_regional_phi(slot_view.cell(ia, ib, ie), static_cast<int>(other),
                                  &other_phi))))
            ++votes[other];
        });
        // Another region only where its own level set does not put the cell outside it.
        long best = -1;
        int most = 0;
        for (const auto& [region, count] : votes) {
          double phi = 0.0;
          const bool has_phi =
              find_regional_phi(&slots[c * kSlotDofs], static_cast<int>(region), &phi);
          if (region == own || (has_phi && phi > 0.0) ||
              (!has_phi && PetscRealPart(near[c]) > 0.0 && !same_phase(own, region)) ||
              (!has_phi && gas_between(own, region)))
            continue;
          if (count > most) best = region, most = count;
        }
        if (best < 0 && votes.count(own)) best = own;
        if (best >= 0) settled.emplace_back(c, static_cast<double>(best));
      }
    }
    long long count = static_cast<long long>(settled.size());
    MLSLS_CALL(MPI_Allreduce(MPI_IN_PLACE, &count, 1, MPI_LONG_LONG, MPI_SUM, grid.comm()));
    if (count == 0) break;
    PetscScalar* chi_array = nullptr;
    PetscScalar* out = nullptr;
    MLSLS_CALL(VecGetArray(chi, &chi_array));
    MLSLS_CALL(VecGetArray(stale, &out));
    for (const auto& [c, region] : settled) {
      if (PetscRealPart(chi_array[c]) != region) ++changed_cells;
      chi_array[c] = region;
      out[c] = -1.0;
    }
    MLSLS_CALL(VecRestoreArray(stale, &out));
    MLSLS_CALL(VecRestoreArray(chi, &chi_array));
  }
  MLSLS_CALL(VecRestoreArrayRead(near_own, &near));
  MLSLS_CALL(VecRestoreArrayRead(level_sets.global(), &slots));
  MLSLS_CALL(DMRestoreGlobalVector(dm, &near_own));
  MLSLS_CALL(DMRestoreGlobalVector(dm, &stale));
  MLSLS_CALL(MPI_Allreduce(MPI_IN_PLACE, &changed_cells, 1, MPI_LONG_LONG, MPI_SUM, grid.comm()));
  return changed_cells;
}

}  // namespace

void return_vanished_targets(RegionTable& regions, const std::vector<long long>& cells,
                             std::vector<TopologyEvent>& events) {
  for (size_t r = 0; r < regions.size(); ++r) {
    if (cells[r] > 0 || !(regions[r].target_volume > 0.0)) continue;
    long heir = regions[r].parent;
    // Parents precede their pieces in the table, so the walk ends.
    while (heir >= 0 && (cells[heir] == 0 || regions[heir].phase != regions[r].phase))
      heir = regions[heir].parent;
    TopologyEvent event;
    event.kind = TopologyEvent::Kind::vanished;
    event.region = static_cast<int>(r);
    event.into = static_cast<int>(heir);
    if (heir >= 0) regions[heir].target_volume += regions[r].target_volume;
    regions[r].target_volume = 0.0;
    events.push_back(event);
  }
}

std::string describe(const TopologyEvent& event, const RegionTable& regions) {
  auto name = [&](int r) {
    return "region " + std::to_string(r) +
           (r >= 0 && r < static_cast<int>(regions.size()) ? " (" + regions[r].origin + ")"
                                                           : std::string());
  };
  if (event.kind == TopologyEvent::Kind::absorbed)
    return name(event.region) + ": " +
           (event.unbound ? "a piece no particles bound, " : "a fragment of ") +
           std::to_string(event.cells) + " cells, joined " + name(event.into);
  if (event.kind == TopologyEvent::Kind::vanished)
    return name(event.region) + ": no cell left; its target volume " +
           (event.into >= 0 ? "returned to " + name(event.into) : std::string("was dropped"));
  if (event.kind == TopologyEvent::Kind::merged)
    return name(event.region) + ": touched " + name(event.into) +
           " of the same liquid and merged into it";
  return name(event.region) + ": split, a piece of " + std::to_string(event.cells) +
         " cells became " + name(event.into);
}

TopologyStats evolve_topology(const Grid& grid, const TrackingParameters& tracking,
                              RegionTable& regions, Vec chi, RegionalLevelSets& level_sets,
                              Particles& particles) {
  TopologyStats stats;
  const DM dm = grid.cell_dm();
  const CellWalker walk(grid);
  const PetscInt n = walk.count();
  merge_touching_liquids(grid, walk, regions, chi, level_sets, particles, stats);
  stats.unbound_cells = dissolve_unbound_cells(grid, walk, tracking, chi, level_sets, particles, regions);
  Vec labels = label_components(grid, walk, chi);

  // Size of every component, then the pieces that are not their region's largest.
  const PetscScalar* label = nullptr;
  const PetscScalar* chi_read = nullptr;
  std::map<std::tuple<double, long>, long long> local_sizes;
  MLSLS_CALL(VecGetArrayRead(labels, &label));
  MLSLS_CALL(VecGetArrayRead(chi, &chi_read));
  for (PetscInt c = 0; c < n; ++c) ++local_sizes[{PetscRealPart(label[c]), region_at(chi_read, c)}];
  MLSLS_CALL(VecRestoreArrayRead(chi, &chi_read));
  MLSLS_CALL(VecRestoreArrayRead(labels, &label));
  const auto sizes = sum_over_ranks(grid.comm(), local_sizes);
  {
    std::vector<long long> cells_of_region(regions.size(), 0);
    for (const auto& [key, cells] : sizes)
      if (std::get<1>(key) >= 0) cells_of_region[std::get<1>(key)] += cells;
    return_vanished_targets(regions, cells_of_region, stats.events);
  }
  // A piece whose boundary its own particles do not bound (fewer than half of its cells next
  // to another region hold a slot of its region) is stale: cells outside every band keep
  // their region, so a patch whose particles were all dropped (a filament thinner than a
  // cell) would stay forever. Unless it is its region's largest, it joins the region around it.
  // (label, 0: boundary, 1: bound, 2: next to another gas region)
  std::map<std::tuple<double, int>, long long> local_bounds;
  auto is_gas = [&](long region) { return has_phase(regions, region, Phase::gas); };
  {
    const LocalCopy chi_local(dm, chi, -1.0);
    const PetscScalar* slots = nullptr;
    MLSLS_CALL(VecGetArrayRead(labels, &label));
    MLSLS_CALL(VecGetArrayRead(level_sets.global(), &slots));
    for (PetscInt c = 0; c < n; ++c) {
      PetscInt ijk[3];
      walk.cell_of(c, ijk);
      const long own = region_at(chi_local.values(), walk.ghosted_index(ijk[0], ijk[1], ijk[2]));
      if (own < 0 || !walk.touches_other_region(chi_local.values(), ijk, own)) continue;
      const double id = PetscRealPart(label[c]);
      ++local_bounds[{id, 0}];
      double phi = 0.0;
      if (find_regional_phi(&slots[c * kSlotDofs], static_cast<int>(own), &phi))
        ++local_bounds[{id, 1}];
      // Next to another gas region: a film separates them.
      if (is_gas(own) && walk.any_neighbour_region(chi_local.values(), ijk, [&](long other) {
            return other != own && is_gas(other);
          }))
        ++local_bounds[{id, 2}];
    }
    MLSLS_CALL(VecRestoreArrayRead(level_sets.global(), &slots));
    MLSLS_CALL(VecRestoreArrayRead(labels, &label));
  }
  const auto bounds = sum_over_ranks(grid.comm(), local_bounds);
  auto unbound = [&](double id) {
    const auto boundary = bounds.find({id, 0});
    if (boundary == bounds.end()) return false;
    const auto bound = bounds.find({id, 1});
    return 2 * (bound == bounds.end() ? 0 : bound->second) < boundary->second;
  };
  // Each region keeps its largest piece, bound or not: where a sheet thinner than a cell lost
  // the particles on both sides, the region around it (the ambient, in the Enright test) is
  // unbound along much of its boundary, and absorbing it would hand the domain to the sheet.
  std::map<long, std::pair<double, long long>> largest;  // region -> (label, cells)
  for (const auto& [key, cells] : sizes) {
    const auto [id, region] = key;
    auto it = largest.find(region);
    if (it == largest.end() || cells > it->second.second) largest[region] = {id, cells};
  }
  auto cells_of_ball = [&](double radius) {
    return grid.dim() == 2 ? kPi * radius * radius : 4.0 / 3.0 * kPi * radius * radius * radius;
  };
  const double ball = cells_of_ball(tracking.min_fragment_radius);
  const double pocket = cells_of_ball(tracking.min_pocket_radius);
  std::map<double, Fate> fates;  // label -> fate, pieces only
  for (const auto& [key, cells] : sizes) {
    const auto [id, region] = key;
    if (region < 0) continue;
    const auto kept = largest.find(region);
    if (kept != largest.end() && kept->second.first == id) continue;
    Fate fate;
    fate.region = static_cast<int>(region);
    fate.cells = cells;
    fate.unbound = unbound(id);
    fate.absorbed = fate.unbound || static_cast<double>(cells) < ball;
    // A piece of a gas region that films bound (other gas regions around it, like the
    // ambient pocket that four bubbles enclose) does not split: split off while the pinch
    // was under way, the pocket and the ambient both claimed the sheet between them, the
    // bubbles' particles there lost their stencils, and the four bubbles' energy rose 80% in
    // 0.4 s (it decays 3% without the split). A gas piece in liquid still splits.
    // Below -tracking_min_pocket_radius (an input's choice: the ambient between four disks
    // touching from the start is no pocket to drain) it drains into the region around it;
    // above, it stays in its region. The films here are a cell thick, so colliding bubbles
    // close them around the ambient between them sooner than soap films would, and trap a
    // pocket that a real cluster drains through the gaps: the 3D four bubbles' centre, 75
    // cells (2.6 in radius) at 40^3 and 177 (3.5) at 48^3 when cut off. Kept, it sat in the
    // cluster's centre with cusped edges, and the borders around it read 20-48 degrees at
    // 40^3; drained into a bubble beside it, whose divergence control sheds the volume gained,
    // the cluster settles to within 2.10% and 1.49% of 120 degrees at 40^3 and 48^3.
    const bool film_bound = bounds.count({id, 2}) > 0;
    if (film_bound && static_cast<double>(cells) < pocket) fate.absorbed = true;
    if (!fate.absorbed && film_bound) continue;
    fates[id] = fate;
  }
  if (fates.empty()) {
    MLSLS_CALL(DMRestoreGlobalVector(dm, &labels));
    return stats;
  }

  // Absorbed fragments join the region holding most of the cells around them (ties to the
  // smaller region).
  {
    const LocalCopy chi_local(dm, chi, -1.0);
    MLSLS_CALL(VecGetArrayRead(labels, &label));
    std::map<std::tuple<double, long>, long long> local_votes;
    for (PetscInt c = 0; c < n; ++c) {
      const auto it = fates.find(PetscRealPart(label[c]));
      if (it == fates.end() || !it->second.absorbed) continue;
      PetscInt ijk[3];
      walk.cell_of(c, ijk);
      walk.neighbours(ijk, [&](PetscInt a, PetscInt b, PetscInt e) {
        const long other = region_at(chi_local.values(), walk.ghosted_index(a, b, e));
        if (other >= 0 && other != it->second.region) ++local_votes[{it->first, other}];
      });
    }
    MLSLS_CALL(VecRestoreArrayRead(labels, &label));
    const auto votes = sum_over_ranks(grid.comm(), local_votes);
    std::map<double, long long> best;
    std::map<double, int> neighbour_regions;
    for (const auto& [key, count] : votes) {
      const auto [id, other] = key;
      if (++neighbour_regions[id] > 1) fates[id].enclosed = false;
      if (count > best[id]) {  // visited in increasing region order: ties keep the smaller
        best[id] = count;
        fates[id].into = static_cast<int>(other);
      }
    }
    for (auto& [id, fate] : fates)
      if (fate.absorbed && best[id] == 0) fate.absorbed = false;  // nothing around: a piece
  }
  // The piece each cell lies nearest to, for the slots and particles of split regions: the
  // labels of a split region's cells, spread to the cells around them, one cell a pass, as
  // far as the band reaches (r_N + 1 passes). -1 where no split region is near.
  Vec nearest = nullptr;
  MLSLS_CALL(DMGetGlobalVector(dm, &nearest));
  {
    PetscScalar* out = nullptr;
    MLSLS_CALL(VecGetArrayRead(labels, &label));
    MLSLS_CALL(VecGetArrayRead(chi, &chi_read));
    MLSLS_CALL(VecGetArray(nearest, &out));
    for (PetscInt c = 0; c < n; ++c) {
      const long region = region_at(chi_read, c);
      const bool split = std::any_of(fates.begin(), fates.end(), [&](const auto& f) {
        return !f.second.absorbed && f.second.region == region;
      });
      out[c] = split ? label[c] : -1.0;
    }
    MLSLS_CALL(VecRestoreArray(nearest, &out));
    MLSLS_CALL(VecRestoreArrayRead(chi, &chi_read));
    MLSLS_CALL(VecRestoreArrayRead(labels, &label));
  }
  const bool any_split =
      std::any_of(fates.begin(), fates.end(), [](const auto& f) { return !f.second.absorbed; });
  const int passes = any_split ? static_cast<int>(std::ceil(tracking.band)) + 1 : 0;
  for (int pass = 0; pass < passes; ++pass) {
    std::vector<std::pair<PetscInt, double>> grown;
    {
      const LocalCopy ghosts(dm, nearest, -1.0);
      for (PetscInt c = 0; c < n; ++c) {
        PetscInt ijk[3];
        walk.cell_of(c, ijk);
        if (PetscRealPart(ghosts.values()[walk.ghosted_index(ijk[0], ijk[1], ijk[2])]) >= 0.0)
          continue;
        double best = -1.0;
        walk.neighbours(ijk, [&](PetscInt a, PetscInt b, PetscInt e) {
          const double other = PetscRealPart(ghosts.values()[walk.ghosted_index(a, b, e)]);
          if (other >= 0.0 && (best < 0.0 || other < best)) best = other;
        });
        if (best >= 0.0) grown.emplace_back(c, best);
      }
    }
    PetscScalar* out = nullptr;
    MLSLS_CALL(VecGetArray(nearest, &out));
    for (const auto& [c, value] : grown) out[c] = value;
    MLSLS_CALL(VecRestoreArray(nearest, &out));
  }
  // Pieces large enough become new regions, in label order.
  // Volume of every piece of a split region, as the region table measures volumes
  // (update_statistics): H(-phi_i) in the cells holding a slot of the region, 1 in its other
  // cells, each cell counted to the piece nearest to it.
  std::map<double, long> region_of_label;
  for (const auto& [key, cells] : sizes) region_of_label[std::get<0>(key)] = std::get<1>(key);
  std::map<std::tuple<double>, double> local_volumes;
  if (any_split) {
    const PetscScalar* near = nullptr;
    const PetscScalar* slots = nullptr;
    MLSLS_CALL(VecGetArrayRead(nearest, &near));
    MLSLS_CALL(VecGetArrayRead(chi, &chi_read));
    MLSLS_CALL(VecGetArrayRead(level_sets.global(), &slots));
    for (PetscInt c = 0; c < n; ++c) {
      const double piece = PetscRealPart(near[c]);
      if (piece < 0.0) continue;
      const long region = region_of_label[piece];
      double phi = 0.0;
      if (find_regional_phi(&slots[c * kSlotDofs], static_cast<int>(region), &phi))
        local_volumes[{piece}] += smoothed_heaviside(-phi, 1.5 * grid.h());
      else if (region_at(chi_read, c) == region)
        local_volumes[{piece}] += 1.0;
    }
    MLSLS_CALL(VecRestoreArrayRead(level_sets.global(), &slots));
    MLSLS_CALL(VecRestoreArrayRead(chi, &chi_read));
    MLSLS_CALL(VecRestoreArrayRead(nearest, &near));
  }
  const auto piece_volumes = sum_over_ranks(grid.comm(), local_volumes);
  std::map<long, double> region_volume;
  for (const auto& [key, volume] : piece_volumes)
    region_volume[region_of_label[std::get<0>(key)]] += volume;
  for (auto& [id, fate] : fates) {
    Region& parent = regions[fate.region];
    TopologyEvent event;
    event.region = fate.region;
    event.cells = fate.cells;
    if (fate.absorbed) {
      // The targets stay: a region's volume is conserved through a numerical loss of a
      // fragment (divergence control restores it).
      event.kind = TopologyEvent::Kind::absorbed;
      event.unbound = fate.unbound;
    } else {
      Region piece = parent;
      piece.id = static_cast<PetscInt>(regions.size());
      const auto volume = piece_volumes.find({id});
      const double share = volume == piece_volumes.end() || !(region_volume[fate.region] > 0.0)
                               ? 0.0
                               : volume->second / region_volume[fate.region];
      piece.target_volume = parent.target_volume * share;
      parent.target_volume -= piece.target_volume;
      piece.origin = "split from region " + std::to_string(fate.region);
      piece.parent = fate.region;
      fate.into = static_cast<int>(piece.id);
      regions.rows().push_back(piece);
      event.kind = TopologyEvent::Kind::split;
    }
    event.into = fate.into;
    stats.events.push_back(event);
  }

  // The region a label's cells carry from now on.
  auto new_region = [&](double id, long region) -> long {
    const auto it = fates.find(id);
    if (it == fates.end() || it->second.region != region) return region;
    return it->second.into;
  };

  // chi and the slots: absorbed cells take their new region; the slots of a split region
  // follow the piece nearest to their cell. `moved` keeps the old region of absorbed cells
  // (encoded by moved_value, below).
  Vec moved = nullptr;
  MLSLS_CALL(DMGetGlobalVector(dm, &moved));
  {
    PetscScalar* chi_array = nullptr;
    PetscScalar* moved_array = nullptr;
    PetscScalar* slots = nullptr;
    const PetscScalar* near = nullptr;
    MLSLS_CALL(VecGetArrayRead(labels, &label));
    MLSLS_CALL(VecGetArrayRead(nearest, &near));
    MLSLS_CALL(VecGetArray(chi, &chi_array));
    MLSLS_CALL(VecGetArray(moved, &moved_array));
    MLSLS_CALL(VecGetArray(level_sets.global(), &slots));
    for (PetscInt c = 0; c < n; ++c) {
      const long region = region_at(chi_array, c);
      const double id = PetscRealPart(label[c]);
      const auto it = fates.find(id);
      moved_array[c] = it != fates.end() && it->second.absorbed
                           ? moved_value(region, it->second.enclosed)
                           : -1.0;
      chi_array[c] = static_cast<double>(new_region(id, region));
      const double piece = PetscRealPart(near[c]);
      if (piece < 0.0) continue;
      double* cell = &slots[c * kSlotDofs];
      for (int s = 0; s < kMaxSlots; ++s)
        if (cell[2 * s] != kNoRegion)
          cell[2 * s] = static_cast<double>(new_region(piece, std::lround(cell[2 * s])));
    }
    MLSLS_CALL(VecRestoreArray(level_sets.global(), &slots));
    MLSLS_CALL(VecRestoreArray(moved, &moved_array));
    MLSLS_CALL(VecRestoreArray(chi, &chi_array));
    MLSLS_CALL(VecRestoreArrayRead(nearest, &near));
    MLSLS_CALL(VecRestoreArrayRead(labels, &label));
  }
  level_sets.update_ghosts();

  // Particles: those of a split region follow the piece nearest to their cell; those that
  // bounded an absorbed fragment go.
  {
    const LocalCopy near(dm, nearest, -1.0);
    const LocalCopy old_region(dm, moved, -1.0);
    const LocalCopy chi_local(dm, chi, -1.0);
    std::vector<char> keep(particles.owned, 1);
    for (size_t p = 0; p < particles.owned; ++p) {
      PetscInt ijk[3];
      owned_cell_of(grid, particles, p, ijk);
      const PetscInt g = walk.ghosted_index(ijk[0], ijk[1], ijk[2]);
      const long region = particles.region[p];
      const double piece = PetscRealPart(near.values()[g]);
      if (piece >= 0.0) particles.region[p] = static_cast<int>(new_region(piece, region));
      // Around an absorbed fragment (its cells and those next to them): the particles of its
      // old region, and those of the region that took it which face one of its cells (the
      // boundary of the hole it left).
      bool drop = false;
      auto check = [&](PetscInt a, PetscInt b, PetscInt e) {
        const PetscInt index = walk.ghosted_index(a, b, e);
        const MovedCell moved_here = moved_cell(PetscRealPart(old_region.values()[index]));
        if (drop || moved_here.from < 0) return;
        if (region == moved_here.from) {
          drop = true;
          return;
        }
        // A fragment on the region's boundary (other regions beside it: a pocket of the
        // ambient in the unresolved film between two touching drops) leaves no hole; the
        // particles facing it still bound the region against its other neighbours, and
        // dropping them opened the film a cell wide, which then unravelled (four regions
        // at 128^2: -26% area).
        if (!moved_here.enclosed || region != region_at(chi_local.values(), index)) return;
        const std::array<double, 3> centre = grid.cell_centre(a, b, e);
        double facing = 0.0;
        for (int d = 0; d < grid.dim(); ++d)
          facing += (centre[d] - particles.position[d][p]) * particles.normal[d][p];
        drop = facing > 0.0;
      };
      check(ijk[0], ijk[1], ijk[2]);
      walk.neighbours(ijk, check);
      if (drop) {
        keep[p] = 0;
        ++stats.particles_dropped;
      }
    }
    particles.keep_owned_where(keep);
  }
  MLSLS_CALL(MPI_Allreduce(MPI_IN_PLACE, &stats.particles_dropped, 1, MPI_LONG_LONG, MPI_SUM,
                           grid.comm()));
  MLSLS_CALL(DMRestoreGlobalVector(dm, &moved));
  MLSLS_CALL(DMRestoreGlobalVector(dm, &nearest));
  MLSLS_CALL(DMRestoreGlobalVector(dm, &labels));
  return stats;
}

}  // namespace mlsls

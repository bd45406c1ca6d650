// particles_to_grid (paper 4.2.2): regional level sets phi_i in the band from MLS fits on each
// region's particles (Algorithm 1), the overlap/vacuum correction of Losasso et al. (subtract
// the mean of the two smallest phi_i), phi_G = min_i phi_i and chi_G = argmin_i phi_i.
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "mlsls/core/error.hpp"
#include "mlsls/grid/dmda_arrays.hpp"
#include "mlsls/levelset/redistance.hpp"
#include "mlsls/levelset/region_surfaces.hpp"
#include "mlsls/levelset/tracking.hpp"

namespace mlsls {

double tracking_halo_width(const Grid& grid, const TrackingParameters& t) {
  return (t.band + mls::kSearchRadiusFactor * t.mls_radius + 1.0) * grid.h();
}

namespace {

// Smallest |cos| between x_c - x_proj and the surface normal at x_proj for which phi_i's sign
// is taken (60 degrees; convex corners give at most 45).
constexpr double kSideCosine = 0.5;

// A cell joins a region new to it only with one of that region's particles within this many
// cells of its centre (see particles_to_grid).
constexpr double kJoinReach = 1.5;

// Indicator values (region indices; -1 for none) of the 3^dim neighbourhood of owned cells,
// from a ghosted copy: cells beyond a wall read -1.
class Neighbourhood {
 public:
  Neighbourhood(const Grid& grid, Vec values)
      : grid_(grid),
        copy_(grid.cell_dm(), values, -1.0),
        box_(ghosted_box(grid.cell_dm(), grid.dim())) {}

  // f(value) for every cell of the neighbourhood of owned cell c (c itself too with
  // include_self) that holds a region.
  template <typename F>
  void visit(size_t c, bool include_self, F f) const {
    const auto [i, j, k] = cell_of(c);
    const int reach_z = grid_.dim() == 3 ? 1 : 0;
    for (int dk = -reach_z; dk <= reach_z; ++dk)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          if (!include_self && di == 0 && dj == 0 && dk == 0) continue;
          const PetscInt a = i + di, b = j + dj, e = k + dk;
          if (a < box_.start[0] || b < box_.start[1] || e < box_.start[2] ||
              a >= box_.start[0] + box_.size[0] || b >= box_.start[1] + box_.size[1] ||
              e >= box_.start[2] + box_.size[2])
            continue;
          const double region = PetscRealPart(copy_.values()[box_.index(a, b, e)]);
          if (region >= 0) f(region);
        }
  }

  // The region of owned cell c itself (-1 for none).
  double at(size_t c) const {
    const auto [i, j, k] = cell_of(c);
    return PetscRealPart(copy_.values()[box_.index(i, j, k)]);
  }

  // Whether `region` holds a cell of c's neighbourhood, c included.
  bool contains(size_t c, double region) const {
    bool found = false;
    visit(c, true, [&](double value) { found = found || value == region; });
    return found;
  }

 private:
  // Global (i, j, k) of owned cell c.
  std::array<PetscInt, 3> cell_of(size_t c) const {
    const CellRange& owned = grid_.owned();
    const PetscInt nx = owned.end[0] - owned.begin[0], ny = owned.end[1] - owned.begin[1];
    const PetscInt n = static_cast<PetscInt>(c);
    return {owned.begin[0] + n % nx, owned.begin[1] + (n / nx) % ny,
            owned.begin[2] + n / (nx * ny)};
  }

  const Grid& grid_;
  LocalCopy copy_;
  ArrayBox box_;
};

// The fields of a batch result (RegionSurfaces::query_batch) that the loops below read, as
// vectors.
template <int Dim>
struct SurfaceFit {
  explicit SurfaceFit(const mls::SurfaceResult& r)
      : status(static_cast<mls::SurfaceStatus>(r.status)),
        signed_distance(r.signed_distance),
        closest_particle(r.closest_particle) {
    for (int d = 0; d < Dim; ++d) foot[d] = r.foot[d], normal[d] = r.normal[d];
  }
  mls::SurfaceStatus status;
  double signed_distance;
  int closest_particle;
  mls::Vec<Dim> foot, normal;
};

// Algorithm 1 for every owned band cell of one region; slots updated in place.
template <int Dim>
void region_to_grid(const Grid& grid, const TrackingParameters& t, const RegionSurfaces& surfaces,
                    const RegionTable& regions, int region, const Neighbourhood& previous,
                    double step_travel, PetscScalar* slots, std::vector<int>& near_regions,
                    std::vector<char>& in_band, Particles& particles, TrackingStats& stats) {
  const Particles& sorted = surfaces.sorted();
  const size_t begin = surfaces.begin(region), end = surfaces.end(region);
  const double h = grid.h();
  // Particle normals from their own region's MLS surface: the normal at the foot of each
  // owned particle. The grid's grad phi_i (paper 4.2.3) is only first-order accurate and
  // breaks down where a filament is a few cells thin; the MLS normal stays accurate there,
  // and the neighbour selection n_p . n_q > 0 of the next fits depends on it.
  std::vector<size_t> fitted;  // sorted indices of the owned particles, in order
  std::vector<double> points;
  for (size_t p = begin; p < end; ++p) {
    if (surfaces.origin(p) >= particles.owned) continue;
    fitted.push_back(p);
    for (int d = 0; d < Dim; ++d) points.push_back(sorted.position[d][p]);
  }
  const std::vector<mls::SurfaceResult> particle_fits = surfaces.query_batch(region, points);
  for (size_t f = 0; f < fitted.size(); ++f) {
    const size_t p = fitted[f];
    const SurfaceFit<Dim> sample(particle_fits[f]);
    mls::Vec<Dim> x;
    for (int d = 0; d < Dim; ++d) x[d] = sorted.position[d][p];
    // A stray particle (no fit through it, or one passing more than h/2 away) would keep a
    // band of its own alive; it is marked and dropped by grid_to_particles.
    // So would a fit that turns the particle's advected normal by more than 60 degrees:
    // at a tip thinner than the fit radius the quadratic is not a graph over the tangent
    // line, and the flipped normal it gives would flip the sign of phi_i cells away.
    const size_t original = surfaces.origin(p);
    double agreement = 0.0;
    for (int d = 0; d < Dim; ++d) agreement += sample.normal[d] * particles.normal[d][original];
    if (!mls::has_surface_geometry(sample.status) || norm(sample.foot - x) > 0.5 * h ||
        agreement < kNormalAgreement) {
      particles.region[original] = -1;
      continue;
    }
    for (int d = 0; d < Dim; ++d) particles.normal[d][original] = sample.normal[d];
  }
  // Band cells: those within r_N of a cell holding one of the region's particles.
  const CellRange& owned = grid.owned();
  const PetscInt nx = owned.end[0] - owned.begin[0], ny = owned.end[1] - owned.begin[1];
  const int reach = static_cast<int>(std::ceil(t.band));
  std::vector<std::int64_t> band;
  auto key = [&](PetscInt i, PetscInt j, PetscInt k) {
    return (static_cast<std::int64_t>(k) * grid.cells()[1] + j) * grid.cells()[0] + i;
  };
  // Cells holding particles first (many particles share a cell), then their neighbourhoods.
  std::vector<std::int64_t> occupied;
  occupied.reserve(end - begin);
  for (size_t p = begin; p < end; ++p) {
    PetscInt c[3] = {0, 0, 0};
    for (int d = 0; d < Dim; ++d)
      c[d] = static_cast<PetscInt>(std::floor((sorted.position[d][p] - grid.lower()[d]) / h));
    occupied.push_back(key(c[0], c[1], c[2]));
  }
  std::sort(occupied.begin(), occupied.end());
  occupied.erase(std::unique(occupied.begin(), occupied.end()), occupied.end());
  for (std::int64_t cell_key : occupied) {
    const PetscInt c[3] = {
        static_cast<PetscInt>(cell_key % grid.cells()[0]),
        static_cast<PetscInt>((cell_key / grid.cells()[0]) % grid.cells()[1]),
        static_cast<PetscInt>(cell_key /
                              (static_cast<std::int64_t>(grid.cells()[0]) * grid.cells()[1]))};
    for (int dk = (Dim == 3 ? -reach : 0); dk <= (Dim == 3 ? reach : 0); ++dk)
      for (int dj = -reach; dj <= reach; ++dj)
        for (int di = -reach; di <= reach; ++di) {
          const PetscInt i = c[0] + di, j = c[1] + dj, k = c[2] + dk;
          if (i < owned.begin[0] || i >= owned.end[0] || j < owned.begin[1] || j >= owned.end[1] ||
              k < owned.begin[2] || k >= owned.end[2])
            continue;
          // Each cell once: the (2 r_N + 1)^dim neighbourhoods overlap about 100-fold in 3D.
          char& mark = in_band[((k - owned.begin[2]) * ny + (j - owned.begin[1])) * nx +
                               (i - owned.begin[0])];
          if (mark) continue;
          mark = 1;
          band.push_back(key(i, j, k));
        }
  }
  std::sort(band.begin(), band.end());
  for (std::int64_t cell_key : band) {  // clear the marks for the next region
    const PetscInt i = cell_key % grid.cells()[0];
    const PetscInt j = (cell_key / grid.cells()[0]) % grid.cells()[1];
    const PetscInt k = cell_key / (static_cast<std::int64_t>(grid.cells()[0]) * grid.cells()[1]);
    in_band[((k - owned.begin[2]) * ny + (j - owned.begin[1])) * nx + (i - owned.begin[0])] = 0;
  }
  const int slot_count = slots_for_dimension(Dim);
  points.clear();
  for (std::int64_t cell_key : band) {
    const std::array<double, 3> centre =
        grid.cell_centre(cell_key % grid.cells()[0], (cell_key / grid.cells()[0]) % grid.cells()[1],
                         cell_key / (static_cast<std::int64_t>(grid.cells()[0]) * grid.cells()[1]));
    for (int d = 0; d < Dim; ++d) points.push_back(centre[d]);
  }
  const std::vector<mls::SurfaceResult> cell_fits = surfaces.query_batch(region, points);
  for (size_t b = 0; b < band.size(); ++b) {
    const std::int64_t cell_key = band[b];
    const PetscInt i = cell_key % grid.cells()[0];
    const PetscInt j = (cell_key / grid.cells()[0]) % grid.cells()[1];
    const PetscInt k = cell_key / (static_cast<std::int64_t>(grid.cells()[0]) * grid.cells()[1]);
    mls::Vec<Dim> x;
    for (int d = 0; d < Dim; ++d) x[d] = points[b * Dim + d];
    const SurfaceFit<Dim> sample(cell_fits[b]);
    if (sample.status == mls::SurfaceStatus::no_particle_in_range) continue;
    if (!mls::has_surface_geometry(sample.status)) ++stats.fallback_fits;
    if (std::fabs(sample.signed_distance) >= t.band * h) continue;
    // The sign of phi_i says on which side of the surface x_c lies. Beyond the open end of a
    // particle curve (the tip of a filament thinner than a cell, whose cap the particles do
    // not resolve) x_c - x_proj runs along the surface rather than across it and the side is
    // undefined; such a cell gets no value from this region.
    const double distance = norm(x - sample.foot);
    if (distance > 1e-3 * h &&
        std::fabs(dot(sample.normal, x - sample.foot)) < kSideCosine * distance) {
      ++stats.beyond_edge;
      continue;
    }
    const PetscInt local =
        ((k - owned.begin[2]) * ny + (j - owned.begin[1])) * nx + (i - owned.begin[0]);
    // Interfaces move at most step_travel cells a step (the CFL number), so a gas region's
    // inside value at a cell that another gas region held before this step is at most that
    // deep, and at a cell none of whose 3^dim neighbourhood it held there is none: such
    // values come from the far sheet of a region thinner than the particle spacing. Where
    // the ambient's two sheets meet or cross (its two sides of a closing gap between bubbles,
    // 3D films above all), the closest particle is as likely the far sheet's, whose sign is
    // the other: the ambient claimed the bubbles' cells to 3.5 h deep, those claims kept its
    // particles in the films alive, and one bubble flooded its neighbours. Only between gas
    // regions: on a liquid-gas sheet thinner than a cell (the single vortex's tail) such
    // values keep the tail's end (putting them outside lost the vortex 1.3% of its area
    // instead of 0.9%).
    double phi_i = sample.signed_distance;
    const bool gas_inside = phi_i < 0.0 && has_phase(regions, region, Phase::gas);
    const long before = gas_inside ? std::lround(previous.at(local)) : region;  // only then
    if (before != region && has_phase(regions, before, Phase::gas)) {
      if (!previous.contains(local, region)) {
        phi_i = -phi_i;
        ++stats.capped;
      } else if (phi_i < -step_travel * h) {
        phi_i = -step_travel * h;
        ++stats.capped;
      }
    }
    insert_slot(&slots[local * kSlotDofs], slot_count, region, phi_i);
    // Whether one of the region's particles lies within a cell and a half of the centre.
    double d2 = 0.0;
    for (int d = 0; d < Dim; ++d) {
      const double delta = x[d] - sorted.position[d][begin + sample.closest_particle];
      d2 += delta * delta;
    }
    if (d2 <= kJoinReach * kJoinReach * h * h)
      for (int s = 0; s < kMaxSlots; ++s)
        if (near_regions[local * kMaxSlots + s] < 0) {
          near_regions[local * kMaxSlots + s] = region;
          break;
        }
  }
}

// Votes of a neighbourhood: the region most cells hold, ties to the smaller region, so that
// the result does not depend on the visiting order.
class Votes {
 public:
  void add(double region) {
    auto it = std::find_if(counts_.begin(), counts_.end(),
                           [&](const auto& v) { return v.first == region; });
    if (it == counts_.end())
      counts_.emplace_back(region, 1);
    else
      ++it->second;
  }
  // The winner and its count; count 0 when nobody voted.
  std::pair<double, int> winner() const {
    double best = -1.0;
    int most = 0;
    for (const auto& [region, count] : counts_)
      if (count > most || (count == most && region < best)) {
        best = region;
        most = count;
      }
    return {best, most};
  }

 private:
  std::vector<std::pair<double, int>> counts_;
};

// A band cell that no region claims (every region that reaches it puts it outside, or
// skipped it as lying beyond a particle curve's end) would keep a stale indicator; it takes
// the indicator most of its claimed neighbours (3^dim stencil) agree on and counts as
// decided, or stays undecided.
void settle_unclaimed_cells(const Grid& grid, Vec chi, std::vector<unsigned char>& known,
                            const std::vector<unsigned char>& unclaimed) {
  Vec claimed = nullptr;
  MLSLS_CALL(DMGetGlobalVector(grid.cell_dm(), &claimed));
  MLSLS_CALL(VecCopy(chi, claimed));
  PetscScalar* values = nullptr;
  MLSLS_CALL(VecGetArray(claimed, &values));
  for (size_t c = 0; c < known.size(); ++c)
    if (!known[c]) values[c] = -1.0;
  MLSLS_CALL(VecRestoreArray(claimed, &values));
  std::vector<std::pair<size_t, double>> settled;
  {
    const Neighbourhood neighbourhood(grid, claimed);
    for (size_t c = 0; c < unclaimed.size(); ++c) {
      if (!unclaimed[c]) continue;
      Votes votes;
      neighbourhood.visit(c, true, [&](double region) { votes.add(region); });
      const auto [best, most] = votes.winner();
      if (most > 0) settled.emplace_back(c, best);
    }
  }
  MLSLS_CALL(DMRestoreGlobalVector(grid.cell_dm(), &claimed));
  PetscScalar* chi_array = nullptr;
  MLSLS_CALL(VecGetArray(chi, &chi_array));
  for (const auto& [c, region] : settled) {
    chi_array[c] = region;
    known[c] = 1;
  }
  MLSLS_CALL(VecRestoreArray(chi, &chi_array));
}

// Outside the band chi_G keeps its value: a region's interior moves with its band. Where a
// band vanishes (its particles dropped as thinner than a cell) the cells it decided would
// keep a stale indicator; but a cell beyond every band lies over 4h from any interface, so all
// its neighbours belong to its region. A cell outside the band that fewer than half of its
// 3^dim - 1 neighbours agree with takes their majority: stale patches shrink by a cell a side
// each step, and a true interior, where all agree, is never touched.
void erode_stale_interior(const Grid& grid, Vec chi, const std::vector<unsigned char>& outside) {
  std::vector<std::pair<size_t, double>> eroded;
  {
    const Neighbourhood neighbourhood(grid, chi);
    const PetscScalar* chi_array = nullptr;
    MLSLS_CALL(VecGetArrayRead(chi, &chi_array));
    for (size_t c = 0; c < outside.size(); ++c) {
      if (!outside[c]) continue;
      const double own = PetscRealPart(chi_array[c]);
      Votes votes;
      int total = 0, agreeing = 0;
      neighbourhood.visit(c, false, [&](double region) {
        ++total;
        agreeing += region == own;
        votes.add(region);
      });
      if (2 * agreeing < total) eroded.emplace_back(c, votes.winner().first);
    }
    MLSLS_CALL(VecRestoreArrayRead(chi, &chi_array));
  }
  PetscScalar* chi_array = nullptr;
  MLSLS_CALL(VecGetArray(chi, &chi_array));
  for (const auto& [c, region] : eroded) chi_array[c] = region;
  MLSLS_CALL(VecRestoreArray(chi, &chi_array));
}

}  // namespace

TrackingStats particles_to_grid(const Grid& grid, const TrackingParameters& t, Particles& particles,
                                const RegionTable& regions, double step_travel,
                                RegionalLevelSets& level_sets, Vec chi, Vec phi) {
  TrackingStats stats;
  const int region_count = static_cast<int>(regions.size());
  // A canonical order (region, id) makes every fit independent of the rank count.
  const RegionSurfaces surfaces(grid, t, particles, region_count);
  PetscScalar* slots = nullptr;
  MLSLS_CALL(VecGetArray(level_sets.global(), &slots));
  const PetscInt cells = grid.owned().count();
  for (PetscInt c = 0; c < cells; ++c) clear_slots(&slots[c * kSlotDofs]);
  std::vector<int> near_regions(static_cast<size_t>(cells) * kMaxSlots, -1);
  std::vector<char> in_band(static_cast<size_t>(cells), 0);  // scratch of region_to_grid
  // The indicator before this step, with ghosts: interfaces move less than a cell per step
  // (CFL), so a cell may only join a region that one of its neighbours belonged to. This
  // keeps a wrong fit at an under-resolved tip from planting an island of that region, and
  // bounds the gas regions' inside values (region_to_grid).
  const Neighbourhood previous(grid, chi);
  for (int region = 0; region < region_count; ++region) {
    if (!surfaces.has_particles(region)) continue;
    if (grid.dim() == 2)
      region_to_grid<2>(grid, t, surfaces, regions, region, previous, step_travel, slots,
                        near_regions, in_band, particles, stats);
    else
      region_to_grid<3>(grid, t, surfaces, regions, region, previous, step_travel, slots,
                        near_regions, in_band, particles, stats);
  }

  // Correction, phi_G and chi_G per cell.
  PetscScalar* chi_array = nullptr;
  PetscScalar* phi_array = nullptr;
  PetscScalar* correction = nullptr;
  MLSLS_CALL(VecGetArray(level_sets.correction(), &correction));
  MLSLS_CALL(VecGetArray(chi, &chi_array));
  MLSLS_CALL(VecGetArray(phi, &phi_array));
  const double h = grid.h();
  // Cells whose region the band decides; the others follow the nearest of them (below).
  std::vector<unsigned char> chi_known(static_cast<size_t>(cells), 0);
  std::vector<unsigned char> unclaimed(static_cast<size_t>(cells), 0);
  std::vector<unsigned char> outside_band(static_cast<size_t>(cells), 0);
  for (PetscInt c = 0; c < cells; ++c) {
    double* cell = &slots[c * kSlotDofs];
    correction[c] = 0.0;
    if (cell[0] == kNoRegion) {
      outside_band[c] = 1;
      phi_array[c] = -t.band * h;  // interior: redistanced later
      continue;
    }
    ++stats.band_cells;
    const bool two = cell[2] != kNoRegion;
    if (two) {
      // phi_a <= phi_b are the two smallest: overlap if both < 0, vacuum if both > 0.
      if (cell[3] < -0.5 * h) ++stats.overlap_cells;
      if (cell[1] > 0.5 * h) ++stats.vacuum_cells;
      const double mean = 0.5 * (cell[1] + cell[3]);
      correction[c] = mean;
      for (int s = 0; s < kMaxSlots; ++s)
        if (cell[2 * s] != kNoRegion) cell[2 * s + 1] -= mean;
    } else if (cell[1] > 0.5 * h && cell[1] < (t.band - 1.0) * h) {
      // Outside the only region tracked here, although the region across its surface would
      // be within the band too. At the band's outer edge (phi_i near r_N) the other region's
      // value just missed the band instead: not a vacuum.
      ++stats.vacuum_cells;
    }
    // A cell joins a region new to it only where that region's own phi_i puts it inside and
    // one of its particles lies near: at the open end of a filament whose cap was dropped,
    // the fits of both sheets claim the cells ahead of it, and the region grew a cap of cells
    // no particle bounds, a cell a step.
    const double raw = cell[1] + correction[c];
    const bool near =
        std::find(&near_regions[c * kMaxSlots], &near_regions[c * kMaxSlots] + kMaxSlots,
                  static_cast<int>(cell[0])) != &near_regions[c * kMaxSlots] + kMaxSlots;
    const bool joins = previous.contains(c, cell[0]) && raw <= 0.0 && near;
    if (cell[1] <= 0.0 && (cell[0] == chi_array[c] || joins)) {
      chi_array[c] = cell[0];
      chi_known[c] = 1;
    } else {
      unclaimed[c] = 1;
    }
    phi_array[c] = -std::fabs(cell[1]);
  }
  MLSLS_CALL(VecRestoreArray(phi, &phi_array));
  MLSLS_CALL(VecRestoreArray(chi, &chi_array));
  MLSLS_CALL(VecRestoreArray(level_sets.correction(), &correction));
  MLSLS_CALL(VecRestoreArray(level_sets.global(), &slots));
  level_sets.update_ghosts();
  settle_unclaimed_cells(grid, chi, chi_known, unclaimed);
  erode_stale_interior(grid, chi, outside_band);
  // phi_G in the region interiors by fast sweeping from the band (redistance.hpp).
  redistance_interior(grid, phi, t.band * h);

  long long counts[6] = {stats.band_cells,    stats.overlap_cells, stats.vacuum_cells,
                         stats.fallback_fits, stats.beyond_edge,   stats.capped};
  MPI_Allreduce(MPI_IN_PLACE, counts, 6, MPI_LONG_LONG, MPI_SUM, grid.comm());
  stats.band_cells = counts[0];
  stats.overlap_cells = counts[1];
  stats.vacuum_cells = counts[2];
  stats.fallback_fits = counts[3];
  stats.beyond_edge = counts[4];
  stats.capped = counts[5];
  return stats;
}

}  // namespace mlsls

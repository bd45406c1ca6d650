// grid_to_particles (paper 4.2.3): project particles onto phi_i = 0 (eq. 4) with normals from
// grad phi_i, refill interface cells holding fewer than n_seed / 2 particles with n_seed new
// ones, and of two particles closer than r_RM remove the one with the larger number density.
#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <vector>

#include "mlsls/core/log_stage.hpp"
#include "mlsls/levelset/region_surfaces.hpp"
#include "mlsls/levelset/tracking.hpp"
#include "mlsls/mls/cell_list.hpp"

namespace mlsls {

namespace {

// Largest correction |m| (cells) at which a particle is still moved onto the corrected
// surface; beyond it the regions disagree by more than a cell (see step 1).
constexpr double kDisagreementLimit = 0.5;

std::int64_t owned_cell_of(const Grid& grid, const Particles& particles, size_t p) {
  const CellRange& r = grid.owned();
  PetscInt c[3] = {0, 0, 0};
  for (int d = 0; d < grid.dim(); ++d) {
    c[d] =
        static_cast<PetscInt>(std::floor((particles.position[d][p] - grid.lower()[d]) / grid.h()));
    c[d] = std::clamp(c[d], r.begin[d], r.end[d] - 1);
  }
  return ((c[2] - r.begin[2]) * (r.end[1] - r.begin[1]) + (c[1] - r.begin[1])) *
             (r.end[0] - r.begin[0]) +
         (c[0] - r.begin[0]);
}

// Removal: particle p goes when a same-region neighbour q closer than r_RM has a smaller
// (number density, id). Decided for all particles at once, so the result does not depend
// on their order or on the rank count.
template <int Dim>
long long remove_crowded(const Grid& grid, const TrackingParameters& t, Particles& particles,
                         int region_count) {
  const double h = grid.h();
  const double remove_radius = t.remove_radius * h;
  const double density_radius = h;
  const RegionSurfaces surfaces(grid, t, particles, region_count);  // owned + halo, sorted
  const Particles& sorted = surfaces.sorted();
  std::vector<char> keep(particles.owned, 1);
  long long removed = 0;
  std::vector<int> neighbours(4096);
  for (int region = 0; region < region_count; ++region) {
    if (!surfaces.has_particles(region)) continue;
    const size_t begin = surfaces.begin(region), end = surfaces.end(region);
    const mls::ParticleView view = sorted.view(begin, end);
    const mls::CellListView cells = surfaces.cells(region);
    std::vector<int> density(end - begin);
    // Only particles of the same sheet count (n_p . n_q > 0, as in the fits): the two sides
    // of a region thinner than r_RM face away from each other and do not crowd each other;
    // removing one side would leave an open curve whose region fills the whole half-plane.
    auto same_sheet = [&](size_t a, size_t b) {
      return dot(mls::particle_normal<Dim>(view, static_cast<int>(a)),
                 mls::particle_normal<Dim>(view, static_cast<int>(b))) > 0.0;
    };
    for (size_t a = 0; a < end - begin; ++a) {
      const mls::Vec<Dim> x = mls::particle_position<Dim>(view, static_cast<int>(a));
      const int found = mls::gather_neighbours(cells, view, x, density_radius, neighbours.data(),
                                               static_cast<int>(neighbours.size()));
      int count = 0;
      for (int m = 0; m < std::min<int>(found, static_cast<int>(neighbours.size())); ++m)
        count += same_sheet(a, static_cast<size_t>(neighbours[m]));
      density[a] = count;
    }
    for (size_t a = 0; a < end - begin; ++a) {
      const size_t original = surfaces.origin(begin + a);
      if (original >= particles.owned) continue;  // a halo copy: its owner decides
      const mls::Vec<Dim> x = mls::particle_position<Dim>(view, static_cast<int>(a));
      const int found = mls::gather_neighbours(cells, view, x, remove_radius, neighbours.data(),
                                               static_cast<int>(neighbours.size()));
      for (int m = 0; m < std::min<int>(found, static_cast<int>(neighbours.size())); ++m) {
        const size_t b = static_cast<size_t>(neighbours[m]);
        if (b == a || !same_sheet(a, b)) continue;
        const bool denser = density[a] != density[b] ? density[a] > density[b]
                                                     : sorted.id[begin + a] > sorted.id[begin + b];
        if (denser) {
          keep[original] = 0;
          ++removed;
          break;
        }
      }
    }
  }
  particles.keep_owned_where(keep);
  return removed;
}

// What the cell centres of a particle's interpolation stencil hold of its region.
struct StencilVerdict {
  // The region's level set reaches the stencil: every corner holds a slot of it, or all but
  // dim - 1 do and each corner without one holds a single other region, of the other phase.
  // That is the open end of a liquid-gas sheet (the single vortex's tail, whose cap the
  // particles do not resolve): dropping its end particles unravelled it a cell a step (area
  // -4.0% instead of -1.0%). Next to a junction (two other regions in the corner), and at the
  // end of a gas-gas film, which surface tension zips, the grid decides: kept there, the
  // four bubbles' energy rose 30% between t = 1 and 1.5 s.
  bool claimed = true;
  // The stencil sees the region's surface: one corner inside it (corrected phi_i < 0) and one
  // outside (phi_i > 0). Not so on a filament of the region thinner than a cell, nor on a
  // crack of it (two of its sheets facing each other across less than a cell): the grid
  // cannot hold either.
  bool seen = false;
};

// Whether the region's corrected level set puts the point a cell behind particle p (x - h n)
// outside the region: the particle's inside is not its region's. That is where a film
// between two bubbles closes: the ambient's two sheets in the gap meet and cross, and the
// sheet that crossed lies on the far bubble's side, facing away from it. From there its
// particles made that bubble's cells within the band read as inside the ambient (the cap in
// particles_to_grid held 300-800 such cells a step), the ambient's reseeding kept the sheet
// alive, and even at rest (zero velocity, 40^3 four bubbles from t = 0.46 s) the bubbles
// lost 0.6% of their volume a step to the ambient at their borders. A gas sheet thinner than
// a cell reads the same and goes as well: the grid cannot hold it. Undecided (kept) where
// the point's stencil leaves the region's band.
bool faces_away_from_region(const SlotView& view, int region, const double x[3],
                            const double n[3]) {
  double behind[3] = {x[0], x[1], x[2]};
  for (int d = 0; d < view.dim; ++d) behind[d] -= view.h * n[d];
  double phi = 0.0, gradient[3];
  return interpolate_regional_phi(view, region, behind, &phi, gradient) && phi > 0.0;
}

// Both verdicts in one walk over the 2^dim corners.
StencilVerdict stencil_verdict(const SlotView& view, int region, const double x[3],
                               const RegionTable& regions) {
  const Phase other_phase =
      has_phase(regions, region, Phase::gas) ? Phase::liquid : Phase::gas;
  const bool known = region < static_cast<int>(regions.size());
  int base[3];
  double w[3];
  cell_centre_stencil(view, x, base, w);
  const int corners = view.dim == 3 ? 8 : 4;
  StencilVerdict verdict;
  bool inside = false, outside = false;
  int missing = 0;
  for (int c = 0; c < corners; ++c) {
    const int i = base[0] + (c & 1), j = base[1] + ((c >> 1) & 1), k = base[2] + ((c >> 2) & 1);
    if (!view.contains(i, j, k)) {
      verdict.claimed = false;
      continue;
    }
    const double* cell = view.cell(i, j, k);
    double phi = 0.0;
    if (find_regional_phi(cell, region, &phi)) {
      inside = inside || phi < 0;
      outside = outside || phi > 0;
      continue;
    }
    int others = 0;
    bool across_phases = true;
    for (int s = 0; s < kMaxSlots; ++s) {
      if (cell[2 * s] == kNoRegion) continue;
      ++others;
      across_phases =
          across_phases && known && has_phase(regions, std::lround(cell[2 * s]), other_phase);
    }
    if (others != 1 || !across_phases || ++missing > view.dim - 1) verdict.claimed = false;
  }
  verdict.seen = inside && outside;
  return verdict;
}

// A new particle must lie near the particles it was fitted to, with a normal close to
// theirs: a quadratic extrapolated a few cells off, or turned over at an under-resolved tip,
// would plant particles where the region is not.
bool near_closest(const RegionSurfaces& surfaces, int region, int closest, const double* foot,
                  const double* normal, int dim, double h) {
  if (closest < 0) return false;
  const size_t p = surfaces.begin(region) + static_cast<size_t>(closest);
  double d2 = 0.0, agreement = 0.0;
  for (int d = 0; d < dim; ++d) {
    const double delta = foot[d] - surfaces.sorted().position[d][p];
    d2 += delta * delta;
    agreement += normal[d] * surfaces.sorted().normal[d][p];
  }
  return d2 <= h * h && agreement >= kNormalAgreement;
}

// Reseeding of one (cell, region) from the region's MLS surface: the feet (Algorithm 1) of
// n_seed random points of the cell, shifted by the correction like the other particles,
// where they lie near the particles fitted and inside the cell. The points of every such
// cell are fitted in one batch per region (RegionSurfaces::query_batch), so this comes in
// two halves: the points, then what their fits plant.
void mls_seed_points(const Grid& grid, const TrackingParameters& t, std::int64_t step, PetscInt i,
                     PetscInt j, PetscInt k, int slot, std::vector<std::int64_t>& ids,
                     std::vector<double>& points) {
  const std::int64_t total_cells =
      static_cast<std::int64_t>(grid.cells()[0]) * grid.cells()[1] * grid.cells()[2];
  const std::int64_t global_cell =
      i + grid.cells()[0] * (j + static_cast<std::int64_t>(grid.cells()[1]) * k);
  const std::array<double, 3> centre = grid.cell_centre(i, j, k);
  for (int q = 0; q < t.seed_per_cell; ++q) {
    const std::int64_t id = seed_id(step, global_cell, slot, q, total_cells);
    double x[3];
    random_point_in_cell(id, centre, grid.h(), grid.dim(), x);
    ids.push_back(id);
    for (int d = 0; d < grid.dim(); ++d) points.push_back(x[d]);
  }
}

void seed_from_mls_fit(const Grid& grid, const SlotView& view, const RegionSurfaces& surfaces,
                       const std::array<double, 3>& centre, int region, std::int64_t id,
                       const mls::SurfaceResult& fit, Particles& seeded) {
  const double h = grid.h();
  // Beyond dim the seed point's coordinate, the cell centre's (random_point_in_cell).
  double foot[3] = {centre[0], centre[1], centre[2]}, n[3] = {0, 0, 0};
  for (int d = 0; d < grid.dim(); ++d) foot[d] = fit.foot[d], n[d] = fit.normal[d];
  const bool ok = mls::has_surface_geometry(static_cast<mls::SurfaceStatus>(fit.status)) &&
                  near_closest(surfaces, region, fit.closest_particle, foot, n, grid.dim(), h);
  if (!ok) return;
  const double raw_correction = interpolate_correction(view, foot);
  if (std::fabs(raw_correction) > kDisagreementLimit * h) return;  // see grid_to_particles
  const double m = std::clamp(raw_correction, -0.1 * h, 0.1 * h);
  bool inside = true;
  for (int d = 0; d < grid.dim(); ++d) {
    foot[d] += m * n[d];
    inside = inside && std::fabs(foot[d] - centre[d]) <= 0.5 * h;
  }
  if (inside) seeded.push_back(foot, n, region, id);
}

// How far the foot of a point lying on a surface of mean curvature kappa (div n, +1/R on a
// circle with outward normals) falls off that surface along n: the weighted least-squares
// quadratic cannot follow the surface's quartic term a4 u^4 (u along the tangent), so its
// value at the centre, the foot, sits c (24 a4 / 3) r^4 outside it. A circle has a4 =
// kappa^3 / 8; a 2D curve in general (3 kappa^3 + kappa_ss) / 24, kappa_ss the second
// derivative of the curvature along the arc. So the offset is
//   2D: c (kappa^3 + kappa_ss / 3) r^4,   3D: c kappa^3 r^4 (the sphere's; see below),
// c from the Wendland C2 fit over evenly spread neighbours (numerical quadrature): 2D 0.00144;
// 3D 0.00044 for a sphere (kappa = 2 / R; a cylinder's c is 3 times that, so 3D takes the
// sphere's, and leaves out the surface Laplacian's share of the quartic). Left in, each
// settle pass grew a circle by the offset (8.6e-5 h a pass at D/h 12.8, r = 2 h, the
// quadrature's 8.7e-5 h): the mode-2 drop's area +2.7e-5 a step with the flow off. The series
// holds within 4% (quadrature, 2D and 3D alike) down to the smallest radius of curvature a
// surface-tension jump resolves, 2.5 h: mean principal curvature times r up to 0.8 at r = 2
// h. Without it there, a 3D drop of R = 3.2 h grew by 14% of its volume in 30 steps of 8
// passes (1.7e-3 h a pass). The kappa_ss term is the fit's smoothing of a shape whose
// curvature varies: without it every pass flattened the mode-2 drop at D/h 6.4 (R = 3.2 h,
// kappa_ss / 3 = -4 eps cos 2 theta / R^3, a peak share of 1.4e-4 h a pass); see the settle
// below for what that cost. kappa_ss / 3 is bounded by the largest kappa^3 the series holds
// for. Only on one sheet between two regions (see offset_removal_applies); elsewhere (a
// junction, the end of a sheet, a fit turned over at a tip) the fit's curvature says nothing
// of its offset and none is taken off.
double quadratic_fit_offset(int dim, double kappa, double kappa_ss, double radius) {
  const double largest_kappa = 0.8 * (dim - 1) / radius;
  if (std::fabs(kappa) > largest_kappa) return 0.0;
  const double c = dim == 2 ? 0.00144 : 0.00044;
  const double r2 = radius * radius;
  const double bound = largest_kappa * largest_kappa * largest_kappa;
  const double variation = dim == 2 ? std::clamp(kappa_ss / 3.0, -bound, bound) : 0.0;
  return c * (kappa * kappa * kappa + variation) * r2 * r2;
}

// Whether the cell holding x sees exactly two regions' level sets within `reach`, one liquid
// and one gas: a liquid-gas sheet away from junctions (settle_onto_mls_surfaces in
// tracking.hpp says why gas-gas films are left out).
bool offset_removal_applies(const FitOffsetRemoval& removal, const double x[3], double reach) {
  const SlotView& view = removal.level_sets;
  int c[3] = {0, 0, 0};
  for (int d = 0; d < view.dim; ++d)
    c[d] = static_cast<int>(std::floor((x[d] - view.lower[d]) / view.h));
  if (!view.contains(c[0], c[1], c[2])) return false;
  const double* cell = view.cell(c[0], c[1], c[2]);
  int regions = 0, liquid = 0;
  for (int s = 0; s < kMaxSlots; ++s) {
    if (cell[2 * s] == kNoRegion || !(std::fabs(cell[2 * s + 1]) < reach)) continue;
    ++regions;
    liquid += has_phase(*removal.regions, std::lround(cell[2 * s]), Phase::liquid);
  }
  return regions == 2 && liquid == 1;
}

}  // namespace

TrackingStats grid_to_particles(const Grid& grid, const TrackingParameters& t, const SlotView& view,
                                std::int64_t step, const RegionTable& regions,
                                const ParticleExchange& exchange, Particles& particles) {
  const int region_count = static_cast<int>(regions.size());
  TrackingStats stats;
  particles.resize(particles.owned);
  const double h = grid.h();
  // 1. Projection onto the corrected zero level set phi_i - m = 0 (eq. 4). A particle already
  // lies on its own region's MLS surface, phi_i = 0, so it moves by the correction m along
  // its (MLS) normal; projecting onto the (bi/tri)linear interpolant of phi_i instead would
  // pull convex interfaces inward by about h^2 kappa / 8 at every step (measured: 11% area
  // lost per radian of solid rotation at D/h 19). |m| is capped at h/10 per step: a larger one
  // means the two regions disagree and the particle would jump across a thin film.
  std::vector<char> keep(particles.owned, 1);
  for (size_t p = 0; p < particles.owned; ++p) {
    double x[3] = {particles.position[0][p], particles.position[1][p], particles.position[2][p]};
    const StencilVerdict stencil = particles.region[p] < 0
                                       ? StencilVerdict{false, false}
                                       : stencil_verdict(view, particles.region[p], x, regions);
    if (!stencil.claimed) {
      keep[p] = 0;  // the particle left its region's band: the region no longer claims it
      ++stats.lost;
      continue;
    }
    const double n[3] = {particles.normal[0][p], particles.normal[1][p], particles.normal[2][p]};
    if (has_phase(regions, particles.region[p], Phase::gas) &&
        faces_away_from_region(view, particles.region[p], x, n)) {
      keep[p] = 0;
      ++stats.inverted;
      continue;
    }
    if (!stencil.seen) {
      // A filament (or gap) thinner than a cell: the grid corrects the particles (paper
      // 4.2.3), so the region gives up what its level set cannot hold.
      keep[p] = 0;
      ++stats.subcell;
      continue;
    }
    const double raw_correction = interpolate_correction(view, x);
    if (std::fabs(raw_correction) > kDisagreementLimit * h) {
      // The two nearest regions' surfaces lie more than h apart here: the particle sits on
      // a surface that its neighbour region does not see (an MLS fit extrapolated past an
      // under-resolved tip). Keeping it would let reseeding grow that surface by up to h a
      // step; the region keeps only what the grid can represent.
      keep[p] = 0;
      ++stats.disagreeing;
      continue;
    }
    const double m = std::clamp(raw_correction, -0.1 * h, 0.1 * h);
    for (int d = 0; d < grid.dim(); ++d)
      particles.position[d][p] = std::clamp(x[d] + m * particles.normal[d][p],
                                            grid.lower()[d] + 1e-9 * h, grid.upper()[d] - 1e-9 * h);
  }
  particles.keep_owned_where(keep);

  // 2. Reseeding: (cell, region) pairs the interface crosses that hold fewer than n_seed / 2
  // particles get n_seed new ones. New particles are the MLS feet (Algorithm 1) of random
  // points of the cell on the region's own particles, shifted by the correction like the
  // others; only where the region has no particles near does the grid's phi_i place them.
  static const PetscLogEvent reseed_event = log_event("Reseed");
  MLSLS_CALL(PetscLogEventBegin(reseed_event, 0, 0, 0, 0));
  exchange.migrate(particles);
  exchange.exchange_halo(particles, tracking_halo_width(grid, t));
  const RegionSurfaces surfaces(grid, t, particles, region_count);
  particles.resize(particles.owned);
  const CellRange& r = grid.owned();
  const std::int64_t regions_key = 1 << 24;
  std::unordered_map<std::int64_t, int> count;
  for (size_t p = 0; p < particles.owned; ++p)
    ++count[owned_cell_of(grid, particles, p) * regions_key + particles.region[p]];
  // The (cell, region) pairs to refill, in cell order, and the seed points of those the
  // region's particles reach, per region.
  struct Refill {
    PetscInt i, j, k;
    int slot, region;
    std::int64_t key;  // local cell * regions_key + region
    size_t first = 0;  // its first seed point in the region's batch (with particles)
  };
  std::vector<Refill> refills;
  std::vector<std::vector<std::int64_t>> seed_ids(static_cast<size_t>(region_count));
  std::vector<std::vector<double>> seed_points(static_cast<size_t>(region_count));
  std::int64_t local = 0;
  for (PetscInt k = r.begin[2]; k < r.end[2]; ++k)
    for (PetscInt j = r.begin[1]; j < r.end[1]; ++j)
      for (PetscInt i = r.begin[0]; i < r.end[0]; ++i, ++local) {
        const double* cell =
            view.cell(static_cast<int>(i), static_cast<int>(j), static_cast<int>(k));
        for (int s = 0; s < kMaxSlots; ++s) {
          // Paper: cells with |phi_i| < h; we take those the interface actually crosses, since
          // a cell near but off the interface never holds particles and would be refilled
          // at every step.
          if (cell[2 * s] == kNoRegion || std::fabs(cell[2 * s + 1]) >= h) continue;
          const int region = static_cast<int>(cell[2 * s]);
          if (!interface_crosses_cell(grid, view, i, j, k, region)) continue;
          const auto it = count.find(local * regions_key + region);
          if (it != count.end() && 2 * it->second >= t.seed_per_cell) continue;
          ++stats.reseeded_cells;
          Refill refill{i, j, k, s, region, local * regions_key + region};
          if (region < region_count && surfaces.has_particles(region)) {
            refill.first = seed_ids[region].size();
            mls_seed_points(grid, t, step, i, j, k, s, seed_ids[region], seed_points[region]);
          }
          refills.push_back(refill);
        }
      }
  std::vector<std::vector<mls::SurfaceResult>> seed_fits(static_cast<size_t>(region_count));
  for (int region = 0; region < region_count; ++region)
    seed_fits[region] = surfaces.query_batch(region, seed_points[region]);
  // What each refill plants, in cell order. The cell's old particles make way only for new
  // ones: where no seed finds a surface (at a junction, or the end of a sheet), removing them
  // unravelled the bubbles' films a cell a step.
  std::unordered_map<std::int64_t, char> refill;
  Particles seeded;
  for (const Refill& f : refills) {
    const size_t seeded_before = seeded.size();
    if (f.region >= region_count || !surfaces.has_particles(f.region)) {
      seed_cell(grid, t, view, step, f.i, f.j, f.k, f.slot, f.region, seeded);
    } else {
      const std::array<double, 3> centre = grid.cell_centre(f.i, f.j, f.k);
      for (int q = 0; q < t.seed_per_cell; ++q)
        seed_from_mls_fit(grid, view, surfaces, centre, f.region, seed_ids[f.region][f.first + q],
                          seed_fits[f.region][f.first + q], seeded);
    }
    if (seeded.size() > seeded_before) refill[f.key] = 1;
  }
  if (!refill.empty()) {
    std::vector<char> keep_old(particles.owned, 1);
    for (size_t p = 0; p < particles.owned; ++p)
      if (refill.count(owned_cell_of(grid, particles, p) * regions_key + particles.region[p]))
        keep_old[p] = 0;
    particles.keep_owned_where(keep_old);
  }
  for (size_t p = 0; p < seeded.size(); ++p) particles.append(seeded, p);
  particles.owned = particles.size();
  MLSLS_CALL(PetscLogEventEnd(reseed_event, 0, 0, 0, 0));

  // 3. Removal, with halo copies so that decisions near rank borders see both sides.
  static const PetscLogEvent remove_event = log_event("RemoveCrowded");
  MLSLS_CALL(PetscLogEventBegin(remove_event, 0, 0, 0, 0));
  exchange.migrate(particles);
  exchange.exchange_halo(particles, std::max(t.remove_radius, 1.0) * h + h);
  stats.removed = grid.dim() == 2 ? remove_crowded<2>(grid, t, particles, region_count)
                                  : remove_crowded<3>(grid, t, particles, region_count);
  MLSLS_CALL(PetscLogEventEnd(remove_event, 0, 0, 0, 0));
  stats.particles = static_cast<long long>(particles.owned);
  long long counts[7] = {stats.particles, stats.reseeded_cells, stats.removed, stats.lost,
                         stats.disagreeing, stats.subcell, stats.inverted};
  MPI_Allreduce(MPI_IN_PLACE, counts, 7, MPI_LONG_LONG, MPI_SUM, grid.comm());
  stats.particles = counts[0];
  stats.reseeded_cells = counts[1];
  stats.removed = counts[2];
  stats.lost = counts[3];
  stats.disagreeing = counts[4];
  stats.subcell = counts[5];
  stats.inverted = counts[6];
  return stats;
}

SettleStats settle_onto_mls_surfaces(const Grid& grid, const TrackingParameters& t,
                                     int region_count, const ParticleExchange& exchange,
                                     Particles& particles, int max_passes, double tolerance,
                                     const FitOffsetRemoval* offset_removal) {
  const double h = grid.h();
  SettleStats stats;
  static const PetscLogEvent pass_event = log_event("SettlePass");
  while (stats.passes < max_passes) {
    MLSLS_CALL(PetscLogEventBegin(pass_event, 0, 0, 0, 0));
    exchange.exchange_halo(particles, tracking_halo_width(grid, t));
    const RegionSurfaces surfaces(grid, t, particles, region_count);
    const Particles& sorted = surfaces.sorted();
    std::vector<double> feet(3 * particles.owned), normals(3 * particles.owned);
    std::vector<char> moved(particles.owned, 0);
    // Of the particles that go on: per region the sum of the normal moves (foot - x) . n and
    // their count, so that the region's mean normal move comes off the RMS (below); last, the
    // sum of |foot - x|^2. One vector, summed over the ranks at once.
    std::vector<double> sums(2 * static_cast<size_t>(region_count) + 1, 0.0);
    for (int region = 0; region < region_count; ++region) {
      // Every owned particle's fit of the region at once (on the GPU with -mls_backend gpu).
      std::vector<size_t> fitted;
      std::vector<double> points;
      for (size_t k = surfaces.begin(region); k < surfaces.end(region); ++k) {
        if (surfaces.origin(k) >= particles.owned) continue;
        fitted.push_back(k);
        for (int d = 0; d < grid.dim(); ++d) points.push_back(sorted.position[d][k]);
      }
      const std::vector<mls::SurfaceResult> fits = surfaces.query_batch(region, points);
      // Which fits go on, and on a liquid-gas sheet (the fit's offset comes off there);
      // after the first pass only those sheets go on: elsewhere each pass would add the
      // fit's offset again (tracking.hpp).
      std::vector<char> goes_on(fitted.size(), 0), on_sheet(fitted.size(), 0);
      std::vector<char> arc(fitted.size(), 0);  // kappa_ss wanted (2D)
      for (size_t f = 0; f < fitted.size(); ++f) {
        on_sheet[f] = offset_removal && offset_removal_applies(*offset_removal, fits[f].foot,
                                                               (t.mls_radius + 1.0) * h);
        goes_on[f] = !(offset_removal && stats.passes > 0 && !on_sheet[f]);
        arc[f] = goes_on[f] && on_sheet[f] && grid.dim() == 2;
      }
      const std::vector<double> kappa_ss = curvatures_along_arc_2d(surfaces, region, fits, arc, h);
      for (size_t f = 0; f < fitted.size(); ++f) {
        if (!goes_on[f]) continue;
        const size_t k = fitted[f];
        const size_t p = surfaces.origin(k);
        double foot[3] = {0, 0, 0}, normal[3] = {0, 0, 0};
        for (int d = 0; d < grid.dim(); ++d)
          foot[d] = fits[f].foot[d], normal[d] = fits[f].normal[d];
        const bool ok = mls::has_surface_geometry(static_cast<mls::SurfaceStatus>(fits[f].status));
        // Back onto the surface the fit stands for, not the fit's own offset from it.
        const double offset = on_sheet[f] ? quadratic_fit_offset(grid.dim(), fits[f].curvature,
                                                                 kappa_ss[f], t.mls_radius * h)
                                          : 0.0;
        for (int d = 0; d < grid.dim(); ++d) foot[d] -= offset * normal[d];
        double d2 = 0.0, across = 0.0;
        for (int d = 0; d < grid.dim(); ++d) {
          const double move = foot[d] - sorted.position[d][k];
          d2 += move * move;
          across += move * normal[d];
        }
        if (!ok || d2 > 0.0625 * h * h) continue;  // more than h/4: keep the seeded point
        moved[p] = 1;
        if (!offset_removal || on_sheet[f]) {
          sums[2 * region] += across;
          sums[2 * region + 1] += 1.0;
          sums.back() += d2;
        }
        for (int d = 0; d < 3; ++d) feet[3 * p + d] = foot[d], normals[3 * p + d] = normal[d];
      }
    }
    // All feet from the same particle positions (Jacobi), then moved together.
    particles.resize(particles.owned);
    for (size_t p = 0; p < particles.owned; ++p) {
      if (!moved[p]) continue;
      for (int d = 0; d < grid.dim(); ++d) {
        particles.position[d][p] = feet[3 * p + d];
        particles.normal[d][p] = normals[3 * p + d];
      }
    }
    exchange.migrate(particles);
    ++stats.passes;
    MLSLS_CALL(PetscLogEventEnd(pass_event, 0, 0, 0, 0));
    // The RMS the tolerance reads is the roughness a pass takes off: each region's mean normal
    // move, a uniform growth or shrink of the whole region, comes off it. That part is what
    // the offset misses on a tight surface: with 8 seeds a cell, c kappa^3 r^4 overstates the
    // pipeline's own offset by 10% at R = 8 h (4.4e-6 h a pass) to 19% at R = 3.2 h (1.3e-4 h),
    // less with more seeds, a shrink that divergence control takes back. Read into the RMS,
    // it held the mode-2 drop at D/h 6.4 above the tolerance (1.5e-4 h RMS from the third pass
    // on), so every step ran its 8 passes, each flattening the mode a little more: kinetic-
    // energy peaks decayed at 5.62 per second over three periods (Basilisk 1.99); with the
    // kappa_ss term and this RMS, 0.48 after 5.1 passes a step (test_oscillating_drop).
    MPI_Allreduce(MPI_IN_PLACE, sums.data(), static_cast<int>(sums.size()), MPI_DOUBLE, MPI_SUM,
                  grid.comm());
    double roughness = sums.back(), counted = 0.0;
    for (int region = 0; region < region_count; ++region) {
      const double sum = sums[2 * region], count = sums[2 * region + 1];
      if (count > 0.0) roughness -= sum * sum / count;
      counted += count;
    }
    stats.rms_step = std::sqrt(std::max(roughness, 0.0) / std::max(counted, 1.0)) / h;
    if (stats.rms_step < tolerance || counted == 0.0) break;
  }
  return stats;
}

}  // namespace mlsls

// seed_particles: n_seed particles in each interface cell, projected onto phi_i = 0.
#include <cmath>

#include "mlsls/levelset/tracking.hpp"

namespace mlsls {

std::int64_t seed_id(std::int64_t step, std::int64_t cell, int slot, int k, std::int64_t cells) {
  return ((step * cells + cell) * kMaxSlots + slot) * 16 + k;
}

namespace {

// splitmix64: a well-mixed 64-bit hash, so that seeds depend only on the particle id.
std::uint64_t mix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace

// Projects x onto phi_i = 0 by Newton steps x -= phi grad phi / |grad phi|^2 (eq. 4 with
// |grad phi| ~ 1), returning the unit normal; false if x leaves the band.
bool project_to_interface(const SlotView& view, int region, double x[3], double normal[3],
                          int iterations) {
  for (int it = 0; it < iterations; ++it) {
    double phi = 0.0, g[3] = {0, 0, 0};
    if (!interpolate_regional_phi(view, region, x, &phi, g)) return false;
    const double g2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
    if (!(g2 > 1e-12)) return false;
    for (int d = 0; d < view.dim; ++d) x[d] -= phi * g[d] / g2;
    const double gn = std::sqrt(g2);
    for (int d = 0; d < 3; ++d) normal[d] = g[d] / gn;
  }
  return true;
}

bool interface_crosses_cell(const Grid& grid, const SlotView& view, PetscInt i, PetscInt j,
                            PetscInt k, int region) {
  const std::array<double, 3> centre = grid.cell_centre(i, j, k);
  double phi = 0.0, g[3] = {0, 0, 0};
  if (!interpolate_regional_phi(view, region, centre.data(), &phi, g)) {
    // At the band's edge the stencil is incomplete; a far cell cannot hold the interface.
    if (!find_regional_phi(view.cell(int(i), int(j), int(k)), region, &phi)) return false;
    return std::fabs(phi) < 0.5 * grid.h();
  }
  const double length = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  if (!(length > 0)) return false;
  // A plane at distance |phi| with unit normal n meets the cell iff |phi| <= h/2 sum |n_d|.
  double reach = 0.0;
  for (int d = 0; d < grid.dim(); ++d) reach += 0.5 * grid.h() * std::fabs(g[d]) / length;
  return std::fabs(phi) <= reach;
}

void random_point_in_cell(std::int64_t id, const std::array<double, 3>& centre, double h, int dim,
                          double x[3]) {
  std::uint64_t bits = mix(static_cast<std::uint64_t>(id));
  for (int d = 0; d < 3; ++d) {
    x[d] = centre[d];
    if (d >= dim) continue;
    bits = mix(bits);
    x[d] += h * (static_cast<double>(bits >> 11) * 0x1.0p-53 - 0.5);
  }
}

void seed_cell(const Grid& grid, const TrackingParameters& tracking, const SlotView& view,
               std::int64_t step, PetscInt i, PetscInt j, PetscInt k, int slot, int region,
               Particles& particles) {
  const std::int64_t cells =
      static_cast<std::int64_t>(grid.cells()[0]) * grid.cells()[1] * grid.cells()[2];
  const std::int64_t cell =
      i + grid.cells()[0] * (j + static_cast<std::int64_t>(grid.cells()[1]) * k);
  const std::array<double, 3> centre = grid.cell_centre(i, j, k);
  const double h = grid.h();
  for (int s = 0; s < tracking.seed_per_cell; ++s) {
    const std::int64_t id = seed_id(step, cell, slot, s, cells);
    double x[3], n[3] = {0, 0, 0};
    random_point_in_cell(id, centre, h, grid.dim(), x);
    if (!project_to_interface(view, region, x, n, 3)) continue;
    // Only particles that land in this cell: the cell is seeded for its own piece of the
    // interface, its neighbours seed theirs.
    bool inside = true;
    for (int d = 0; d < grid.dim(); ++d) inside = inside && std::fabs(x[d] - centre[d]) <= 0.5 * h;
    if (inside) particles.push_back(x, n, region, id);
  }
}

void seed_particles(const Grid& grid, const TrackingParameters& tracking, const SlotView& view,
                    std::int64_t step, Particles& particles) {
  const CellRange& r = grid.owned();
  for (PetscInt k = r.begin[2]; k < r.end[2]; ++k)
    for (PetscInt j = r.begin[1]; j < r.end[1]; ++j)
      for (PetscInt i = r.begin[0]; i < r.end[0]; ++i) {
        const double* cell =
            view.cell(static_cast<int>(i), static_cast<int>(j), static_cast<int>(k));
        for (int s = 0; s < kMaxSlots; ++s) {
          if (cell[2 * s] == kNoRegion) continue;
          if (!interface_crosses_cell(grid, view, i, j, k, static_cast<int>(cell[2 * s]))) continue;
          seed_cell(grid, tracking, view, step, i, j, k, s, static_cast<int>(cell[2 * s]),
                    particles);
        }
      }
  particles.owned = particles.size();
}

}  // namespace mlsls

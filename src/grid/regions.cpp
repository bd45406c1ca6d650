#include "mlsls/grid/regions.hpp"

#include <cmath>
#include <sstream>

#include "mlsls/core/error.hpp"

namespace mlsls {

double smoothed_heaviside(double x, double eps) {
  if (x <= -eps) return 0.0;
  if (x >= eps) return 1.0;
  return 0.5 * (1.0 + x / eps + std::sin(M_PI * x / eps) / M_PI);
}

void RegionTable::update_statistics(const Grid& grid, Vec chi, Vec cell_velocity,
                                    const SlotView* slots) {
  const size_t n = rows_.size();
  // Per region: count, sum of centres (3), sum of velocities (3).
  std::vector<double> sums(8 * n, 0.0);
  const PetscScalar* chi_array = nullptr;
  const PetscScalar* u_array = nullptr;
  MLSLS_CALL(VecGetArrayRead(chi, &chi_array));
  MLSLS_CALL(VecGetArrayRead(cell_velocity, &u_array));
  const CellRange& r = grid.owned();
  PetscInt local = 0;
  for (PetscInt k = r.begin[2]; k < r.end[2]; ++k)
    for (PetscInt j = r.begin[1]; j < r.end[1]; ++j)
      for (PetscInt i = r.begin[0]; i < r.end[0]; ++i, ++local) {
        const long region = std::lround(PetscRealPart(chi_array[local]));
        const std::array<double, 3> x = grid.cell_centre(i, j, k);
        auto add = [&](long r, double weight) {
          if (r < 0 || r >= static_cast<long>(n) || weight == 0.0) return;
          double* s = &sums[8 * r];
          s[0] += weight;
          for (int d = 0; d < 3; ++d) {
            s[1 + d] += weight * x[d];
            s[4 + d] += weight * PetscRealPart(u_array[3 * local + d]);
          }
        };
        const double* cell =
            slots ? slots->cell(static_cast<int>(i), static_cast<int>(j), static_cast<int>(k))
                  : nullptr;
        bool own_slot = false;
        if (cell) {
          for (int s = 0; s < kMaxSlots; ++s) {
            if (cell[2 * s] == kNoRegion) continue;
            const long r = std::lround(cell[2 * s]);
            own_slot = own_slot || r == region;
            add(r, smoothed_heaviside(-cell[2 * s + 1], 1.5 * grid.h()));
          }
        }
        if (!own_slot) add(region, 1.0);
        if (region >= 0 && region < static_cast<long>(n)) sums[8 * region + 7] += 1.0;
      }
  MLSLS_CALL(VecRestoreArrayRead(cell_velocity, &u_array));
  MLSLS_CALL(VecRestoreArrayRead(chi, &chi_array));
  MPI_Allreduce(MPI_IN_PLACE, sums.data(), static_cast<int>(sums.size()), MPI_DOUBLE, MPI_SUM,
                grid.comm());
  for (size_t region = 0; region < n; ++region) {
    const double* s = &sums[8 * region];
    Region& row = rows_[region];
    row.cells = std::llround(s[7]);
    row.volume = s[0] * grid.cell_volume();
    for (int d = 0; d < 3; ++d) {
      row.centroid[d] = s[0] > 0 ? s[1 + d] / s[0] : 0.0;
      row.velocity[d] = s[0] > 0 ? s[4 + d] / s[0] : 0.0;
    }
  }
}

std::vector<double> RegionTable::densities() const {
  std::vector<double> density;
  for (const Region& row : rows_) density.push_back(row.density);
  return density;
}

std::vector<double> RegionTable::pack() const {
  std::vector<double> values;
  values.reserve(rows_.size() * kFieldsPerRegion);
  for (const Region& row : rows_) {
    const double fields[kFieldsPerRegion] = {static_cast<double>(row.id),
                                             static_cast<double>(row.phase),
                                             row.density,
                                             row.target_volume,
                                             row.volume,
                                             row.centroid[0],
                                             row.centroid[1],
                                             row.centroid[2],
                                             row.velocity[0],
                                             row.velocity[1],
                                             row.velocity[2],
                                             row.divergence_control,
                                             static_cast<double>(row.parent)};
    values.insert(values.end(), fields, fields + kFieldsPerRegion);
  }
  return values;
}

void RegionTable::unpack(const std::vector<double>& values) {
  if (values.size() % kFieldsPerRegion != 0)
    throw InputError("region table: " + std::to_string(values.size()) +
                     " values is not a whole number of rows");
  rows_.assign(values.size() / kFieldsPerRegion, Region{});
  for (size_t i = 0; i < rows_.size(); ++i) {
    const double* f = &values[i * kFieldsPerRegion];
    Region& row = rows_[i];
    row.id = static_cast<PetscInt>(std::lround(f[0]));
    row.phase = static_cast<Phase>(std::lround(f[1]));
    row.density = f[2];
    row.target_volume = f[3];
    row.volume = f[4];
    row.centroid = {f[5], f[6], f[7]};
    row.velocity = {f[8], f[9], f[10]};
    row.divergence_control = f[11];
    row.parent = static_cast<PetscInt>(std::lround(f[12]));
    row.origin = row.parent >= 0 ? "split from region " + std::to_string(row.parent) : "checkpoint";
  }
}

std::string RegionTable::pack_origins() const {
  std::string lines;
  for (const Region& row : rows_) lines += row.origin + "\n";
  return lines;
}

void RegionTable::unpack_origins(const std::string& lines) {
  std::istringstream in(lines);
  std::string line;
  for (Region& row : rows_)
    if (std::getline(in, line)) row.origin = line;
}

long runaway_region(const RegionTable& regions, double factor, double min_volume) {
  for (size_t r = 0; r < regions.size(); ++r)
    if (regions[r].target_volume >= min_volume &&
        regions[r].volume > factor * regions[r].target_volume)
      return static_cast<long>(r);
  return -1;
}

}  // namespace mlsls

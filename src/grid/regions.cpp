#include "mlsls/grid/regions.hpp"

#include <cmath>

#include "mlsls/core/error.hpp"

namespace mlsls {

void RegionTable::update_statistics(const Grid& grid, Vec chi, Vec cell_velocity) {
  const size_t n = rows_.size();
  // Per region: count, sum of centres (3), sum of velocities (3).
  std::vector<double> sums(7 * n, 0.0);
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
        if (region < 0 || region >= static_cast<long>(n)) continue;
        const std::array<double, 3> x = grid.cell_centre(i, j, k);
        double* s = &sums[7 * region];
        s[0] += 1.0;
        for (int d = 0; d < 3; ++d) {
          s[1 + d] += x[d];
          s[4 + d] += PetscRealPart(u_array[3 * local + d]);
        }
      }
  MLSLS_CALL(VecRestoreArrayRead(cell_velocity, &u_array));
  MLSLS_CALL(VecRestoreArrayRead(chi, &chi_array));
  MPI_Allreduce(MPI_IN_PLACE, sums.data(), static_cast<int>(sums.size()), MPI_DOUBLE, MPI_SUM,
                grid.comm());
  for (size_t region = 0; region < n; ++region) {
    const double* s = &sums[7 * region];
    Region& row = rows_[region];
    row.volume = s[0] * grid.cell_volume();
    for (int d = 0; d < 3; ++d) {
      row.centroid[d] = s[0] > 0 ? s[1 + d] / s[0] : 0.0;
      row.velocity[d] = s[0] > 0 ? s[4 + d] / s[0] : 0.0;
    }
  }
}

std::vector<double> RegionTable::pack() const {
  std::vector<double> values;
  values.reserve(rows_.size() * kFieldsPerRegion);
  for (const Region& row : rows_) {
    const double fields[kFieldsPerRegion] = {
        static_cast<double>(row.id), static_cast<double>(row.phase), row.density,
        row.target_volume, row.volume, row.centroid[0], row.centroid[1], row.centroid[2],
        row.velocity[0], row.velocity[1], row.velocity[2], row.divergence_control, 0.0};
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
    row.origin = "checkpoint";
  }
}

}  // namespace mlsls

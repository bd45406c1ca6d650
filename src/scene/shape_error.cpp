// Symmetric difference between a tracked region and an exact shape, and exact boundary
// measures of primitives (shape_error.hpp).
#include "mlsls/scene/shape_error.hpp"

#include <cmath>
#include <limits>

#include "mlsls/core/error.hpp"

namespace mlsls {

double symmetric_difference(const Grid& grid, Vec chi, const SlotView& slots, int region,
                            const ExactShape& exact, int samples_per_axis) {
  const int dim = grid.dim();
  const double h = grid.h();
  const int n = std::max(1, samples_per_axis);
  const int samples_z = dim == 3 ? n : 1;
  const double sample_volume = grid.cell_volume() / (dim == 3 ? n * n * n : n * n);
  // The exact boundary crosses a cell only if it passes within h sqrt(dim) / 2 of its centre.
  const double reach = 0.5 * std::sqrt(static_cast<double>(dim)) * h * (1.0 + 1e-9);
  const PetscScalar* chi_array = nullptr;
  MLSLS_CALL(VecGetArrayRead(chi, &chi_array));
  const CellRange& r = grid.owned();
  double difference = 0.0;
  PetscInt local = 0;
  for (PetscInt k = r.begin[2]; k < r.end[2]; ++k)
    for (PetscInt j = r.begin[1]; j < r.end[1]; ++j)
      for (PetscInt i = r.begin[0]; i < r.end[0]; ++i, ++local) {
        const std::array<double, 3> centre = grid.cell_centre(i, j, k);
        const bool in_chi = std::lround(PetscRealPart(chi_array[local])) == region;
        double cell_phi = 0.0;
        const bool has_slot = find_regional_phi(
            slots.cell(static_cast<int>(i), static_cast<int>(j), static_cast<int>(k)), region,
            &cell_phi);
        const double exact_centre = exact(centre);
        if (!has_slot && std::fabs(exact_centre) >= reach) {
          if (in_chi != (exact_centre < 0)) difference += grid.cell_volume();
          continue;
        }
        // Near an interface: the midpoint rule on n^dim sub-cells.
        long mismatched = 0;
        for (int c = 0; c < samples_z; ++c)
          for (int b = 0; b < n; ++b)
            for (int a = 0; a < n; ++a) {
              std::array<double, 3> x = centre;
              const int index[3] = {a, b, c};
              for (int d = 0; d < dim; ++d) x[d] += h * ((index[d] + 0.5) / n - 0.5);
              double phi = 0.0, gradient[3];
              bool inside = in_chi;
              if (interpolate_regional_phi(slots, region, x.data(), &phi, gradient))
                inside = phi < 0;
              else if (has_slot)
                inside = cell_phi < 0;  // the band's edge: the cell's own value
              if (inside != (exact(x) < 0)) ++mismatched;
            }
        difference += mismatched * sample_volume;
      }
  MLSLS_CALL(VecRestoreArrayRead(chi, &chi_array));
  MPI_Allreduce(MPI_IN_PLACE, &difference, 1, MPI_DOUBLE, MPI_SUM, grid.comm());
  return difference;
}

double sharp_volume(const Grid& grid, Vec chi, const SlotView& slots, int region,
                    int samples_per_axis) {
  // The symmetric difference with the empty shape is the region itself.
  const ExactShape empty = [](const std::array<double, 3>&) {
    return std::numeric_limits<double>::infinity();
  };
  return symmetric_difference(grid, chi, slots, region, empty, samples_per_axis);
}

double boundary_measure(const Primitive& s, int dim) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (s.kind != Primitive::Kind::sphere || s.mode_amplitude != 0.0) return nan;  // no formula
  if (s.cuts.empty()) return dim == 2 ? 2.0 * M_PI * s.radius : 4.0 * M_PI * s.radius * s.radius;
  if (dim != 2) return nan;
  // Strictly inside a cut box: that piece of the circle or of another box's edge is gone.
  auto in_cut = [&](const std::array<double, 3>& x, size_t skip) {
    for (size_t c = 0; c < s.cuts.size(); ++c)
      if (c != skip && box_signed_distance(s.cuts[c].lower, s.cuts[c].upper, x, 2) < 0) return true;
    return false;
  };
  const long samples = 1L << 20;
  double length = 0.0;
  // Arcs of the circle outside every cut.
  long kept = 0;
  for (long m = 0; m < samples; ++m) {
    const double angle = 2.0 * M_PI * (m + 0.5) / samples;
    const std::array<double, 3> x = {s.centre[0] + s.radius * std::cos(angle),
                                     s.centre[1] + s.radius * std::sin(angle), 0.0};
    if (!in_cut(x, s.cuts.size())) ++kept;
  }
  length += 2.0 * M_PI * s.radius * kept / samples;
  // Edges of each cut inside the disk and outside the other cuts.
  for (size_t c = 0; c < s.cuts.size(); ++c) {
    const std::array<double, 3>& lo = s.cuts[c].lower;
    const std::array<double, 3>& hi = s.cuts[c].upper;
    const double corners[4][2] = {{lo[0], lo[1]}, {hi[0], lo[1]}, {hi[0], hi[1]}, {lo[0], hi[1]}};
    for (int e = 0; e < 4; ++e) {
      const double* a = corners[e];
      const double* b = corners[(e + 1) % 4];
      const double edge = std::hypot(b[0] - a[0], b[1] - a[1]);
      const long edge_samples = samples / 4;
      long inside = 0;
      for (long m = 0; m < edge_samples; ++m) {
        const double t = (m + 0.5) / edge_samples;
        const std::array<double, 3> x = {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), 0.0};
        if (std::hypot(x[0] - s.centre[0], x[1] - s.centre[1]) < s.radius && !in_cut(x, c))
          ++inside;
      }
      length += edge * inside / edge_samples;
    }
  }
  return length;
}

ExactShape rotated_shape(const Primitive& primitive, int dim, const std::array<double, 3>& centre,
                         double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return [primitive, dim, centre, c, s](const std::array<double, 3>& x) {
    // x = R(angle) (x0 - centre) + centre, so x0 = R(-angle) (x - centre) + centre.
    std::array<double, 3> x0 = x;
    const double dx = x[0] - centre[0], dy = x[1] - centre[1];
    x0[0] = centre[0] + c * dx + s * dy;
    x0[1] = centre[1] - s * dx + c * dy;
    return primitive.signed_distance(x0, dim);
  };
}

}  // namespace mlsls

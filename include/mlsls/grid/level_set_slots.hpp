// Sparse regional level sets (DESIGN.md section 3): each cell of the narrow band holds a few
// (region, phi_i) slots, never one dense array per region, so memory and cost grow with the
// interface area and not with the number of regions.
//
// Storage: a DMDA with the cell decomposition and 2 * kMaxSlots dofs per cell, laid out as
// [region_0, phi_0, region_1, phi_1, ...]. A slot's region is a region id stored as a double
// (kNoRegion = -1 when empty, then phi = kFarAway). Slots are sorted by phi ascending (the
// most negative, i.e. the region the cell lies deepest in, first), empty slots last.
// 2D uses the first 3 slots, 3D all 4 (slots_for_dimension).
#pragma once

#include <cmath>

#include "mlsls/core/hostdevice.hpp"

namespace mlsls {

constexpr int kMaxSlots = 4;
constexpr int kSlotDofs = 2 * kMaxSlots;
constexpr double kNoRegion = -1.0;
constexpr double kFarAway = 1e30;

MLSLS_INLINE int slots_for_dimension(int dim) {
  return dim == 2 ? 3 : 4;
}

// phi_i of `region` in one cell's slots (a pointer to its kSlotDofs values); false if the
// cell holds no slot for that region.
MLSLS_INLINE bool find_regional_phi(const double* cell, int region, double* phi) {
  for (int s = 0; s < kMaxSlots; ++s) {
    if (cell[2 * s] == static_cast<double>(region)) {
      *phi = cell[2 * s + 1];
      return true;
    }
  }
  return false;
}

MLSLS_INLINE void clear_slots(double* cell) {
  for (int s = 0; s < kMaxSlots; ++s) {
    cell[2 * s] = kNoRegion;
    cell[2 * s + 1] = kFarAway;
  }
}

// Inserts (region, phi) keeping the slots sorted by phi; when all `slots` are full the
// largest phi (the region farthest away) is dropped. Returns false if (region, phi) itself
// was dropped.
MLSLS_INLINE bool insert_slot(double* cell, int slots, int region, double phi) {
  int at = slots;
  for (int s = 0; s < slots; ++s) {
    if (cell[2 * s] == kNoRegion || phi < cell[2 * s + 1]) {
      at = s;
      break;
    }
  }
  if (at == slots) return false;
  for (int s = slots - 1; s > at; --s) {
    cell[2 * s] = cell[2 * (s - 1)];
    cell[2 * s + 1] = cell[2 * (s - 1) + 1];
  }
  cell[2 * at] = static_cast<double>(region);
  cell[2 * at + 1] = phi;
  return true;
}

// Read-only view of the ghosted slot array: cell (i, j, k) starts at
// (((k - start[2]) * size[1] + (j - start[1])) * size[0] + (i - start[0])) * kSlotDofs.
struct SlotView {
  const double* data = nullptr;
  const double* correction = nullptr;  // per cell: the mean m subtracted by the correction
  int dim = 2;
  int start[3] = {0, 0, 0};
  int size[3] = {1, 1, 1};
  double lower[3] = {0, 0, 0};
  double h = 1.0;

  MLSLS_INLINE const double* cell(int i, int j, int k) const {
    return data + ((static_cast<long>(k - start[2]) * size[1] + (j - start[1])) * size[0] +
                   (i - start[0])) *
                      kSlotDofs;
  }
  MLSLS_INLINE bool contains(int i, int j, int k) const {
    return i >= start[0] && i < start[0] + size[0] && j >= start[1] && j < start[1] + size[1] &&
           k >= start[2] && k < start[2] + size[2];
  }
};

// The (bi/tri)linear stencil between cell centres around x: lowest corner cell `base` and
// the weights w of its upper neighbours per direction.
MLSLS_INLINE void cell_centre_stencil(const SlotView& v, const double x[3], int base[3],
                                      double w[3]) {
  for (int d = 0; d < 3; ++d) {
    base[d] = 0;
    w[d] = 0.0;
  }
  for (int d = 0; d < v.dim; ++d) {
    const double s = (x[d] - v.lower[d]) / v.h - 0.5;
    base[d] = static_cast<int>(std::floor(s));
    w[d] = s - base[d];
  }
}

// The overlap/vacuum correction m at x (bilinear/trilinear between cell centres; 0 where it
// was not applied). Moving a particle by m along its normal puts it on the corrected
// phi_i - m = 0 without re-sampling phi_i itself.
MLSLS_INLINE double interpolate_correction(const SlotView& v, const double x[3]) {
  int base[3];
  double w[3];
  cell_centre_stencil(v, x, base, w);
  double value = 0.0;
  const int corners = v.dim == 3 ? 8 : 4;
  for (int c = 0; c < corners; ++c) {
    const int a = c & 1, b = (c >> 1) & 1, e = (c >> 2) & 1;
    int i = base[0] + a, j = base[1] + b, k = base[2] + e;
    if (!v.contains(i, j, k)) continue;
    const double weight =
        (a ? w[0] : 1 - w[0]) * (b ? w[1] : 1 - w[1]) * (v.dim == 3 ? (e ? w[2] : 1 - w[2]) : 1.0);
    value +=
        weight * v.correction[(static_cast<long>(k - v.start[2]) * v.size[1] + (j - v.start[1])) *
                                  v.size[0] +
                              (i - v.start[0])];
  }
  return value;
}

// phi_i and its gradient at x by (bi/tri)linear interpolation between cell centres. False
// when a corner of the stencil holds no slot for the region (x is outside phi_i's band).
MLSLS_INLINE bool interpolate_regional_phi(const SlotView& v, int region, const double x[3],
                                           double* phi, double gradient[3]) {
  int base[3];
  double w[3];
  cell_centre_stencil(v, x, base, w);
  const int corners = v.dim == 3 ? 8 : 4;
  double value = 0.0, g[3] = {0, 0, 0};
  for (int c = 0; c < corners; ++c) {
    const int a = c & 1, b = (c >> 1) & 1, e = (c >> 2) & 1;
    const int i = base[0] + a, j = base[1] + b, k = base[2] + e;
    if (!v.contains(i, j, k)) return false;
    double corner_phi = 0.0;
    if (!find_regional_phi(v.cell(i, j, k), region, &corner_phi)) return false;
    const double wx = a ? w[0] : 1 - w[0], wy = b ? w[1] : 1 - w[1];
    const double wz = v.dim == 3 ? (e ? w[2] : 1 - w[2]) : 1.0;
    value += wx * wy * wz * corner_phi;
    g[0] += (a ? 1.0 : -1.0) * wy * wz * corner_phi / v.h;
    g[1] += wx * (b ? 1.0 : -1.0) * wz * corner_phi / v.h;
    if (v.dim == 3) g[2] += wx * wy * (e ? 1.0 : -1.0) * corner_phi / v.h;
  }
  *phi = value;
  for (int d = 0; d < 3; ++d) gradient[d] = g[d];
  return true;
}

}  // namespace mlsls

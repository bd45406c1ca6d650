#include "mlsls/flow/surface_tension.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "mlsls/core/error.hpp"
#include "mlsls/flow/pressure_projection.hpp"
#include "mlsls/grid/dmda_arrays.hpp"
#include "mlsls/levelset/region_surfaces.hpp"

namespace mlsls {
namespace {

// k of eq. (2): one liquid-gas interface, or a gas-gas film with its two.
double interface_count(Phase a, Phase b) {
  if (a != b) return 1.0;
  return a == Phase::gas ? 2.0 : 0.0;  // two liquids merge (4.2.4): no interface between them
}

template <int Dim>
SurfaceTensionStats jumps(const Grid& grid, const RegionSurfaces& surfaces,
                          const RegionTable& regions, Vec chi, Vec phi, double gamma,
                          double max_curvature, Vec face_jump, bool remove_fit_bias) {
  SurfaceTensionStats stats;
  LocalCopy local_phi(grid.cell_dm(), phi), local_chi(grid.cell_dm(), chi);
  const ArrayBox cells = ghosted_box(grid.cell_dm(), Dim);
  const ArrayBox faces = owned_box(grid.face_dm(), Dim);
  const double h = grid.h();
  // The interface faces first, each with its point x_theta on both regions' fits; then the
  // fits of each region's points in one batch (on the GPU with -mls_backend gpu); then the
  // jumps from the two curvatures.
  constexpr size_t kNoFit = static_cast<size_t>(-1);
  struct InterfaceFace {
    size_t value;         // index of the face's jump in face_jump's array
    double k;             // k of eq. (2)
    size_t fit_a, fit_b;  // x_theta's place in region a's and b's batch, or kNoFit
    long a, b;
  };
  std::vector<InterfaceFace> interface_faces;
  std::vector<std::vector<double>> points(surfaces.region_count());
  auto add_point = [&](long region, const std::array<double, 3>& x) {
    if (region < 0 || region >= surfaces.region_count() || !surfaces.has_particles(region))
      return kNoFit;
    std::vector<double>& list = points[region];
    for (int d = 0; d < Dim; ++d) list.push_back(x[d]);
    return list.size() / Dim - 1;
  };
  PetscScalar* jump = nullptr;
  MLSLS_CALL(VecGetArray(face_jump, &jump));
  PetscInt p[3];
  for (p[2] = faces.start[2]; p[2] < faces.start[2] + faces.size[2]; ++p[2])
    for (p[1] = faces.start[1]; p[1] < faces.start[1] + faces.size[1]; ++p[1])
      for (p[0] = faces.start[0]; p[0] < faces.start[0] + faces.size[0]; ++p[0])
        for (int d = 0; d < Dim; ++d) {
          const size_t value = Dim * faces.index(p) + d;
          jump[value] = 0.0;
          bool off_grid = p[d] == 0 || p[d] == grid.cells()[d];  // wall faces carry none
          for (int e = 0; e < Dim; ++e) off_grid |= e != d && p[e] == grid.cells()[e];
          if (off_grid) continue;
          PetscInt lower[3] = {p[0], p[1], p[2]};
          lower[d] -= 1;
          const PetscInt L = cells.index(lower), U = cells.index(p);
          const long a = std::lround(PetscRealPart(local_chi.values()[L]));
          const long b = std::lround(PetscRealPart(local_chi.values()[U]));
          if (a == b) continue;
          if (a < 0 || b < 0 || a >= static_cast<long>(regions.size()) ||
              b >= static_cast<long>(regions.size()))
            throw RunError("surface_tension_jumps: a face between regions " + std::to_string(a) +
                           " and " + std::to_string(b) + " of a table of " +
                           std::to_string(regions.size()));
          const double k = interface_count(regions[a].phase, regions[b].phase);
          if (k == 0.0) continue;
          ++stats.interface_faces;
          const double theta = lower_side_fraction(PetscRealPart(local_phi.values()[L]),
                                                   PetscRealPart(local_phi.values()[U]));
          std::array<double, 3> x = grid.cell_centre(lower[0], lower[1], lower[2]);
          x[d] += theta * h;
          interface_faces.push_back({value, k, add_point(a, x), add_point(b, x), a, b});
        }
  std::vector<std::vector<mls::SurfaceResult>> fits(points.size());
  for (size_t r = 0; r < points.size(); ++r)
    fits[r] = surfaces.query_batch(static_cast<int>(r), points[r]);
  // In 2D the fit bias's curvature-variation part needs kappa_ss at each fitted foot
  // (without_quadratic_fit_bias): two more fits per foot, in one batch per region. Only on
  // liquid-gas faces: a gas-gas film ends at a junction, where the curvature turns within a
  // fit's support and the series says nothing (taken there too, the settled double bubbles'
  // rims read 3.7% and 4.5% off 120 degrees instead of 1.05% and 1.15%, the four bubbles
  // 3.22% instead of 0.98%).
  std::vector<std::vector<double>> kappa_ss(points.size());
  if (remove_fit_bias && Dim == 2) {
    std::vector<std::vector<char>> liquid_gas(points.size());  // the fit serves such a face
    for (size_t r = 0; r < points.size(); ++r) liquid_gas[r].assign(fits[r].size(), 0);
    for (const InterfaceFace& face : interface_faces) {
      if (face.k != 1.0) continue;
      if (face.fit_a != kNoFit) liquid_gas[face.a][face.fit_a] = 1;
      if (face.fit_b != kNoFit) liquid_gas[face.b][face.fit_b] = 1;
    }
    for (size_t r = 0; r < points.size(); ++r)
      kappa_ss[r] =
          curvatures_along_arc_2d(surfaces, static_cast<int>(r), fits[r], liquid_gas[r], h);
  }
  // Curvature of region r's surface at its point `fit`, when its fit has one.
  auto curvature_of = [&](long region, size_t fit, double* kappa) {
    if (fit == kNoFit) return false;
    const mls::SurfaceResult& sample = fits[region][fit];
    if (!mls::has_surface_geometry(static_cast<mls::SurfaceStatus>(sample.status))) return false;
    *kappa = remove_fit_bias
                 ? without_quadratic_fit_bias(Dim, sample.curvature, surfaces.params().fit_radius,
                                              Dim == 2 ? kappa_ss[region][fit] : 0.0)
                 : sample.curvature;
    return true;
  };
  for (const InterfaceFace& face : interface_faces) {
    double kappa_a = 0.0, kappa_b = 0.0;
    const bool has_a = curvature_of(face.a, face.fit_a, &kappa_a);
    const bool has_b = curvature_of(face.b, face.fit_b, &kappa_b);
    double kappa = 0.0;
    if (has_a && has_b) {
      kappa = 0.5 * (kappa_a - kappa_b);
    } else if (has_a || has_b) {
      kappa = has_a ? kappa_a : -kappa_b;
      ++stats.one_sided;
    } else {
      ++stats.no_curvature;
      continue;
    }
    if (std::fabs(kappa) > max_curvature) {
      // Tighter than the grid resolves: a fit on a few particles at a junction or a
      // pinching tip (measured up to kappa h = 107 where two bubbles met), whose jump
      // would accelerate the gas there to tens of m/s in one step.
      kappa = std::clamp(kappa, -max_curvature, max_curvature);
      ++stats.bounded;
    }
    jump[face.value] = -face.k * gamma * kappa;  // p(upper) - p(lower) = p_b - p_a
  }
  MLSLS_CALL(VecRestoreArray(face_jump, &jump));
  long long counts[4] = {stats.interface_faces, stats.one_sided, stats.no_curvature, stats.bounded};
  MPI_Allreduce(MPI_IN_PLACE, counts, 4, MPI_LONG_LONG, MPI_SUM, grid.comm());
  stats.interface_faces = counts[0];
  stats.one_sided = counts[1];
  stats.no_curvature = counts[2];
  stats.bounded = counts[3];
  return stats;
}

}  // namespace

SurfaceTensionStats surface_tension_jumps(const Grid& grid, const TrackingParameters& tracking,
                                          const Particles& particles, const RegionTable& regions,
                                          Vec chi, Vec phi, double surface_tension,
                                          double max_curvature, Vec face_jump,
                                          bool remove_fit_bias) {
  const RegionSurfaces surfaces(grid, tracking, particles, static_cast<int>(regions.size()));
  return grid.dim() == 2 ? jumps<2>(grid, surfaces, regions, chi, phi, surface_tension,
                                    max_curvature, face_jump, remove_fit_bias)
                         : jumps<3>(grid, surfaces, regions, chi, phi, surface_tension,
                                    max_curvature, face_jump, remove_fit_bias);
}

}  // namespace mlsls

// Signed distance, normal, curvature and metric from a region's particles at a point x_c,
// following the paper's Algorithm 1 (section 4.2.2; its Appendix B is not in our copy of the
// paper, so the sharp-feature adjustment of line 8 is our own, see project.hpp):
//   2  closest particle p (position x_p, normal n_p) within r_cp, else nothing (line 4)
//   6  fit the local quadratic surface at x_p over neighbours with n_p . n_q > 0
//   7  Newton-project x_c onto it -> x_proj
//      (pass 2, MLS proper: refit in the frame of x_proj and its normal, weights centred at
//       x_proj, and project again; the curvature is then read where the fit is centred,
//       which removes the odd-order error of evaluating a quadratic off-centre)
//   8  pull x_proj back into the particle cloud if it left it (constrain_to_particle_cloud)
//   9  normal n_proj and curvature at x_proj
//   10 phi = sign(n_p . (x_c - x_proj)) |x_c - x_proj|  if |x_c - x_proj| < |x_c - x_p|,
//      else sign(n_p . (x_c - x_p)) |x_c - x_p|
// phi > 0 on the side the particle normals point to.
#pragma once

#include "mlsls/core/hostdevice.hpp"
#include "mlsls/mls/cell_list.hpp"
#include "mlsls/mls/fit.hpp"
#include "mlsls/mls/frame.hpp"
#include "mlsls/mls/particle_view.hpp"
#include "mlsls/mls/project.hpp"
#include "mlsls/mls/small_algebra.hpp"

namespace mlsls::mls {

enum class SurfaceStatus : int {
  ok = 0,
  adjusted = 1,              // ok, but the foot was pulled back into the particle cloud
  no_particle_in_range = 2,  // no particle within r_cp (Algorithm 1 line 4): no value
  too_few_neighbours = 3,    // fit impossible: phi from the closest particle (line 13)
  degenerate = 4,            // collinear/coincident neighbours: phi from closest particle
  neighbour_overflow = 5,    // more neighbours than the buffer holds: phi from particle
  not_converged = 6,         // Newton did not converge: values from the last iterate
};

// True when distance, normal and curvature come from a valid fit.
MLSLS_INLINE bool has_surface_geometry(SurfaceStatus status) {
  return status == SurfaceStatus::ok || status == SurfaceStatus::adjusted;
}

// Most neighbours one query may gather (the buffer of indices lives on the stack / in GPU
// local memory, 4 KiB). A 3D curvature fit (r = 3 h, neighbours within 1.25 r, 16 seeds per
// cell) gathers about 490 on a sphere and up to 530 where the surface crowds its particles:
// with 512 the fits at the poles of the 3D mode-2 drop (D/h 12.8) overflowed from t = 0.027
// s, lost their curvature and so their pressure jump, and the drop blew up there.
constexpr int kMaxSurfaceNeighbours = 1024;

// Default MLS kernel radius r_mls in grid cells (r = r_mls h), chosen by `mlsls-bench
// curvature` with particles at spacing h/2: r_mls = 2 meets the height-function curvature
// references (2D 0.89/0.22/0.055 % vs 1.4/0.31/0.076 % at D/h 12.8/25.6/51.2; 3D 1.1/0.28 %
// vs 4.4/0.80 %) and is half as sensitive to position noise as r_mls = 1.5; larger radii
// raise the O((r / R)^2) bias of the quadratic (r_mls = 2.5 reaches 1.39 % at D/h 12.8).
constexpr double kDefaultMlsRadiusCells = 2.0;

struct SurfaceParams {
  double fit_radius = 0.0;        // kernel support r = r_mls * h
  double closest_radius = 0.0;    // r_cp: closest particles farther than this give no value
  int passes = 2;                 // 1: fit at x_p only; 2: refit centred at the first foot
  double min_pivot_ratio = 1e-9;  // degeneracy threshold of the normal equations
  ProjectionParams projection;
};

// Neighbours are gathered once around x_p; the second-pass fit centred at the first foot
// needs every particle within r of that foot, guaranteed when the foot lies within
// (search - 1) r of x_p (triangle inequality).
constexpr double kSearchRadiusFactor = 1.25;

template <int Dim>
struct SurfaceSample {
  double signed_distance;  // phi(x_c) of Algorithm 1
  Vec<Dim> foot;           // x_proj (or x_p when the fit failed)
  Vec<Dim> normal;         // n_proj (or n_p when the fit failed)
  double curvature;        // div n at the foot (0 when the fit failed)
  double metric[3];        // first fundamental form g_ss, g_st, g_tt in the fit frame
  int closest_particle;    // p, or -1
  int neighbours;          // particles gathered within the search radius of x_p
  SurfaceStatus status;
};

namespace detail {

template <int Dim>
MLSLS_INLINE SurfaceSample<Dim> sample_from_particle(const ParticleView& particles, int closest,
                                                     const Vec<Dim>& x, SurfaceStatus status) {
  SurfaceSample<Dim> sample;
  const Vec<Dim> xp = particle_position<Dim>(particles, closest);
  const Vec<Dim> np = particle_normal<Dim>(particles, closest);
  sample.signed_distance = copysign(norm(x - xp), dot(np, x - xp));
  sample.foot = xp;
  sample.normal = np;
  sample.curvature = 0.0;
  sample.metric[0] = 1.0;
  sample.metric[1] = 0.0;
  sample.metric[2] = Dim == 3 ? 1.0 : 0.0;
  sample.closest_particle = closest;
  sample.neighbours = 0;
  sample.status = status;
  return sample;
}

MLSLS_INLINE SurfaceStatus status_of_fit(FitStatus status) {
  return status == FitStatus::too_few_neighbours ? SurfaceStatus::too_few_neighbours
                                                 : SurfaceStatus::degenerate;
}

}  // namespace detail

// Algorithm 1 for one point, given its closest particle and the neighbours of that particle
// (all particles within kSearchRadiusFactor * fit_radius of x_p, in any order).
template <int Dim>
MLSLS_INLINE SurfaceSample<Dim> evaluate_surface(const ParticleView& particles, int closest,
                                                 const int* neighbours, int neighbour_count,
                                                 const Vec<Dim>& x, const SurfaceParams& params) {
  const Vec<Dim> xp = particle_position<Dim>(particles, closest);
  const Vec<Dim> np = particle_normal<Dim>(particles, closest);
  FitParams fit_params;
  fit_params.radius = params.fit_radius;
  fit_params.min_pivot_ratio = params.min_pivot_ratio;

  // Line 6-7: fit at x_p in the frame of n_p, project x.
  HeightFunction<Dim> fit;
  const FitStatus first = fit_height_function(particles, neighbours, neighbour_count,
                                              make_frame(xp, np), fit_params, fit);
  if (first != FitStatus::ok)
    return detail::sample_from_particle(particles, closest, x, detail::status_of_fit(first));
  SurfacePoint<Dim> point = project_onto_height_function(fit, x, params.projection);

  // Second pass: refit in the frame of the foot and its normal.
  const double shift_limit = (kSearchRadiusFactor - 1.0) * params.fit_radius;
  if (params.passes >= 2 && point.converged && norm(point.foot - xp) <= shift_limit) {
    HeightFunction<Dim> refit;
    const FitStatus second =
        fit_height_function(particles, neighbours, neighbour_count,
                            make_frame(point.foot, point.normal), fit_params, refit);
    if (second == FitStatus::ok) {
      fit = refit;
      point = project_onto_height_function(fit, x, params.projection);
    }
  }

  // Line 8-9: keep the foot inside the particle cloud; geometry at the foot.
  point = constrain_to_particle_cloud(fit, point);

  SurfaceSample<Dim> sample;
  const double distance_to_foot = norm(x - point.foot);
  const double distance_to_particle = norm(x - xp);
  if (distance_to_foot < distance_to_particle)  // line 10-14
    sample.signed_distance = copysign(distance_to_foot, dot(np, x - point.foot));
  else
    sample.signed_distance = copysign(distance_to_particle, dot(np, x - xp));
  sample.foot = point.foot;
  sample.normal = point.normal;
  sample.curvature = point.curvature;
  for (int k = 0; k < 3; ++k) sample.metric[k] = point.metric[k];
  sample.closest_particle = closest;
  sample.neighbours = neighbour_count;
  sample.status = !point.converged ? SurfaceStatus::not_converged
                  : point.adjusted ? SurfaceStatus::adjusted
                                   : SurfaceStatus::ok;
  return sample;
}

// Algorithm 1 for one point including the neighbour search on the cell list.
template <int Dim>
MLSLS_INLINE SurfaceSample<Dim> query_surface(const CellListView& cells,
                                              const ParticleView& particles, const Vec<Dim>& x,
                                              const SurfaceParams& params) {
  double closest_distance = 0.0;
  const int closest =
      find_closest_particle(cells, particles, x, params.closest_radius, &closest_distance);
  if (closest < 0) {
    SurfaceSample<Dim> sample;
    sample.signed_distance = 0.0;
    sample.foot = x;
    sample.normal = zero_vector<Dim>();
    sample.curvature = 0.0;
    for (int k = 0; k < 3; ++k) sample.metric[k] = 0.0;
    sample.closest_particle = -1;
    sample.neighbours = 0;
    sample.status = SurfaceStatus::no_particle_in_range;
    return sample;
  }
  int neighbours[kMaxSurfaceNeighbours];
  const Vec<Dim> xp = particle_position<Dim>(particles, closest);
  const int count = gather_neighbours(cells, particles, xp, kSearchRadiusFactor * params.fit_radius,
                                      neighbours, kMaxSurfaceNeighbours);
  if (count > kMaxSurfaceNeighbours) {
    SurfaceSample<Dim> sample =
        detail::sample_from_particle(particles, closest, x, SurfaceStatus::neighbour_overflow);
    sample.neighbours = count;
    return sample;
  }
  return evaluate_surface(particles, closest, neighbours, count, x, params);
}

}  // namespace mlsls::mls

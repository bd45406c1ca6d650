// Unit tests of the MLS surface kernels (no MPI, no PETSc): frames, the SPD solver, fits,
// projection, curvature and signed distance accuracy against the height-function
// references of VALIDATION.md, the cell list, and CPU vs GPU agreement.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "mlsls/mls/batch.hpp"
#include "mlsls/mls/cell_list.hpp"
#include "mlsls/mls/fit.hpp"
#include "mlsls/mls/frame.hpp"
#include "mlsls/mls/gpu.hpp"
#include "mlsls/mls/project.hpp"
#include "mlsls/mls/shapes.hpp"
#include "mlsls/mls/signed_distance.hpp"
#include "mlsls/mls/small_algebra.hpp"

namespace mlsls::mls {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<int> all_indices(int count) {
  std::vector<int> indices(count);
  for (int i = 0; i < count; ++i) indices[i] = i;
  return indices;
}

// ---------------------------------------------------------------------------------------------
// Frames and small algebra

TEST(Frame, OrthonormalRightHandedForManyNormals3D) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> gaussian(0.0, 1.0);
  std::vector<Vec<3>> normals = {{{0, 0, 1}},  {{0, 0, -1}},     {{1, 0, 0}},
                                 {{0, -1, 0}}, {{1e-12, 0, -1}}, {{0, 1e-9, 1}}};
  for (int i = 0; i < 10000; ++i)
    normals.push_back(normalized(Vec<3>{{gaussian(rng), gaussian(rng), gaussian(rng)}}));
  for (Vec<3>& n : normals) {
    n = normalized(n);
    const Frame<3> f = make_frame(Vec<3>{{1, 2, 3}}, n);
    EXPECT_NEAR(norm(f.tangent[0]), 1.0, 1e-14);
    EXPECT_NEAR(norm(f.tangent[1]), 1.0, 1e-14);
    EXPECT_NEAR(dot(f.tangent[0], f.tangent[1]), 0.0, 1e-14);
    EXPECT_NEAR(dot(f.tangent[0], n), 0.0, 1e-14);
    EXPECT_NEAR(dot(f.tangent[1], n), 0.0, 1e-14);
    const Vec<3> c = cross(f.tangent[0], f.tangent[1]);
    EXPECT_NEAR(norm(c - n), 0.0, 1e-14);  // e1 x e2 = n
    const Vec<3> x{{0.3, -1.7, 2.2}};
    EXPECT_NEAR(norm(to_global(f, to_local(f, x)) - x), 0.0, 1e-13);
  }
}

TEST(Frame, OrthonormalRightHanded2D) {
  for (int i = 0; i < 360; ++i) {
    const double angle = 2 * kPi * i / 360.0;
    const Vec<2> n{{std::cos(angle), std::sin(angle)}};
    const Frame<2> f = make_frame(Vec<2>{{0, 0}}, n);
    EXPECT_NEAR(norm(f.tangent[0]), 1.0, 1e-15);
    EXPECT_NEAR(dot(f.tangent[0], n), 0.0, 1e-15);
    EXPECT_NEAR(cross(f.tangent[0], n), 1.0, 1e-15);
  }
}

TEST(SmallAlgebra, SolvesSpdSystemAndFlagsSingular) {
  // A = B^T B + I for a fixed B; solution known.
  double a[4][4] = {{5, 1, 0, 2}, {1, 4, 1, 0}, {0, 1, 3, 1}, {2, 0, 1, 6}};
  const double x_exact[4] = {1, -2, 0.5, 3};
  double b[4];
  for (int i = 0; i < 4; ++i) {
    b[i] = 0;
    for (int j = 0; j < 4; ++j) b[i] += a[i][j] * x_exact[j];
  }
  double x[4];
  double ratio = 0;
  ASSERT_EQ(solve_symmetric_positive_definite<4>(a, b, x, 1e-12, &ratio), SolveStatus::ok);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(x[i], x_exact[i], 1e-13);
  EXPECT_GT(ratio, 0.1);

  double singular[3][3] = {{1, 2, 3}, {2, 4, 6}, {3, 6, 9}};  // rank 1
  const double rhs[3] = {1, 2, 3};
  double y[3] = {0, 0, 0};
  EXPECT_NE(solve_symmetric_positive_definite<3>(singular, rhs, y, 1e-9), SolveStatus::ok);
  double indefinite[2][2] = {{1, 0}, {0, -1}};
  const double rhs2[2] = {1, 1};
  double z[2];
  EXPECT_EQ(solve_symmetric_positive_definite<2>(indefinite, rhs2, z, 1e-9),
            SolveStatus::not_positive_definite);
}

// ---------------------------------------------------------------------------------------------
// Fits

// Particles on the graph of a given height function over a tilted frame.
template <int Dim>
ParticleSet particles_on_quadratic(const Frame<Dim>& frame, const double* c, double extent,
                                   double spacing) {
  ParticleSet set;
  set.dim = Dim;
  const int steps = static_cast<int>(extent / spacing);
  for (int i = -steps; i <= steps; ++i)
    for (int j = Dim == 3 ? -steps : 0; j <= (Dim == 3 ? steps : 0); ++j) {
      const double s = i * spacing + 0.1 * spacing * std::sin(3.0 * i + j);
      const double t = j * spacing + 0.1 * spacing * std::cos(2.0 * i - j);
      Vec<Dim> local;
      Vec<Dim> normal_local;
      if constexpr (Dim == 2) {
        local = Vec<2>{{s, c[0] + c[1] * s + c[2] * s * s}};
        normal_local = normalized(Vec<2>{{-(c[1] + 2 * c[2] * s), 1.0}});
      } else {
        const double w = c[0] + c[1] * s + c[2] * t + c[3] * s * s + c[4] * s * t + c[5] * t * t;
        local = Vec<3>{{s, t, w}};
        normal_local = normalized(
            Vec<3>{{-(c[1] + 2 * c[3] * s + c[4] * t), -(c[2] + c[4] * s + 2 * c[5] * t), 1.0}});
      }
      const Vec<Dim> x = to_global(frame, local);
      const Vec<Dim> n = direction_to_global(frame, normal_local);
      set.add(x.component, n.component);
    }
  return set;
}

TEST(Fit, RecoversQuadratic2D) {
  const Frame<2> frame = make_frame(Vec<2>{{0.3, -0.2}}, normalized(Vec<2>{{0.6, 0.8}}));
  const double c[3] = {0.01, 0.2, -0.15};
  const ParticleSet set = particles_on_quadratic(frame, c, 2.0, 0.5);
  const std::vector<int> neighbours = all_indices(set.size());
  FitParams params;
  params.radius = 2.0;
  HeightFunction<2> fit;
  ASSERT_EQ(fit_height_function(set.view(), neighbours.data(), set.size(), frame, params, fit),
            FitStatus::ok);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(fit.coefficient[k], c[k], 1e-12);
  // kappa = -h'' / (1 + h'^2)^(3/2) at s = 0.4.
  const double s[1] = {0.4};
  const SurfacePoint<2> p = surface_point_at(fit, s);
  const double slope = c[1] + 2 * c[2] * 0.4;
  EXPECT_NEAR(p.curvature, -2 * c[2] / std::pow(1 + slope * slope, 1.5), 1e-12);
  EXPECT_NEAR(p.metric[0], 1 + slope * slope, 1e-12);
}

TEST(Fit, RecoversQuadratic3D) {
  const Frame<3> frame = make_frame(Vec<3>{{1.0, 2.0, -1.0}}, normalized(Vec<3>{{0.2, -0.5, 0.8}}));
  const double c[6] = {-0.02, 0.1, -0.3, 0.2, 0.05, -0.1};
  const ParticleSet set = particles_on_quadratic(frame, c, 2.0, 0.5);
  const std::vector<int> neighbours = all_indices(set.size());
  FitParams params;
  params.radius = 2.0;
  HeightFunction<3> fit;
  ASSERT_EQ(fit_height_function(set.view(), neighbours.data(), set.size(), frame, params, fit),
            FitStatus::ok);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(fit.coefficient[k], c[k], 1e-12);
  const double st[2] = {0.0, 0.0};
  const SurfacePoint<3> p = surface_point_at(fit, st);
  // At the origin: kappa = -[(1+ht^2) hss - 2 hs ht hst + (1+hs^2) htt] / (1+|g|^2)^(3/2)
  const double hs = c[1], ht = c[2], hss = 2 * c[3], hst = c[4], htt = 2 * c[5];
  const double expected = -((1 + ht * ht) * hss - 2 * hs * ht * hst + (1 + hs * hs) * htt) /
                          std::pow(1 + hs * hs + ht * ht, 1.5);
  EXPECT_NEAR(p.curvature, expected, 1e-12);
  EXPECT_NEAR(p.metric[1], hs * ht, 1e-12);
}

TEST(Fit, ReportsTooFewAndDegenerateNeighbourhoods) {
  FitParams params;
  params.radius = 2.0;
  // 2D: two particles cannot determine three coefficients.
  {
    ParticleSet set;
    set.dim = 2;
    const double n[2] = {0, 1};
    const double x0[2] = {0, 0}, x1[2] = {0.5, 0};
    set.add(x0, n);
    set.add(x1, n);
    const std::vector<int> neighbours = all_indices(set.size());
    HeightFunction<2> fit;
    EXPECT_EQ(fit_height_function(set.view(), neighbours.data(), 2,
                                  make_frame(Vec<2>{{0, 0}}, Vec<2>{{0, 1}}), params, fit),
              FitStatus::too_few_neighbours);
  }
  // 3D: many particles on one line are collinear: the quadratic in t is undetermined.
  {
    ParticleSet set;
    set.dim = 3;
    const double n[3] = {0, 0, 1};
    for (int i = -3; i <= 3; ++i) {
      const double x[3] = {0.25 * i, 0, 0.01 * i * i};
      set.add(x, n);
    }
    const std::vector<int> neighbours = all_indices(set.size());
    HeightFunction<3> fit;
    EXPECT_EQ(fit_height_function(set.view(), neighbours.data(), set.size(),
                                  make_frame(Vec<3>{{0, 0, 0}}, Vec<3>{{0, 0, 1}}), params, fit),
              FitStatus::degenerate);
    for (int k = 0; k < 6; ++k) EXPECT_TRUE(std::isfinite(fit.coefficient[k]));
  }
  // Particles whose normals oppose the frame normal are excluded (n_p . n_q > 0).
  {
    ParticleSet set;
    set.dim = 2;
    const double down[2] = {0, -1};
    for (int i = -3; i <= 3; ++i) {
      const double x[2] = {0.5 * i, 0};
      set.add(x, down);
    }
    const std::vector<int> neighbours = all_indices(set.size());
    HeightFunction<2> fit;
    EXPECT_EQ(fit_height_function(set.view(), neighbours.data(), set.size(),
                                  make_frame(Vec<2>{{0, 0}}, Vec<2>{{0, 1}}), params, fit),
              FitStatus::too_few_neighbours);
  }
}

// ---------------------------------------------------------------------------------------------
// Shared accuracy harness: Algorithm 1 at the grid-line crossings x_theta (curvature, normals)
// and at band cell centres (signed distance), h = 1, random centres.

struct Accuracy {
  double rms_curvature = 0;
  double max_curvature = 0;
  double max_normal_angle = 0;
  double max_distance = 0;
  long failures = 0;
};

SurfaceParams default_params(double h) {
  SurfaceParams params;
  params.fit_radius = kDefaultMlsRadiusCells * h;
  params.closest_radius = 5.0 * h;
  return params;
}

std::vector<SurfaceResult> run_queries(int dim, const ParticleSet& particles,
                                       const std::vector<std::array<double, 3>>& points,
                                       const SurfaceParams& params) {
  CellList cells;
  cells.build_around_particles(dim, kSearchRadiusFactor * params.fit_radius, particles.view());
  std::vector<double> coordinate[3];
  for (int d = 0; d < 3; ++d)
    for (const auto& p : points) coordinate[d].push_back(p[d]);
  QueryPoints queries;
  queries.count = static_cast<int>(points.size());
  for (int d = 0; d < dim; ++d) queries.coordinate[d] = coordinate[d].data();
  std::vector<SurfaceResult> results(points.size());
  fit_and_project_batch(dim, cells.view(), particles.view(), queries, params, results.data());
  return results;
}

// Zero position noise (particles exactly on the surface, exact normals), tangential jitter 0.25
// of the spacing h/2: the setting in which the height-function references are asserted.
Accuracy measure(int dim, double d_over_h, double aspect, int samples, std::uint64_t seed,
                 bool with_distance) {
  const double h = 1.0;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const SurfaceParams params = default_params(h);
  const double origin[3] = {0, 0, 0};
  Accuracy accuracy;
  double sum_squared = 0;
  long points = 0;
  for (int sample = 0; sample < samples; ++sample) {
    Ellipsoid shape;
    shape.dim = dim;
    const double factors[3] = {std::sqrt(aspect), 1.0 / std::sqrt(aspect), 1.0};
    for (int d = 0; d < dim; ++d) {
      shape.centre[d] = 2 * d_over_h + uniform(rng);
      shape.semi_axis[d] = 0.5 * d_over_h * h * factors[(d + sample) % dim];
    }
    SamplingOptions sampling;
    sampling.spacing = 0.5 * h;
    sampling.tangential_jitter = 0.25;
    sampling.seed = rng();
    const ParticleSet particles = sample_surface(shape, sampling);

    const auto crossings = grid_line_crossings(shape, h, origin);
    const auto results = run_queries(dim, particles, crossings, params);
    for (std::size_t i = 0; i < crossings.size(); ++i) {
      if (!has_surface_geometry(static_cast<SurfaceStatus>(results[i].status))) {
        ++accuracy.failures;
        continue;
      }
      const double exact = exact_curvature(shape, crossings[i].data());
      const double error = std::fabs(results[i].curvature - exact) / exact;
      sum_squared += error * error;
      accuracy.max_curvature = std::max(accuracy.max_curvature, error);
      double n[3] = {0, 0, 0};
      exact_normal(shape, crossings[i].data(), n);
      double c = 0;
      for (int d = 0; d < dim; ++d) c += n[d] * results[i].normal[d];
      accuracy.max_normal_angle = std::max(accuracy.max_normal_angle, std::acos(std::min(1.0, c)));
      ++points;
    }
    if (with_distance) {  // cells within the 4h band
      const auto centres = cell_centres_in_band(shape, h, origin, 4.0 * h);
      const auto distances = run_queries(dim, particles, centres, params);
      for (std::size_t i = 0; i < centres.size(); ++i) {
        if (!has_surface_geometry(static_cast<SurfaceStatus>(distances[i].status))) {
          ++accuracy.failures;
          continue;
        }
        const double exact = exact_signed_distance(shape, centres[i].data());
        accuracy.max_distance =
            std::max(accuracy.max_distance, std::fabs(distances[i].signed_distance - exact));
      }
    }
  }
  accuracy.rms_curvature = std::sqrt(sum_squared / std::max<long>(points, 1));
  return accuracy;
}

// ---------------------------------------------------------------------------------------------
// Projection

TEST(Project, NewtonFindsClosestPointOnCircleAndSphere) {
  for (int dim : {2, 3}) {
    Ellipsoid shape;
    shape.dim = dim;
    for (int d = 0; d < dim; ++d) {
      shape.centre[d] = 0.3 + 0.1 * d;
      shape.semi_axis[d] = 12.8;
    }
    SamplingOptions sampling;
    sampling.spacing = 0.5;
    const ParticleSet particles = sample_surface(shape, sampling);
    std::vector<std::array<double, 3>> points;
    std::mt19937_64 rng(3);
    std::normal_distribution<double> gaussian(0.0, 1.0);
    std::uniform_real_distribution<double> offset(-3.0, 3.0);
    for (int i = 0; i < 200; ++i) {
      double direction[3] = {gaussian(rng), gaussian(rng), dim == 3 ? gaussian(rng) : 0.0};
      const double length = std::sqrt(direction[0] * direction[0] + direction[1] * direction[1] +
                                      direction[2] * direction[2]);
      const double r = 12.8 + offset(rng);
      std::array<double, 3> p = {0, 0, 0};
      for (int d = 0; d < dim; ++d) p[d] = shape.centre[d] + r * direction[d] / length;
      points.push_back(p);
    }
    const auto results = run_queries(dim, particles, points, default_params(1.0));
    for (std::size_t i = 0; i < points.size(); ++i) {
      ASSERT_TRUE(has_surface_geometry(static_cast<SurfaceStatus>(results[i].status)));
      double foot[3] = {0, 0, 0};
      exact_signed_distance(shape, points[i].data(), foot);
      double error = 0;
      for (int d = 0; d < dim; ++d) error += std::pow(results[i].foot[d] - foot[d], 2);
      EXPECT_LT(std::sqrt(error), 1e-3) << "dim " << dim;  // in units of h
    }
  }
}

TEST(Project, SharpCornerFootIsPulledBackToParticles) {
  // An L-shaped corner: edge y = 0 (x <= 0) with normals +y, edge x = 0 (y < 0) with +x.
  ParticleSet set;
  set.dim = 2;
  for (int i = 0; i <= 12; ++i) {
    const double x[2] = {-0.5 * i, 0.0}, n[2] = {0.0, 1.0};
    set.add(x, n);
  }
  for (int i = 1; i <= 12; ++i) {
    const double x[2] = {0.0, -0.5 * i}, n[2] = {1.0, 0.0};
    set.add(x, n);
  }
  // Query beyond the corner: closest particle is the corner (0, 0) with normal +y; the fit
  // uses the top edge only and the unconstrained foot (1, 0) would leave the particles.
  const std::vector<std::array<double, 3>> points = {{{1.0, 0.2, 0.0}}};
  const auto results = run_queries(2, set, points, default_params(1.0));
  EXPECT_EQ(results[0].status, static_cast<int>(SurfaceStatus::adjusted));
  EXPECT_NEAR(results[0].foot[0], 0.0, 1e-12);
  EXPECT_NEAR(results[0].foot[1], 0.0, 1e-12);
  EXPECT_NEAR(results[0].signed_distance, std::hypot(1.0, 0.2), 1e-12);
}

TEST(SignedDistance, ReportsNoParticleInRange) {
  ParticleSet set;
  set.dim = 2;
  for (int i = 0; i < 10; ++i) {
    const double x[2] = {0.5 * i, 0.0}, n[2] = {0.0, 1.0};
    set.add(x, n);
  }
  const std::vector<std::array<double, 3>> points = {{{2.0, 10.0, 0.0}}};
  const auto results = run_queries(2, set, points, default_params(1.0));
  EXPECT_EQ(results[0].status, static_cast<int>(SurfaceStatus::no_particle_in_range));
  EXPECT_EQ(results[0].closest_particle, -1);
  EXPECT_TRUE(std::isfinite(results[0].signed_distance));
}

// ---------------------------------------------------------------------------------------------
// Curvature accuracy vs the height-function references (Basilisk, random circles/spheres):
// 2D RMS 1.4 %, 0.31 %, 0.076 % at D/h 12.8, 25.6, 51.2; 3D 4.4 %, 0.80 % at 12.8, 25.6;
// observed order >= 1.5; ellipses/ellipsoids within a factor 2 of those figures.
// All with zero position noise (see measure()).

TEST(Curvature, CirclesMeetHeightFunctionReference) {
  const double d_over_h[3] = {12.8, 25.6, 51.2};
  const double reference[3] = {0.014, 0.0031, 0.00076};
  double rms[3];
  for (int i = 0; i < 3; ++i) {
    const Accuracy a = measure(2, d_over_h[i], 1.0, 10, 100 + i, false);
    rms[i] = a.rms_curvature;
    EXPECT_EQ(a.failures, 0);
    EXPECT_LT(a.rms_curvature, reference[i]) << "D/h " << d_over_h[i];
  }
  for (int i = 1; i < 3; ++i) EXPECT_GE(std::log2(rms[i - 1] / rms[i]), 1.5);
}

TEST(Curvature, SpheresMeetHeightFunctionReference) {
  const double d_over_h[2] = {12.8, 25.6};
  const double reference[2] = {0.044, 0.0080};
  double rms[2];
  for (int i = 0; i < 2; ++i) {
    const Accuracy a = measure(3, d_over_h[i], 1.0, 2, 200 + i, false);
    rms[i] = a.rms_curvature;
    EXPECT_EQ(a.failures, 0);
    EXPECT_LT(a.rms_curvature, reference[i]) << "D/h " << d_over_h[i];
  }
  EXPECT_GE(std::log2(rms[0] / rms[1]), 1.5);
}

TEST(Curvature, EllipsesWithinTwiceTheCircleReference) {
  const double d_over_h[3] = {12.8, 25.6, 51.2};
  const double reference[3] = {0.014, 0.0031, 0.00076};
  for (int i = 0; i < 3; ++i) {
    const Accuracy a = measure(2, d_over_h[i], 1.44, 10, 300 + i, false);
    EXPECT_EQ(a.failures, 0);
    EXPECT_LT(a.rms_curvature, 2.0 * reference[i]) << "D/h " << d_over_h[i];
  }
}

TEST(Curvature, EllipsoidsWithinTwiceTheSphereReference) {
  const double d_over_h[2] = {12.8, 25.6};
  const double reference[2] = {0.044, 0.0080};
  for (int i = 0; i < 2; ++i) {
    const Accuracy a = measure(3, d_over_h[i], 1.44, 1, 400 + i, false);
    EXPECT_EQ(a.failures, 0);
    EXPECT_LT(a.rms_curvature, 2.0 * reference[i]) << "D/h " << d_over_h[i];
  }
}

// Signed distance in the 4h band at D/h 25.6: error < 2e-3 h.
TEST(SignedDistance, CircleAndSphereBandErrorBelowBound) {
  for (int dim : {2, 3}) {
    const Accuracy a = measure(dim, 25.6, 1.0, dim == 2 ? 5 : 1, 500 + dim, true);
    EXPECT_EQ(a.failures, 0);
    EXPECT_LT(a.max_distance, 2e-3) << "dim " << dim;
    EXPECT_LT(a.max_normal_angle, 1e-3) << "dim " << dim;
  }
}

// ---------------------------------------------------------------------------------------------
// Cell list against brute force

TEST(CellList, MatchesBruteForce) {
  for (int dim : {2, 3}) {
    std::mt19937_64 rng(11 + dim);
    std::uniform_real_distribution<double> uniform(-3.0, 3.0);
    ParticleSet set;
    set.dim = dim;
    for (int i = 0; i < 2000; ++i) {
      const double x[3] = {uniform(rng), uniform(rng), uniform(rng)};
      const double n[3] = {0, 0, 1};
      set.add(x, n);
    }
    CellList cells;
    // Deliberately too small a grid: outside particles are clamped into boundary cells.
    const double origin[3] = {-2.0, -2.0, -2.0};
    const int counts[3] = {5, 4, 6};
    cells.build(dim, origin, 0.7, counts, set.view());
    std::vector<int> buffer(4000);
    for (int q = 0; q < 200; ++q) {
      const double p[3] = {1.2 * uniform(rng), 1.2 * uniform(rng), 1.2 * uniform(rng)};
      const double radius = 0.9;
      std::vector<int> expected;
      int expected_closest = -1;
      double best = radius * radius;
      for (int i = 0; i < set.size(); ++i) {
        double d2 = 0;
        for (int d = 0; d < dim; ++d) d2 += std::pow(set.position[d][i] - p[d], 2);
        if (d2 <= radius * radius) expected.push_back(i);
        if (d2 <= best && (expected_closest < 0 || d2 < best)) {
          best = d2;
          expected_closest = i;
        }
      }
      int found = 0, closest = -1;
      double distance = 0;
      if (dim == 2) {
        const Vec<2> x{{p[0], p[1]}};
        found = gather_neighbours(cells.view(), set.view(), x, radius, buffer.data(), 4000);
        closest = find_closest_particle(cells.view(), set.view(), x, radius, &distance);
      } else {
        const Vec<3> x{{p[0], p[1], p[2]}};
        found = gather_neighbours(cells.view(), set.view(), x, radius, buffer.data(), 4000);
        closest = find_closest_particle(cells.view(), set.view(), x, radius, &distance);
      }
      std::vector<int> got(buffer.begin(), buffer.begin() + found);
      std::sort(got.begin(), got.end());
      EXPECT_EQ(got, expected);
      EXPECT_EQ(closest, expected_closest);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// CPU vs GPU: same inline functions, results equal to 1e-12 relative.

TEST(Gpu, MatchesCpu) {
#ifndef MLSLS_HAVE_CUDA
  GTEST_SKIP() << "built without CUDA";
#else
  if (!mls_gpu_available()) GTEST_SKIP() << "no CUDA device";
  for (int dim : {2, 3}) {
    Ellipsoid shape;
    shape.dim = dim;
    for (int d = 0; d < dim; ++d) {
      shape.centre[d] = 20.3 + 0.1 * d;
      shape.semi_axis[d] = 6.4 * (1.0 + 0.2 * d);
    }
    SamplingOptions sampling;
    sampling.spacing = 0.5;
    sampling.tangential_jitter = 0.25;
    sampling.normal_noise = 0.01;
    const ParticleSet particles = sample_surface(shape, sampling);
    const double origin[3] = {0, 0, 0};
    const auto points = cell_centres_in_band(shape, 1.0, origin, 4.0);
    const SurfaceParams params = default_params(1.0);
    CellList cells;
    cells.build_around_particles(dim, kSearchRadiusFactor * params.fit_radius, particles.view());
    std::vector<double> coordinate[3];
    for (int d = 0; d < 3; ++d)
      for (const auto& p : points) coordinate[d].push_back(p[d]);
    QueryPoints queries;
    queries.count = static_cast<int>(points.size());
    for (int d = 0; d < dim; ++d) queries.coordinate[d] = coordinate[d].data();
    std::vector<SurfaceResult> cpu(points.size()), gpu(points.size());
    fit_and_project_batch(dim, cells.view(), particles.view(), queries, params, cpu.data());
    fit_and_project_batch_gpu(dim, cells.view(), particles.view(), queries, params, gpu.data());
    auto close = [](double a, double b) {
      return std::fabs(a - b) <= 1e-12 * std::max({1.0, std::fabs(a), std::fabs(b)});
    };
    for (std::size_t i = 0; i < points.size(); ++i) {
      ASSERT_EQ(cpu[i].status, gpu[i].status) << i;
      ASSERT_EQ(cpu[i].closest_particle, gpu[i].closest_particle) << i;
      EXPECT_TRUE(close(cpu[i].signed_distance, gpu[i].signed_distance)) << i;
      EXPECT_TRUE(close(cpu[i].curvature, gpu[i].curvature)) << i;
      for (int d = 0; d < 3; ++d) {
        EXPECT_TRUE(close(cpu[i].normal[d], gpu[i].normal[d])) << i;
        EXPECT_TRUE(close(cpu[i].foot[d], gpu[i].foot[d])) << i;
        EXPECT_TRUE(close(cpu[i].metric[d], gpu[i].metric[d])) << i;
      }
    }
  }
#endif
}

}  // namespace
}  // namespace mlsls::mls

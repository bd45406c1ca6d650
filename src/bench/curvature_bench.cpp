// `mlsls-bench curvature`: MLS curvature / normal / distance accuracy and fit throughput on
// analytic circles, spheres, ellipses and ellipsoids (see curvature_bench.hpp).
#include "mlsls/mls/curvature_bench.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <random>
#include <sstream>
#include <tuple>

#include "mlsls/mls/batch.hpp"
#include "mlsls/mls/cell_list.hpp"
#include "mlsls/mls/gpu.hpp"
#include "mlsls/mls/shapes.hpp"

namespace mlsls::mls {

namespace {

// Accumulated errors of one (dim, shape, D/h, noise) case over all random samples.
struct CaseErrors {
  double sum_squared_relative = 0.0;
  double max_relative = 0.0;
  double max_normal_angle = 0.0;
  double max_distance = 0.0;  // in units of h
  long curvature_points = 0;
  long failed = 0;  // queries without surface geometry
  long particles = 0;
  double query_seconds = 0.0;
  long queries = 0;
};

template <typename T>
bool parse_list(const std::string& text, std::vector<T>& values) {
  values.clear();
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    std::stringstream field(item);
    T value;
    if (!(field >> value)) return false;
    values.push_back(value);
  }
  return !values.empty();
}

template <typename T>
bool parse_value(const std::string& text, T& value) {
  std::stringstream field(text);
  return static_cast<bool>(field >> value) && field.eof();
}

// Random axis-aligned shape with equivalent diameter D = 2 (prod a)^(1/dim) at a random centre
// inside one grid cell (the grid has origin 0 and spacing h).
Ellipsoid random_shape(int dim, bool ellipse, double diameter, double aspect, double h,
                       std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  Ellipsoid shape;
  shape.dim = dim;
  const double radius = 0.5 * diameter;
  for (int d = 0; d < dim; ++d) {
    shape.centre[d] = 2.0 * diameter + h * uniform(rng);
    shape.semi_axis[d] = radius;
  }
  if (ellipse) {
    // Largest / smallest = aspect, product of semi-axes = R^dim; random axis order.
    const double stretch = std::sqrt(aspect);
    double factors[3] = {stretch, 1.0 / stretch, 1.0};
    std::shuffle(factors, factors + dim, rng);
    for (int d = 0; d < dim; ++d) shape.semi_axis[d] = radius * factors[d];
  }
  return shape;
}

double angle_between(const double* a, const double* b, int dim) {
  double c = 0.0;
  for (int d = 0; d < dim; ++d) c += a[d] * b[d];
  return std::acos(std::min(1.0, std::max(-1.0, c)));
}

void run_batch(const std::string& backend, int dim, const CellListView& cells,
               const ParticleView& particles, const QueryPoints& queries,
               const SurfaceParams& params, SurfaceResult* results) {
#ifdef MLSLS_HAVE_CUDA
  if (backend == "gpu") {
    fit_and_project_batch_gpu(dim, cells, particles, queries, params, results);
    return;
  }
#endif
  (void)backend;
  fit_and_project_batch(dim, cells, particles, queries, params, results);
}

// Structure-of-arrays copy of a point list for QueryPoints.
struct QueryStorage {
  std::vector<double> coordinate[3];
  QueryPoints view(int dim) const {
    QueryPoints q;
    q.count = static_cast<int>(coordinate[0].size());
    for (int d = 0; d < dim; ++d) q.coordinate[d] = coordinate[d].data();
    return q;
  }
};

QueryStorage to_storage(const std::vector<std::array<double, 3>>& points) {
  QueryStorage storage;
  for (int d = 0; d < 3; ++d) {
    storage.coordinate[d].reserve(points.size());
    for (const auto& p : points) storage.coordinate[d].push_back(p[d]);
  }
  return storage;
}

CaseErrors run_case(const CurvatureBenchOptions& options, int dim, bool ellipse, double d_over_h,
                    double noise, std::uint64_t seed) {
  const double h = 1.0;  // lengths in units of the grid spacing
  std::mt19937_64 rng(seed);
  SurfaceParams params;
  params.fit_radius = options.r_mls * h;
  params.closest_radius = (options.band_over_h + 1.0) * h;
  params.passes = options.passes;
  const double origin[3] = {0.0, 0.0, 0.0};
  CaseErrors errors;
  const int samples = dim == 2 ? options.samples_2d : options.samples_3d;
  for (int sample = 0; sample < samples; ++sample) {
    const Ellipsoid shape =
        random_shape(dim, ellipse, d_over_h * h, options.ellipse_aspect, h, rng);
    SamplingOptions sampling;
    sampling.spacing = options.spacing_over_h * h;
    sampling.tangential_jitter = options.tangential_jitter;
    sampling.normal_noise = noise * h;
    sampling.seed = rng();
    const ParticleSet particles = sample_surface(shape, sampling);
    errors.particles += particles.size();
    CellList cells;
    cells.build_around_particles(dim, kSearchRadiusFactor * params.fit_radius, particles.view());

    // Curvature and normals at the grid-line crossings x_theta.
    const auto crossings = grid_line_crossings(shape, h, origin);
    const QueryStorage crossing_storage = to_storage(crossings);
    std::vector<SurfaceResult> results(crossings.size());
    const auto start = std::chrono::steady_clock::now();
    run_batch(options.backend, dim, cells.view(), particles.view(), crossing_storage.view(dim),
              params, results.data());
    errors.query_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    errors.queries += static_cast<long>(crossings.size());
    for (std::size_t i = 0; i < crossings.size(); ++i) {
      const SurfaceResult& r = results[i];
      if (!has_surface_geometry(static_cast<SurfaceStatus>(r.status))) {
        ++errors.failed;
        continue;
      }
      const double exact = exact_curvature(shape, crossings[i].data());
      const double relative = std::fabs(r.curvature - exact) / std::fabs(exact);
      errors.sum_squared_relative += relative * relative;
      errors.max_relative = std::max(errors.max_relative, relative);
      double normal[3] = {0, 0, 0};
      exact_normal(shape, crossings[i].data(), normal);
      errors.max_normal_angle =
          std::max(errors.max_normal_angle, angle_between(normal, r.normal, dim));
      ++errors.curvature_points;
    }

    // Signed distance at cell centres in the band.
    const auto centres = cell_centres_in_band(shape, h, origin, options.band_over_h * h);
    const QueryStorage centre_storage = to_storage(centres);
    std::vector<SurfaceResult> distances(centres.size());
    run_batch(options.backend, dim, cells.view(), particles.view(), centre_storage.view(dim),
              params, distances.data());
    for (std::size_t i = 0; i < centres.size(); ++i) {
      if (distances[i].status == static_cast<int>(SurfaceStatus::no_particle_in_range)) {
        ++errors.failed;
        continue;
      }
      const double exact = exact_signed_distance(shape, centres[i].data());
      errors.max_distance =
          std::max(errors.max_distance, std::fabs(distances[i].signed_distance - exact) / h);
    }
  }
  return errors;
}

}  // namespace

bool parse_curvature_bench_args(int argc, const char* const* argv, CurvatureBenchOptions& options,
                                std::string& error) {
  for (int i = 0; i < argc; ++i) {
    std::string key = argv[i];
    if (key == "-table" || key == "-no_table") {
      options.table = key == "-table";
      continue;
    }
    if (key.size() < 2 || key[0] != '-' || i + 1 >= argc) {
      error = "expected -key value, got '" + key + "'";
      return false;
    }
    key = key.substr(1);
    const std::string value = argv[++i];
    bool ok = true;
    if (key == "dims")
      ok = parse_list(value, options.dims);
    else if (key == "d_over_h_2d")
      ok = parse_list(value, options.d_over_h_2d);
    else if (key == "d_over_h_3d")
      ok = parse_list(value, options.d_over_h_3d);
    else if (key == "shapes")
      ok = parse_list(value, options.shapes);
    else if (key == "normal_noise")
      ok = parse_list(value, options.normal_noise);
    else if (key == "tangential_jitter")
      ok = parse_value(value, options.tangential_jitter);
    else if (key == "spacing_over_h")
      ok = parse_value(value, options.spacing_over_h);
    else if (key == "r_mls")
      ok = parse_value(value, options.r_mls);
    else if (key == "passes")
      ok = parse_value(value, options.passes);
    else if (key == "band_over_h")
      ok = parse_value(value, options.band_over_h);
    else if (key == "ellipse_aspect")
      ok = parse_value(value, options.ellipse_aspect);
    else if (key == "samples_2d")
      ok = parse_value(value, options.samples_2d);
    else if (key == "samples_3d")
      ok = parse_value(value, options.samples_3d);
    else if (key == "seed")
      ok = parse_value(value, options.seed);
    else if (key == "backend")
      ok = parse_value(value, options.backend);
    else {
      error = "unknown option -" + key;
      return false;
    }
    if (!ok) {
      error = "bad value '" + value + "' for -" + key;
      return false;
    }
  }
  for (int dim : options.dims)
    if (dim != 2 && dim != 3) {
      error = "dims must be 2 and/or 3";
      return false;
    }
  for (const std::string& shape : options.shapes)
    if (shape != "circle" && shape != "ellipse") {
      error = "shapes must be circle and/or ellipse";
      return false;
    }
  if (options.backend != "cpu" && options.backend != "gpu") {
    error = "backend must be cpu or gpu";
    return false;
  }
  return true;
}

int run_curvature_bench(const CurvatureBenchOptions& options, std::FILE* out) {
  if (options.backend == "gpu" && !mls_gpu_available()) {
    std::fprintf(out, "{\"case\":\"curvature\",\"error\":\"gpu backend unavailable\"}\n");
    return 2;
  }
  struct Row {
    std::string shape;
    int dim;
    double noise;
    double d_over_h;
    double rms;
    double max;
    double normal;
    double distance;
    long particles;
    double fits_per_s;
    long failed;
  };
  std::vector<Row> rows;
  std::uint64_t case_seed = options.seed;
  for (int dim : options.dims)
    for (const std::string& shape_kind : options.shapes)
      for (double noise : options.normal_noise) {
        const bool ellipse = shape_kind == "ellipse";
        const std::string shape =
            ellipse ? (dim == 2 ? "ellipse" : "ellipsoid") : (dim == 2 ? "circle" : "sphere");
        for (double d_over_h : dim == 2 ? options.d_over_h_2d : options.d_over_h_3d) {
          const CaseErrors e = run_case(options, dim, ellipse, d_over_h, noise, case_seed++);
          const double points = std::max<long>(1, e.curvature_points);
          const double rms = std::sqrt(e.sum_squared_relative / points);
          const double fits_per_s = e.query_seconds > 0 ? e.queries / e.query_seconds : 0.0;
          std::fprintf(out,
                       "{\"case\":\"curvature\",\"shape\":\"%s\",\"dim\":%d,\"D_over_h\":%g,"
                       "\"noise_over_h\":%g,\"jitter\":%g,\"r_mls\":%g,\"passes\":%d,"
                       "\"query_points\":\"grid_line_crossings\",\"rms_rel_err\":%.4e,"
                       "\"max_rel_err\":%.4e,\"normal_err\":%.4e,\"distance_err\":%.4e,"
                       "\"particles\":%ld,\"queries\":%ld,\"failed\":%ld,\"time_s\":%.4e,"
                       "\"fits_per_s\":%.4e,\"backend\":\"%s\"}\n",
                       shape.c_str(), dim, d_over_h, noise, options.tangential_jitter,
                       options.r_mls, options.passes, rms, e.max_relative, e.max_normal_angle,
                       e.max_distance, e.particles, e.queries, e.failed, e.query_seconds,
                       fits_per_s, options.backend.c_str());
          rows.push_back({shape, dim, noise, d_over_h, rms, e.max_relative, e.max_normal_angle,
                          e.max_distance, e.particles, fits_per_s, e.failed});
        }
      }
  // Observed order between successive resolutions of the same series.
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const Row& a = rows[i - 1];
    const Row& b = rows[i];
    if (a.shape != b.shape || a.noise != b.noise || a.dim != b.dim) continue;
    const double order = std::log(a.rms / b.rms) / std::log(b.d_over_h / a.d_over_h);
    std::fprintf(out,
                 "{\"case\":\"curvature_order\",\"shape\":\"%s\",\"dim\":%d,\"noise_over_h\":%g,"
                 "\"D_over_h\":[%g,%g],\"order\":%.3f}\n",
                 a.shape.c_str(), a.dim, a.noise, a.d_over_h, b.d_over_h, order);
  }
  if (options.table) {
    std::fprintf(out, "# %-9s %3s %6s %7s %10s %10s %6s %10s %10s %10s %9s %9s\n", "shape", "dim",
                 "noise", "D/h", "rms_rel", "max_rel", "order", "normal_rad", "dist/h", "particles",
                 "fits/s", "failed");
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const Row& r = rows[i];
      char order[16] = "     -";
      if (i > 0 && rows[i - 1].shape == r.shape && rows[i - 1].noise == r.noise &&
          rows[i - 1].dim == r.dim)
        std::snprintf(
            order, sizeof order, "%6.2f",
            std::log(rows[i - 1].rms / r.rms) / std::log(r.d_over_h / rows[i - 1].d_over_h));
      std::fprintf(out, "# %-9s %3d %6.3f %7.1f %10.3e %10.3e %6s %10.3e %10.3e %10ld %9.3e %9ld\n",
                   r.shape.c_str(), r.dim, r.noise, r.d_over_h, r.rms, r.max, order, r.normal,
                   r.distance, r.particles, r.fits_per_s, r.failed);
    }
  }
  return 0;
}

}  // namespace mlsls::mls

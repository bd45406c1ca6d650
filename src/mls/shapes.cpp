// Analytic ellipses/ellipsoids: sampling, exact geometry, grid crossings (see shapes.hpp).
#include "mlsls/mls/shapes.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace mlsls::mls {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Implicit function F = sum ((x - c) / a)^2 - 1, gradient 2 (x - c) / a^2, Hessian 2 / a^2.
void implicit_gradient(const Ellipsoid& shape, const double* x, double* gradient) {
  for (int d = 0; d < shape.dim; ++d)
    gradient[d] = 2.0 * (x[d] - shape.centre[d]) / (shape.semi_axis[d] * shape.semi_axis[d]);
}

double implicit_value(const Ellipsoid& shape, const double* x) {
  double sum = 0.0;
  for (int d = 0; d < shape.dim; ++d) {
    const double u = (x[d] - shape.centre[d]) / shape.semi_axis[d];
    sum += u * u;
  }
  return sum - 1.0;
}

// Uniformly random rotation matrix from a random unit quaternion (Shoemake 1992).
void random_rotation(std::mt19937_64& rng, double (&rotation)[3][3]) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double u1 = uniform(rng), u2 = uniform(rng), u3 = uniform(rng);
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  const double w = a * std::sin(2 * kPi * u2), x = a * std::cos(2 * kPi * u2);
  const double y = b * std::sin(2 * kPi * u3), z = b * std::cos(2 * kPi * u3);
  const double m[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
                          {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
                          {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) rotation[i][j] = m[i][j];
}

// Adds the particle at parameter point u (2D: unit circle, 3D: unit sphere), mapped to the
// ellipsoid x = c + a u, with its exact normal and an optional normal offset.
void add_mapped_particle(const Ellipsoid& shape, const double* u, double offset, ParticleSet& set) {
  double x[3] = {0, 0, 0}, n[3] = {0, 0, 0};
  for (int d = 0; d < shape.dim; ++d) x[d] = shape.centre[d] + shape.semi_axis[d] * u[d];
  exact_normal(shape, x, n);
  for (int d = 0; d < shape.dim; ++d) x[d] += offset * n[d];
  set.add(x, n);
}

ParticleSet sample_ellipse(const Ellipsoid& shape, const SamplingOptions& options,
                           std::mt19937_64& rng) {
  const double a = shape.semi_axis[0], b = shape.semi_axis[1];
  // Arc length s(theta) of (a cos theta, b sin theta) by the trapezoidal rule on a fine table.
  const int table =
      std::max(4096, static_cast<int>(64.0 * 2 * kPi * std::max(a, b) / options.spacing));
  std::vector<double> arc(table + 1, 0.0);
  auto speed = [&](double theta) { return std::hypot(a * std::sin(theta), b * std::cos(theta)); };
  const double step = 2 * kPi / table;
  for (int k = 0; k < table; ++k)
    arc[k + 1] = arc[k] + 0.5 * step * (speed(k * step) + speed((k + 1) * step));
  const double perimeter = arc[table];
  const int count = std::max(8, static_cast<int>(std::ceil(perimeter / options.spacing)));
  const double arc_step = perimeter / count;

  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> gaussian(0.0, 1.0);
  const double phase = uniform(rng);
  ParticleSet set;
  set.dim = 2;
  for (int k = 0; k < count; ++k) {
    const double jitter = options.tangential_jitter * (2.0 * uniform(rng) - 1.0);
    double s = std::fmod((k + phase + jitter) * arc_step + perimeter, perimeter);
    const int cell =
        static_cast<int>(std::upper_bound(arc.begin(), arc.end(), s) - arc.begin()) - 1;
    const int i = std::min(std::max(cell, 0), table - 1);
    const double theta = (i + (s - arc[i]) / (arc[i + 1] - arc[i])) * step;
    const double u[2] = {std::cos(theta), std::sin(theta)};
    const double offset = options.normal_noise > 0.0 ? options.normal_noise * gaussian(rng) : 0.0;
    add_mapped_particle(shape, u, offset, set);
  }
  return set;
}

ParticleSet sample_ellipsoid(const Ellipsoid& shape, const SamplingOptions& options,
                             std::mt19937_64& rng) {
  const double largest = std::max({shape.semi_axis[0], shape.semi_axis[1], shape.semi_axis[2]});
  // Hexagonal lattice of spacing d covers (sqrt(3) / 2) d^2 per point.
  const double area_per_point = 0.5 * std::sqrt(3.0) * options.spacing * options.spacing;
  const int count =
      std::max(32, static_cast<int>(std::ceil(4 * kPi * largest * largest / area_per_point)));
  double rotation[3][3];
  random_rotation(rng, rotation);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> gaussian(0.0, 1.0);
  const double golden_angle = kPi * (3.0 - std::sqrt(5.0));
  const double jitter_angle = options.tangential_jitter * options.spacing / largest;
  ParticleSet set;
  set.dim = 3;
  for (int k = 0; k < count; ++k) {
    // Fibonacci lattice point on the unit sphere, rotated.
    const double z = 1.0 - (2.0 * k + 1.0) / count;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double p[3] = {r * std::cos(k * golden_angle), r * std::sin(k * golden_angle), z};
    double u[3];
    for (int i = 0; i < 3; ++i)
      u[i] = rotation[i][0] * p[0] + rotation[i][1] * p[1] + rotation[i][2] * p[2];
    if (jitter_angle > 0.0) {  // random tangential shift, then back onto the sphere
      double shift[3];
      for (double& s : shift) s = jitter_angle * (2.0 * uniform(rng) - 1.0);
      const double radial = shift[0] * u[0] + shift[1] * u[1] + shift[2] * u[2];
      double length = 0.0;
      for (int i = 0; i < 3; ++i) {
        u[i] += shift[i] - radial * u[i];
        length += u[i] * u[i];
      }
      length = std::sqrt(length);
      for (double& c : u) c /= length;
    }
    const double offset = options.normal_noise > 0.0 ? options.normal_noise * gaussian(rng) : 0.0;
    add_mapped_particle(shape, u, offset, set);
  }
  return set;
}

}  // namespace

ParticleView ParticleSet::view() const {
  ParticleView v;
  v.count = size();
  for (int d = 0; d < dim; ++d) {
    v.position[d] = position[d].data();
    v.normal[d] = normal[d].data();
  }
  return v;
}

void ParticleSet::add(const double* x, const double* n) {
  for (int d = 0; d < dim; ++d) {
    position[d].push_back(x[d]);
    normal[d].push_back(n[d]);
  }
}

ParticleSet sample_surface(const Ellipsoid& shape, const SamplingOptions& options) {
  if (shape.dim != 2 && shape.dim != 3) throw std::invalid_argument("sample_surface: dim");
  if (!(options.spacing > 0.0)) throw std::invalid_argument("sample_surface: spacing");
  std::mt19937_64 rng(options.seed);
  return shape.dim == 2 ? sample_ellipse(shape, options, rng)
                        : sample_ellipsoid(shape, options, rng);
}

void exact_normal(const Ellipsoid& shape, const double* x, double* normal) {
  double g[3] = {0, 0, 0};
  implicit_gradient(shape, x, g);
  const double length = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  for (int d = 0; d < shape.dim; ++d) normal[d] = g[d] / length;
}

// kappa = div(grad F / |grad F|) = (|g|^2 tr H - g^T H g) / |g|^3 with H = diag(2 / a^2).
double exact_curvature(const Ellipsoid& shape, const double* x) {
  double g[3] = {0, 0, 0};
  implicit_gradient(shape, x, g);
  double g2 = 0.0, trace = 0.0, ghg = 0.0;
  for (int d = 0; d < shape.dim; ++d) {
    const double hdd = 2.0 / (shape.semi_axis[d] * shape.semi_axis[d]);
    g2 += g[d] * g[d];
    trace += hdd;
    ghg += g[d] * hdd * g[d];
  }
  return (g2 * trace - ghg) / (g2 * std::sqrt(g2));
}

// Closest point on the ellipsoid: by symmetry work with y = |x - c| >= 0; the foot is
// z_d = a_d^2 y_d / (t + a_d^2) where t > -min a^2 is the root of the decreasing function
// G(t) = sum (a_d y_d / (t + a_d^2))^2 - 1 (Eberly, "Distance from a point to an ellipse, an
// ellipsoid, or a hyperellipsoid"), found by bisection to round-off.
double exact_signed_distance(const Ellipsoid& shape, const double* x, double* foot) {
  const int dim = shape.dim;
  double y[3] = {0, 0, 0}, a[3] = {1, 1, 1};
  bool sphere = true;
  for (int d = 0; d < dim; ++d) {
    y[d] = std::fabs(x[d] - shape.centre[d]);
    a[d] = shape.semi_axis[d];
    sphere = sphere && a[d] == a[0];
  }
  double z[3] = {0, 0, 0};
  if (sphere) {
    const double r = std::sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2]);
    for (int d = 0; d < dim; ++d) z[d] = r > 0.0 ? a[0] * y[d] / r : (d == 0 ? a[0] : 0.0);
  } else {
    double min_a2 = a[0] * a[0], max_a = a[0], y_norm = 0.0;
    for (int d = 0; d < dim; ++d) {
      min_a2 = std::min(min_a2, a[d] * a[d]);
      max_a = std::max(max_a, a[d]);
      y_norm += y[d] * y[d];
    }
    auto g = [&](double t) {
      double sum = 0.0;
      for (int d = 0; d < dim; ++d) {
        const double r = a[d] * y[d] / (t + a[d] * a[d]);
        sum += r * r;
      }
      return sum - 1.0;
    };
    double low = -min_a2, high = max_a * std::sqrt(y_norm) + max_a * max_a;
    for (int iteration = 0; iteration < 2000; ++iteration) {
      const double middle = 0.5 * (low + high);
      if (middle <= low || middle >= high) break;
      (g(middle) > 0.0 ? low : high) = middle;
    }
    const double t = 0.5 * (low + high);
    for (int d = 0; d < dim; ++d) z[d] = a[d] * a[d] * y[d] / (t + a[d] * a[d]);
  }
  double distance = 0.0;
  for (int d = 0; d < dim; ++d) distance += (y[d] - z[d]) * (y[d] - z[d]);
  distance = std::sqrt(distance);
  if (foot) {
    for (int d = 0; d < dim; ++d)
      foot[d] = shape.centre[d] + std::copysign(z[d], x[d] - shape.centre[d]);
  }
  return implicit_value(shape, x) < 0.0 ? -distance : distance;
}

std::vector<std::array<double, 3>> grid_line_crossings(const Ellipsoid& shape, double spacing,
                                                       const double* origin) {
  const int dim = shape.dim;
  std::vector<std::array<double, 3>> points;
  // Index range of cell centres origin + (i + 1/2) h inside [c - a, c + a] along direction e.
  auto first = [&](int e) {
    return static_cast<int>(
        std::ceil((shape.centre[e] - shape.semi_axis[e] - origin[e]) / spacing - 0.5));
  };
  auto last = [&](int e) {
    return static_cast<int>(
        std::floor((shape.centre[e] + shape.semi_axis[e] - origin[e]) / spacing - 0.5));
  };
  for (int d = 0; d < dim; ++d) {  // lines parallel to axis d
    const int e1 = (d + 1) % dim, e2 = (d + 2) % dim;
    const int k_first = dim == 3 ? first(e2) : 0, k_last = dim == 3 ? last(e2) : 0;
    for (int j = first(e1); j <= last(e1); ++j)
      for (int k = k_first; k <= k_last; ++k) {
        std::array<double, 3> p = {0, 0, 0};
        p[e1] = origin[e1] + (j + 0.5) * spacing;
        double rest = 1.0;
        const double u1 = (p[e1] - shape.centre[e1]) / shape.semi_axis[e1];
        rest -= u1 * u1;
        if (dim == 3) {
          p[e2] = origin[e2] + (k + 0.5) * spacing;
          const double u2 = (p[e2] - shape.centre[e2]) / shape.semi_axis[e2];
          rest -= u2 * u2;
        }
        if (!(rest > 0.0)) continue;
        for (double side : {-1.0, 1.0}) {
          p[d] = shape.centre[d] + side * shape.semi_axis[d] * std::sqrt(rest);
          points.push_back(p);
        }
      }
  }
  return points;
}

std::vector<std::array<double, 3>> cell_centres_in_band(const Ellipsoid& shape, double spacing,
                                                        const double* origin, double band) {
  const int dim = shape.dim;
  int low[3] = {0, 0, 0}, high[3] = {0, 0, 0};
  for (int d = 0; d < dim; ++d) {
    const double reach = shape.semi_axis[d] + band;
    low[d] = static_cast<int>(std::floor((shape.centre[d] - reach - origin[d]) / spacing));
    high[d] = static_cast<int>(std::ceil((shape.centre[d] + reach - origin[d]) / spacing));
  }
  std::vector<std::array<double, 3>> points;
  for (int k = low[2]; k <= high[2]; ++k)
    for (int j = low[1]; j <= high[1]; ++j)
      for (int i = low[0]; i <= high[0]; ++i) {
        const int index[3] = {i, j, k};
        std::array<double, 3> p = {0, 0, 0};
        for (int d = 0; d < dim; ++d) p[d] = origin[d] + (index[d] + 0.5) * spacing;
        if (std::fabs(exact_signed_distance(shape, p.data())) < band) points.push_back(p);
      }
  return points;
}

}  // namespace mlsls::mls

// 3D films, Plateau borders and sphere fits from the particles (film_geometry_3d.hpp).
#include "mlsls/levelset/film_geometry_3d.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <set>
#include <unordered_map>

#include "mlsls/core/error.hpp"
#include "mlsls/levelset/film_geometry.hpp"

namespace mlsls {

namespace {

constexpr double kBorderSpacing = 3.0;  // cells between samples along a border
constexpr double kVertexClear = 4.0;    // cells kept from where four regions meet
constexpr double kTangentRadius = 3.0;  // cells: corners that give a sample's tangent
constexpr double kSlab = 0.75;          // cells: film points either side of the plane across (1.5 h bent
                                        // the exact rim's projected films by 0.6 degrees)
constexpr double kNormalWindow = 6.0;  // cells: film points whose plane gives its normal
constexpr double kWindow = 10.0;        // cells: film points near a sample (films_meet fits to 8)
constexpr double kRimClear = 3.0;       // cells: fit_film_sphere leaves out points near borders

double distance(const Point3& a, const Point3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

Eigen::Vector3d vec(const Point3& x) { return {x[0], x[1], x[2]}; }

// Points binned by the cell they lie in, for searches within a cell size.
class PointBins3D {
 public:
  PointBins3D(const std::vector<Point3>& points, const InterfaceSnapshot3D& s)
      : points_(points), s_(s) {
    for (size_t p = 0; p < points.size(); ++p) bins_[key(cell(points[p]))].push_back(p);
  }
  // True when some point lies within r (<= h) of x.
  bool any_within(const Point3& x, double r) const {
    const std::array<long, 3> c = cell(x);
    for (long dk = -1; dk <= 1; ++dk)
      for (long dj = -1; dj <= 1; ++dj)
        for (long di = -1; di <= 1; ++di) {
          const auto found = bins_.find(key({c[0] + di, c[1] + dj, c[2] + dk}));
          if (found == bins_.end()) continue;
          for (size_t p : found->second)
            if (distance(points_[p], x) < r) return true;
        }
    return false;
  }

 private:
  std::array<long, 3> cell(const Point3& x) const {
    std::array<long, 3> c;
    for (int a = 0; a < 3; ++a) c[a] = static_cast<long>(std::floor((x[a] - s_.lower[a]) / s_.h));
    return c;
  }
  static long long key(const std::array<long, 3>& c) {
    return ((static_cast<long long>(c[2]) + 4096) << 42) + ((static_cast<long long>(c[1]) + 4096) << 21) +
           (c[0] + 4096);
  }
  const std::vector<Point3>& points_;
  const InterfaceSnapshot3D& s_;
  std::unordered_map<long long, std::vector<size_t>> bins_;
};

std::vector<Point3> points_of(const InterfaceSnapshot3D& s, int region) {
  std::vector<Point3> points;
  for (size_t p = 0; p < s.point.size(); ++p)
    if (s.region[p] == region) points.push_back(s.point[p]);
  return points;
}

std::vector<Point3> both_sides(const InterfaceSnapshot3D& s, int a, int b) {
  std::vector<Point3> points = film_points(s, a, b), other = film_points(s, b, a);
  points.insert(points.end(), other.begin(), other.end());
  return points;
}

}  // namespace

InterfaceSnapshot3D gather_interfaces_3d(const Grid& grid, Vec chi, const Particles& particles) {
  if (grid.dim() != 3) throw InputError("film geometry: gather_interfaces_3d needs a 3D grid");
  InterfaceSnapshot3D s;
  s.h = grid.h();
  for (int a = 0; a < 3; ++a) {
    s.lower[a] = grid.lower()[a];
    s.cells[a] = grid.cells()[a];
  }
  gather_chi_and_particles(grid, chi, particles, s.chi, s.point, s.region);
  return s;
}

std::vector<Point3> film_points(const InterfaceSnapshot3D& s, int a, int b) {
  const std::vector<Point3> others = points_of(s, b);
  const PointBins3D bins(others, s);
  std::vector<Point3> film;
  for (const Point3& x : points_of(s, a))
    if (bins.any_within(x, 0.5 * s.h)) film.push_back(x);
  return film;
}

std::vector<BorderCorner> border_corners(const InterfaceSnapshot3D& s) {
  const PetscInt nx = s.cells[0], ny = s.cells[1], nz = s.cells[2];
  auto chi = [&](PetscInt i, PetscInt j, PetscInt k) { return s.chi[(k * ny + j) * nx + i]; };
  std::vector<BorderCorner> corners;
  for (PetscInt k = 0; k + 1 < nz; ++k)
    for (PetscInt j = 0; j + 1 < ny; ++j)
      for (PetscInt i = 0; i + 1 < nx; ++i) {
        int block[8];
        for (int c = 0; c < 8; ++c) block[c] = chi(i + (c & 1), j + (c >> 1 & 1), k + (c >> 2));
        // Most blocks hold one region: leave them before building the set.
        if (std::all_of(block + 1, block + 8, [&](int r) { return r == block[0]; })) continue;
        const std::set<int> present(block, block + 8);
        if (present.size() < 3) continue;
        BorderCorner corner{{s.lower[0] + (i + 1) * s.h, s.lower[1] + (j + 1) * s.h,
                             s.lower[2] + (k + 1) * s.h},
                            {-1, -1, -1}};
        if (present.size() == 3) std::copy(present.begin(), present.end(), corner.regions.begin());
        corners.push_back(corner);
      }
  return corners;
}

std::vector<BorderSample> plateau_border_samples(const InterfaceSnapshot3D& s) {
  return plateau_border_samples(s, border_corners(s));
}

std::vector<BorderSample> plateau_border_samples(const InterfaceSnapshot3D& s,
                                                 const std::vector<BorderCorner>& corners) {
  std::vector<Point3> vertices;
  std::map<std::array<int, 3>, std::vector<Point3>> borders;
  for (const BorderCorner& c : corners) {
    if (c.regions[0] < 0)
      vertices.push_back(c.point);
    else
      borders[c.regions].push_back(c.point);
  }
  std::map<std::pair<int, int>, std::vector<Point3>> films;  // both sides of each film
  auto film = [&](int a, int b) -> const std::vector<Point3>& {
    auto found = films.find({a, b});
    if (found == films.end()) found = films.emplace(std::make_pair(a, b), both_sides(s, a, b)).first;
    return found->second;
  };

  std::vector<BorderSample> samples;
  for (const auto& [r, line] : borders) {
    std::vector<Point3> taken;
    for (const Point3& corner : line) {
      bool clear = true;
      for (const Point3& v : vertices) clear = clear && distance(corner, v) >= kVertexClear * s.h;
      for (const Point3& t : taken) clear = clear && distance(corner, t) >= kBorderSpacing * s.h;
      if (!clear) continue;
      taken.push_back(corner);
      // The border's direction: the principal axis of the corners near this one.
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      std::vector<Eigen::Vector3d> near;
      for (const Point3& x : line)
        if (distance(x, corner) <= kTangentRadius * s.h) near.push_back(vec(x)), mean += vec(x);
      if (near.size() < 3) continue;
      mean /= static_cast<double>(near.size());
      Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
      for (const Eigen::Vector3d& x : near) covariance += (x - mean) * (x - mean).transpose();
      Eigen::Vector3d t =
          Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(covariance).eigenvectors().col(2);
      // The corners step along the lattice, which tilts that axis by several degrees; the
      // border lies in every film, so t is refined to the direction most nearly normal to
      // the three films' normals (planes fitted to each film's points 0.75 h to 6 h from the
      // border, within 6 h of the sample).
      const std::array<std::pair<int, int>, 3> pairs = {
          std::make_pair(r[0], r[1]), std::make_pair(r[1], r[2]), std::make_pair(r[0], r[2])};
      Eigen::Matrix3d normals = Eigen::Matrix3d::Zero();
      for (int f = 0; f < 3; ++f) {
        Eigen::Vector3d film_mean = Eigen::Vector3d::Zero();
        std::vector<Eigen::Vector3d> near_film;
        for (const Point3& x : film(pairs[f].first, pairs[f].second)) {
          const Eigen::Vector3d d = vec(x) - mean;
          const double across = (d - d.dot(t) * t).norm();
          if (across < kSlab * s.h || d.norm() > kNormalWindow * s.h) continue;
          near_film.push_back(vec(x));
          film_mean += vec(x);
        }
        if (near_film.size() < 6) continue;
        film_mean /= static_cast<double>(near_film.size());
        Eigen::Matrix3d spread = Eigen::Matrix3d::Zero();
        for (const Eigen::Vector3d& x : near_film) spread += (x - film_mean) * (x - film_mean).transpose();
        const Eigen::Vector3d n =
            Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(spread).eigenvectors().col(0);
        normals += n * n.transpose();
      }
      const Eigen::Vector3d refined =
          Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(normals).eigenvectors().col(0);
      if (normals.trace() > 2.5) t = refined;  // all three films fitted
      // A basis (e1, e2) of the plane across the border.
      const Eigen::Vector3d e1 = t.unitOrthogonal(), e2 = t.cross(e1);
      // Each film's points near the plane, projected on it.
      std::array<std::vector<std::array<double, 2>>, 3> cut;
      for (int f = 0; f < 3; ++f)
        for (const Point3& x : film(pairs[f].first, pairs[f].second)) {
          const Eigen::Vector3d d = vec(x) - mean;
          if (std::fabs(d.dot(t)) >= kSlab * s.h || d.norm() >= kWindow * s.h) continue;
          cut[f].push_back({d.dot(e1), d.dot(e2)});
        }
      std::array<double, 2> centre = {0.0, 0.0};
      BorderSample sample;
      sample.regions = r;
      if (!films_meet({&cut[0], &cut[1], &cut[2]}, s.h, centre, sample.angle_degrees)) continue;
      const Eigen::Vector3d at = mean + centre[0] * e1 + centre[1] * e2;
      sample.point = {at[0], at[1], at[2]};
      sample.tangent = {t[0], t[1], t[2]};
      samples.push_back(sample);
    }
  }
  return samples;
}

SphereFit fit_sphere(const std::vector<Point3>& points) {
  SphereFit fit;
  fit.points = points.size();
  if (points.size() < 4) return fit;
  // Pratt: A |x|^2 + B . x + D = 0 minimising the algebraic residual subject to
  // |B|^2 - 4 A D = 1, in coordinates about the points' mean scaled to unit spread. A plane
  // is A = 0, so a flat wall reads curvature 2 A = 0 instead of an ill-posed centre.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Point3& x : points) mean += vec(x) / static_cast<double>(points.size());
  double spread = 0.0;
  for (const Point3& x : points) spread = std::max(spread, (vec(x) - mean).norm());
  using Matrix5d = Eigen::Matrix<double, 5, 5>;
  using Vector5d = Eigen::Matrix<double, 5, 1>;
  Matrix5d m = Matrix5d::Zero();
  for (const Point3& x : points) {
    const Eigen::Vector3d u = (vec(x) - mean) / spread;
    Vector5d row;
    row << u.squaredNorm(), u[0], u[1], u[2], 1.0;
    m += row * row.transpose();
  }
  Matrix5d n = Matrix5d::Zero();
  n(0, 4) = n(4, 0) = -2.0;
  n(1, 1) = n(2, 2) = n(3, 3) = 1.0;
  const Eigen::EigenSolver<Matrix5d> eigen(n.inverse() * m);
  double best = INFINITY;
  Vector5d c = Vector5d::Zero();
  for (int k = 0; k < 5; ++k) {
    if (std::fabs(eigen.eigenvalues()[k].imag()) > 1e-12) continue;
    const Vector5d v = eigen.eigenvectors().col(k).real();
    const double constraint = v.dot(n * v);
    if (!(constraint > 0)) continue;
    const double residual = v.dot(m * v) / constraint;
    if (residual < best) best = residual, c = v / std::sqrt(constraint);
  }
  fit.curvature = 2.0 * std::fabs(c[0]) / spread;
  if (fit.curvature * spread < 1e-9) {  // a plane: B . u + D = 0, |B| = 1
    fit.radius = INFINITY;
    double sum = 0.0;
    for (const Point3& x : points) {
      const Eigen::Vector3d u = (vec(x) - mean) / spread;
      sum += std::pow((c.segment<3>(1).dot(u) + c[4]) * spread, 2);
    }
    fit.rms = std::sqrt(sum / points.size());
    return fit;
  }
  Eigen::Vector4d sphere;
  sphere << mean - spread * c.segment<3>(1) / (2 * c[0]), 1.0 / fit.curvature;
  // Gauss-Newton on the geometric distances |x - centre| - R.
  for (int iteration = 0; iteration < 20; ++iteration) {
    Eigen::MatrixXd j(points.size(), 4);
    Eigen::VectorXd residual(points.size());
    for (size_t k = 0; k < points.size(); ++k) {
      const Eigen::Vector3d d = vec(points[k]) - sphere.head<3>();
      const double r = d.norm();
      j.row(k) << -d.transpose() / r, -1.0;
      residual[k] = r - sphere[3];
    }
    const Eigen::Vector4d step = j.colPivHouseholderQr().solve(-residual);
    sphere += step;
    if (step.norm() < 1e-14 * sphere[3]) break;
  }
  double sum = 0.0;
  for (const Point3& x : points) sum += std::pow((vec(x) - sphere.head<3>()).norm() - sphere[3], 2);
  fit.centre = {sphere[0], sphere[1], sphere[2]};
  fit.radius = sphere[3];
  fit.curvature = 1.0 / sphere[3];
  fit.rms = std::sqrt(sum / points.size());
  return fit;
}

SphereFit fit_film_sphere(const InterfaceSnapshot3D& s, int a, int b,
                          const std::vector<BorderCorner>& corners) {
  std::vector<Point3> points;
  for (const Point3& x : both_sides(s, a, b)) {
    bool far = true;
    for (const BorderCorner& c : corners) far = far && distance(x, c.point) >= kRimClear * s.h;
    if (far) points.push_back(x);
  }
  return fit_sphere(points);
}

void BorderAverage::add(const std::vector<BorderSample>& found) {
  ++snapshots_;
  std::set<std::array<int, 3>> seen;
  for (const BorderSample& sample : found) {
    Entry& e = entries_[sample.regions];
    for (int k = 0; k < 3; ++k) e.angle_sum[k] += sample.angle_degrees[k];
    ++e.samples;
    if (seen.insert(sample.regions).second) ++e.snapshots;
  }
}

double BorderAverage::worst_error() const {
  if (entries_.empty()) return NAN;  // no border found: nothing was measured
  double worst = 0.0;
  for (const auto& [regions, e] : entries_)
    for (int k = 0; k < 3; ++k) worst = std::max(worst, std::fabs(e.mean_angle(k) / 120.0 - 1.0));
  return worst;
}

}  // namespace mlsls

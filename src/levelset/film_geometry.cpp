// Films, Plateau junctions and circle fits from the particles (film_geometry.hpp).
#include "mlsls/levelset/film_geometry.hpp"

#include <petscdmda.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <unordered_map>

#include "mlsls/core/error.hpp"

namespace mlsls {

namespace {

using Point = std::array<double, 2>;

double distance(const Point& a, const Point& b) { return std::hypot(a[0] - b[0], a[1] - b[1]); }

// Every rank's values, concatenated in rank order.
template <typename T>
std::vector<T> all_gather(MPI_Comm comm, const std::vector<T>& mine, MPI_Datatype type) {
  int size = 1;
  MPI_Comm_size(comm, &size);
  int count = static_cast<int>(mine.size());
  std::vector<int> counts(static_cast<size_t>(size)), offsets(static_cast<size_t>(size), 0);
  MLSLS_CALL(MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, comm));
  for (int r = 1; r < size; ++r) offsets[r] = offsets[r - 1] + counts[r - 1];
  std::vector<T> all(static_cast<size_t>(offsets.back() + counts.back()));
  MLSLS_CALL(MPI_Allgatherv(mine.data(), count, type, all.data(), counts.data(), offsets.data(),
                            type, comm));
  return all;
}

// Points binned by the cell they lie in, for searches within a cell size.
class PointBins {
 public:
  PointBins(const std::vector<Point>& points, const InterfaceSnapshot& s) : points_(points), s_(s) {
    for (size_t p = 0; p < points.size(); ++p) bins_[key(cell(points[p], 0), cell(points[p], 1))].push_back(p);
  }
  // True when some point lies within r (<= h) of x.
  bool any_within(const Point& x, double r) const {
    const long i = cell(x, 0), j = cell(x, 1);
    for (long dj = -1; dj <= 1; ++dj)
      for (long di = -1; di <= 1; ++di) {
        const auto found = bins_.find(key(i + di, j + dj));
        if (found == bins_.end()) continue;
        for (size_t p : found->second)
          if (distance(points_[p], x) < r) return true;
      }
    return false;
  }

 private:
  long cell(const Point& x, int axis) const {
    return static_cast<long>(std::floor((x[axis] - s_.lower[axis]) / s_.h));
  }
  static long long key(long i, long j) { return (static_cast<long long>(j) << 32) + i; }
  const std::vector<Point>& points_;
  const InterfaceSnapshot& s_;
  std::unordered_map<long long, std::vector<size_t>> bins_;
};

std::vector<Point> points_of(const InterfaceSnapshot& s, int region) {
  std::vector<Point> points;
  for (size_t p = 0; p < s.point.size(); ++p)
    if (s.region[p] == region) points.push_back(s.point[p]);
  return points;
}

// The film's unit direction away from `centre` and the point where it passes the centre,
// from a circle fitted to its points between r_in and r_out of it (a straight line where the
// film is flat); false with under 6 points.
bool film_tangent(const std::vector<Point>& film, const Point& centre, double r_in, double r_out,
                  Point& direction, Point& passing) {
  std::vector<Point> window;
  Point mean = {0.0, 0.0};  // of the unit vectors from the centre: the film's way out
  for (const Point& x : film) {
    const double r = distance(x, centre);
    if (r <= r_in || r >= r_out) continue;
    window.push_back(x);
    mean[0] += (x[0] - centre[0]) / r;
    mean[1] += (x[1] - centre[1]) / r;
  }
  if (window.size() < 6) return false;
  const double norm = std::hypot(mean[0], mean[1]);
  const Point m = {mean[0] / norm, mean[1] / norm}, n = {-m[1], m[0]};
  const CircleFit fit = fit_circle(window);
  Point t;
  if (std::isfinite(fit.radius)) {
    // The circle's point nearest the centre, and its tangent there, along m.
    const Point radial = {centre[0] - fit.centre[0], centre[1] - fit.centre[1]};
    const double length = std::hypot(radial[0], radial[1]);
    passing = {fit.centre[0] + fit.radius * radial[0] / length,
               fit.centre[1] + fit.radius * radial[1] / length};
    t = {-radial[1] / length, radial[0] / length};
  } else {
    // A line y = a0 + a1 s in the frame of m.
    Eigen::MatrixXd a(window.size(), 2);
    Eigen::VectorXd y(window.size());
    for (size_t k = 0; k < window.size(); ++k) {
      const Point v = {window[k][0] - centre[0], window[k][1] - centre[1]};
      a.row(k) << 1.0, v[0] * m[0] + v[1] * m[1];
      y[k] = v[0] * n[0] + v[1] * n[1];
    }
    const Eigen::Vector2d c = a.colPivHouseholderQr().solve(y);
    passing = {centre[0] + c[0] * n[0], centre[1] + c[0] * n[1]};
    t = {m[0] + c[1] * n[0], m[1] + c[1] * n[1]};
  }
  const double sign = t[0] * m[0] + t[1] * m[1] < 0 ? -1.0 : 1.0;
  const double t_norm = std::hypot(t[0], t[1]);
  direction = {sign * t[0] / t_norm, sign * t[1] / t_norm};
  return true;
}

}  // namespace

void gather_chi_and_particles(const Grid& grid, Vec chi, const Particles& particles,
                              std::vector<int>& chi_natural, std::vector<std::array<double, 3>>& points,
                              std::vector<int>& regions) {
  // chi in natural order on every rank.
  DM dm = grid.cell_dm();
  Vec natural = nullptr, all = nullptr;
  VecScatter scatter = nullptr;
  MLSLS_CALL(DMDACreateNaturalVector(dm, &natural));
  MLSLS_CALL(DMDAGlobalToNaturalBegin(dm, chi, INSERT_VALUES, natural));
  MLSLS_CALL(DMDAGlobalToNaturalEnd(dm, chi, INSERT_VALUES, natural));
  MLSLS_CALL(VecScatterCreateToAll(natural, &scatter, &all));
  MLSLS_CALL(VecScatterBegin(scatter, natural, all, INSERT_VALUES, SCATTER_FORWARD));
  MLSLS_CALL(VecScatterEnd(scatter, natural, all, INSERT_VALUES, SCATTER_FORWARD));
  const PetscScalar* values = nullptr;
  PetscInt n = 0;
  MLSLS_CALL(VecGetSize(all, &n));
  MLSLS_CALL(VecGetArrayRead(all, &values));
  chi_natural.resize(static_cast<size_t>(n));
  for (PetscInt c = 0; c < n; ++c) chi_natural[c] = static_cast<int>(std::lround(values[c]));
  MLSLS_CALL(VecRestoreArrayRead(all, &values));
  MLSLS_CALL(VecScatterDestroy(&scatter));
  MLSLS_CALL(VecDestroy(&all));
  MLSLS_CALL(VecDestroy(&natural));

  // Owned particles, as (region, id, x, y, z) rows sorted by (region, id).
  constexpr size_t kRow = 5;
  std::vector<double> mine;
  for (size_t p = 0; p < particles.owned; ++p) {
    mine.push_back(particles.region[p]);
    mine.push_back(static_cast<double>(particles.id[p]));
    for (int a = 0; a < 3; ++a)
      mine.push_back(a < grid.dim() ? particles.position[a][p] : 0.0);
  }
  const std::vector<double> rows = all_gather(grid.comm(), mine, MPI_DOUBLE);
  std::vector<size_t> order(rows.size() / kRow);
  std::iota(order.begin(), order.end(), size_t{0});
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return std::make_pair(rows[kRow * a], rows[kRow * a + 1]) <
           std::make_pair(rows[kRow * b], rows[kRow * b + 1]);
  });
  points.clear();
  regions.clear();
  for (size_t p : order) {
    regions.push_back(static_cast<int>(rows[kRow * p]));
    points.push_back({rows[kRow * p + 2], rows[kRow * p + 3], rows[kRow * p + 4]});
  }
}

InterfaceSnapshot gather_interfaces(const Grid& grid, Vec chi, const Particles& particles) {
  if (grid.dim() != 2) throw InputError("film geometry: gather_interfaces is 2D (3D: gather_interfaces_3d)");
  InterfaceSnapshot s;
  s.h = grid.h();
  s.lower = {grid.lower()[0], grid.lower()[1]};
  s.cells = {grid.cells()[0], grid.cells()[1]};
  std::vector<std::array<double, 3>> points;
  gather_chi_and_particles(grid, chi, particles, s.chi, points, s.region);
  for (const auto& x : points) s.point.push_back({x[0], x[1]});
  return s;
}

std::vector<Point> film_points(const InterfaceSnapshot& s, int a, int b) {
  const std::vector<Point> others = points_of(s, b);
  const PointBins bins(others, s);
  std::vector<Point> film;
  for (const Point& x : points_of(s, a))
    if (bins.any_within(x, 0.5 * s.h)) film.push_back(x);
  return film;
}

std::vector<Junction> plateau_junctions(const InterfaceSnapshot& s) {
  const PetscInt nx = s.cells[0], ny = s.cells[1];
  // 2x2 blocks of three regions: their shared corner and their regions.
  std::vector<std::pair<Point, std::array<int, 3>>> blocks;
  for (PetscInt j = 0; j + 1 < ny; ++j)
    for (PetscInt i = 0; i + 1 < nx; ++i) {
      const std::set<int> present = {s.chi[j * nx + i], s.chi[j * nx + i + 1],
                                     s.chi[(j + 1) * nx + i], s.chi[(j + 1) * nx + i + 1]};
      if (present.size() != 3) continue;
      std::array<int, 3> triple;
      std::copy(present.begin(), present.end(), triple.begin());
      blocks.push_back({{s.lower[0] + (i + 1) * s.h, s.lower[1] + (j + 1) * s.h}, triple});
    }
  std::map<std::pair<int, int>, std::vector<Point>> films;  // both sides of each film
  auto film = [&](int a, int b) -> const std::vector<Point>& {
    const auto key = std::make_pair(a, b);
    auto found = films.find(key);
    if (found != films.end()) return found->second;
    std::vector<Point> points = film_points(s, a, b), other = film_points(s, b, a);
    points.insert(points.end(), other.begin(), other.end());
    return films.emplace(key, std::move(points)).first->second;
  };

  std::vector<Junction> junctions;
  std::vector<char> used(blocks.size(), 0);
  for (size_t a = 0; a < blocks.size(); ++a) {
    if (used[a]) continue;
    Point centre = {0.0, 0.0};
    int members = 0;
    for (size_t b = a; b < blocks.size(); ++b) {
      if (used[b] || blocks[b].second != blocks[a].second ||
          distance(blocks[b].first, blocks[a].first) >= 3.0 * s.h)
        continue;
      used[b] = 1;
      centre[0] += blocks[b].first[0];
      centre[1] += blocks[b].first[1];
      ++members;
    }
    centre = {centre[0] / members, centre[1] / members};
    const std::array<int, 3>& r = blocks[a].second;
    Junction junction{centre, r, {0.0, 0.0, 0.0}};
    if (!films_meet({&film(r[0], r[1]), &film(r[1], r[2]), &film(r[0], r[2])}, s.h,
                    junction.point, junction.angle_degrees))
      continue;
    junctions.push_back(junction);
  }
  return junctions;
}

bool films_meet(const std::array<const std::vector<Point>*, 3>& films, double h, Point& centre,
                std::array<double, 3>& angle_degrees) {
  constexpr double kInner = 3.0, kOuter = 8.0;  // fit window, cells from the junction
  std::array<Point, 3> direction, passing;
  for (int pass = 0; pass < 3; ++pass) {
    for (int f = 0; f < 3; ++f)
      if (!film_tangent(*films[f], centre, kInner * h, kOuter * h, direction[f], passing[f]))
        return false;
    // The point nearest the three tangent lines: sum (I - t t^T)(x - p) = 0.
    Eigen::Matrix2d m = Eigen::Matrix2d::Zero();
    Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
    for (int f = 0; f < 3; ++f) {
      const Eigen::Vector2d t(direction[f][0], direction[f][1]);
      const Eigen::Matrix2d projector = Eigen::Matrix2d::Identity() - t * t.transpose();
      m += projector;
      rhs += projector * Eigen::Vector2d(passing[f][0], passing[f][1]);
    }
    const Eigen::Vector2d x = m.ldlt().solve(rhs);
    centre = {x[0], x[1]};
  }
  // Region k of (r0, r1, r2) lies between films {0, 2}, {0, 1}, {1, 2}.
  constexpr int kOwn[3][2] = {{0, 2}, {0, 1}, {1, 2}};
  for (int k = 0; k < 3; ++k) {
    const Point& u = direction[kOwn[k][0]];
    const Point& v = direction[kOwn[k][1]];
    angle_degrees[k] = std::acos(std::clamp(u[0] * v[0] + u[1] * v[1], -1.0, 1.0)) * 180.0 / M_PI;
  }
  return true;
}

CircleFit fit_circle(const std::vector<Point>& points) {
  CircleFit fit;
  fit.points = points.size();
  if (points.size() < 3) return fit;
  // Pratt: A (x^2 + y^2) + B x + C y + D = 0 minimising the algebraic residual subject to
  // B^2 + C^2 - 4 A D = 1, in coordinates about the points' mean scaled to unit spread. A
  // line is A = 0, so a flat wall reads curvature 2 A = 0 instead of an ill-posed centre.
  Point mean = {0.0, 0.0};
  for (const Point& x : points) mean[0] += x[0] / points.size(), mean[1] += x[1] / points.size();
  double spread = 0.0;
  for (const Point& x : points) spread = std::max(spread, distance(x, mean));
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  for (const Point& x : points) {
    const double u = (x[0] - mean[0]) / spread, v = (x[1] - mean[1]) / spread;
    const Eigen::Vector4d row(u * u + v * v, u, v, 1.0);
    m += row * row.transpose();
  }
  Eigen::Matrix4d n = Eigen::Matrix4d::Zero();
  n(0, 3) = n(3, 0) = -2.0;
  n(1, 1) = n(2, 2) = 1.0;
  const Eigen::EigenSolver<Eigen::Matrix4d> eigen(n.inverse() * m);
  double best = INFINITY;
  Eigen::Vector4d c = Eigen::Vector4d::Zero();
  for (int k = 0; k < 4; ++k) {
    if (std::fabs(eigen.eigenvalues()[k].imag()) > 1e-12) continue;
    const Eigen::Vector4d v = eigen.eigenvectors().col(k).real();
    const double constraint = v.dot(n * v);
    if (!(constraint > 0)) continue;
    const double residual = v.dot(m * v) / constraint;
    if (residual < best) best = residual, c = v / std::sqrt(constraint);
  }
  fit.curvature = 2.0 * std::fabs(c[0]) / spread;
  if (fit.curvature * spread < 1e-9) {  // a line: B u + C v + D = 0
    fit.radius = INFINITY;
    double sum = 0.0;
    for (const Point& x : points) {
      const double u = (x[0] - mean[0]) / spread, v = (x[1] - mean[1]) / spread;
      sum += std::pow((c[1] * u + c[2] * v + c[3]) * spread, 2);
    }
    fit.rms = std::sqrt(sum / points.size());
    return fit;
  }
  Eigen::Vector3d circle(mean[0] - spread * c[1] / (2 * c[0]), mean[1] - spread * c[2] / (2 * c[0]),
                         1.0 / fit.curvature);
  // Gauss-Newton on the geometric distances |x - centre| - R.
  for (int iteration = 0; iteration < 20; ++iteration) {
    Eigen::MatrixXd j(points.size(), 3);
    Eigen::VectorXd residual(points.size());
    for (size_t k = 0; k < points.size(); ++k) {
      const double dx = points[k][0] - circle[0], dy = points[k][1] - circle[1];
      const double r = std::hypot(dx, dy);
      j.row(k) << -dx / r, -dy / r, -1.0;
      residual[k] = r - circle[2];
    }
    const Eigen::Vector3d step = j.colPivHouseholderQr().solve(-residual);
    circle += step;
    if (step.norm() < 1e-14 * circle[2]) break;
  }
  double sum = 0.0;
  for (const Point& x : points) sum += std::pow(distance(x, {circle[0], circle[1]}) - circle[2], 2);
  fit.centre = {circle[0], circle[1]};
  fit.radius = circle[2];
  fit.curvature = 1.0 / circle[2];
  fit.rms = std::sqrt(sum / points.size());
  return fit;
}

CircleFit fit_film_circle(const InterfaceSnapshot& s, int a, int b,
                          const std::vector<Junction>& junctions) {
  std::vector<Point> points;
  for (const std::vector<Point>& side : {film_points(s, a, b), film_points(s, b, a)})
    for (const Point& x : side) {
      bool far = true;
      for (const Junction& j : junctions) far = far && distance(x, j.point) >= 3.0 * s.h;
      if (far) points.push_back(x);
    }
  return fit_circle(points);
}

void JunctionAverage::add(const std::vector<Junction>& found, double h) {
  ++samples_;
  fewest_ = std::min(fewest_, found.size());
  for (const Junction& j : found) {
    Entry* match = nullptr;
    for (Entry& e : entries_)
      if (e.regions == j.regions && distance(e.point, j.point) < 4 * h) match = &e;
    if (!match) {
      entries_.push_back({j.point, j.regions});
      match = &entries_.back();
    }
    for (int k = 0; k < 3; ++k) match->angle_sum[k] += j.angle_degrees[k];
    ++match->samples;
  }
}

double JunctionAverage::worst_error() const {
  double worst = 0.0;
  for (const Entry& e : entries_)
    for (int k = 0; k < 3; ++k) worst = std::max(worst, std::fabs(e.mean_angle(k) / 120.0 - 1.0));
  return worst;
}

}  // namespace mlsls

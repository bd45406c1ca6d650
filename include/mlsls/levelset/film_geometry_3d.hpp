// Geometry of 3D films and Plateau borders measured from the particles (VALIDATION.md
// "Flow": the 3D four bubbles' angles, the 3D double bubble's wall curvature).
//
// A film between regions a and b is, as in 2D (film_geometry.hpp), the set of a's particles
// lying within h/2 of one of b's. A Plateau border is the line where three films meet: the
// corners shared by 2x2x2 cell blocks of chi holding three regions. Along each border,
// samples every 3 h (clear of the points where four regions meet) get the border's tangent
// t (the axis of the corners within 3 h, refined to lie in the three films' planes). The
// films' particles within 0.75 h of the plane across the border there, projected on it, are
// three curves that meet as a 2D junction does (films_meet): circle fits 3 h to 8 h out, their tangents where they pass the border,
// the border moved to the point nearest the three tangent lines. The angles between them are
// the films' dihedral angles, 120 degrees at rest (Plateau's laws).
#pragma once

#include <array>
#include <map>
#include <vector>

#include "mlsls/grid/grid.hpp"
#include "mlsls/particles/particles.hpp"

namespace mlsls {

using Point3 = std::array<double, 3>;

// chi and the owned particles of every rank, on every rank, in an order that does not
// depend on the rank count (cells natural, particles by (region, id)).
struct InterfaceSnapshot3D {
  double h = 0.0;
  Point3 lower = {0.0, 0.0, 0.0};
  std::array<PetscInt, 3> cells = {0, 0, 0};
  std::vector<int> chi;       // [(k * cells[1] + j) * cells[0] + i]
  std::vector<Point3> point;  // particle positions
  std::vector<int> region;    // particle regions
};

// Collective; 3D grids only (InputError otherwise).
InterfaceSnapshot3D gather_interfaces_3d(const Grid& grid, Vec chi, const Particles& particles);

// The particles of region a within h/2 of a particle of region b.
std::vector<Point3> film_points(const InterfaceSnapshot3D& snapshot, int a, int b);

// The corners of 2x2x2 blocks holding exactly three regions (`regions` ascending), and of
// those holding four or more (where borders meet: `regions` = {-1, -1, -1}).
struct BorderCorner {
  Point3 point;
  std::array<int, 3> regions;
};
std::vector<BorderCorner> border_corners(const InterfaceSnapshot3D& snapshot);

struct BorderSample {
  Point3 point;    // on the border, m
  Point3 tangent;  // unit
  std::array<int, 3> regions;           // ascending
  std::array<double, 3> angle_degrees;  // the dihedral angle each of `regions` makes there
};

// Samples every 3 h along every Plateau border, 4 h or more from where four regions meet,
// whose three films hold enough particles to fit.
std::vector<BorderSample> plateau_border_samples(const InterfaceSnapshot3D& snapshot);
// The same from the snapshot's border_corners, when the caller needs them too.
std::vector<BorderSample> plateau_border_samples(const InterfaceSnapshot3D& snapshot,
                                                 const std::vector<BorderCorner>& corners);

struct SphereFit {
  Point3 centre = {0.0, 0.0, 0.0};  // (0, 0, 0) for a plane
  double radius = 0.0;              // infinite for a plane
  double curvature = 0.0;           // 1 / radius, 0 for a plane
  double rms = 0.0;                 // rms distance of the points from the sphere, m
  size_t points = 0;
};

// Least-squares sphere through points: Pratt's algebraic fit (a plane reads curvature 0),
// then Gauss-Newton on the geometric distances. radius 0 with under 4 points.
SphereFit fit_sphere(const std::vector<Point3>& points);

// The sphere through the film between regions a and b (both sides' particles), leaving out
// those within 3 h of a border corner (the double bubble's caps and wall).
SphereFit fit_film_sphere(const InterfaceSnapshot3D& snapshot, int a, int b,
                          const std::vector<BorderCorner>& corners);

// Border angles averaged over samples along each border and over snapshots of a resting
// state: one entry per triple of regions (each triple meets along one border in the scenes
// measured: the double bubble's rim, the four bubbles' ten borders).
class BorderAverage {
 public:
  struct Entry {
    std::array<double, 3> angle_sum = {0.0, 0.0, 0.0};
    long samples = 0;    // border samples, over every snapshot
    int snapshots = 0;   // snapshots in which the border was found
    double mean_angle(int k) const { return angle_sum[k] / samples; }
  };
  void add(const std::vector<BorderSample>& found);
  const std::map<std::array<int, 3>, Entry>& entries() const { return entries_; }
  int snapshots() const { return snapshots_; }
  double worst_error() const;  // largest |mean angle / 120 - 1|; NaN when no border was found

 private:
  std::map<std::array<int, 3>, Entry> entries_;
  int snapshots_ = 0;
};

}  // namespace mlsls

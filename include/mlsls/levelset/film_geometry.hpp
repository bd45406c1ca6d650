// Geometry of 2D films and Plateau junctions measured from the particles (VALIDATION.md
// "Flow": four bubbles' junction angles, the double bubble's wall curvature).
//
// A film between regions a and b is the set of a's particles lying within h/2 of one of
// b's. A junction is a cluster of 2x2 cell blocks of chi holding three regions; each of its
// three films gets a circle (or line) fitted to its particles between 3 h and 8 h from it,
// whose tangent where it passes the junction is the film's direction. The junction moves to
// the point nearest the three tangent lines and the fits are redone. (Chords from the
// junction would misread a curved film by s kappa / 2, about 7 degrees for the four bubbles'
// outer arcs at s = 5.5 h; a quadratic in the chord's frame still misses its cubic term by
// 1.6 degrees on an arc of radius 12.8 h.)
#pragma once

#include <array>
#include <vector>

#include "mlsls/grid/grid.hpp"
#include "mlsls/particles/particles.hpp"

namespace mlsls {

// chi and the owned particles of every rank, on every rank, in an order that does not
// depend on the rank count (cells natural, particles by (region, id)).
struct InterfaceSnapshot {
  double h = 0.0;
  std::array<double, 2> lower = {0.0, 0.0};
  std::array<PetscInt, 2> cells = {0, 0};
  std::vector<int> chi;                      // [j * cells[0] + i]
  std::vector<std::array<double, 2>> point;  // particle positions
  std::vector<int> region;                   // particle regions
};

// Collective, any dimension: chi in natural cell order and the owned particles of every rank
// sorted by (region, id), on every rank (z = 0 in 2D).
void gather_chi_and_particles(const Grid& grid, Vec chi, const Particles& particles,
                              std::vector<int>& chi_natural, std::vector<std::array<double, 3>>& points,
                              std::vector<int>& regions);

// Collective; 2D grids only (InputError otherwise; 3D: film_geometry_3d.hpp).
InterfaceSnapshot gather_interfaces(const Grid& grid, Vec chi, const Particles& particles);

// The particles of region a within h/2 of a particle of region b.
std::vector<std::array<double, 2>> film_points(const InterfaceSnapshot& snapshot, int a, int b);

struct Junction {
  std::array<double, 2> point;          // m
  std::array<int, 3> regions;           // ascending
  std::array<double, 3> angle_degrees;  // the angle each of `regions` makes there
};

// Where three films (both sides' points) meet near `centre` in a plane: films[0] lies between
// regions r0 and r1, films[1] between r1 and r2, films[2] between r0 and r2. Each film's
// direction comes from a circle fitted to its points between 3 h and 8 h from the centre; the
// centre moves to the point nearest the three tangent lines, and the fits are redone twice.
// angle_degrees[k] is the angle region r_k makes there. False when a film has under 6
// points in its window. (A 3D Plateau border's films, projected on the plane across it, meet
// so too.)
bool films_meet(const std::array<const std::vector<std::array<double, 2>>*, 3>& films, double h,
                std::array<double, 2>& centre, std::array<double, 3>& angle_degrees);

// Every junction whose three films hold enough particles to fit (6 between 3 h and 8 h).
std::vector<Junction> plateau_junctions(const InterfaceSnapshot& snapshot);

struct CircleFit {
  std::array<double, 2> centre = {0.0, 0.0};  // (0, 0) for a line
  double radius = 0.0;                        // infinite for a line
  double curvature = 0.0;                     // 1 / radius, 0 for a line
  double rms = 0.0;  // rms distance of the points from the circle, m
  size_t points = 0;
};

// Least-squares circle through points: Pratt's algebraic fit (which reads a line as
// curvature 0), then Gauss-Newton on the geometric distances. radius 0 with under 3 points.
CircleFit fit_circle(const std::vector<std::array<double, 2>>& points);

// The circle through the film between regions a and b (both sides' particles), leaving out
// those within 3 h of a junction (the double bubble's arcs and wall).
CircleFit fit_film_circle(const InterfaceSnapshot& snapshot, int a, int b,
                          const std::vector<Junction>& junctions);

// Junction angles averaged over samples of a resting state (its angles jitter by about 1.5
// degrees with the spurious currents): a junction is matched to one of an earlier sample with
// the same regions within 4 h.
class JunctionAverage {
 public:
  struct Entry {
    std::array<double, 2> point;  // where it was first seen
    std::array<int, 3> regions;
    std::array<double, 3> angle_sum = {0.0, 0.0, 0.0};
    int samples = 0;
    double mean_angle(int k) const { return angle_sum[k] / samples; }
  };
  void add(const std::vector<Junction>& found, double h);
  const std::vector<Entry>& entries() const { return entries_; }
  int samples() const { return samples_; }
  size_t fewest_junctions() const { return samples_ ? fewest_ : 0; }  // in one sample
  double worst_error() const;  // largest |mean angle / 120 - 1|

 private:
  std::vector<Entry> entries_;
  int samples_ = 0;
  size_t fewest_ = static_cast<size_t>(-1);
};

}  // namespace mlsls

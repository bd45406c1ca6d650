// make_scene (options -> primitives) and build_scene (primitives -> chi, phi, u, regions).
#include "mlsls/scene/scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "mlsls/core/error.hpp"
#include "mlsls/flow/pressure_projection.hpp"
#include "sphere_index.hpp"

namespace mlsls {

namespace {

std::string point_text(const std::array<double, 3>& x, int dim) {
  std::ostringstream out;
  out << "(" << x[0] << ", " << x[1];
  if (dim == 3) out << ", " << x[2];
  out << ")";
  return out.str();
}

// The built-in Plateau scene (paper Fig. 11/12): four soap bubbles in air, each moving
// toward the centre; 2D at the corners of a square, 3D at the corners of a tetrahedron.
void add_four_bubbles(const Parameters& p, Scene& scene) {
  const int dim = static_cast<int>(p.dim);
  std::array<double, 3> centre, extent;
  for (int d = 0; d < 3; ++d) {
    centre[d] = 0.5 * (p.lower[d] + p.upper[d]);
    extent[d] = p.upper[d] - p.lower[d];
  }
  const double size = *std::min_element(extent.begin(), extent.begin() + dim);
  const double radius = 0.15 * size;
  const double spacing = 0.36 * size;  // centre-to-centre distance of neighbours
  std::vector<std::array<double, 3>> directions;
  if (dim == 2) {
    directions = {{-1, -1, 0}, {1, -1, 0}, {-1, 1, 0}, {1, 1, 0}};
  } else {
    directions = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  }
  // Square: neighbours are spacing apart at offset spacing/2 per axis. Tetrahedron: edge
  // length spacing at offset spacing/sqrt(8) per axis.
  const double offset = dim == 2 ? 0.5 * spacing : spacing / std::sqrt(8.0);
  for (size_t b = 0; b < directions.size(); ++b) {
    Primitive s;
    s.kind = Primitive::Kind::sphere;
    s.phase = Phase::gas;
    s.radius = radius;
    double norm = 0.0;
    for (int d = 0; d < dim; ++d) norm += directions[b][d] * directions[b][d];
    norm = std::sqrt(norm);
    for (int d = 0; d < dim; ++d) {
      s.centre[d] = centre[d] + offset * directions[b][d];
      s.velocity[d] = -p.scene.approach_speed * directions[b][d] / norm;
    }
    s.label = "bubble " + std::to_string(b + 1);
    scene.primitives.push_back(s);
  }
}

// The double bubble (VALIDATION.md "Flow"): two gas bubbles of outer radii r1 >= r2 at rest,
// centred in the domain along x at the distance of the standard double bubble,
// d^2 = r1^2 + r2^2 - r1 r2 (outer arcs meeting at 120 degrees), each sphere cut by the
// plane x = x_j through the circles' intersection, so that a flat wall joins them. For equal
// bubbles that is the equilibrium; for unequal ones the wall must bend to the curvature
// 1/r3 = 1/r2 - 1/r1 of the pressure difference, and the rim's angles to 120 degrees.
void add_double_bubble(const Parameters& p, Scene& scene) {
  const int dim = static_cast<int>(p.dim);
  const double r1 = std::max(p.scene.double_bubble[0], p.scene.double_bubble[1]);
  const double r2 = std::min(p.scene.double_bubble[0], p.scene.double_bubble[1]);
  const double d = std::sqrt(r1 * r1 + r2 * r2 - r1 * r2);
  Primitive big, small;
  big.kind = small.kind = Primitive::Kind::sphere;
  big.phase = small.phase = Phase::gas;
  big.radius = r1;
  small.radius = r2;
  for (int a = 0; a < dim; ++a) big.centre[a] = small.centre[a] = 0.5 * (p.lower[a] + p.upper[a]);
  big.centre[0] -= 0.5 * d;
  small.centre[0] += 0.5 * d;
  const double wall = big.centre[0] + (d * d + r1 * r1 - r2 * r2) / (2 * d);
  CutBox beyond, before;  // x > wall (off the big one), x < wall (off the small one)
  beyond.lower = before.lower = p.lower;
  beyond.upper = before.upper = p.upper;
  beyond.lower[0] = before.upper[0] = wall;
  big.cuts.push_back(beyond);
  small.cuts.push_back(before);
  // Each cut-away cap lies inside the other sphere (beyond their common chord), so the
  // ambient's boundary is that of the two whole spheres.
  big.cuts_border_primitives = small.cuts_border_primitives = true;
  big.label = "bubble 1 (r1 " + std::to_string(r1) + ")";
  small.label = "bubble 2 (r2 " + std::to_string(r2) + ")";
  scene.primitives.push_back(big);
  scene.primitives.push_back(small);
}

void check_inside_domain(const Primitive& s, const Parameters& p) {
  const int dim = static_cast<int>(p.dim);
  const double tolerance = 1e-12 * (p.upper[0] - p.lower[0]);
  for (int d = 0; d < dim; ++d) {
    bool outside = false;
    if (s.kind == Primitive::Kind::sphere)
      outside = s.centre[d] - s.outer_radius() < p.lower[d] - tolerance ||
                s.centre[d] + s.outer_radius() > p.upper[d] + tolerance;
    if (s.kind == Primitive::Kind::box)
      outside = s.lower[d] < p.lower[d] - tolerance || s.upper[d] > p.upper[d] + tolerance ||
                s.upper[d] <= s.lower[d];
    if (outside)
      throw InputError("scene: " + s.label + " falls outside the domain " +
                       point_text(p.lower, dim) + " - " + point_text(p.upper, dim) +
                       " (or is empty) in direction " + std::to_string(d));
  }
  if (s.kind == Primitive::Kind::half_space &&
      (s.height <= p.lower[s.axis] || s.height >= p.upper[s.axis]))
    throw InputError("-scene_liquid_below: height " + std::to_string(s.height) +
                     " must lie inside the domain (" + std::to_string(p.lower[s.axis]) + ", " +
                     std::to_string(p.upper[s.axis]) + ")");
}

// -scene_sphere_cuts: each box is removed from every sphere of -scene_spheres (`spheres`) it
// meets. A box outside the domain, empty, meeting no sphere or swallowing one whole is an
// input error.
void add_sphere_cuts(const Parameters& p, std::vector<Primitive>& spheres) {
  const int dim = static_cast<int>(p.dim);
  const std::vector<double>& values = p.scene.sphere_cuts;
  const double tolerance = 1e-12 * (p.upper[0] - p.lower[0]);
  for (size_t b = 0; b < values.size() / (2 * dim); ++b) {
    CutBox cut;
    for (int d = 0; d < dim; ++d) {
      cut.lower[d] = values[2 * dim * b + d];
      cut.upper[d] = values[2 * dim * b + dim + d];
    }
    const std::string name = "-scene_sphere_cuts: box " + std::to_string(b + 1) + " " +
                             point_text(cut.lower, dim) + " - " + point_text(cut.upper, dim);
    for (int d = 0; d < dim; ++d) {
      if (!(cut.upper[d] > cut.lower[d]))
        throw InputError(name + " is empty in direction " + std::to_string(d) + " (give lo_x,lo_y" +
                         (dim == 3 ? ",lo_z" : "") + " then hi_x,hi_y" + (dim == 3 ? ",hi_z" : "") +
                         ")");
      if (cut.lower[d] < p.lower[d] - tolerance || cut.upper[d] > p.upper[d] + tolerance)
        throw InputError(name + " falls outside the domain " + point_text(p.lower, dim) + " - " +
                         point_text(p.upper, dim) + " in direction " + std::to_string(d));
    }
    bool meets_a_sphere = false;
    for (Primitive& sphere : spheres) {
      // The box meets the ball when its nearest point is closer than r to the centre.
      if (!(box_signed_distance(cut.lower, cut.upper, sphere.centre, dim) < sphere.radius))
        continue;
      bool swallowed = true;
      for (int d = 0; d < dim; ++d)
        swallowed = swallowed && cut.lower[d] <= sphere.centre[d] - sphere.radius &&
                    sphere.centre[d] + sphere.radius <= cut.upper[d];
      if (swallowed) throw InputError(name + " removes all of " + sphere.label);
      sphere.cuts.push_back(cut);
      meets_a_sphere = true;
    }
    if (!meets_a_sphere) throw InputError(name + " meets no sphere of -scene_spheres");
  }
}

}  // namespace

Scene make_scene(const Parameters& p) {
  const SceneParameters& o = p.scene;
  const int dim = static_cast<int>(p.dim);
  const double h = cell_size(p, 0);
  Scene scene;
  scene.ambient_phase = o.ambient_phase;
  // Order sets precedence: tank, then boxes, then spheres.
  if (o.liquid_below >= 0) {
    Primitive tank;
    tank.kind = Primitive::Kind::half_space;
    tank.phase = Phase::liquid;
    tank.axis = dim - 1;
    tank.height = o.liquid_below;
    if (!o.liquid_wave.empty()) {
      tank.wave_amplitude = o.liquid_wave[0];
      tank.wave_length = o.liquid_wave[1];
    }
    tank.label = "liquid tank";
    scene.primitives.push_back(tank);
  }
  for (size_t b = 0; b < o.boxes.size() / (2 * dim); ++b) {
    Primitive box;
    box.kind = Primitive::Kind::box;
    box.phase = o.box_phase;
    for (int d = 0; d < dim; ++d) {
      box.lower[d] = o.boxes[2 * dim * b + d];
      box.upper[d] = o.boxes[2 * dim * b + dim + d];
      if (!o.box_velocities.empty()) box.velocity[d] = o.box_velocities[dim * b + d];
    }
    box.label = "box " + std::to_string(b + 1) + " of -scene_boxes";
    scene.primitives.push_back(box);
  }
  std::vector<Primitive> spheres;
  if (o.preset == ScenePreset::four_bubbles || o.preset == ScenePreset::double_bubble) {
    Scene bubbles;
    if (o.preset == ScenePreset::four_bubbles) add_four_bubbles(p, bubbles);
    if (o.preset == ScenePreset::double_bubble) add_double_bubble(p, bubbles);
    spheres = bubbles.primitives;
  }
  std::vector<Primitive> listed_spheres;  // of -scene_spheres, which -scene_sphere_cuts cut
  for (size_t s = 0; s < o.spheres.size() / (dim + 1); ++s) {
    Primitive sphere;
    sphere.kind = Primitive::Kind::sphere;
    sphere.phase = o.sphere_phase;
    for (int d = 0; d < dim; ++d) sphere.centre[d] = o.spheres[(dim + 1) * s + d];
    sphere.radius = o.spheres[(dim + 1) * s + dim];
    if (!o.sphere_velocities.empty())
      for (int d = 0; d < dim; ++d) sphere.velocity[d] = o.sphere_velocities[dim * s + d];
    sphere.label = "sphere " + std::to_string(s + 1) + " of -scene_spheres";
    if (!o.sphere_mode.empty()) {
      sphere.mode = static_cast<int>(o.sphere_mode[0]);
      sphere.mode_amplitude = o.sphere_mode[1];
    }
    if (!(sphere.radius > 0))
      throw InputError("-scene_spheres: " + sphere.label + " has radius <= 0");
    listed_spheres.push_back(sphere);
  }
  add_sphere_cuts(p, listed_spheres);
  spheres.insert(spheres.end(), listed_spheres.begin(), listed_spheres.end());
  if (!o.sphere_file.empty()) {
    const std::vector<Primitive> listed = read_sphere_file(o.sphere_file, dim, o.sphere_phase);
    spheres.insert(spheres.end(), listed.begin(), listed.end());
  }
  if (o.preset == ScenePreset::random_pack) {
    std::array<double, 3> upper = p.upper;
    if (o.liquid_below >= 0) upper[dim - 1] = o.liquid_below;  // bubbles under the surface
    const std::vector<Primitive> pack =
        random_pack(dim, o.bubbles, static_cast<unsigned long long>(o.seed), o.radius_min,
                    o.radius_max, o.gap * h, p.lower, upper, o.sphere_phase);
    spheres.insert(spheres.end(), pack.begin(), pack.end());
  }
  scene.primitives.insert(scene.primitives.end(), spheres.begin(), spheres.end());
  for (const Primitive& s : scene.primitives) check_inside_domain(s, p);

  // Spheres may touch other primitives but not each other: two bubbles in one place is not
  // a scene. Checked through the same buckets the level set uses, on whole spheres unless a
  // cut makes room (the double bubble's: then on what the cuts leave, sphere_index.hpp).
  std::vector<const Primitive*> sphere_list;
  for (const Primitive& s : scene.primitives)
    if (s.kind == Primitive::Kind::sphere) sphere_list.push_back(&s);
  const SphereIndex index(sphere_list, dim, p.lower, p.upper);
  const std::pair<int, int> overlap = index.first_overlap();
  if (overlap.first >= 0)
    throw InputError("scene: " + sphere_list[overlap.first]->label + " and " +
                     sphere_list[overlap.second]->label + " overlap");
  return scene;
}

void build_scene(const Scene& scene, const Parameters& p, const Grid& grid, RegionTable& regions,
                 Vec chi, Vec phi, Vec face_velocity) {
  const int dim = grid.dim();
  std::vector<const Primitive*> spheres;
  std::vector<size_t> sphere_region;  // region index of each sphere
  std::vector<size_t> others;         // primitive indices of boxes and half spaces
  for (size_t i = 0; i < scene.primitives.size(); ++i) {
    if (scene.primitives[i].kind == Primitive::Kind::sphere) {
      spheres.push_back(&scene.primitives[i]);
      sphere_region.push_back(i + 1);
    } else {
      others.push_back(i);
    }
  }
  const SphereIndex index(spheres, dim, grid.lower(), grid.upper());

  // Region of a point: the last primitive containing it (spheres come last).
  auto region_at = [&](const std::array<double, 3>& x) -> size_t {
    const int s = index.containing(x);
    if (s >= 0) return sphere_region[s];
    for (size_t k = others.size(); k-- > 0;)
      if (scene.primitives[others[k]].signed_distance(x, dim) < 0) return others[k] + 1;
    return 0;
  };
  // Distance from x, inside a box or tank, to that primitive's faces inside the domain
  // (faces on the domain walls are walls, not interfaces).
  auto interior_distance = [&](const Primitive& s, const std::array<double, 3>& x) {
    if (s.kind == Primitive::Kind::half_space) return -s.signed_distance(x, dim);
    double best = std::numeric_limits<double>::infinity();
    const double tolerance = 1e-12 * grid.h();
    for (int d = 0; d < dim; ++d) {
      if (s.lower[d] > grid.lower()[d] + tolerance) best = std::min(best, x[d] - s.lower[d]);
      if (s.upper[d] < grid.upper()[d] - tolerance) best = std::min(best, s.upper[d] - x[d]);
    }
    return best;
  };
  // phi = -(distance to the nearest point of another region), paper 4.1.2.
  auto level_set_at = [&](const std::array<double, 3>& x, size_t region) {
    double distance = std::numeric_limits<double>::infinity();
    if (region > 0) {
      const Primitive& own = scene.primitives[region - 1];
      if (own.kind == Primitive::Kind::sphere) return own.signed_distance(x, dim);
      distance = interior_distance(own, x);
    }
    for (size_t k : others)
      if (k + 1 > region)
        distance = std::min(distance, std::max(0.0, scene.primitives[k].signed_distance(x, dim)));
    distance = std::min(distance, std::max(0.0, index.nearest_surface(x)));
    // A region with no interface at all (a single-phase box): distance to the far wall.
    if (!std::isfinite(distance)) {
      distance = 0.0;
      for (int d = 0; d < dim; ++d) distance += std::pow(grid.upper()[d] - grid.lower()[d], 2);
      distance = std::sqrt(distance);
    }
    return -distance;
  };

  PetscScalar* chi_array = nullptr;
  PetscScalar* phi_array = nullptr;
  MLSLS_CALL(VecGetArray(chi, &chi_array));
  MLSLS_CALL(VecGetArray(phi, &phi_array));
  const CellRange& r = grid.owned();
  PetscInt local = 0;
  for (PetscInt k = r.begin[2]; k < r.end[2]; ++k)
    for (PetscInt j = r.begin[1]; j < r.end[1]; ++j)
      for (PetscInt i = r.begin[0]; i < r.end[0]; ++i, ++local) {
        const std::array<double, 3> x = grid.cell_centre(i, j, k);
        const size_t region = region_at(x);
        chi_array[local] = static_cast<double>(region);
        phi_array[local] = level_set_at(x, region);
      }
  MLSLS_CALL(VecRestoreArray(phi, &phi_array));
  MLSLS_CALL(VecRestoreArray(chi, &chi_array));

  // The region table (its statistics come later).
  std::vector<Region>& rows = regions.rows();
  rows.assign(scene.primitives.size() + 1, Region{});
  for (size_t i = 0; i < rows.size(); ++i) {
    Region& row = rows[i];
    row.id = static_cast<PetscInt>(i);
    row.phase = i == 0 ? scene.ambient_phase : scene.primitives[i - 1].phase;
    row.density = row.phase == Phase::liquid ? p.liquid_density : p.gas_density;
    row.origin = i == 0 ? "ambient" : scene.primitives[i - 1].label;
    if (i > 0) row.velocity = scene.primitives[i - 1].velocity;
  }

  // Face velocities: a face whose two cells lie in regions of different densities starts
  // with their momentum, the mass-weighted mean of the regions' velocities with the
  // projection's density mixing (flow/pressure_projection: rho_f = theta rho_L + (1 - theta)
  // rho_U); any other face takes the velocity of the region at its centre (a region thinner
  // than a cell may hold it); zero normal velocity on the walls. A face a liquid-gas interface
  // crosses carries mostly the liquid's mass; given the gas's zero there, as the face-centre
  // rule did, a water drop translating at 0.5 m/s (R = 20 cells) started 2% slow (R = 10
  // cells: 3.5%). Between equal densities both rules sample the same jump to first order, and
  // the face-centre rule keeps the soap bubbles' collisions as they were: the length-weighted
  // mean left the 3D head-on pair's worst volume at 1.95% (1.96%), but moved the settled 3D
  // four bubbles (test_foam_3d, 32^3) from 2.74% to 5.55% off 120 degrees, another outcome of
  // a collision that amplifies any change.
  PetscInt fs[3] = {0, 0, 0}, fm[3] = {1, 1, 1};
  MLSLS_CALL(DMDAGetCorners(grid.face_dm(), &fs[0], &fs[1], &fs[2], &fm[0], &fm[1], &fm[2]));
  if (dim == 2) {
    fs[2] = 0;
    fm[2] = 1;
  }
  PetscScalar* u = nullptr;
  MLSLS_CALL(VecGetArray(face_velocity, &u));
  local = 0;
  for (PetscInt k = fs[2]; k < fs[2] + fm[2]; ++k)
    for (PetscInt j = fs[1]; j < fs[1] + fm[1]; ++j)
      for (PetscInt i = fs[0]; i < fs[0] + fm[0]; ++i, ++local) {
        const PetscInt index3[3] = {i, j, k};
        for (int c = 0; c < dim; ++c) {
          double value = 0.0;
          bool exists = true;  // faces beyond the last cell exist only for their own axis
          for (int d = 0; d < dim; ++d)
            if (d != c && index3[d] == grid.cells()[d]) exists = false;
          const bool wall = index3[c] == 0 || index3[c] == grid.cells()[c];
          if (exists && !wall) {
            std::array<PetscInt, 3> lower = {i, j, k};
            --lower[c];
            const std::array<double, 3> x_L = grid.cell_centre(lower[0], lower[1], lower[2]),
                                        x_U = grid.cell_centre(i, j, k);
            const size_t region_L = region_at(x_L), region_U = region_at(x_U);
            if (region_L == region_U || rows[region_L].density == rows[region_U].density) {
              value = rows[region_at(grid.face_centre(c, i, j, k))].velocity[c];
            } else {
              const double theta =
                  lower_side_fraction(level_set_at(x_L, region_L), level_set_at(x_U, region_U));
              const double mass_L = theta * rows[region_L].density,
                           mass_U = (1.0 - theta) * rows[region_U].density;
              value = (mass_L * rows[region_L].velocity[c] + mass_U * rows[region_U].velocity[c]) /
                      (mass_L + mass_U);
            }
          }
          u[dim * local + c] = value;
        }
      }
  MLSLS_CALL(VecRestoreArray(face_velocity, &u));
}

}  // namespace mlsls

namespace mlsls {

namespace {

// The regions' exact signed distances at a point, from the primitives near it: region k
// (primitive k-1) is P_k minus the later primitives, phi_k = max(d_k, -d_l, ...), and the
// ambient region 0 is the domain minus every primitive. Box faces on the walls do not count.
class RegionDistances {
 public:
  RegionDistances(const Scene& scene, const Grid& grid)
      : scene_(scene),
        grid_(grid),
        index_(spheres_of(scene, sphere_primitive_, others_), grid.dim(), grid.lower(),
               grid.upper()) {}

  // (region, phi) for every region with |phi| < reach at x.
  void at(const std::array<double, 3>& x, double reach,
          std::vector<std::pair<int, double>>& out) const {
    out.clear();
    near_ = others_;
    index_.visit_near(x, reach, [&](int s) { near_.push_back(sphere_primitive_[s]); });
    std::sort(near_.begin(), near_.end());
    near_.erase(std::unique(near_.begin(), near_.end()), near_.end());
    distance_.resize(near_.size());
    ambient_distance_.resize(near_.size());
    for (size_t m = 0; m < near_.size(); ++m) {
      const Primitive& p = scene_.primitives[near_[m]];
      distance_[m] = boundary_distance(p, x);
      ambient_distance_[m] =
          p.cuts_border_primitives ? p.ambient_signed_distance(x, grid_.dim()) : distance_[m];
    }
    for (size_t m = 0; m < near_.size(); ++m) {
      double phi = distance_[m];
      for (size_t l = m + 1; l < near_.size(); ++l) phi = std::max(phi, -distance_[l]);
      if (std::fabs(phi) < reach) out.emplace_back(static_cast<int>(near_[m]) + 1, phi);
    }
    double phi0 = -std::numeric_limits<double>::infinity();
    for (size_t m = 0; m < near_.size(); ++m) phi0 = std::max(phi0, -ambient_distance_[m]);
    if (near_.empty()) phi0 = -reach;
    if (std::fabs(phi0) < reach) out.emplace_back(0, phi0);
  }

 private:
  static std::vector<const Primitive*> spheres_of(const Scene& scene, std::vector<size_t>& index,
                                                  std::vector<size_t>& others) {
    std::vector<const Primitive*> spheres;
    for (size_t i = 0; i < scene.primitives.size(); ++i) {
      if (scene.primitives[i].kind == Primitive::Kind::sphere) {
        spheres.push_back(&scene.primitives[i]);
        index.push_back(i);
      } else {
        others.push_back(i);
      }
    }
    return spheres;
  }

  // Signed distance of primitive P as a region boundary: inside a box only its faces off the
  // walls count.
  double boundary_distance(const Primitive& p, const std::array<double, 3>& x) const {
    const double d = p.signed_distance(x, grid_.dim());
    if (p.kind != Primitive::Kind::box || d > 0) return d;
    const double tolerance = 1e-12 * grid_.h();
    double inside = std::numeric_limits<double>::infinity();
    for (int a = 0; a < grid_.dim(); ++a) {
      if (p.lower[a] > grid_.lower()[a] + tolerance) inside = std::min(inside, x[a] - p.lower[a]);
      if (p.upper[a] < grid_.upper()[a] - tolerance) inside = std::min(inside, p.upper[a] - x[a]);
    }
    return -inside;
  }

  const Scene& scene_;
  const Grid& grid_;
  std::vector<size_t> sphere_primitive_, others_;
  SphereIndex index_;
  mutable std::vector<size_t> near_;
  mutable std::vector<double> distance_;
  mutable std::vector<double> ambient_distance_;  // as region 0 sees each primitive
};

}  // namespace

void initial_regional_level_sets(const Scene& scene, const Grid& grid, double band,
                                 RegionalLevelSets& level_sets) {
  const RegionDistances distances(scene, grid);
  const int slots = level_sets.slots();
  PetscScalar* a = nullptr;
  MLSLS_CALL(VecGetArray(level_sets.global(), &a));
  const CellRange& r = grid.owned();
  PetscInt local = 0;
  std::vector<std::pair<int, double>> near;
  for (PetscInt k = r.begin[2]; k < r.end[2]; ++k)
    for (PetscInt j = r.begin[1]; j < r.end[1]; ++j)
      for (PetscInt i = r.begin[0]; i < r.end[0]; ++i, ++local) {
        double* cell = &a[local * kSlotDofs];
        clear_slots(cell);
        distances.at(grid.cell_centre(i, j, k), band, near);
        for (const auto& [region, phi] : near) insert_slot(cell, slots, region, phi);
      }
  MLSLS_CALL(VecRestoreArray(level_sets.global(), &a));
  level_sets.update_ghosts();
}

}  // namespace mlsls

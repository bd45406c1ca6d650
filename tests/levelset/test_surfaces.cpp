// Interface surfaces from the sparse regional level sets: exact signed distances of two
// circles (2D) / spheres (3D) in the slots must give contours of the right length / area,
// with vertices on the exact interface, oriented out of their region, the same on every rank
// count, and written to surfaces_<step>.h5 + surfaces.xmf.
//
// Tolerances. A contour vertex is the zero of the linear interpolant of phi along a dual edge
// of length L (h for marching squares; up to sqrt(3) h for the tetrahedra of the cube). Along
// a line, the distance to a circle/sphere of radius r has f'' <= 1 / rho, rho the distance to
// the centre, which is >= r - L on an edge that crosses the interface, so the chord's zero is
// within L^2 / (8 (r - L)) of the interface: 0.0145 h in 2D (r = 9.6 h, L = h) and 0.048 h
// in 3D (r = 9.6 h, L = sqrt(3) h); hence 0.02 h and 0.05 h. The length of a chord polygon
// inscribed in a circle is short by about theta^2 / 24 (theta ~ h / r), 0.05 % here, and
// the vertex errors add O(h^2 / r) of the same order: 0.5 % is a safe bound in 2D. In 3D the
// triangles of the tetrahedra are not inscribed in the sphere and their normals carry the
// O(h / r) error of a linear interpolant's gradient, so the area error is larger: 1 %.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "mlsls/core/error.hpp"
#include "mlsls/grid/grid.hpp"
#include "mlsls/grid/level_set_slots.hpp"
#include "mlsls/io/surfaces.hpp"
#include "support/test_support.hpp"

namespace mlsls {
namespace {

using Point = std::array<double, 3>;

// A circle (2D) or sphere (3D) occupied by region `region`; region 0 is the ambient outside.
struct Ball {
  Point centre;
  double radius;
  int region;
};

const std::vector<int> kPhases = {0, 1, 1};  // ambient liquid, two gas bubbles

double distance(int dim, const Point& x, const Point& y) {
  double s = 0.0;
  for (int d = 0; d < dim; ++d) s += (x[d] - y[d]) * (x[d] - y[d]);
  return std::sqrt(s);
}

double signed_distance(int dim, const Point& x, const Ball& ball) {
  return distance(dim, x, ball.centre) - ball.radius;
}

// The exact phi_region at x: the ball's own signed distance, or for the ambient region minus
// the distance to the nearest ball (positive inside the balls).
double exact_phi(int dim, const Point& x, const std::vector<Ball>& balls, int region) {
  double nearest = 1e300;
  for (const Ball& b : balls) {
    if (b.region == region) return signed_distance(dim, x, b);
    nearest = std::min(nearest, signed_distance(dim, x, b));
  }
  return -nearest;
}

// The outward unit normal of `region` at x (the gradient of the exact phi_region).
Point exact_normal(int dim, const Point& x, const std::vector<Ball>& balls, int region) {
  const Ball* ball = &balls[0];
  for (const Ball& b : balls)
    if (b.region == region ||
        (region == 0 && signed_distance(dim, x, b) < signed_distance(dim, x, *ball)))
      ball = &b;
  Point n{0, 0, 0};
  const double r = distance(dim, x, ball->centre);
  for (int d = 0; d < dim; ++d) n[d] = (x[d] - ball->centre[d]) / r * (region == 0 ? -1 : 1);
  return n;
}

// The slots of the balls' exact signed distances in a band 4h wide (|phi| < 2h), extracted.
SurfaceMesh extract_balls(const Grid& grid, const std::vector<Ball>& balls) {
  const int dim = grid.dim();
  const double band = 2.0 * grid.h();
  DM slot_dm = nullptr;
  Vec slots = nullptr, local = nullptr;
  MLSLS_CALL(DMDACreateCompatibleDMDA(grid.cell_dm(), kSlotDofs, &slot_dm));
  MLSLS_CALL(DMCreateGlobalVector(slot_dm, &slots));
  PetscScalar* a = nullptr;
  MLSLS_CALL(VecGetArray(slots, &a));
  const CellRange& r = grid.owned();
  PetscInt n = 0;
  for (PetscInt k = r.begin[2]; k < r.end[2]; ++k)
    for (PetscInt j = r.begin[1]; j < r.end[1]; ++j)
      for (PetscInt i = r.begin[0]; i < r.end[0]; ++i, ++n) {
        double* cell = a + n * kSlotDofs;
        clear_slots(cell);
        const Point x = grid.cell_centre(i, j, k);
        for (int region = 0; region <= static_cast<int>(balls.size()); ++region) {
          const double phi = exact_phi(dim, x, balls, region);
          if (std::fabs(phi) < band) insert_slot(cell, slots_for_dimension(dim), region, phi);
        }
      }
  MLSLS_CALL(VecRestoreArray(slots, &a));
  MLSLS_CALL(DMGetLocalVector(slot_dm, &local));
  MLSLS_CALL(DMGlobalToLocalBegin(slot_dm, slots, INSERT_VALUES, local));
  MLSLS_CALL(DMGlobalToLocalEnd(slot_dm, slots, INSERT_VALUES, local));
  SurfaceMesh mesh = extract_region_surfaces(grid, slot_dm, local, kPhases);
  // A global vector has no ghosts: refused rather than misread.
  EXPECT_THROW(extract_region_surfaces(grid, slot_dm, slots, kPhases), RunError);
  MLSLS_CALL(DMRestoreLocalVector(slot_dm, &local));
  MLSLS_CALL(VecDestroy(&slots));
  MLSLS_CALL(DMDestroy(&slot_dm));
  return mesh;
}

Point vertex(const SurfaceMesh& mesh, size_t e, int corner) {
  const int v = mesh.connectivity[mesh.nodes_per_element() * e + corner];
  return {mesh.vertices[3 * v], mesh.vertices[3 * v + 1], mesh.vertices[3 * v + 2]};
}

// Closed curves / surfaces: in 2D every vertex ends exactly two segments, in 3D every edge
// borders exactly two triangles (one rank's mesh: ranks do not share vertices).
bool is_closed(const SurfaceMesh& mesh) {
  std::map<std::pair<int, int>, int> uses;
  for (size_t e = 0; e < mesh.element_count(); ++e) {
    const int* v = &mesh.connectivity[mesh.nodes_per_element() * e];
    if (mesh.dim == 2) {
      ++uses[{v[0], -1}];
      ++uses[{v[1], -1}];
    } else {
      for (int c = 0; c < 3; ++c) {
        const int a = v[c], b = v[(c + 1) % 3];
        ++uses[{std::min(a, b), std::max(a, b)}];
      }
    }
  }
  for (const auto& entry : uses)
    if (entry.second != 2) return false;
  return !uses.empty();
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Reads a whole dataset as `type` (rank 0, serial HDF5 access), with its shape.
template <typename T>
std::vector<T> read_dataset(const std::string& file, const char* name, hid_t type,
                            std::vector<hsize_t>* dims) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
  const hid_t space = H5Dget_space(d);
  dims->assign(H5Sget_simple_extent_ndims(space), 0);
  H5Sget_simple_extent_dims(space, dims->data(), nullptr);
  std::vector<T> values(H5Sget_simple_extent_npoints(space));
  if (!values.empty()) H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(f);
  return values;
}

// Everything the brief promises, for one grid and set of balls.
void check_surfaces(const std::string& options, const std::vector<Ball>& balls,
                    double measure_tolerance, double vertex_tolerance, const std::string& name) {
  const Parameters p = testing::parameters_from(options);
  Grid grid(PETSC_COMM_WORLD, p);
  const int dim = grid.dim();
  const double h = grid.h();
  const SurfaceMesh mesh = extract_balls(grid, balls);
  ASSERT_EQ(mesh.dim, dim);
  ASSERT_EQ(mesh.regions, 3);

  // Length / area of each region against the exact one; the ambient region's is the sum.
  const std::vector<double> measure = region_measures(PETSC_COMM_WORLD, mesh);
  const double pi = std::acos(-1.0);
  std::vector<double> exact(3, 0.0);
  for (const Ball& b : balls) {
    exact[b.region] = dim == 2 ? 2 * pi * b.radius : 4 * pi * b.radius * b.radius;
    exact[0] += exact[b.region];
  }
  for (int region = 0; region < 3; ++region)
    EXPECT_NEAR(measure[region], exact[region], measure_tolerance * exact[region])
        << "region " << region << ": relative error "
        << (measure[region] - exact[region]) / exact[region];

  // Vertices on the exact interface; elements oriented out of their region; region/phase.
  double worst = 0.0;
  int misoriented = 0;
  for (size_t e = 0; e < mesh.element_count(); ++e) {
    const int region = mesh.region[e];
    ASSERT_EQ(mesh.phase[e], kPhases[region]);
    Point centroid{0, 0, 0};
    for (int c = 0; c < mesh.nodes_per_element(); ++c) {
      const Point x = vertex(mesh, e, c);
      worst = std::max(worst, std::fabs(exact_phi(dim, x, balls, region)) / h);
      for (int d = 0; d < 3; ++d) centroid[d] += x[d] / mesh.nodes_per_element();
      if (dim == 2) {
        EXPECT_EQ(x[2], grid.cell_centre(0, 0, 0)[2]);  // in the slab of fields.xmf
      }
    }
    const Point a = vertex(mesh, e, 0), b = vertex(mesh, e, 1);
    Point normal{b[1] - a[1], a[0] - b[0], 0.0};  // right-hand normal of a -> b
    if (dim == 3) {
      const Point c = vertex(mesh, e, 2);
      const Point u{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
      const Point v{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
      normal = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    }
    const Point n = exact_normal(dim, centroid, balls, region);
    // Degenerate elements (a vertex on a node) have no meaningful direction.
    if (element_measure(mesh, e) > 1e-6 * std::pow(h, dim - 1) &&
        normal[0] * n[0] + normal[1] * n[1] + normal[2] * n[2] <= 0.0)
      ++misoriented;
  }
  MPI_Allreduce(MPI_IN_PLACE, &worst, 1, MPI_DOUBLE, MPI_MAX, PETSC_COMM_WORLD);
  MPI_Allreduce(MPI_IN_PLACE, &misoriented, 1, MPI_INT, MPI_SUM, PETSC_COMM_WORLD);
  EXPECT_LT(worst, vertex_tolerance) << "farthest vertex from the interface, in h";
  EXPECT_EQ(misoriented, 0);
  if (testing::rank() == 0)
    std::printf("[ surfaces ] %dD: relative errors %.3e %.3e %.3e, farthest vertex %.4f h\n", dim,
                (measure[0] - exact[0]) / exact[0], (measure[1] - exact[1]) / exact[1],
                (measure[2] - exact[2]) / exact[2], worst);

  // The same surfaces as one rank alone finds them: equal element counts, equal measures up
  // to the order of the sums.
  const std::vector<long long> count = region_element_counts(PETSC_COMM_WORLD, mesh);
  std::vector<double> serial_measure(3, 0.0);
  std::vector<long long> serial_count(3, 0);
  if (testing::rank() == 0) {
    Grid serial(PETSC_COMM_SELF, testing::parameters_from(options, PETSC_COMM_SELF));
    const SurfaceMesh alone = extract_balls(serial, balls);
    serial_measure = region_measures(PETSC_COMM_SELF, alone);
    serial_count = region_element_counts(PETSC_COMM_SELF, alone);
    EXPECT_TRUE(is_closed(alone));
  }
  MPI_Bcast(serial_measure.data(), 3, MPI_DOUBLE, 0, PETSC_COMM_WORLD);
  MPI_Bcast(serial_count.data(), 3, MPI_LONG_LONG, 0, PETSC_COMM_WORLD);
  for (int region = 0; region < 3; ++region) {
    EXPECT_EQ(count[region], serial_count[region]) << "region " << region;
    EXPECT_NEAR(measure[region], serial_measure[region], 1e-12 * serial_measure[region]);
  }

  // Written and read back: element and vertex counts, global connectivity, the region of
  // each element; and an empty step is an empty .h5 and an empty collection in the XDMF.
  const std::string dir = testing::scratch_directory(name);
  SurfaceWriter writer(PETSC_COMM_WORLD, dir);
  writer.write(0, 0.0, mesh);
  SurfaceMesh empty;
  empty.dim = dim;
  empty.regions = 3;
  writer.write(1, 0.5, empty);
  long long vertices = static_cast<long long>(mesh.vertex_count());
  MPI_Allreduce(MPI_IN_PLACE, &vertices, 1, MPI_LONG_LONG, MPI_SUM, PETSC_COMM_WORLD);
  const long long elements = count[0] + count[1] + count[2];
  if (testing::rank() == 0) {
    const std::string file = dir + "/surfaces_000000.h5";
    std::vector<hsize_t> dims;
    const auto connectivity =
        read_dataset<long long>(file, "connectivity", H5T_NATIVE_LLONG, &dims);
    ASSERT_EQ(dims.size(), 2u);
    EXPECT_EQ(dims[0], static_cast<hsize_t>(elements));
    EXPECT_EQ(dims[1], static_cast<hsize_t>(mesh.nodes_per_element()));
    EXPECT_GE(*std::min_element(connectivity.begin(), connectivity.end()), 0);
    EXPECT_LT(*std::max_element(connectivity.begin(), connectivity.end()), vertices);
    read_dataset<double>(file, "vertices", H5T_NATIVE_DOUBLE, &dims);
    EXPECT_EQ(dims[0], static_cast<hsize_t>(vertices));
    EXPECT_EQ(dims[1], 3u);
    const auto region = read_dataset<int>(file, "region", H5T_NATIVE_INT, &dims);
    for (int r = 0; r < 3; ++r)
      EXPECT_EQ(std::count(region.begin(), region.end(), r), count[r]) << "region " << r;
    read_dataset<int>(file, "phase", H5T_NATIVE_INT, &dims);
    EXPECT_EQ(dims[0], static_cast<hsize_t>(elements));
    // Every element of the file is on the exact interface of its region: the global
    // connectivity points at the right rows.
    const auto positions = read_dataset<double>(file, "vertices", H5T_NATIVE_DOUBLE, &dims);
    double file_worst = 0.0;
    for (size_t i = 0; i < connectivity.size(); ++i) {
      const long long v = connectivity[i];
      const Point x{positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]};
      const int r = region[i / mesh.nodes_per_element()];
      file_worst = std::max(file_worst, std::fabs(exact_phi(dim, x, balls, r)) / h);
    }
    EXPECT_LT(file_worst, vertex_tolerance);
    read_dataset<double>(dir + "/surfaces_000001.h5", "vertices", H5T_NATIVE_DOUBLE, &dims);
    EXPECT_EQ(dims[0], 0u);
    const std::string xmf = read_text(dir + "/surfaces.xmf");
    EXPECT_NE(xmf.find(dim == 2 ? "TopologyType=\"Polyline\" NodesPerElement=\"2\""
                                : "TopologyType=\"Triangle\""),
              std::string::npos);
    EXPECT_NE(xmf.find("NumberOfElements=\"" + std::to_string(elements) + "\""), std::string::npos);
    EXPECT_NE(xmf.find("surfaces_000000.h5:/connectivity"), std::string::npos);
    EXPECT_EQ(xmf.find("surfaces_000001.h5"), std::string::npos);  // an empty collection
    EXPECT_NE(xmf.find("<Time Value=\"0.5\"/>"), std::string::npos);
    EXPECT_EQ(xmf.find(".tmp"), std::string::npos);
  }
}

TEST(Surfaces, TwoCirclesGiveClosedContoursOfTheRightLength) {
  // r = 9.6 h and 12.8 h; 6 h apart; both cross the rank boundaries at x, y = 0.5.
  const std::vector<Ball> balls = {{{0.32, 0.36, 0.0}, 0.15, 1}, {{0.68, 0.62, 0.0}, 0.20, 2}};
  check_surfaces("-dim 2 -grid_cells 64", balls, 5e-3, 0.02, "surfaces_2d");
}

TEST(Surfaces, TwoSpheresGiveClosedSurfacesOfTheRightArea) {
  // h = 1/32, r = 0.3 = 9.6 h, off the lattice's symmetry planes.
  const std::vector<Ball> balls = {{{0.52, 0.49, 0.51}, 0.3, 1}, {{1.47, 0.515, 0.495}, 0.3, 2}};
  check_surfaces("-dim 3 -grid_cells 64,32,32 -domain_upper 2,1,1", balls, 1e-2, 0.05,
                 "surfaces_3d");
}

}  // namespace
}  // namespace mlsls

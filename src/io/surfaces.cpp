// Interface surfaces: contouring the sparse regional level sets on the dual (cell-centre)
// lattice, their measures, and SurfaceWriter (HDF5 hyperslabs per rank + surfaces.xmf).
#include "mlsls/io/surfaces.hpp"

#include <hdf5.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <unordered_map>
#include <utility>

#include "mlsls/core/error.hpp"
#include "mlsls/grid/level_set_slots.hpp"
#include "mlsls/io/output.hpp"

namespace mlsls {

namespace {

using Point = std::array<double, 3>;

// A dual-lattice node: a cell centre, with its global cell index and phi_i there.
struct Node {
  long long id = 0;
  Point x{};
  double phi = 0.0;
  bool inside() const { return phi < 0.0; }  // phi == 0 counts as outside, consistently
};

// A contour vertex lies on the dual edge between two nodes; one vertex per (region, edge).
struct EdgeKey {
  long long low = 0, high = 0;
  int region = 0;
  bool operator==(const EdgeKey& o) const {
    return low == o.low && high == o.high && region == o.region;
  }
};

struct EdgeKeyHash {
  size_t operator()(const EdgeKey& k) const {
    size_t h = std::hash<long long>()(k.low);
    h ^= std::hash<long long>()(k.high) + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    h ^= std::hash<int>()(k.region) + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    return h;
  }
};

Point minus(const Point& a, const Point& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
Point cross(const Point& a, const Point& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Point& a, const Point& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
double norm(const Point& a) {
  return std::sqrt(dot(a, a));
}

// Appends vertices and elements to a SurfaceMesh, sharing vertices between the elements of
// this rank.
class SurfaceBuilder {
 public:
  SurfaceBuilder(SurfaceMesh& mesh, const std::vector<int>& region_phase)
      : mesh_(mesh), region_phase_(region_phase) {}

  // The zero of the linear interpolant of phi on edge (a, b), one sign change assumed.
  // Always interpolated from the lower node id, so the result does not depend on which
  // element (or rank) meets the edge first.
  int vertex(int region, const Node& a, const Node& b) {
    const Node& low = a.id < b.id ? a : b;
    const Node& high = a.id < b.id ? b : a;
    const EdgeKey key{low.id, high.id, region};
    const auto found = vertex_of_edge_.find(key);
    if (found != vertex_of_edge_.end()) return found->second;
    const double t = low.phi / (low.phi - high.phi);
    for (int d = 0; d < 3; ++d) mesh_.vertices.push_back(low.x[d] + t * (high.x[d] - low.x[d]));
    const int index = static_cast<int>(mesh_.vertices.size() / 3) - 1;
    vertex_of_edge_.emplace(key, index);
    return index;
  }

  Point position(int v) const {
    return {mesh_.vertices[3 * v], mesh_.vertices[3 * v + 1], mesh_.vertices[3 * v + 2]};
  }

  void add_element(int region, std::initializer_list<int> vertices) {
    mesh_.connectivity.insert(mesh_.connectivity.end(), vertices);
    mesh_.region.push_back(region);
    mesh_.phase.push_back(region_phase_[region]);
  }

 private:
  SurfaceMesh& mesh_;
  const std::vector<int>& region_phase_;
  std::unordered_map<EdgeKey, int, EdgeKeyHash> vertex_of_edge_;
};

// Marching squares on one dual square; corners counter-clockwise from the lowest:
// (0,0) (1,0) (1,1) (0,1). Edge e joins corners e and e + 1 (mod 4).
void contour_square(SurfaceBuilder& builder, int region, const Node* c, double h) {
  int mask = 0;
  for (int n = 0; n < 4; ++n)
    if (c[n].inside()) mask |= 1 << n;
  if (mask == 0 || mask == 15) return;
  // Pairs of edges joined by a segment; -1 ends the list. The saddles (5, 10) are resolved
  // below by the mean of the corners (the bilinear value at the square's centre).
  static const int kTable[16][4] = {
      {-1, -1, -1, -1}, {3, 0, -1, -1},   {0, 1, -1, -1},   {3, 1, -1, -1},
      {1, 2, -1, -1},   {-1, -1, -1, -1}, {0, 2, -1, -1},   {3, 2, -1, -1},
      {2, 3, -1, -1},   {0, 2, -1, -1},   {-1, -1, -1, -1}, {1, 2, -1, -1},
      {1, 3, -1, -1},   {0, 1, -1, -1},   {3, 0, -1, -1},   {-1, -1, -1, -1}};
  const int* edges = kTable[mask];
  if (mask == 5 || mask == 10) {
    // Corners 0, 2 (mask 5) or 1, 3 (mask 10) inside: cut off corners 1 and 3 (edge pairs
    // 0-1, 2-3) or corners 0 and 2 (edge pairs 3-0, 1-2), whichever the centre's sign says.
    static const int kCutOff13[4] = {0, 1, 2, 3}, kCutOff02[4] = {3, 0, 1, 2};
    const bool centre_inside = (c[0].phi + c[1].phi + c[2].phi + c[3].phi) < 0.0;
    edges = (mask == 5) == centre_inside ? kCutOff13 : kCutOff02;
  }
  for (int s = 0; s < 4 && edges[s] >= 0; s += 2) {
    int p = builder.vertex(region, c[edges[s]], c[(edges[s] + 1) % 4]);
    int q = builder.vertex(region, c[edges[s + 1]], c[(edges[s + 1] + 1) % 4]);
    // Region i (phi < 0) on the left of p -> q: the right-hand normal must go up the
    // gradient of the bilinear interpolant, taken at the segment's midpoint.
    const Point a = builder.position(p), b = builder.position(q);
    const double u = (0.5 * (a[0] + b[0]) - c[0].x[0]) / h;
    const double v = (0.5 * (a[1] + b[1]) - c[0].x[1]) / h;
    const double gx = (1 - v) * (c[1].phi - c[0].phi) + v * (c[2].phi - c[3].phi);
    const double gy = (1 - u) * (c[3].phi - c[0].phi) + u * (c[2].phi - c[1].phi);
    if ((b[1] - a[1]) * gx - (b[0] - a[0]) * gy < 0.0) std::swap(p, q);
    builder.add_element(region, {p, q});
  }
}

// Orients triangle (a, b, c) of a tetrahedron's zero plane so that its normal points from an
// inside node to an outside one: the plane separates them, so the sign test is exact.
void add_oriented_triangle(SurfaceBuilder& builder, int region, int a, int b, int c, const Node& in,
                           const Node& out) {
  const Point pa = builder.position(a);
  const Point normal = cross(minus(builder.position(b), pa), minus(builder.position(c), pa));
  if (dot(normal, minus(out.x, in.x)) < 0.0) std::swap(b, c);
  builder.add_element(region, {a, b, c});
}

// Marching tetrahedra on one tetrahedron of the dual cube.
void contour_tetrahedron(SurfaceBuilder& builder, int region, const Node* (&t)[4]) {
  int inside[4], outside[4], n_in = 0, n_out = 0;
  for (int n = 0; n < 4; ++n) {
    if (t[n]->inside())
      inside[n_in++] = n;
    else
      outside[n_out++] = n;
  }
  if (n_in == 0 || n_out == 0) return;
  const Node& in = *t[inside[0]];
  const Node& out = *t[outside[0]];
  if (n_in == 1 || n_out == 1) {  // one node apart: one triangle around it
    const int lone = n_in == 1 ? inside[0] : outside[0];
    int v[3], m = 0;
    for (int n = 0; n < 4; ++n)
      if (n != lone) v[m++] = builder.vertex(region, *t[lone], *t[n]);
    add_oriented_triangle(builder, region, v[0], v[1], v[2], in, out);
    return;
  }
  // Two and two: the quad (p r, p s, q s, q r) as two triangles.
  const Node &p = *t[inside[0]], &q = *t[inside[1]], &r = *t[outside[0]], &s = *t[outside[1]];
  const int pr = builder.vertex(region, p, r), ps = builder.vertex(region, p, s);
  const int qs = builder.vertex(region, q, s), qr = builder.vertex(region, q, r);
  add_oriented_triangle(builder, region, pr, ps, qs, in, out);
  add_oriented_triangle(builder, region, pr, qs, qr, in, out);
}

// The six tetrahedra of a cube sharing its main diagonal (corner 0 to corner 7; corner c
// is at offset (c & 1, c >> 1 & 1, c >> 2 & 1)). This split is the same in every cube, so the
// face diagonals of neighbouring cubes match and the surface is closed.
const int kTetrahedra[6][4] = {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7},
                               {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}};

void contour_cube(SurfaceBuilder& builder, int region, const Node (&c)[8]) {
  for (const auto& tet : kTetrahedra) {
    const Node* t[4] = {&c[tet[0]], &c[tet[1]], &c[tet[2]], &c[tet[3]]};
    contour_tetrahedron(builder, region, t);
  }
}

// --- files ---

int rank_of(MPI_Comm comm) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  return rank;
}

}  // namespace

// --- Extraction ------------------------------------------------------------------------------

SurfaceMesh extract_region_surfaces(const Grid& grid, DM slot_dm, Vec slots_local,
                                    const std::vector<int>& region_phase) {
  const int dim = grid.dim();
  PetscInt dm_dim = 0, global[3] = {1, 1, 1}, dof = 0, width = 0;
  MLSLS_CALL(DMDAGetInfo(slot_dm, &dm_dim, &global[0], &global[1], &global[2], nullptr, nullptr,
                         nullptr, &dof, &width, nullptr, nullptr, nullptr, nullptr));
  const auto& cells = grid.cells();
  if (dm_dim != dim || dof != kSlotDofs || global[0] != cells[0] || global[1] != cells[1] ||
      (dim == 3 && global[2] != cells[2]))
    throw RunError("surfaces: the slot DM does not match the grid");
  // Dual elements at the upper edge of the owned box need the next cell: one ghost layer.
  if (width < 1) throw RunError("surfaces: the slot DM needs a ghost width of at least 1");
  PetscInt xs, ys, zs, xm, ym, zm, gxs, gys, gzs, gxm, gym, gzm;
  MLSLS_CALL(DMDAGetCorners(slot_dm, &xs, &ys, &zs, &xm, &ym, &zm));
  MLSLS_CALL(DMDAGetGhostCorners(slot_dm, &gxs, &gys, &gzs, &gxm, &gym, &gzm));
  const CellRange& owned = grid.owned();
  if (xs != owned.begin[0] || ys != owned.begin[1] || (dim == 3 && zs != owned.begin[2]) ||
      xm != owned.end[0] - owned.begin[0] || ym != owned.end[1] - owned.begin[1])
    throw RunError("surfaces: the slot DM does not have the cell decomposition");
  PetscInt local_size = 0;
  MLSLS_CALL(VecGetLocalSize(slots_local, &local_size));
  if (local_size != gxm * gym * gzm * dof)
    throw RunError("surfaces: pass a ghosted local vector of the slot DM");

  SurfaceMesh mesh;
  mesh.dim = dim;
  mesh.regions = static_cast<int>(region_phase.size());
  SurfaceBuilder builder(mesh, region_phase);
  const double h = grid.h();
  const PetscScalar* slots = nullptr;
  MLSLS_CALL(VecGetArrayRead(slots_local, &slots));
  auto cell_slots = [&](PetscInt i, PetscInt j, PetscInt k) {
    const PetscInt local = ((k - gzs) * gym + (j - gys)) * gxm + (i - gxs);
    return slots + local * kSlotDofs;
  };
  const int corners = dim == 2 ? 4 : 8;
  // Corner offsets: 2D counter-clockwise (marching squares), 3D by bits (c & 1, c >> 1 & 1,
  // c >> 2 & 1) as kTetrahedra expects.
  static const int kSquare[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  Node nodes[8];
  const double* corner_slots[8] = {};
  PetscInt offset[8][3] = {};
  for (int c = 0; c < corners; ++c) {
    offset[c][0] = dim == 2 ? kSquare[c][0] : (c & 1);
    offset[c][1] = dim == 2 ? kSquare[c][1] : (c >> 1 & 1);
    offset[c][2] = dim == 2 ? 0 : (c >> 2 & 1);
  }
  bool bad_region = false;
  for (PetscInt k = owned.begin[2]; k < owned.end[2]; ++k) {
    if (dim == 3 && k + 1 >= cells[2]) continue;
    for (PetscInt j = owned.begin[1]; j < owned.end[1]; ++j) {
      if (j + 1 >= cells[1]) continue;
      for (PetscInt i = owned.begin[0]; i < owned.end[0]; ++i) {
        if (i + 1 >= cells[0]) continue;
        for (int c = 0; c < corners; ++c)
          corner_slots[c] = cell_slots(i + offset[c][0], j + offset[c][1], k + offset[c][2]);
        // Candidate regions: those of the lowest corner; the others must hold them too.
        for (int s = 0; s < kMaxSlots; ++s) {
          const double id = corner_slots[0][2 * s];
          if (id == kNoRegion) continue;
          const int region = static_cast<int>(id);
          if (region < 0 || region >= mesh.regions) {
            bad_region = true;
            continue;
          }
          bool covered = true, any_inside = false, any_outside = false;
          for (int c = 0; c < corners && covered; ++c) {
            covered = find_regional_phi(corner_slots[c], region, &nodes[c].phi);
            if (covered) (nodes[c].inside() ? any_inside : any_outside) = true;
          }
          if (!covered || !any_inside || !any_outside) continue;
          for (int c = 0; c < corners; ++c) {
            const PetscInt ci = i + offset[c][0], cj = j + offset[c][1], ck = k + offset[c][2];
            nodes[c].id = ci + cells[0] * (cj + static_cast<long long>(cells[1]) * ck);
            nodes[c].x = grid.cell_centre(ci, cj, ck);
          }
          if (dim == 2) {
            contour_square(builder, region, nodes, h);
          } else {
            contour_cube(builder, region, nodes);
          }
        }
      }
    }
  }
  MLSLS_CALL(VecRestoreArrayRead(slots_local, &slots));
  if (bad_region)
    throw RunError("surfaces: a slot holds a region id outside 0.." +
                   std::to_string(mesh.regions - 1));
  return mesh;
}

double element_measure(const SurfaceMesh& mesh, size_t element) {
  const int n = mesh.nodes_per_element();
  auto at = [&](int corner) {
    const int v = mesh.connectivity[n * element + corner];
    return Point{mesh.vertices[3 * v], mesh.vertices[3 * v + 1], mesh.vertices[3 * v + 2]};
  };
  const Point a = at(0);
  if (n == 2) return norm(minus(at(1), a));
  return 0.5 * norm(cross(minus(at(1), a), minus(at(2), a)));
}

std::vector<double> region_measures(MPI_Comm comm, const SurfaceMesh& mesh) {
  std::vector<double> measure(mesh.regions, 0.0);
  for (size_t e = 0; e < mesh.element_count(); ++e)
    measure[mesh.region[e]] += element_measure(mesh, e);
  MPI_Allreduce(MPI_IN_PLACE, measure.data(), mesh.regions, MPI_DOUBLE, MPI_SUM, comm);
  return measure;
}

std::vector<long long> region_element_counts(MPI_Comm comm, const SurfaceMesh& mesh) {
  std::vector<long long> count(mesh.regions, 0);
  for (int r : mesh.region) ++count[r];
  MPI_Allreduce(MPI_IN_PLACE, count.data(), mesh.regions, MPI_LONG_LONG, MPI_SUM, comm);
  return count;
}

// --- Writer ----------------------------------------------------------------------------------

std::string SurfaceWriter::file_name(PetscInt step) {
  char name[64];
  std::snprintf(name, sizeof(name), "surfaces_%06d.h5", static_cast<int>(step));
  return name;
}

void SurfaceWriter::write(PetscInt step, double time, const SurfaceMesh& mesh) {
  const std::string final_path = dir_ + "/" + file_name(step);
  const std::string temporary = final_path + ".tmp";
  const int columns = mesh.nodes_per_element();
  const long long local_vertices = static_cast<long long>(mesh.vertex_count());
  const long long local_elements = static_cast<long long>(mesh.element_count());
  if (mesh.connectivity.size() != static_cast<size_t>(columns * local_elements) ||
      mesh.phase.size() != mesh.region.size() || mesh.vertices.size() != 3 * mesh.vertex_count())
    throw RunError("surface writer: inconsistent surface arrays");
  // Rows of this rank in the file, and the totals.
  long long local[2] = {local_vertices, local_elements}, offset[2] = {0, 0}, total[2] = {0, 0};
  MPI_Exscan(local, offset, 2, MPI_LONG_LONG, MPI_SUM, comm_);
  if (rank_of(comm_) == 0) offset[0] = offset[1] = 0;  // MPI_Exscan leaves rank 0 undefined
  MPI_Allreduce(local, total, 2, MPI_LONG_LONG, MPI_SUM, comm_);
  // Local vertex indices become global ones: shift by this rank's first vertex row.
  std::vector<long long> connectivity(mesh.connectivity.begin(), mesh.connectivity.end());
  for (long long& v : connectivity) v += offset[0];

  const hid_t access = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_fapl_mpio(access, comm_, MPI_INFO_NULL);
  const hid_t file = H5Fcreate(temporary.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access);
  H5Pclose(access);
  if (file < 0) throw RunError("cannot create '" + temporary + "'");
  const unsigned element_columns = static_cast<unsigned>(columns);
  bool ok =
      write_rows(file, comm_, "vertices", H5T_NATIVE_DOUBLE, mesh.vertices.data(), local[0], 3);
  ok = write_rows(file, comm_, "connectivity", H5T_NATIVE_LLONG, connectivity.data(), local[1],
                  element_columns) &&
       ok;
  ok = write_rows(file, comm_, "region", H5T_NATIVE_INT, mesh.region.data(), local[1], 1) && ok;
  ok = write_rows(file, comm_, "phase", H5T_NATIVE_INT, mesh.phase.data(), local[1], 1) && ok;
  {  // The time, as fields_<step>.h5 carries it (same value on every rank).
    const hid_t scalar = H5Screate(H5S_SCALAR);
    const hid_t attribute =
        H5Acreate2(file, "time", H5T_NATIVE_DOUBLE, scalar, H5P_DEFAULT, H5P_DEFAULT);
    ok = ok && attribute >= 0 && H5Awrite(attribute, H5T_NATIVE_DOUBLE, &time) >= 0;
    if (attribute >= 0) H5Aclose(attribute);
    H5Sclose(scalar);
  }
  ok = H5Fclose(file) >= 0 && ok;
  int all_ok = ok ? 1 : 0;
  MPI_Allreduce(MPI_IN_PLACE, &all_ok, 1, MPI_INT, MPI_MIN, comm_);
  if (!all_ok) throw RunError("writing surfaces to '" + temporary + "' failed");
  commit_file(comm_, temporary, final_path);
  while (!history_.empty() && history_.back().step >= step) history_.pop_back();
  history_.push_back({step, time, total[0], total[1], mesh.dim});
  write_xdmf();
}

void SurfaceWriter::restore_history(const std::vector<OutputRecord>& steps, int dim) {
  history_.clear();
  for (const OutputRecord& r : steps) {
    const std::string path = dir_ + "/" + file_name(r.step);
    const long long vertices = dataset_rows(comm_, path, "vertices");
    const long long elements = dataset_rows(comm_, path, "region");
    if (vertices >= 0 && elements >= 0)
      history_.push_back({r.step, r.time, vertices, elements, dim});
  }
}

void SurfaceWriter::write_xdmf() const {
  if (rank_of(comm_) != 0) return;
  std::ostringstream x;
  x.precision(17);
  x << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
       "<Xdmf Version=\"2.0\">\n <Domain>\n"
       "  <Grid Name=\"surfaces\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  // Each step is a spatial collection holding one uniform grid, or none when the step has no
  // element at all: ParaView's XDMF reader fails on zero-sized data items, and an empty
  // collection among uniform grids draws a data type warning. (Leaving the step out would
  // show the previous step's surface at that time.)
  for (const SurfaceRecord& record : history_) {
    x << "   <Grid Name=\"step_" << record.step
      << "\" GridType=\"Collection\" CollectionType=\"Spatial\">\n"
      << "    <Time Value=\"" << record.time << "\"/>\n";
    if (record.elements > 0) {
      const std::string file = file_name(record.step);
      const long long n = record.vertices, m = record.elements;
      const int per_element = record.dim == 2 ? 2 : 3;
      x << "    <Grid Name=\"surfaces\" GridType=\"Uniform\">\n";
      if (record.dim == 2)
        x << "     <Topology TopologyType=\"Polyline\" NodesPerElement=\"2\" "
             "NumberOfElements=\""
          << m << "\">\n";
      else
        x << "     <Topology TopologyType=\"Triangle\" NumberOfElements=\"" << m << "\">\n";
      x << "      <DataItem Dimensions=\"" << m << " " << per_element
        << "\" NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">" << file
        << ":/connectivity</DataItem>\n"
        << "     </Topology>\n"
        << "     <Geometry GeometryType=\"XYZ\">\n"
        << "      <DataItem Dimensions=\"" << n
        << " 3\" NumberType=\"Float\" Precision=\"8\" "
           "Format=\"HDF\">"
        << file << ":/vertices</DataItem>\n"
        << "     </Geometry>\n";
      for (const char* name : {"region", "phase"})
        x << "     <Attribute Name=\"" << name << "\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
          << "      <DataItem Dimensions=\"" << m
          << "\" NumberType=\"Int\" Precision=\"4\" "
             "Format=\"HDF\">"
          << file << ":/" << name << "</DataItem>\n"
          << "     </Attribute>\n";
      x << "    </Grid>\n";
    }
    x << "   </Grid>\n";
  }
  x << "  </Grid>\n </Domain>\n</Xdmf>\n";
  write_text_file(dir_ + "/surfaces.xmf", x.str());
}

}  // namespace mlsls

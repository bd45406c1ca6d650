// Interface surfaces for viewing and validation: the zero contour of every regional level set
// phi_i, extracted from the sparse slots on the dual lattice whose nodes are cell centres
// (marching squares in 2D, marching tetrahedra in 3D), and written as surfaces_<step>.h5 with
// an XDMF temporal collection surfaces.xmf that ParaView opens.
#pragma once

#include <petscdm.h>
#include <petscvec.h>

#include <string>
#include <vector>

#include "mlsls/grid/grid.hpp"
#include "mlsls/io/output.hpp"

namespace mlsls {

// This rank's part of the interface surfaces: line segments (2D) or triangles (3D).
struct SurfaceMesh {
  int dim = 2;
  int regions = 0;                // region ids are 0 .. regions - 1
  std::vector<double> vertices;   // 3 per vertex (z = mid-layer of the cells in 2D)
  std::vector<int> connectivity;  // nodes_per_element() local vertex indices per element
  std::vector<int> region;        // per element: the region whose zero contour it is
  std::vector<int> phase;         // per element: that region's phase (0 liquid, 1 gas)

  int nodes_per_element() const { return dim == 2 ? 2 : 3; }
  size_t vertex_count() const { return vertices.size() / 3; }
  size_t element_count() const { return region.size(); }
};

// Extracts, for every region i, the zero contour of phi_i. `slots_local` is a ghosted local
// vector of `slot_dm` (kSlotDofs dofs per cell, ghost width >= 1, after DMGlobalToLocal);
// `region_phase[i]` is region i's phase. A dual square/cube is contoured for region i only
// where all its corner cells hold a slot for i. Each rank contours the dual elements whose
// lowest corner cell it owns, so the union over ranks does not depend on the rank count.
// Vertices come from linear interpolation of phi along dual edges (computed from the lower
// node to the upper one, so they are bitwise the same whichever element or rank finds them)
// and are shared within a rank. Elements are oriented with region i on the left of a segment
// (2D) / with the normal (b - a) x (c - a) pointing out of region i (3D).
// Collective only in that it reads ghost values the caller has already exchanged.
SurfaceMesh extract_region_surfaces(const Grid& grid, DM slot_dm, Vec slots_local,
                                    const std::vector<int>& region_phase);

// Length (2D) or area (3D) of one element.
double element_measure(const SurfaceMesh& mesh, size_t element);

// Total length (2D) / area (3D) of each region's surface over all ranks of `comm`
// (collective), indexed by region id.
std::vector<double> region_measures(MPI_Comm comm, const SurfaceMesh& mesh);

// Total number of elements of each region over all ranks of `comm` (collective).
std::vector<long long> region_element_counts(MPI_Comm comm, const SurfaceMesh& mesh);

// One step of surfaces.xmf.
struct SurfaceRecord {
  PetscInt step = 0;
  double time = 0.0;
  long long vertices = 0;
  long long elements = 0;
  int dim = 2;
};

// surfaces_<step>.h5: datasets vertices (N,3) double, connectivity (M,2|3) int64 of global
// vertex indices, region (M) and phase (M) int32; each rank writes its rows with a hyperslab,
// collectively. surfaces.xmf indexes the steps: each a spatial collection of one uniform grid
// (Polyline in 2D, Triangle in 3D; region and phase as cell data), so that a step with no
// element at all (empty datasets in its .h5) can be an empty collection, which ParaView
// reads as an empty surface where it rejects zero-sized data items.
class SurfaceWriter {
 public:
  SurfaceWriter(MPI_Comm comm, std::string dir) : comm_(comm), dir_(std::move(dir)) {}
  void write(PetscInt step, double time, const SurfaceMesh& mesh);
  std::vector<SurfaceRecord>& history() { return history_; }
  // On restart: the outputs of `steps` (those of the fields) that exist on disk.
  void restore_history(const std::vector<OutputRecord>& steps, int dim);
  static std::string file_name(PetscInt step);

 private:
  void write_xdmf() const;
  MPI_Comm comm_;
  std::string dir_;
  std::vector<SurfaceRecord> history_;
};

}  // namespace mlsls

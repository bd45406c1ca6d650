// The background grid G (paper 4.1.2) over PETSc DMDAs: cell-centred scalar fields and MAC
// face velocities, decomposed alike over the ranks.
#pragma once

#include <petscdmda.h>

#include <array>
#include <vector>

#include "mlsls/core/parameters.hpp"

namespace mlsls {

// Index box of cells [begin, end) owned by this rank (third axis is [0,1) in 2D).
struct CellRange {
  std::array<PetscInt, 3> begin{};
  std::array<PetscInt, 3> end{};
  PetscInt count() const { return (end[0] - begin[0]) * (end[1] - begin[1]) * (end[2] - begin[2]); }
};

class Grid {
 public:
  Grid(MPI_Comm comm, const Parameters& parameters);
  ~Grid();
  Grid(const Grid&) = delete;
  Grid& operator=(const Grid&) = delete;

  MPI_Comm comm() const { return comm_; }
  int dim() const { return dim_; }
  double h() const { return h_; }
  double cell_volume() const { return dim_ == 2 ? h_ * h_ : h_ * h_ * h_; }
  const std::array<PetscInt, 3>& cells() const { return cells_; }
  const std::array<double, 3>& lower() const { return lower_; }
  const std::array<double, 3>& upper() const { return upper_; }
  PetscInt ghost_width() const { return ghost_width_; }
  const CellRange& owned() const { return owned_; }

  // Cell-centred scalars (chi, phi, pressure, density): one dof per cell.
  DM cell_dm() const { return cell_dm_; }
  // MAC velocity: `dim` dofs per point, component d at the lower face of cell i in direction
  // d; one more point than cells per direction so that the upper boundary faces exist.
  DM face_dm() const { return face_dm_; }
  // Cell-centred 3-vectors for output (ParaView wants 3 components in 2D too).
  DM cell_vector_dm() const { return cell_vector_dm_; }

  // A new DMDA with the cell decomposition and `dof` values per point; with `faces`, one
  // more point per direction (as face_dm). The caller destroys it.
  DM create_aligned_dm(PetscInt dof, bool faces) const;

  // Position of the centre of cell (i, j, k).
  std::array<double, 3> cell_centre(PetscInt i, PetscInt j, PetscInt k) const {
    return {lower_[0] + (i + 0.5) * h_, lower_[1] + (j + 0.5) * h_,
            dim_ == 3 ? lower_[2] + (k + 0.5) * h_ : 0.5 * (lower_[2] + upper_[2])};
  }
  // Position of the centre of the lower face of cell (i, j, k) in direction `axis`.
  std::array<double, 3> face_centre(int axis, PetscInt i, PetscInt j, PetscInt k) const {
    std::array<double, 3> x = cell_centre(i, j, k);
    x[axis] -= 0.5 * h_;
    return x;
  }

 private:
  MPI_Comm comm_;
  int dim_;
  double h_;
  std::array<PetscInt, 3> cells_;
  std::array<double, 3> lower_;
  std::array<double, 3> upper_;
  PetscInt ghost_width_;
  CellRange owned_;
  std::array<PetscInt, 3> ranks_ = {1, 1, 1};         // ranks per direction
  std::array<std::vector<PetscInt>, 3> cell_ranges_;  // cells per rank per direction
  DM cell_dm_ = nullptr;
  DM face_dm_ = nullptr;
  DM cell_vector_dm_ = nullptr;
};

}  // namespace mlsls

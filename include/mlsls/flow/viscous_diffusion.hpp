// Optional variable-viscosity diffusion of the MAC velocity (issue 6; the paper's flow is
// inviscid), backward Euler in time:
//   rho_f u_f - dt [div(2 mu D(u))]_f = rho_f u*_f,   D(u) = (grad u + grad u^T) / 2,
// or Crank-Nicolson: rho_f u_f - dt/2 [div(2 mu D(u))]_f = rho_f u*_f + dt/2 [div(2 mu D(u*))]_f,
// whose right-hand side is 2 rho_f u* - A u* for the operator A = rho - dt/2 div(2 mu D),
// one coupled symmetric positive definite system for all components, solved by a PETSc KSP
// with the options prefix "viscous_". Scenes whose viscosities are all zero never build it.
#pragma once

#include <petscksp.h>

#include <array>
#include <vector>

#include "mlsls/core/parameters.hpp"
#include "mlsls/grid/grid.hpp"

namespace mlsls {

// What one solve did, identical on every rank.
struct ViscousSolveStats {
  PetscInt iterations = 0;
};

class ViscousDiffusion {
 public:
  // walls[2 d + s]: the lower (s = 0) and upper (s = 1) wall of axis d.
  ViscousDiffusion(const Grid& grid, const std::array<WallSlip, 6>& walls);
  ~ViscousDiffusion();
  ViscousDiffusion(const ViscousDiffusion&) = delete;
  ViscousDiffusion& operator=(const ViscousDiffusion&) = delete;

  // Diffuses face_velocity (global, grid.face_dm(); u* in, u out) over dt. face_density:
  // rho_f (grid.face_dm(), as for the projection); chi: region per cell (grid.cell_dm());
  // region_viscosity[r]: mu of region r (Pa s). A cell's viscosity is its region's; the
  // shear stresses on cell edges take the mean of the cells around the edge, the normal
  // stresses in cell centres the cell's own. Throws StepFailure when the solver diverges.
  ViscousSolveStats diffuse(double dt, Vec face_density, Vec chi,
                            const std::vector<double>& region_viscosity, Vec face_velocity,
                            bool crank_nicolson = false);

  KSP ksp() const { return ksp_; }

 private:
  void assemble(double dt, Vec face_density, Vec chi, const std::vector<double>& viscosity,
                Vec face_velocity);

  const Grid& grid_;
  std::array<WallSlip, 6> walls_;
  DM dm_ = nullptr;  // face layout, box stencil of width 1
  Mat operator_ = nullptr;
  Vec rhs_ = nullptr;
  Vec applied_ = nullptr;  // A u*, Crank-Nicolson's explicit half (made on its first use)
  KSP ksp_ = nullptr;
};

}  // namespace mlsls

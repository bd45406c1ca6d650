// Time step: the advection CFL limit dt <= CFL h / max|u|, bounded by -max_dt and by the
// time left to -end_time; with -flow also the capillary and gravity limits.
#include <algorithm>
#include <cmath>
#include <limits>

#include "mlsls/app/simulation.hpp"
#include "mlsls/core/error.hpp"
#include "mlsls/flow/prescribed_velocity.hpp"
#include "mlsls/grid/dmda_arrays.hpp"

namespace mlsls {
namespace {

// Whether two gas regions share a cell face anywhere (a film). Collective.
bool gas_regions_touch(const Grid& grid, Vec chi, const RegionTable& regions) {
  const int dim = grid.dim();
  LocalCopy local(grid.cell_dm(), chi, -1.0);
  const ArrayBox cells = ghosted_box(grid.cell_dm(), dim);
  const CellRange& owned = grid.owned();
  auto gas_region = [&](PetscInt i, PetscInt j, PetscInt k) {
    const long r = std::lround(PetscRealPart(local.values()[cells.index(i, j, k)]));
    return has_phase(regions, r, Phase::gas) ? r : -1L;
  };
  int touch = 0;
  for (PetscInt k = owned.begin[2]; k < owned.end[2] && !touch; ++k)
    for (PetscInt j = owned.begin[1]; j < owned.end[1] && !touch; ++j)
      for (PetscInt i = owned.begin[0]; i < owned.end[0] && !touch; ++i) {
        const long here = gas_region(i, j, k);
        if (here < 0) continue;
        const PetscInt next[3][3] = {{i + 1, j, k}, {i, j + 1, k}, {i, j, k + 1}};
        for (int d = 0; d < dim && !touch; ++d) {
          if (next[d][d] >= grid.cells()[d]) continue;
          const long there = gas_region(next[d][0], next[d][1], next[d][2]);
          touch = there >= 0 && there != here;
        }
      }
  MPI_Allreduce(MPI_IN_PLACE, &touch, 1, MPI_INT, MPI_LOR, grid.comm());
  return touch != 0;
}

}  // namespace

Simulation::TimeStep Simulation::compute_time_step() const {
  const Parameters& p = parameters_;
  double max_speed = 0.0;
  if (p.prescribed_velocity == PrescribedVelocity::none) {
    MLSLS_CALL(VecNorm(face_velocity_, NORM_INFINITY, &max_speed));
    if (particles_use_extension_) {
      // The particles moved through the liquid's extrapolation over the gas faces next to it
      // (flow_step.cpp), which may be faster there than the faces' own normal part.
      double particle_speed = 0.0;
      MLSLS_CALL(VecNorm(particle_velocity_, NORM_INFINITY, &particle_speed));
      max_speed = std::max(max_speed, particle_speed);
    }
  } else {
    // The speed over the whole step, not at its start: the vortex and deformation fields
    // scale with cos(pi t / T) and vanish at t = T / 2, where a step sized by the field at its
    // start took -max_dt (the single vortex at 256^2 moved 54 cells in that one step and tore
    // the spiral apart). The field at the step's middle and end can only shorten the step, and
    // each shorter one is checked again.
    Vec probe = nullptr;
    MLSLS_CALL(VecDuplicate(face_velocity_, &probe));
    auto speed_at = [&](double t) {
      set_prescribed_velocity(*grid_, p, t, probe);
      double speed = 0.0;
      MLSLS_CALL(VecNorm(probe, NORM_INFINITY, &speed));
      return speed;
    };
    max_speed = speed_at(time_);
    for (int pass = 0; pass < 8; ++pass) {
      double step = std::min(p.max_dt, p.end_time - time_);
      if (max_speed > 0.0) step = std::min(step, p.cfl * grid_->h() / max_speed);
      const double later = std::max(speed_at(time_ + 0.5 * step), speed_at(time_ + step));
      if (later <= max_speed) break;
      max_speed = later;
    }
    MLSLS_CALL(VecDestroy(&probe));
  }
  double dt = p.max_dt;
  const char* binding = "-max_dt";
  // The bound of the limits that do not depend on the flow's speed (capillary, gravity).
  double speed_free = std::numeric_limits<double>::infinity();
  auto limit = [&](double bound, const char* name) {
    if (!(bound >= dt)) dt = bound, binding = name;  // NaN bounds win: reported
  };
  auto speed_free_limit = [&](double bound, const char* name) {
    speed_free = std::min(speed_free, bound);
    limit(bound, name);
  };
  const double h = grid_->h();
  if (max_speed > 0.0) limit(p.cfl * h / max_speed, "the advection CFL limit");
  if (p.flow) {
    // Capillary waves (Brackbill et al.): dt <= sqrt((rho_1 + rho_2) h^3 / (4 pi k gamma)) for
    // each kind of interface the grid has: liquid-gas (k = 1), and gas-gas films (k = 2) where
    // two gas regions touch. (Counting regions was not enough: a piece of gas split off a
    // rising bubble in liquid cut the step 32-fold, a limit for a film that did not exist.)
    if (p.surface_tension > 0.0) {
      int gas = 0, liquid = 0;
      for (const Region& r : regions_.rows()) (r.phase == Phase::gas ? gas : liquid) += 1;
      auto capillary = [&](double density_sum, double k) {
        return std::sqrt(density_sum * h * h * h / (4.0 * M_PI * k * p.surface_tension));
      };
      if (gas > 0 && liquid > 0)
        speed_free_limit(capillary(p.liquid_density + p.gas_density, 1),
                         "the liquid-gas capillary limit sqrt((rho_l + rho_g) h^3 / (4 pi gamma))");
      if (gas > 1 && gas_regions_touch(*grid_, chi_, regions_))
        speed_free_limit(capillary(2.0 * p.gas_density, 2),
                         "the gas-gas film capillary limit sqrt(2 rho_g h^3 / (8 pi gamma))");
    }
    // Gravity: a body starting from rest falls at most CFL h in one step, g dt^2 / 2 <= CFL h.
    const double g = std::sqrt(p.gravity[0] * p.gravity[0] + p.gravity[1] * p.gravity[1] +
                               p.gravity[2] * p.gravity[2]);
    if (g > 0.0)
      speed_free_limit(std::sqrt(2.0 * p.cfl * h / g), "the gravity limit sqrt(2 CFL h / |g|)");
  }
  // Divergence control's gains scale with 1 / dt. Taken from a dt the advection limit has
  // cut, a velocity spike stiffens the controller, whose source feeds the spike: the four
  // bubbles' dt fell from 1.35e-3 s to 1e-35 s in 20 steps. The speed-free step stops that.
  const double control =
      std::isfinite(speed_free) ? std::max(dt, std::min(speed_free, p.max_dt)) : dt;
  TimeStep step{dt, dt, control, binding};
  step.max_speed = max_speed;
  if (p.flow) step.runaway_cells = max_speed * std::min(speed_free, p.max_dt) / h;
  const double left = p.end_time - time_;
  // Take the remainder in one step rather than leave a sliver for the next.
  if (dt >= left || left - dt < 1e-6 * dt) step.dt = left;
  return step;
}

}  // namespace mlsls

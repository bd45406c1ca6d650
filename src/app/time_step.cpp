// Time step: the advection CFL limit dt <= CFL h / max|u|, bounded by -max_dt and by the
// time left to -end_time. (The capillary and gravity limits join with the flow solver.)
#include <algorithm>

#include "mlsls/app/simulation.hpp"
#include "mlsls/core/error.hpp"
#include "mlsls/flow/prescribed_velocity.hpp"

namespace mlsls {

double Simulation::compute_time_step() const {
  const Parameters& p = parameters_;
  double max_speed = 0.0;
  if (p.prescribed_velocity != PrescribedVelocity::none) {
    // The field at the start of the step bounds the speed of this step closely enough.
    double speed = 0.0;
    MLSLS_CALL(VecNorm(face_velocity_, NORM_INFINITY, &speed));
    max_speed = speed;
    if (max_speed == 0.0) {
      // First step of a prescribed run: evaluate the field once to know its speed.
      Vec probe = nullptr;
      MLSLS_CALL(VecDuplicate(face_velocity_, &probe));
      set_prescribed_velocity(*grid_, p, time_, probe);
      MLSLS_CALL(VecNorm(probe, NORM_INFINITY, &max_speed));
      MLSLS_CALL(VecDestroy(&probe));
    }
  } else {
    MLSLS_CALL(VecNorm(face_velocity_, NORM_INFINITY, &max_speed));
  }
  double dt = p.max_dt;
  if (max_speed > 0.0) dt = std::min(dt, p.cfl * grid_->h() / max_speed);
  const double left = p.end_time - time_;
  // Take the remainder in one step rather than leave a sliver for the next.
  if (dt >= left || left - dt < 1e-6 * dt) dt = left;
  return dt;
}

}  // namespace mlsls

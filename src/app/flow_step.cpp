// The flow stage of the time step (paper 5.1, with -flow), in the paper's order:
//   u* = advect(u^n)                 MacCormack with a clamp limiter (flow/advect_velocity)
//   u* += dt g                       gravity
//   J_f = k gamma kappa              surface-tension jumps from the MLS curvature at x_theta
//   rho_f                            face densities by the length fraction theta
//   u^{n+1} = u* - dt/rho_f (grad p - J)   with div u^{n+1} = 0   (flow/pressure_projection)
// The interfaces then move with u^{n+1} (track_interfaces).
#include "mlsls/app/simulation.hpp"
#include "mlsls/core/error.hpp"
#include "mlsls/flow/advect_velocity.hpp"
#include "mlsls/flow/surface_tension.hpp"
#include "mlsls/levelset/tracking.hpp"

namespace mlsls {

void Simulation::solve_flow() {
  const Parameters& p = parameters_;
  double start = MPI_Wtime();
  MLSLS_CALL(PetscLogStagePush(stage_advect_velocity_));
  advect_velocity(*grid_, AdvectionParameters{}, dt_, face_velocity_);
  add_gravity(*grid_, p.gravity, dt_, face_velocity_);
  MLSLS_CALL(PetscLogStagePop());
  stage_seconds_.advect_velocity += MPI_Wtime() - start;

  start = MPI_Wtime();
  MLSLS_CALL(PetscLogStagePush(stage_projection_));
  MLSLS_CALL(VecSet(face_jump_, 0.0));
  if (level_sets_ && p.surface_tension > 0.0) {
    // Curvature fits near rank borders need the neighbours' particles.
    Particles with_halo = particles_;
    exchange_->exchange_halo(with_halo, tracking_halo_width(*grid_, p.tracking));
    surface_tension_jumps(*grid_, p.tracking, with_halo, regions_, chi_, phi_, p.surface_tension,
                          face_jump_);
  }
  std::vector<double> density;
  for (const Region& r : regions_.rows()) density.push_back(r.density);
  compute_face_density(*grid_, phi_, chi_, density, face_density_);
  projection_->set_face_density(face_density_);
  const PressureSolveStats stats = projection_->project(dt_, face_velocity_, pressure_, face_jump_);
  solver_iterations_ = stats.iterations;
  MLSLS_CALL(PetscLogStagePop());
  stage_seconds_.projection += MPI_Wtime() - start;
}

}  // namespace mlsls

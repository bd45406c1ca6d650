// The flow stage of the time step (paper 5.1, with -flow), in the paper's order:
//   u^n on the faces the liquid took over since the last step = the liquid's own, extended
//                                    (flow/velocity_extension)
//   u* = advect(u^n)                 MacCormack, each phase by itself (flow/advect_velocity)
//   u* += dt g                       gravity
//   rho_f                            face densities by the length fraction theta
//   rho_f u* - dt div(2 mu D(u*)) = rho_f u*   only where a phase has a viscosity (issue 6;
//                                    the paper is inviscid; flow/viscous_diffusion)
//   J_f = k gamma kappa              surface-tension jumps from the MLS curvature at x_theta
//   s_i                              divergence control: a source per region (Kim 2007)
//   u^{n+1} = u* - dt/rho_f (grad p - J)   with div u^{n+1} = 0   (flow/pressure_projection)
//   u^{n+1} on gas faces next to the liquid += the normal part of the liquid's extrapolation,
//   which the particles move through (flow/velocity_extension)
// The interfaces then move with u^{n+1} (track_interfaces).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mlsls/app/simulation.hpp"
#include "mlsls/core/error.hpp"
#include "mlsls/flow/advect_velocity.hpp"
#include "mlsls/flow/surface_tension.hpp"
#include "mlsls/flow/velocity_extension.hpp"
#include "mlsls/levelset/tracking.hpp"

namespace mlsls {

void Simulation::solve_flow() {
  const Parameters& p = parameters_;
  const bool last_phases_known = particles_use_extension_;  // face_phase_: last step's
  particles_use_extension_ = false;  // set once this step's particle_velocity_ is filled
  double start = MPI_Wtime();
  MLSLS_CALL(PetscLogStagePush(stage_advect_velocity_));
  // Reverting to semi-Lagrangian where MacCormack leaves the stencil's bounds (Selle et al.
  // 2008) is the default: with clamping, the inviscid mode-2 drop oscillation (D/h 12.8,
  // density ratio 1) gains energy, its kinetic-energy peaks 30-60% higher after three
  // periods; reverted they decay by about 15%, semi-Lagrangian alone by 40%.
  static_assert(static_cast<int>(AdvectionLimiter::none) == 0 &&
                    static_cast<int>(AdvectionLimiter::clamp) == 1 &&
                    static_cast<int>(AdvectionLimiter::revert_to_semi_lagrangian) == 2,
                "-velocity_limiter's indices follow AdvectionLimiter");
  AdvectionParameters advection;
  advection.limiter = static_cast<AdvectionLimiter>(p.velocity_limiter);
  // Each face belongs to the phase that carries most of its mass (velocity_extension.hpp).
  // Inviscid scenes only: with a viscosity the velocity is continuous across the interface,
  // and overwriting the gas's (density ratio 10 in Hysing's case 1) moved the bubble's rise.
  // And a light gas only, ratio 10 or more: the gas faces then follow the liquid. Mode-2 drop,
  // D/h 12.8, kinetic-energy damping and omega against Lamb's, extension on / off: ratio 1000
  // 0.17 +0.60% / 3.64 +0.09%, ratio 10 0.09 -1.35% / 2.35 -2.37%, ratio 3 0.11 -4.06% /
  // 2.12 -3.20%, ratio 1 2.25 +8.5% / 1.66 -3.5%.
  const bool extension =
      p.velocity_extension && !viscous_ && p.gas_density <= 0.1 * p.liquid_density;
  // The faces the liquid took over since the last projection start from the liquid's own
  // velocity (start_taken_faces_from_their_class); face_phase_ still holds the last step's
  // phases. With -velocity_extension_whole those faces already hold the liquid's whole
  // extrapolation. Only the liquid's: doing the gas's too kept the translating drop's air
  // within 1.33 U (not 1.37 U) but stopped the 2D life cycle of a bubble at t = 0.386 s
  // instead of 0.452 s. Not after a restart (face_phase_ is not checkpointed): its first step
  // leaves those faces as they are.
  Vec phase_before = nullptr;
  if (extension && last_phases_known && !p.velocity_extension_whole) {
    MLSLS_CALL(DMGetGlobalVector(grid_->face_dm(), &phase_before));
    MLSLS_CALL(VecCopy(face_phase_, phase_before));
  }
  compute_face_density(*grid_, phi_, chi_, regions_.densities(), face_density_,
                       extension ? face_phase_ : nullptr);
  if (extension) {
    PetscScalar* phase = nullptr;
    PetscInt n = 0;
    MLSLS_CALL(VecGetLocalSize(face_phase_, &n));
    MLSLS_CALL(VecGetArray(face_phase_, &phase));
    for (PetscInt f = 0; f < n; ++f) {
      const long region = std::lround(PetscRealPart(phase[f]));
      phase[f] = region < 0 ? -1.0 : static_cast<double>(regions_[region].phase);
    }
    MLSLS_CALL(VecRestoreArray(face_phase_, &phase));
    if (phase_before) {
      start_taken_faces_from_their_class(*grid_, phase_before, face_phase_,
                                         static_cast<int>(Phase::liquid), face_velocity_);
      MLSLS_CALL(DMRestoreGlobalVector(grid_->face_dm(), &phase_before));
    }
    advect_velocity_by_class(*grid_, advection, dt_, face_phase_, 2, face_velocity_);
  } else {
    advect_velocity(*grid_, advection, dt_, face_velocity_);
  }
  add_gravity(*grid_, p.gravity, dt_, face_velocity_);
  MLSLS_CALL(PetscLogStagePop());
  stage_seconds_.advect_velocity += MPI_Wtime() - start;
  if (viscous_) {
    start = MPI_Wtime();
    MLSLS_CALL(PetscLogStagePush(stage_viscosity_));
    std::vector<double> viscosity;
    for (const Region& r : regions_.rows())
      viscosity.push_back(r.phase == Phase::liquid ? p.liquid_viscosity : p.gas_viscosity);
    try {
      viscous_iterations_ =
          viscous_->diffuse(dt_, face_density_, chi_, viscosity, face_velocity_,
                            p.viscosity_crank_nicolson)
              .iterations;
    } catch (const StepFailure& failure) {
      throw StepFailure(std::string("stage viscosity: ") + failure.what());
    }
    MLSLS_CALL(PetscLogStagePop());
    stage_seconds_.viscosity += MPI_Wtime() - start;
  }

  start = MPI_Wtime();
  MLSLS_CALL(PetscLogStagePush(stage_projection_));
  MLSLS_CALL(VecSet(face_jump_, 0.0));
  if (level_sets_ && p.surface_tension > 0.0) {
    // The curvature fits take a kernel of -curvature_mls_radius (3 cells) instead of the
    // tracking's 2. Fitted on moving particles at radius 2, the curvature is noisy enough
    // that the inviscid mode-2 drop (D/h 12.8, ratio 1000) oscillates 9% slow and its energy
    // grows; at 3 it is 1.8% slow and loses energy slowly (fitted damped cosines of its
    // second moment; 2.5: -4.2%, 3.5: -2.8%). With the particles settled onto their MLS
    // surfaces every step (track_interfaces) it was -2.3% at D/h 12.8 and -1.5% at 25.6 with
    // one pass, and radius 2 again worse (-3.4%); settled to tolerance, +3.1%, +0.4% and
    // -0.6% at D/h 6.4, 12.8 and 25.6 (kinetic-energy peaks). Fits near rank borders need
    // the neighbours' particles within the wider of the two radii.
    TrackingParameters curvature_fit = p.tracking;
    curvature_fit.mls_radius = p.curvature_mls_radius;
    Particles with_halo = particles_;
    exchange_->exchange_halo(with_halo, std::max(tracking_halo_width(*grid_, p.tracking),
                                                 tracking_halo_width(*grid_, curvature_fit)));
    const double max_curvature =
        resolvable_curvature(static_cast<int>(p.dim), p.curvature_min_radius, grid_->h());
    const SurfaceTensionStats jumps =
        surface_tension_jumps(*grid_, curvature_fit, with_halo, regions_, chi_, phi_,
                              p.surface_tension, max_curvature, face_jump_,
                              p.curvature_remove_fit_bias);
    if (monitor_tracking_)
      PetscPrintf(comm_,
                  "  surface tension: faces %lld  one_sided %lld  no_curvature %lld  "
                  "bounded %lld\n",
                  jumps.interface_faces, jumps.one_sided, jumps.no_curvature, jumps.bounded);
  }
  // Divergence control (Kim et al. 2007): each region's volume error x = (V - V0) / V0
  // drives a source div u = -(k_p x + k_i integral x dt) in its cells, a PI controller with
  // Kim's gains k_p = 2.3 / (25 dt), k_i = (k_p / 8.4)^2; -volume_control_steps sets the 25,
  // -volume_control_damping zeta in k_i = (k_p / (2 zeta))^2, Kim's zeta being 4.2
  // (parameters.hpp: what a slower control costs and saves). Their dt is not the last step cut
  // to -end_time (a sliver step's 1/dt gain turned the volume error into a velocity spike:
  // the oscillating drop's kinetic energy x14 in its last step of 2.4e-5 s), nor one the
  // advection limit cut (time_step.cpp: TimeStep::control).
  update_derived_fields();  // current region volumes
  check_volume_runaway();
  const double gain_dt = std::max(dt_, control_dt_);
  const double k_p = p.volume_control_steps > 0.0 ? 2.3 / (p.volume_control_steps * gain_dt) : 0.0;
  const double k_i = std::pow(k_p / (2.0 * p.volume_control_damping), 2);
  // The source moves a region's boundary by s V dt / A per step, at most s dt R / dim (a
  // sphere of the same volume has the least area A). It is held to h / 10 per step, the
  // particles' own correction cap (grid_to_particles), and the integral stops while it is
  // held (anti-windup): a volume error of hundreds of percent, left by pieces of a split
  // region absorbed by its neighbours, drove sources of 270 / s and doubled the four
  // bubbles' energy in 0.1 s.
  const int dim = static_cast<int>(p.dim);
  std::vector<double> source(regions_.size(), 0.0);
  for (size_t r = 0; p.volume_control_steps > 0.0 && r < regions_.size(); ++r) {
    Region& region = regions_[r];
    if (!(region.target_volume > 0.0) || !(region.volume > 0.0)) continue;
    const double error = (region.volume - region.target_volume) / region.target_volume;
    const double radius =
        dim == 2 ? std::sqrt(region.volume / M_PI) : std::cbrt(3.0 * region.volume / (4.0 * M_PI));
    const double held = 0.1 * grid_->h() * dim / (radius * dt_);
    const double integral = region.divergence_control + error * dt_;
    const double wanted = -(k_p * error + k_i * integral);
    if (std::fabs(wanted) <= held) {
      region.divergence_control = integral;
      source[r] = wanted;
    } else {
      source[r] = std::copysign(held, wanted);
    }
  }
  {
    const PetscScalar* region_of = nullptr;
    PetscScalar* s = nullptr;
    MLSLS_CALL(VecGetArrayRead(chi_, &region_of));
    MLSLS_CALL(VecGetArray(target_divergence_, &s));
    for (PetscInt c = 0; c < grid_->owned().count(); ++c) {
      const long r = std::lround(PetscRealPart(region_of[c]));
      s[c] = r >= 0 && r < static_cast<long>(source.size()) ? source[r] : 0.0;
    }
    MLSLS_CALL(VecRestoreArray(target_divergence_, &s));
    MLSLS_CALL(VecRestoreArrayRead(chi_, &region_of));
  }
  projection_->set_face_density(face_density_);
  PressureSolveStats stats;
  try {
    stats = projection_->project(dt_, face_velocity_, pressure_, face_jump_, target_divergence_);
  } catch (const StepFailure& failure) {
    throw StepFailure(std::string("stage projection: ") + failure.what());
  }
  // A scene of gas regions only (the soap foams) has no liquid face to extend from.
  const bool any_liquid = std::any_of(regions_.rows().begin(), regions_.rows().end(),
                                      [](const Region& r) { return r.phase == Phase::liquid; });
  if (extension && any_liquid) {
    // The particles move through the liquid's linear extrapolation over the gas faces next to
    // it, so that they carry the liquid's velocity, not the gas's; those gas faces take its
    // normal part only and keep their own tangential velocity (velocity_extension.hpp). One
    // layer: with two, an earlier form of the advection damped the mode-2 drop alike (0.656
    // against 0.655 per second). Mode-2 drop at D/h 12.8, six kinetic-energy peaks: damping
    // 0.17 per second with the whole extrapolation on those faces, -0.31 with its normal part
    // (omega +0.60%, +0.72%); without the particles' extension 1.54.
    Vec liquid = nullptr;
    MLSLS_CALL(DMGetGlobalVector(grid_->face_dm(), &liquid));
    mark_faces_of_class(face_phase_, static_cast<int>(Phase::liquid), liquid);
    MLSLS_CALL(VecCopy(face_velocity_, particle_velocity_));
    extend_face_velocity(*grid_, 1, Extrapolation::linear, liquid, particle_velocity_);
    MLSLS_CALL(DMRestoreGlobalVector(grid_->face_dm(), &liquid));
    if (p.velocity_extension_whole)
      MLSLS_CALL(VecCopy(particle_velocity_, face_velocity_));
    else
      add_normal_part_of_extension(*grid_, regions_, phi_, chi_, particle_velocity_,
                                   face_velocity_);
    particles_use_extension_ = true;
  }
  solver_iterations_ = stats.iterations;
  solver_round_off_stop_ = stats.round_off_stop;
  MLSLS_CALL(PetscLogStagePop());
  stage_seconds_.projection += MPI_Wtime() - start;
}

void Simulation::check_volume_runaway() const {
  const double factor = parameters_.volume_runaway_factor;
  if (!(factor > 0.0)) return;
  const double cell_volume = std::pow(grid_->h(), static_cast<int>(parameters_.dim));
  const long r = runaway_region(regions_, factor, 8.0 * cell_volume);
  if (r < 0) return;
  const Region& region = regions_[static_cast<size_t>(r)];
  char ratio[96];
  std::snprintf(ratio, sizeof ratio, "%.3g times its target volume (-volume_runaway_factor %g)",
                region.volume / region.target_volume, factor);
  throw StepFailure("stage flow: region " + std::to_string(r) + " (" + region.origin +
                    ") holds " + ratio +
                    ": the tracking lost the films around it and it is taking its "
                    "neighbours' cells (README, Status: the 3D collisions where this is seen)");
}

}  // namespace mlsls

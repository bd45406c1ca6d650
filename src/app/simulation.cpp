// Simulation: set-up and the time step (paper 5.3). step() lists the stages in the paper's
// order; stages land here as they are built (DESIGN.md section 2).
#include "mlsls/app/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "mlsls/core/error.hpp"
#include "mlsls/core/log_stage.hpp"
#include "mlsls/flow/prescribed_velocity.hpp"
#include "mlsls/io/checkpoint.hpp"
#include "mlsls/levelset/redistance.hpp"
#include "mlsls/scene/scene.hpp"

namespace mlsls {

Simulation::Simulation(MPI_Comm comm, const Parameters& parameters)
    : comm_(comm), parameters_(parameters) {
  stage_setup_ = log_stage("setup");
  stage_prescribed_velocity_ = log_stage("prescribed_velocity");
  stage_write_output_ = log_stage("write_output");
  stage_advect_particles_ = log_stage("advect_particles");
  stage_particles_to_grid_ = log_stage("particles_to_grid");
  stage_grid_to_particles_ = log_stage("grid_to_particles");
  stage_advect_velocity_ = log_stage("advect_velocity");
  stage_projection_ = log_stage("projection");
  stage_viscosity_ = log_stage("viscosity");
  grid_ = std::make_unique<Grid>(comm, parameters_);
  auto create = [&](DM dm, const char* name, Vec* v) {
    MLSLS_CALL(DMCreateGlobalVector(dm, v));
    MLSLS_CALL(PetscObjectSetName(reinterpret_cast<PetscObject>(*v), name));
    MLSLS_CALL(VecSet(*v, 0.0));
  };
  create(grid_->cell_dm(), "chi", &chi_);
  create(grid_->cell_dm(), "phi", &phi_);
  create(grid_->cell_dm(), "pressure", &pressure_);
  create(grid_->cell_dm(), "density", &density_);
  create(grid_->face_dm(), "face_velocity", &face_velocity_);
  create(grid_->cell_vector_dm(), "velocity", &cell_velocity_);
  field_writer_ = std::make_unique<FieldWriter>(*grid_, parameters_.output_dir);
  region_csv_ = std::make_unique<RegionCsv>(comm, parameters_.output_dir);
  exchange_ = std::make_unique<ParticleExchange>(*grid_);
  if (parameters_.flow) {
    create(grid_->face_dm(), "face_density", &face_density_);
    create(grid_->face_dm(), "face_phase", &face_phase_);
    create(grid_->face_dm(), "particle_velocity", &particle_velocity_);
    create(grid_->face_dm(), "face_jump", &face_jump_);
    create(grid_->cell_dm(), "target_divergence", &target_divergence_);
    PressureProjectionParameters pressure;
    pressure.reuse_steps = parameters_.pressure_reuse_steps;
    projection_ = std::make_unique<PressureProjection>(*grid_, pressure);
    if (parameters_.liquid_viscosity > 0.0 || parameters_.gas_viscosity > 0.0)
      viscous_ = std::make_unique<ViscousDiffusion>(*grid_, parameters_.walls);
    if (parameters_.bubble_csv) bubble_csv_ = std::make_unique<BubbleCsv>(comm, parameters_.output_dir);
    energy_csv_ = std::make_unique<EnergyCsv>(comm, parameters_.output_dir);
  }
  monitor_tracking_ = parameters_.tracking.monitor;
  if (parameters_.tracking.enabled) {
    level_sets_ = std::make_unique<RegionalLevelSets>(*grid_);
    particle_writer_ = std::make_unique<ParticleWriter>(comm, parameters_.output_dir);
    surface_writer_ = std::make_unique<SurfaceWriter>(comm, parameters_.output_dir);
  }
}

Simulation::~Simulation() {
  projection_.reset();
  viscous_.reset();
  for (Vec* v : {&chi_, &phi_, &pressure_, &density_, &face_velocity_, &cell_velocity_,
                 &face_density_, &face_phase_, &particle_velocity_, &face_jump_,
                 &target_divergence_, &good_.chi, &good_.phi, &good_.face_velocity,
                 &good_.pressure, &good_.level_sets})
    VecDestroy(v);
}

bool Simulation::evolves() const {
  return parameters_.flow || parameters_.prescribed_velocity != PrescribedVelocity::none;
}

void Simulation::initialize() {
  MLSLS_CALL(PetscLogStagePush(stage_setup_));
  const bool restart = !parameters_.restart_file.empty();
  if (restart) {
    CheckpointState state;
    state.grid_fields = {chi_, phi_, face_velocity_, pressure_};
    if (level_sets_) {
      state.grid_fields.push_back(level_sets_->global());
      state.particles = &particles_;
      state.exchange = exchange_.get();
    }
    state.regions = &regions_;
    state.field_outputs = &field_writer_->history();
    read_checkpoint(*grid_, parameters_.restart_file, state);
    if (level_sets_) level_sets_->update_ghosts();
    step_ = state.step;
    time_ = state.time;
    dt_ = state.dt;
    // Later outputs of the run that wrote the checkpoint are superseded by this one.
    while (!field_writer_->history().empty() && field_writer_->history().back().step > step_)
      field_writer_->history().pop_back();
    if (level_sets_) {
      particle_writer_->restore_history(field_writer_->history());
      surface_writer_->restore_history(field_writer_->history(), grid_->dim());
    }
    last_output_step_ = step_;
    last_checkpoint_step_ = step_;
  } else {
    const Scene scene = make_scene(parameters_);
    build_scene(scene, parameters_, *grid_, regions_, chi_, phi_, face_velocity_);
    if (level_sets_) {
      // Regional level sets from the primitives, then n_seed particles per interface cell.
      initial_regional_level_sets(scene, *grid_, parameters_.tracking.band * grid_->h(),
                                  *level_sets_);
      seed_particles(*grid_, parameters_.tracking, level_sets_->view(), 0, particles_);
      exchange_->migrate(particles_);
      settle_onto_mls_surfaces(*grid_, parameters_.tracking, static_cast<int>(regions_.size()),
                               *exchange_, particles_, 2, 0.0, nullptr);
    }
  }
  make_output_directory(comm_, parameters_.output_dir);
  update_derived_fields();
  if (!restart) {
    for (Region& r : regions_.rows()) {
      if (r.cells == 0)
        throw InputError("scene: region " + std::to_string(r.id) + " (" + r.origin +
                         ") covers no cell centre; make it larger than the cell size " +
                         std::to_string(grid_->h()) + " m or refine -grid_cells");
      r.target_volume = r.volume;
    }
  }
  region_csv_->open(restart, step_);
  if (energy_csv_) energy_csv_->open(restart, step_);
  if (bubble_csv_) {
    bubble_csv_->open(restart, step_);
    if (!restart) bubble_csv_->append(step_, time_, gas_body());
  }
  MLSLS_CALL(PetscLogStagePop());
  PetscPrintf(comm_,
              "mlsls: %dD grid %d x %d%s%s, h = %g m, %zu regions, MLS fits on the %s, output "
              "in %s\n",
              grid_->dim(), static_cast<int>(grid_->cells()[0]),
              static_cast<int>(grid_->cells()[1]), grid_->dim() == 3 ? " x " : "",
              grid_->dim() == 3 ? std::to_string(grid_->cells()[2]).c_str() : "", grid_->h(),
              regions_.size(), parameters_.tracking.gpu ? "GPU" : "CPU",
              parameters_.output_dir.c_str());
  if (restart)
    PetscPrintf(comm_, "mlsls: restarted from %s at step %d, t = %g s\n",
                parameters_.restart_file.c_str(), static_cast<int>(step_), time_);
  else
    write_output();
}

void Simulation::apply_prescribed_velocity(double t) {
  const double start = MPI_Wtime();
  MLSLS_CALL(PetscLogStagePush(stage_prescribed_velocity_));
  set_prescribed_velocity(*grid_, parameters_, t, face_velocity_);
  MLSLS_CALL(PetscLogStagePop());
  stage_seconds_.prescribed_velocity += MPI_Wtime() - start;
}

void Simulation::step() {
  // Velocity u_G for this step: from the flow solver (5.1) with -flow, else the analytic
  // field at t^{n+1/2} (midpoint rule) when one is prescribed.
  const double start = MPI_Wtime();
  const TimeStep time_step = compute_time_step();
  dt_ = time_step.dt;
  control_dt_ = time_step.control;
  if (!(time_step.stable > 0.0) || !std::isfinite(time_step.stable))
    throw StepFailure("stage time_step: dt = " + std::to_string(time_step.stable) + " s from " +
                      time_step.limit + " (check the densities, -surface_tension and -gravity)");
  // A blown-up velocity does not always overflow: the CFL limit shrinks the step with it and
  // the run crawls on (a satellite bubble of light gas reached 1e14 m/s in 5000 steps of
  // 1e-12 s). No flow crosses 100 cells in a step that capillary waves and gravity allow.
  constexpr double kRunawayCells = 100.0;
  if (time_step.runaway_cells > kRunawayCells) {
    const long region = region_of_fastest_face();
    const std::string where =
        region >= 0 && region < static_cast<long>(regions_.size())
            ? " in region " + std::to_string(region) + " (" + regions_[region].origin + ")"
            : std::string();
    throw StepFailure("stage time_step: the velocity blew up" + where + ", max |u| = " +
                      std::to_string(time_step.max_speed) + " m/s would cross " +
                      std::to_string(time_step.runaway_cells) +
                      " cells in one step of the capillary/gravity limits");
  }
  if (!(dt_ > 0.0))
    throw RunError("step " + std::to_string(step_ + 1) +
                   ": no time left to -end_time (t = " + std::to_string(time_) + " s)");
  if (parameters_.flow) {
    solve_flow();
    check_finite("flow");
  } else {
    apply_prescribed_velocity(time_ + 0.5 * dt_);
    check_finite("prescribed_velocity");
  }
  if (level_sets_) track_interfaces();
  time_ += dt_;
  ++step_;
  stage_seconds_.step += MPI_Wtime() - start;
}

StageTimes Simulation::stage_times() const {
  StageTimes worst = stage_seconds_;
  double* fields[] = {&worst.prescribed_velocity, &worst.advect_particles,
                      &worst.particles_to_grid,   &worst.grid_to_particles,
                      &worst.advect_velocity,     &worst.viscosity,
                      &worst.projection,          &worst.write_output,
                      &worst.step};
  constexpr int kFields = sizeof(fields) / sizeof(fields[0]);
  double seconds[kFields];
  for (int f = 0; f < kFields; ++f) seconds[f] = *fields[f];
  MPI_Allreduce(MPI_IN_PLACE, seconds, kFields, MPI_DOUBLE, MPI_MAX, comm_);
  for (int f = 0; f < kFields; ++f) *fields[f] = seconds[f];
  return worst;
}

void Simulation::track_interfaces() {
  const TrackingParameters& t = parameters_.tracking;
  // 4.2.1: particles move with u_G, then go to the ranks owning their new cells.
  double start = MPI_Wtime();
  MLSLS_CALL(PetscLogStagePush(stage_advect_particles_));
  advect_particles(*grid_, particles_use_extension_ ? particle_velocity_ : face_velocity_, dt_,
                   particles_);
  exchange_->migrate(particles_);
  MLSLS_CALL(PetscLogStagePop());
  stage_seconds_.advect_particles += MPI_Wtime() - start;
  start = MPI_Wtime();
  // 4.2.2: regional level sets from MLS fits (halo copies for fits near rank borders).
  MLSLS_CALL(PetscLogStagePush(stage_particles_to_grid_));
  exchange_->exchange_halo(particles_, tracking_halo_width(*grid_, t));
  tracking_stats_ = particles_to_grid(*grid_, t, particles_, regions_, parameters_.cfl,
                                      *level_sets_, chi_, phi_);
  check_finite("particles_to_grid");
  MLSLS_CALL(PetscLogStagePop());
  stage_seconds_.particles_to_grid += MPI_Wtime() - start;
  start = MPI_Wtime();
  // 4.2.3: particles back onto the grid's interface, reseeded.
  MLSLS_CALL(PetscLogStagePush(stage_grid_to_particles_));
  const TrackingStats correction = grid_to_particles(*grid_, t, level_sets_->view(), step_ + 1,
                                                     regions_, *exchange_, particles_);
  tracking_stats_.particles = correction.particles;
  tracking_stats_.reseeded_cells = correction.reseeded_cells;
  tracking_stats_.removed = correction.removed;
  tracking_stats_.lost = correction.lost;
  tracking_stats_.disagreeing = correction.disagreeing;
  tracking_stats_.subcell = correction.subcell;
  tracking_stats_.inverted = correction.inverted;
  // With -flow each particle then moves to the foot of its region's MLS surface. Without it,
  // the roughness below the fits' scale (2 cells) that advection and reseeding leave is seen
  // by no fit, so nothing restores it: in the inviscid mode-2 drop it grew to 0.04 h RMS
  // (0.06 h at D/h 25.6, 0.37 h at worst) against 0.001 h settled, and the curvature that
  // 0.01 h of noise already spoils by 12% drove spurious flow. Passes repeat until one moves
  // the particles by less than -tracking_settle_tolerance (1e-4 h RMS about each region's
  // mean normal move), at most
  // -tracking_settle_passes (8): what one pass leaves entered the dynamics, the drop's
  // frequency -2.6%, -1.8%, -1.25%, -0.4% at 1, 1/2, 1/4, 1/8 of the capillary step (D/h
  // 12.8); settled to tolerance it was +0.16%, +0.21%, +0.34% at 1, 1/2, 1/4 of it, after 4.9,
  // 3.3, 2.2 passes a step (now 1.9 passes at the full step, +0.54% over three periods). A
  // pass costs about as much as the rest of grid_to_particles (in 2D it fits three times at
  // each liquid-gas particle, for kappa_ss).
  // Prescribed-velocity runs keep their particles: the pass rounds corners (Zalesak's disk:
  // area +1.2% per turn instead of -0.08%). On liquid-gas interfaces the pass takes off the
  // quadratic fit's own offset, c (kappa^3 + kappa_ss / 3) r^4 in 2D (kappa_ss: along the
  // arc), c kappa^3 r^4 in 3D, which it would otherwise add every pass (tracking.hpp).
  if (t.settle_passes > 0) {
    const FitOffsetRemoval offset_removal{level_sets_->view(), &regions_};
    const SettleStats settle = settle_onto_mls_surfaces(
        *grid_, t, static_cast<int>(regions_.size()), *exchange_, particles_,
        static_cast<int>(t.settle_passes), t.settle_tolerance, &offset_removal);
    tracking_stats_.settle_passes = settle.passes;
    tracking_stats_.settle_rms = settle.rms_step;
  }
  // 4.2.4: touching liquids merge, regions in several pieces split, and pieces too small to
  // resolve or left without particles join their surroundings (topology.hpp).
  const TopologyStats topology =
      evolve_topology(*grid_, t, regions_, chi_, *level_sets_, particles_);
  topology_events_ = topology.events;

  for (const TopologyEvent& event : topology_events_)
    PetscPrintf(comm_, "  step %lld topology: %s\n", static_cast<long long>(step_ + 1),
                describe(event, regions_).c_str());
  MLSLS_CALL(PetscLogStagePop());
  stage_seconds_.grid_to_particles += MPI_Wtime() - start;
  if (monitor_tracking_) {
    const TrackingStats& s = tracking_stats_;
    PetscPrintf(
        comm_,
        "  tracking: band %lld  overlap %lld  vacuum %lld  fallback %lld  beyond_edge %lld  "
        "capped %lld  reseeded %lld  removed %lld  lost %lld  disagreeing %lld  subcell %lld  "
        "inverted %lld  unbound %lld  settle %d passes (last %.1e h)\n",
        s.band_cells, s.overlap_cells, s.vacuum_cells, s.fallback_fits, s.beyond_edge, s.capped,
        s.reseeded_cells, s.removed, s.lost, s.disagreeing, s.subcell, s.inverted,
        topology.unbound_cells,
        s.settle_passes, s.settle_rms);
  }
}

PetscInt Simulation::owned_cell_of_entry(bool faces, PetscInt entry) const {
  const CellRange& cells = grid_->owned();
  PetscInt corner[3] = {0, 0, 0}, size[3] = {1, 1, 1};
  MLSLS_CALL(DMDAGetCorners(faces ? grid_->face_dm() : grid_->cell_dm(), &corner[0], &corner[1],
                            &corner[2], &size[0], &size[1], &size[2]));
  const PetscInt point = entry / (faces ? grid_->dim() : 1);
  PetscInt c[3] = {point % size[0], (point / size[0]) % size[1], point / (size[0] * size[1])};
  for (int d = 0; d < 3; ++d)
    c[d] = std::clamp(c[d] + corner[d], cells.begin[d], cells.end[d] - 1) - cells.begin[d];
  const PetscInt nx = cells.end[0] - cells.begin[0], ny = cells.end[1] - cells.begin[1];
  return (c[2] * ny + c[1]) * nx + c[0];
}

long Simulation::region_of_fastest_face() const {
  // This rank's fastest face, then over the ranks the region of the fastest of all.
  const PetscScalar* u = nullptr;
  const PetscScalar* chi = nullptr;
  PetscInt n = 0;
  MLSLS_CALL(VecGetLocalSize(face_velocity_, &n));
  MLSLS_CALL(VecGetArrayRead(face_velocity_, &u));
  MLSLS_CALL(VecGetArrayRead(chi_, &chi));
  struct {
    double speed;
    int region;
  } fastest = {-1.0, -1};
  for (PetscInt e = 0; e < n; ++e) {
    const double speed = std::fabs(PetscRealPart(u[e]));
    if (!(speed > fastest.speed)) continue;
    fastest.speed = speed;
    fastest.region =
        static_cast<int>(std::lround(PetscRealPart(chi[owned_cell_of_entry(true, e)])));
  }
  MLSLS_CALL(VecRestoreArrayRead(chi_, &chi));
  MLSLS_CALL(VecRestoreArrayRead(face_velocity_, &u));
  MPI_Allreduce(MPI_IN_PLACE, &fastest, 1, MPI_DOUBLE_INT, MPI_MAXLOC, comm_);
  return fastest.region;
}

void Simulation::check_finite(const char* stage) const {
  for (Vec v : {face_velocity_, phi_}) {
    PetscReal norm = 0.0;
    MLSLS_CALL(VecNorm(v, NORM_INFINITY, &norm));
    if (std::isfinite(norm)) continue;
    // The region where it first went bad: chi of the cell of this rank's first non-finite
    // entry (a face counts to the cell above it), the smallest such region over the ranks.
    const PetscScalar* values = nullptr;
    const PetscScalar* chi = nullptr;
    PetscInt n = 0;
    MLSLS_CALL(VecGetLocalSize(v, &n));
    MLSLS_CALL(VecGetArrayRead(v, &values));
    MLSLS_CALL(VecGetArrayRead(chi_, &chi));
    long region = std::numeric_limits<long>::max();
    for (PetscInt e = 0; e < n; ++e) {
      if (std::isfinite(PetscRealPart(values[e]))) continue;
      region = std::lround(PetscRealPart(chi[owned_cell_of_entry(v == face_velocity_, e)]));
      break;
    }
    MLSLS_CALL(VecRestoreArrayRead(chi_, &chi));
    MLSLS_CALL(VecRestoreArrayRead(v, &values));
    MPI_Allreduce(MPI_IN_PLACE, &region, 1, MPI_LONG, MPI_MIN, comm_);
    const char* name = nullptr;
    MLSLS_CALL(PetscObjectGetName(reinterpret_cast<PetscObject>(v), &name));
    std::string where = "";
    if (region >= 0 && region < static_cast<long>(regions_.size()))
      where = " in region " + std::to_string(region) + " (" + regions_[region].origin + ")";
    throw StepFailure("stage " + std::string(stage) + ": " + name + " is not finite" + where);
  }
}

void Simulation::save_good_state() {
  const std::pair<Vec, Vec*> fields[] = {
      {chi_, &good_.chi},
      {phi_, &good_.phi},
      {face_velocity_, &good_.face_velocity},
      {pressure_, &good_.pressure},
      {level_sets_ ? level_sets_->global() : nullptr, &good_.level_sets}};
  for (const auto& [from, to] : fields) {
    if (!from) continue;
    if (!*to) MLSLS_CALL(VecDuplicate(from, to));
    MLSLS_CALL(VecCopy(from, *to));
  }
  good_.particles = particles_;
  good_.regions = regions_;
  good_.time = time_;
  good_.dt = dt_;
  good_.step = step_;
}

void Simulation::restore_good_state() {
  const std::pair<Vec, Vec> fields[] = {
      {good_.chi, chi_},
      {good_.phi, phi_},
      {good_.face_velocity, face_velocity_},
      {good_.pressure, pressure_},
      {good_.level_sets, level_sets_ ? level_sets_->global() : nullptr}};
  for (const auto& [from, to] : fields)
    if (from && to) MLSLS_CALL(VecCopy(from, to));
  if (level_sets_) level_sets_->update_ghosts();
  particles_ = good_.particles;
  regions_ = good_.regions;
  time_ = good_.time;
  dt_ = good_.dt;
  step_ = good_.step;
}

void Simulation::run(const std::function<void(Simulation&)>& after_each_step) {
  if (!evolves()) {
    PetscPrintf(comm_,
                "mlsls: no enabled stage evolves this scene (-flow 0 and no -prescribed_velocity); "
                "wrote the initial state\n");
    write_checkpoint_now();
    return;
  }
  const Parameters& p = parameters_;
  const double start_wall = MPI_Wtime();
  const PetscInt first_step = step_;
  const double end_tolerance = 1e-12 * p.end_time;
  while (time_ < p.end_time - end_tolerance && step_ < p.max_steps) {
    const double step_start = MPI_Wtime();
    save_good_state();
    try {
      step();
    } catch (const StepFailure& failure) {
      // Every rank is here: write the last good step's fields and checkpoint, then stop.
      const PetscInt failed_step = step_ + 1;
      restore_good_state();
      write_output();
      write_checkpoint_now();
      throw StepFailure("step " + std::to_string(failed_step) + ", " + failure.what() +
                        "; wrote the last good state (step " + std::to_string(step_) +
                        ", t = " + std::to_string(time_) + " s) to " + p.output_dir +
                        " (fields and checkpoint; -restart continues from it)");
    }
    const double wall = MPI_Wtime() - step_start;
    const double per_step = (MPI_Wtime() - start_wall) / static_cast<double>(step_ - first_step);
    const double steps_left = std::min<double>(static_cast<double>(p.max_steps - step_),
                                               std::ceil((p.end_time - time_) / dt_));
    double max_speed = 0.0;
    MLSLS_CALL(VecNorm(face_velocity_, NORM_INFINITY, &max_speed));
    PetscPrintf(comm_,
                "step %6d  t %.6e s  dt %.3e s  CFL %.3f  regions %zu  particles %lld  "
                "solver_its %d%s%s  wall %.3e s/step  left %.1f s\n",
                static_cast<int>(step_), time_, dt_, max_speed * dt_ / grid_->h(), regions_.size(),
                tracking_stats_.particles, static_cast<int>(solver_iterations_),
                solver_round_off_stop_ ? " (at round-off)" : "",
                viscous_ ? ("  viscous_its " + std::to_string(viscous_iterations_)).c_str() : "",
                wall,
                per_step * std::max(0.0, steps_left));
    const bool last = !(time_ < p.end_time - end_tolerance && step_ < p.max_steps);
    if (after_each_step) after_each_step(*this);
    if (bubble_csv_) bubble_csv_->append(step_, time_, gas_body());
    if ((p.output_every > 0 && step_ % p.output_every == 0) || last) write_output();
    if ((p.checkpoint_every > 0 && step_ % p.checkpoint_every == 0) || last) write_checkpoint_now();
  }
  // Nothing left to step (a restart at the end, or a caller that stepped itself): the last
  // output and checkpoint are still written.
  if (step_ == first_step) {
    write_output();
    write_checkpoint_now();
  }
  PetscPrintf(comm_, "mlsls: done, %d steps to t = %g s in %.2f s\n",
              static_cast<int>(step_ - first_step), time_, MPI_Wtime() - start_wall);
}

}  // namespace mlsls

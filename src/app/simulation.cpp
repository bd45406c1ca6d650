// Simulation: set-up and the time step (paper 5.3). step() lists the stages in the paper's
// order; stages land here as they are built (DESIGN.md section 2).
#include "mlsls/app/simulation.hpp"

#include <cmath>
#include <string>

#include "mlsls/core/error.hpp"
#include "mlsls/core/log_stage.hpp"
#include "mlsls/flow/prescribed_velocity.hpp"
#include "mlsls/io/checkpoint.hpp"
#include "mlsls/scene/scene.hpp"

namespace mlsls {

Simulation::Simulation(MPI_Comm comm, const Parameters& parameters)
    : comm_(comm), parameters_(parameters) {
  stage_setup_ = log_stage("setup");
  stage_prescribed_velocity_ = log_stage("prescribed_velocity");
  stage_write_output_ = log_stage("write_output");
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
}

Simulation::~Simulation() {
  for (Vec* v : {&chi_, &phi_, &pressure_, &density_, &face_velocity_, &cell_velocity_})
    VecDestroy(v);
}

bool Simulation::evolves() const {
  return parameters_.prescribed_velocity != PrescribedVelocity::none;
}

void Simulation::initialize() {
  MLSLS_CALL(PetscLogStagePush(stage_setup_));
  const bool restart = !parameters_.restart_file.empty();
  if (restart) {
    CheckpointState state;
    state.grid_fields = {chi_, phi_, face_velocity_, pressure_};
    state.regions = &regions_;
    state.field_outputs = &field_writer_->history();
    read_checkpoint(*grid_, parameters_.restart_file, state);
    step_ = state.step;
    time_ = state.time;
    dt_ = state.dt;
    // Later outputs of the run that wrote the checkpoint are superseded by this one.
    while (!field_writer_->history().empty() && field_writer_->history().back().step > step_)
      field_writer_->history().pop_back();
    last_output_step_ = step_;
    last_checkpoint_step_ = step_;
  } else {
    const Scene scene = make_scene(parameters_);
    build_scene(scene, parameters_, *grid_, regions_, chi_, phi_, face_velocity_);
  }
  make_output_directory(comm_, parameters_.output_dir);
  update_derived_fields();
  if (!restart) {
    for (Region& r : regions_.rows()) {
      if (r.volume <= 0.0)
        throw InputError("scene: region " + std::to_string(r.id) + " (" + r.origin +
                         ") covers no cell centre; make it larger than the cell size " +
                         std::to_string(grid_->h()) + " m or refine -grid_cells");
      r.target_volume = r.volume;
    }
  }
  region_csv_->open(restart, step_);
  MLSLS_CALL(PetscLogStagePop());
  PetscPrintf(comm_,
              "mlsls: %dD grid %d x %d%s%s, h = %g m, %zu regions, output in %s\n",
              grid_->dim(), static_cast<int>(grid_->cells()[0]),
              static_cast<int>(grid_->cells()[1]), grid_->dim() == 3 ? " x " : "",
              grid_->dim() == 3 ? std::to_string(grid_->cells()[2]).c_str() : "", grid_->h(),
              regions_.size(), parameters_.output_dir.c_str());
  if (restart)
    PetscPrintf(comm_, "mlsls: restarted from %s at step %d, t = %g s\n",
                parameters_.restart_file.c_str(), static_cast<int>(step_), time_);
  else
    write_output();
}

void Simulation::apply_prescribed_velocity(double t) {
  MLSLS_CALL(PetscLogStagePush(stage_prescribed_velocity_));
  set_prescribed_velocity(*grid_, parameters_, t, face_velocity_);
  MLSLS_CALL(PetscLogStagePop());
}

void Simulation::step() {
  // Velocity u_G for this step: the analytic field at t^{n+1/2} (midpoint rule) when one is
  // prescribed. Tracking (4.2.1-4.2.4) and the flow solver (5.1) slot in here as they land.
  dt_ = compute_time_step();
  apply_prescribed_velocity(time_ + 0.5 * dt_);
  check_finite("prescribed_velocity");
  time_ += dt_;
  ++step_;
}

void Simulation::check_finite(const char* stage) const {
  for (Vec v : {face_velocity_, phi_}) {
    PetscReal norm = 0.0;
    MLSLS_CALL(VecNorm(v, NORM_INFINITY, &norm));
    if (!std::isfinite(norm)) {
      const char* name = nullptr;
      MLSLS_CALL(PetscObjectGetName(reinterpret_cast<PetscObject>(v), &name));
      throw RunError("step " + std::to_string(step_ + 1) + ", stage " + stage + ": " + name +
                     " is not finite; last good output at step " +
                     std::to_string(last_output_step_));
    }
  }
}

void Simulation::run() {
  if (!evolves()) {
    PetscPrintf(comm_,
                "mlsls: no enabled stage evolves this scene yet (the flow solver is not built; "
                "-prescribed_velocity moves the geometry); wrote the initial state\n");
    write_checkpoint_now();
    return;
  }
  const Parameters& p = parameters_;
  const double start_wall = MPI_Wtime();
  const PetscInt first_step = step_;
  const double end_tolerance = 1e-12 * p.end_time;
  while (time_ < p.end_time - end_tolerance && step_ < p.max_steps) {
    const double step_start = MPI_Wtime();
    step();
    const double wall = MPI_Wtime() - step_start;
    const double per_step = (MPI_Wtime() - start_wall) / static_cast<double>(step_ - first_step);
    const double steps_left = std::min<double>(static_cast<double>(p.max_steps - step_),
                                               std::ceil((p.end_time - time_) / dt_));
    double max_speed = 0.0;
    MLSLS_CALL(VecNorm(face_velocity_, NORM_INFINITY, &max_speed));
    PetscPrintf(comm_,
                "step %6d  t %.6e s  dt %.3e s  CFL %.3f  regions %zu  particles %d  "
                "solver_its %d  wall %.3e s/step  left %.1f s\n",
                static_cast<int>(step_), time_, dt_, max_speed * dt_ / grid_->h(),
                regions_.size(), 0, 0, wall, per_step * std::max(0.0, steps_left));
    const bool last = !(time_ < p.end_time - end_tolerance && step_ < p.max_steps);
    if ((p.output_every > 0 && step_ % p.output_every == 0) || last) write_output();
    if ((p.checkpoint_every > 0 && step_ % p.checkpoint_every == 0) || last)
      write_checkpoint_now();
  }
  if (step_ == first_step) write_checkpoint_now();
  PetscPrintf(comm_, "mlsls: done, %d steps to t = %g s in %.2f s\n",
              static_cast<int>(step_ - first_step), time_, MPI_Wtime() - start_wall);
}

}  // namespace mlsls

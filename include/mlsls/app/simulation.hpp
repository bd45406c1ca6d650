// The simulation: state, set-up (scene or restart) and the time step of paper 5.3 as a list
// of stages, one file and one PETSc log stage each (DESIGN.md section 2).
#pragma once

#include <petscvec.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mlsls/core/parameters.hpp"
#include "mlsls/flow/pressure_projection.hpp"
#include "mlsls/flow/viscous_diffusion.hpp"
#include "mlsls/grid/grid.hpp"
#include "mlsls/grid/regions.hpp"
#include "mlsls/io/output.hpp"
#include "mlsls/io/surfaces.hpp"
#include "mlsls/levelset/regional_level_sets.hpp"
#include "mlsls/levelset/topology.hpp"
#include "mlsls/levelset/tracking.hpp"
#include "mlsls/particles/particles.hpp"

namespace mlsls {

// Wall-clock seconds spent in each stage since the Simulation was made (mlsls-bench reads
// them). The stages are those of step() and the PETSc log stages of the same names.
struct StageTimes {
  double prescribed_velocity = 0.0;
  double advect_particles = 0.0;
  double particles_to_grid = 0.0;  // with the interior redistance of phi_G
  double grid_to_particles = 0.0;
  double advect_velocity = 0.0;  // with gravity (-flow)
  double viscosity = 0.0;        // implicit viscous diffusion (-liquid/-gas_viscosity)
  double projection = 0.0;       // surface-tension jumps, face densities, pressure solve
  double write_output = 0.0;     // fields, surfaces, particles, region rows and checkpoints
  double step = 0.0;             // whole calls of step()
};

class Simulation {
 public:
  Simulation(MPI_Comm comm, const Parameters& parameters);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Builds the scene, or loads the checkpoint of -restart; writes the initial output.
  void initialize();
  // Steps until the end time or the step limit, printing a progress line each step; writes
  // outputs and checkpoints as the options ask and the final ones, and on a failed step the
  // last good state. `after_each_step` (collective, optional) sees each step before its
  // outputs: the benchmarks' and equilibria's measurements.
  void run(const std::function<void(Simulation&)>& after_each_step = nullptr);
  // One time step of the pipeline.
  void step();
  // Writes the fields, particles, surfaces and region rows of the current step and refreshes
  // the region table (once per step; a second call writes nothing). For callers that drive
  // step() themselves; run() writes on its own.
  void write_output();

  const Grid& grid() const { return *grid_; }
  const RegionTable& regions() const { return regions_; }
  Vec chi() const { return chi_; }
  Vec phi() const { return phi_; }
  Vec face_velocity() const { return face_velocity_; }
  Vec pressure() const { return pressure_; }
  const Particles& particles() const { return particles_; }
  RegionalLevelSets* level_sets() const { return level_sets_.get(); }
  const TrackingStats& tracking_stats() const { return tracking_stats_; }
  // Splits and absorbed fragments of the last step (paper 4.2.4), identical on all ranks.
  const std::vector<TopologyEvent>& topology_events() const { return topology_events_; }
  // Seconds per stage so far, the largest over the ranks for each stage (collective).
  StageTimes stage_times() const;
  // The gas regions but the ambient as one body (bubble.csv's row): refreshes the region
  // table and extracts the surfaces. Collective. (write_output.cpp)
  GasBody gas_body();
  double time() const { return time_; }
  PetscInt step_index() const { return step_; }
  // True when some enabled stage changes the state (false until the tracker or the flow
  // solver is enabled, in which case run() writes the initial state only).
  bool evolves() const;
  // Kinetic energy of the MAC velocity and surface energy of the current state (collective;
  // extracts the region surfaces; the energy.csv columns of -flow runs).
  Energy energy() const;

 private:
  // Stages (one file each in src/app/).
  struct TimeStep {
    double dt;          // the step taken: stable, or cut to the time left to -end_time
    double stable;      // before the cut to -end_time
    double control;     // divergence control's gain step: stable, or the speed-free bound
    const char* limit;  // the bound that set `stable`, for messages
    // Cells the fastest face would cross in one speed-free step (capillary, gravity, -max_dt):
    // far above 1 only when the velocity has blown up (0 without -flow).
    double runaway_cells = 0.0;
    double max_speed = 0.0;  // m/s
  };
  TimeStep compute_time_step() const;        // time_step.cpp
  void apply_prescribed_velocity(double t);  // simulation.cpp (flow/prescribed_velocity)
  void track_interfaces();                   // simulation.cpp: paper 4.2.1-4.2.3 in order
  void write_checkpoint_now();               // write_output.cpp
  void update_derived_fields();              // write_output.cpp: density, cell velocity
  // StepFailure when a region holds over -volume_runaway_factor times its target volume.
  void check_volume_runaway() const;
  // Throws StepFailure naming the step, the stage, the field and the region of its first
  // non-finite value (collective).
  void check_finite(const char* stage) const;
  long region_of_fastest_face() const;  // collective
  // This rank's cell (flat owned index) of entry `entry` of a global face-DM (faces) or
  // cell-DM vector; a face counts to the cell above it, clamped to this rank's cells.
  PetscInt owned_cell_of_entry(bool faces, PetscInt entry) const;
  std::vector<double> surface_measures() const;  // per region, marching squares/tetrahedra
  // The state of the last good step (run() keeps it so that a failing step can write it).
  void save_good_state();
  void restore_good_state();
  // energy() with each region's boundary measure (length/area) given.
  Energy energy_of(const std::vector<double>& region_measures) const;

  MPI_Comm comm_;
  Parameters parameters_;
  std::unique_ptr<Grid> grid_;
  RegionTable regions_;
  std::unique_ptr<FieldWriter> field_writer_;
  std::unique_ptr<RegionCsv> region_csv_;
  std::unique_ptr<EnergyCsv> energy_csv_;  // with -flow
  std::unique_ptr<ParticleWriter> particle_writer_;
  std::unique_ptr<SurfaceWriter> surface_writer_;
  std::unique_ptr<ParticleExchange> exchange_;
  std::unique_ptr<RegionalLevelSets> level_sets_;  // null without tracking
  Particles particles_;                            // MLSLS particles E (checkpointed)
  TrackingStats tracking_stats_;
  std::vector<TopologyEvent> topology_events_;
  bool monitor_tracking_ = false;  // -tracking_monitor: one line of tracking counts per step

  // State (checkpointed).
  Vec chi_ = nullptr;            // region index per cell (chi_G)
  Vec phi_ = nullptr;            // global level set phi_G <= 0
  Vec face_velocity_ = nullptr;  // MAC velocity u_G
  Vec pressure_ = nullptr;       // cell pressure
  double time_ = 0.0;
  double dt_ = 0.0;
  double control_dt_ = 0.0;  // divergence control's gain step (TimeStep::control)
  PetscInt step_ = 0;
  PetscInt last_output_step_ = -1;
  PetscInt last_checkpoint_step_ = -1;

  struct GoodState {
    Vec chi = nullptr, phi = nullptr, face_velocity = nullptr, pressure = nullptr;
    Vec level_sets = nullptr;
    Particles particles;
    RegionTable regions;
    double time = 0.0, dt = 0.0;
    PetscInt step = -1;
  } good_;

  // Derived, for output only.
  Vec density_ = nullptr;
  Vec cell_velocity_ = nullptr;

  PetscLogStage stage_setup_ = 0, stage_prescribed_velocity_ = 0, stage_write_output_ = 0;
  PetscLogStage stage_advect_particles_ = 0, stage_particles_to_grid_ = 0;
  PetscLogStage stage_grid_to_particles_ = 0;
  PetscLogStage stage_advect_velocity_ = 0, stage_projection_ = 0;

  // Flow (paper 5.1), with -flow.
  void solve_flow();  // flow_step.cpp
  std::unique_ptr<PressureProjection> projection_;
  std::unique_ptr<ViscousDiffusion> viscous_;  // only where a phase has a viscosity
  PetscInt viscous_iterations_ = 0;
  std::unique_ptr<BubbleCsv> bubble_csv_;      // -bubble_csv
  PetscLogStage stage_viscosity_ = 0;
  Vec face_density_ = nullptr;       // rho_f of the projection
  Vec face_phase_ = nullptr;         // the phase carrying most of each face's mass
  // With the velocity extension: u with the liquid's extrapolation over the gas faces next to
  // it, which the particles move through (flow_step.cpp).
  Vec particle_velocity_ = nullptr;
  bool particles_use_extension_ = false;  // this step's
  Vec face_jump_ = nullptr;          // [p] = k gamma kappa on interface faces
  Vec target_divergence_ = nullptr;  // per cell: its region's divergence-control source
  PetscInt solver_iterations_ = 0;
  bool solver_round_off_stop_ = false;  // the pressure CG stopped at its round-off floor
  StageTimes stage_seconds_;  // this rank's
};

}  // namespace mlsls

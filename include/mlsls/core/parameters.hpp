// Every user setting of a run, with its default, filled in one place from the PETSc options
// database (read_parameters). `mlsls -help` lists each option with its default and unit.
#pragma once

#include <petscsys.h>

#include <array>
#include <string>
#include <vector>

namespace mlsls {

enum class Phase { liquid = 0, gas = 1 };
const char* phase_name(Phase phase);

// Scenes built into the program; `primitives` takes the spheres, boxes and tank from options.
// double_bubble: two gas bubbles at rest joined by a flat wall (scene.cpp, add_double_bubble).
enum class ScenePreset { four_bubbles, primitives, random_pack, double_bubble };

// Tangential velocity condition of one wall for the viscous stresses: no-slip (u = 0 on the
// wall) or free-slip (zero shear stress). The normal velocity is zero on every wall either way.
enum class WallSlip { no_slip = 0, free_slip = 1 };

// Analytic velocity fields that replace the flow solver for geometry validation.
enum class PrescribedVelocity { none, solid_rotation, single_vortex, enright_deformation };

struct SceneParameters {
  ScenePreset preset = ScenePreset::four_bubbles;
  Phase ambient_phase = Phase::gas;  // phase of region 0, whatever no primitive covers
  double liquid_below = -1.0;        // m; a liquid tank below this height (last axis); <0: none
  std::vector<double> liquid_wave;   // a,lambda: tank surface at height + a cos(2 pi x / lambda)
  std::vector<double> boxes;         // lo..., hi... per box (2*dim values each), m
  Phase box_phase = Phase::liquid;
  std::vector<double> box_velocities;  // initial velocity per box (dim values), m/s
  std::vector<double> spheres;         // centre..., radius per sphere (dim+1 values), m
  Phase sphere_phase = Phase::gas;
  std::vector<double> sphere_velocities;  // initial velocity per sphere (dim values), m/s
  std::vector<double> sphere_mode;        // n,epsilon: r = R (1 + epsilon cos n theta) (2D) or
                                          // R (1 + epsilon P_n(cos theta)) (3D); empty: none
  std::vector<double> sphere_cuts;        // boxes lo..., hi... (2*dim values each) cut out of
                                          // every sphere of `spheres` they meet, m
  std::string sphere_file;                // CSV: x,y[,z],r[,phase[,vx,vy[,vz]]]
  PetscInt bubbles = 100;                 // random_pack: number of bubbles
  PetscInt seed = 1;                      // random_pack: generator seed
  double radius_min = 0.02;               // random_pack: smallest radius, m
  double radius_max = 0.04;               // random_pack: largest radius, m
  double gap = 2.0;                       // random_pack: least gap between bubbles, cells
  double approach_speed = 0.5;            // four_bubbles: initial speed toward the centre, m/s
  std::vector<double> double_bubble = {0.2, 0.1};  // double_bubble: outer radii r1,r2, m
};

// MLSLS interface tracking (paper 4.2), lengths in cells of size h.
struct TrackingParameters {
  bool enabled = true;         // particles + regional level sets; off: chi, phi stay fixed
  bool monitor = false;        // print tracking counts every step
  PetscInt seed_per_cell = 0;  // n_seed; 0: 8 in 2D, 16 in 3D (paper 4.2.3)
  double band = 4.0;           // narrow band r_N (cells)
  double mls_radius = 2.0;     // MLS kernel radius r_mls (cells)
  double remove_radius = 0.0;  // r_RM (cells); 0: h / (2 n_seed) in 2D, h / (2 sqrt(n_seed)) in 3D
  // Most passes of every particle onto its region's MLS surface after each grid-to-particle
  // correction; -1: 8 with -flow, 0 without (see simulation.cpp, track_interfaces). They stop
  // once a pass moves the particles by less than settle_tolerance RMS (cells), about each
  // region's mean normal move.
  PetscInt settle_passes = -1;
  double settle_tolerance = 1e-4;
  // Pieces split off a region (paper 4.2.4) with an equivalent radius below this (cells) join
  // the region around them instead of becoming regions of their own (topology.hpp).
  double min_fragment_radius = 2.5;
  // Gas pieces that films bound (other gas regions around them: the ambient pocket that
  // colliding bubbles close around) drain into the region around them below this equivalent
  // radius (cells), and stay in their region above it (topology.hpp). 0 (the default): they
  // all stay, as the ambient between four disks touching from the start must (test_tracking);
  // the 3D four bubbles' input sets 4.5.
  double min_pocket_radius = 0.0;
  // Where the band cells' and particles' MLS fits of particles_to_grid and the settle run
  // (-mls_backend): auto, the default, takes the GPU where the build has CUDA and a device
  // is visible; gpu resolves to true then (read_parameters). The answers are the CPU's
  // (mls/gpu.hpp).
  enum class Backend { automatic, cpu, gpu };
  Backend backend = Backend::automatic;
  bool gpu = false;
};

struct Parameters {
  PetscInt dim = 2;                                 // 2 or 3
  std::array<PetscInt, 3> cells = {128, 128, 128};  // cells per direction
  std::array<double, 3> lower = {0, 0, 0};          // domain lower corner, m
  std::array<double, 3> upper = {1, 1, 1};          // domain upper corner, m
  double end_time = 1.0;                            // s
  PetscInt max_steps = 1000000;                     // step limit
  double cfl = 0.5;                                 // advection CFL number
  double max_dt = 1e-2;                             // s; upper bound on the time step
  std::array<double, 3> gravity = {0, 0, 0};        // m/s^2
  double liquid_density = 1000.0;                   // kg/m^3
  double gas_density = 1.2;                         // kg/m^3
  // N/m per liquid-gas interface (a gas-gas film carries 2x): a soap film's, as the default
  // scene's four soap bubbles. With water's 0.0728 those bubbles' colliding films tear at the
  // outer junctions at 128^2 (t ~ 0.33 s) and the bubbles lose up to 14% of their volume by
  // t = 1 s; scene files for water (inputs/) set 0.0728 themselves.
  double surface_tension = 0.025;
  double liquid_viscosity = 0.0;                    // Pa s; 0 with gas_viscosity 0: inviscid
  double gas_viscosity = 0.0;                       // Pa s
  // Crank-Nicolson instead of backward Euler for the viscous diffusion (viscous_diffusion.hpp):
  // second order in time, but stiff modes (nu dt / h^2 >> 1) ring instead of dying out.
  // The viscous capillary wave at 32 points per wavelength: RMS 0.0067 instead of 0.0071.
  bool viscosity_crank_nicolson = false;
  // Walls' tangential condition with viscosity, [2 d + s] the lower (s = 0) or upper wall of
  // axis d.
  std::array<WallSlip, 6> walls = {WallSlip::no_slip, WallSlip::no_slip, WallSlip::no_slip,
                                   WallSlip::no_slip, WallSlip::no_slip, WallSlip::no_slip};
  bool bubble_csv = false;  // bubble.csv: the gas phase as one body, every step (-flow)
  PrescribedVelocity prescribed_velocity = PrescribedVelocity::none;
  bool flow = true;  // solve the multiphase flow (5.1); off when a velocity is prescribed
  // MacCormack limiter of the velocity advection, as AdvectionLimiter (advect_velocity.hpp):
  // 0 none, 1 clamp, 2 revert to semi-Lagrangian where the corrected value leaves the
  // stencil's bounds (the default: the only one that keeps an inviscid oscillating drop's
  // energy from growing; see flow_step.cpp).
  PetscInt velocity_limiter = 2;
  // Each phase's velocity advected by itself and the liquid's velocity extended over the gas
  // faces next to it after the projection (flow/velocity_extension.hpp), in inviscid scenes
  // whose gas is at most a tenth as dense as the liquid (flow_step.cpp);
  // false: one field for all phases (the inviscid mode-2 drop's energy then decays 20 times
  // faster).
  bool velocity_extension = true;
  // With the extension, the gas faces next to the liquid take the whole of the liquid's
  // extrapolation after the projection, its tangential part too (as before 2026-12-23): the
  // inviscid gas is then held to the liquid's tangential velocity there, and a translating
  // drop sheds vorticity into it every step. false (default): the normal part only.
  bool velocity_extension_whole = false;
  // Steps one pressure preconditioner may serve while the face densities change
  // (PressureProjectionParameters::reuse_steps); 0: rebuilt whenever they change.
  PetscInt pressure_reuse_steps = 0;
  // Response time of the divergence control (Kim 2007; flow_step.cpp), in steps: the
  // proportional gain is 2.3 / (steps dt); 0 turns the control off. On the inviscid mode-2
  // drop (D/h 12.8, 1053 steps, 14 kinetic-energy peaks) with 25, 100, 400 and off: volume
  // drift at step 1000 -0.005%, +0.005%, -0.32%, -1.86% (the moving interface's own loss);
  // energy decay 3.56, 3.32, 3.34, 3.37 per second. So the control is not what damps it.
  double volume_control_steps = 25.0;
  // Damping ratio zeta of the divergence control's PI loop, dx/dt = -k_p x - k_i int x + leak:
  // k_i = (k_p / (2 zeta))^2. Kim's 4.2 (k_i = (k_p / 8.4)^2) leaves an integral 70 times
  // slower than the proportional part (k_i / k_p = k_p / 70.6), so a steady loss or gain of
  // the tracking is held at leak / k_p for about 3 s of the 3D double bubble (flow_step.cpp).
  double volume_control_damping = 4.2;
  // A region holding more than this many times its target volume stops the run (a
  // StepFailure: the last good state is written). No flow or control grows a bubble so: it
  // means the tracking lost the films around it and the region is flooding its neighbours
  // (3D bubbles colliding at D/h 10 to 14 grew 4 to 20 times in 0.3 s). 0: no check.
  double volume_runaway_factor = 3.0;
  // MLS kernel radius (cells) of the curvature fits of the surface-tension jumps; the
  // tracking's own fits keep -tracking_mls_radius. Wider than the tracking's 2: the
  // curvature of moving particles is noise-limited (see flow_step.cpp).
  double curvature_mls_radius = 3.0;
  // The curvature fits' own bias taken off (flow/surface_tension.hpp,
  // without_quadratic_fit_bias): r = 3 cells reads a sphere of 4.8 cells' radius 4.6% too
  // curved. On 2D liquid-gas faces with the fits' smoothing of curvature variations too
  // (kappa_ss), elsewhere the circle's or sphere's part only. Off by default: the inviscid
  // mode-2 drop (ratio 1000) goes from +4.33%, +0.74%, +0.02% off Lamb's frequency at D/h
  // 6.4, 12.8, 25.6 to -1.24%, -0.89%, -0.39% with it (the circle's part alone: +6.59% and
  // -2.27% at 6.4 and 12.8), the capillary wave's period from +2.0% to +1.5% (its input takes
  // it). On for resting foams, whose equilibrium only the constant-curvature bias moves (the
  // 3D double bubble's wall).
  bool curvature_remove_fit_bias = false;
  // Smallest radius of curvature (cells) a surface-tension jump may use: |kappa| is cut to
  // (dim - 1) / (R_min h), the curvature of the smallest sphere the topology stage keeps
  // (-tracking_min_fragment_radius, 2.5 by default); see surface_tension.cpp.
  double curvature_min_radius = 2.5;
  double vortex_period = 8.0;         // s; period T of the prescribed velocity (a turn)
  std::string output_dir = "output";  // output directory
  PetscInt output_every = 10;         // steps between field outputs; 0: first and last only
  PetscInt checkpoint_every = 0;      // steps between checkpoints; 0: none but the last
  std::string restart_file;           // checkpoint to continue from
  PetscInt ghost_width = 3;           // ghost layers (MacCormack needs 2, MLS stencils 3)
  SceneParameters scene;
  TrackingParameters tracking;
};

// Reads every option (collective). Throws InputError naming the option on a bad value.
// Returns false when -help was given: the caller prints nothing more and exits with 0.
bool read_parameters(MPI_Comm comm, Parameters& parameters);

// Fails (InputError) when the options database holds options nobody used: a typo must not
// silently fall back to a default.
void require_no_unused_options();

// Marks the KSP options with `prefix` that PETSc reads only inside KSPSolve (the viewers
// -<prefix>ksp_converged_reason, -<prefix>ksp_view and the like), after the check above, as
// used: a solver built before the check calls it, so that they are not refused as unused.
void claim_solve_time_options(const char* prefix);

double cell_size(const Parameters& p, int axis);

}  // namespace mlsls

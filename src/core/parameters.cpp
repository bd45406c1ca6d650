// read_parameters: the one place that turns the PETSc options database into Parameters.
#include "mlsls/core/parameters.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "mlsls/core/error.hpp"
#include "mlsls/mls/gpu.hpp"

namespace mlsls {

const char* phase_name(Phase phase) {
  return phase == Phase::liquid ? "liquid" : "gas";
}

double cell_size(const Parameters& p, int axis) {
  return (p.upper[axis] - p.lower[axis]) / static_cast<double>(p.cells[axis]);
}

namespace {

const char* const kPhaseNames[] = {"liquid", "gas"};
const char* const kSceneNames[] = {"four_bubbles", "primitives", "random_pack", "double_bubble"};
const char* const kBackendNames[] = {"auto", "cpu", "gpu"};

const char* const kVelocityNames[] = {"none", "solid_rotation", "single_vortex",
                                      "enright_deformation"};

std::string describe(const std::vector<double>& values) {
  std::ostringstream out;
  for (size_t i = 0; i < values.size(); ++i) out << (i ? "," : "") << values[i];
  return out.str();
}

// A phase choice: -NAME liquid|gas. (PETSc's option macros need PetscOptionsObject.)
PetscErrorCode read_phase(PetscOptionItems* PetscOptionsObject, const char* name, const char* help,
                          Phase& phase) {
  PetscFunctionBeginUser;
  PetscInt index = static_cast<PetscInt>(phase);
  PetscCall(
      PetscOptionsEList(name, help, nullptr, kPhaseNames, 2, kPhaseNames[index], &index, nullptr));
  phase = static_cast<Phase>(index);
  PetscFunctionReturn(0);
}

// A comma-separated list of reals of any length up to `capacity`.
PetscErrorCode read_real_list(PetscOptionItems* PetscOptionsObject, const char* name,
                              const char* help, std::vector<double>& values) {
  PetscFunctionBeginUser;
  std::vector<PetscReal> buffer(100000);
  PetscInt count = static_cast<PetscInt>(buffer.size());
  PetscBool set = PETSC_FALSE;
  PetscCall(PetscOptionsRealArray(name, help, nullptr, buffer.data(), &count, &set));
  if (set) values.assign(buffer.begin(), buffer.begin() + count);
  PetscFunctionReturn(0);
}

void require(bool ok, const std::string& message) {
  if (!ok) throw InputError(message);
}

// Options whose values must be numbers (comma-separated lists for the arrays). Checked
// before PETSc parses them, so that "-cfl abc" is reported as such and not as a PETSc trace.
const char* const kNumericOptions[] = {"-dim",
                                       "-grid_cells",
                                       "-domain_lower",
                                       "-domain_upper",
                                       "-grid_ghost_width",
                                       "-end_time",
                                       "-max_steps",
                                       "-cfl",
                                       "-max_dt",
                                       "-gravity",
                                       "-liquid_density",
                                       "-gas_density",
                                       "-surface_tension",
                                       "-pressure_reuse_steps",
                                       "-volume_control_steps",
                                       "-volume_control_damping",
                                       "-volume_runaway_factor",
                                       "-liquid_viscosity",
                                       "-gas_viscosity",
                                       "-vortex_period",
                                       "-scene_liquid_below",
                                       "-scene_liquid_wave",
                                       "-scene_boxes",
                                       "-scene_box_velocities",
                                       "-scene_spheres",
                                       "-scene_sphere_velocities",
                                       "-scene_sphere_cuts",
                                       "-scene_sphere_mode",
                                       "-scene_bubbles",
                                       "-scene_seed",
                                       "-scene_radius_min",
                                       "-scene_radius_max",
                                       "-scene_gap",
                                       "-scene_approach_speed",
                                       "-scene_double_bubble",
                                       "-output_every",
                                       "-checkpoint_every",
                                       "-tracking_seed_per_cell",
                                       "-tracking_band",
                                       "-tracking_mls_radius",
                                       "-curvature_mls_radius",
                                       "-curvature_min_radius",
                                       "-tracking_remove_radius",
                                       "-tracking_settle_passes",
                                       "-tracking_settle_tolerance",
                                       "-tracking_min_fragment_radius",
                                       "-tracking_min_pocket_radius"};

// A relative input file (-scene_sphere_file) is looked up in the working directory first, then
// next to each -options_file of the command line (the first that holds it; not files named
// in PETSC_OPTIONS, .petscrc or inside another options file), so that
//   mpirun -n 2 /path/to/mlsls -options_file /path/to/inputs/droplet_and_bubbles_2d.opts
// finds the CSV beside the .opts file from any directory. Unchanged when found nowhere (the
// reader's error then names the path as given).
std::string resolve_input_file(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code error;  // an unreadable directory reads as "not there", never throws
  if (path.empty() || fs::path(path).is_absolute() || fs::is_regular_file(path, error))
    return path;
  int argc = 0;
  char** argv = nullptr;
  if (PetscGetArgs(&argc, &argv) != 0) return path;
  for (int a = 1; a + 1 < argc; ++a) {
    if (std::string(argv[a]) != "-options_file") continue;
    const fs::path candidate = fs::path(argv[a + 1]).parent_path() / path;
    if (fs::is_regular_file(candidate, error)) return candidate.string();
  }
  return path;
}

void check_numeric_values() {
  for (const char* name : kNumericOptions) {
    char value[4096] = "";
    PetscBool set = PETSC_FALSE;
    MLSLS_CALL(PetscOptionsGetString(nullptr, nullptr, name, value, sizeof(value), &set));
    if (!set) continue;
    const std::string text = value;
    if (text.empty()) throw InputError(std::string(name) + ": needs a value");
    size_t start = 0;
    while (start <= text.size()) {
      const size_t comma = std::min(text.find(',', start), text.size());
      const std::string item = text.substr(start, comma - start);
      char* end = nullptr;
      std::strtod(item.c_str(), &end);
      if (item.empty() || end != item.c_str() + item.size())
        throw InputError(std::string(name) + ": '" + item + "' is not a number (in '" + text +
                         "')");
      start = comma + 1;
    }
  }
}

// A PETSc boolean option read into a bool of Parameters (PetscOptionsBool takes a PetscBool);
// called between PetscOptionsBegin and PetscOptionsEnd, with their PetscOptionsObject.
PetscErrorCode bool_option(PetscOptionItems* PetscOptionsObject, const char* name, const char* help,
                           bool& value) {
  PetscFunctionBeginUser;
  PetscBool flag = value ? PETSC_TRUE : PETSC_FALSE;
  PetscCall(PetscOptionsBool(name, help, nullptr, flag, &flag, nullptr));
  value = flag == PETSC_TRUE;
  PetscFunctionReturn(0);
}

// The options block: PETSc's macros return error codes, so it is a PetscErrorCode function;
// range checks come after it, in read_parameters.
PetscErrorCode process_options(MPI_Comm comm, Parameters& p, std::string& output_dir_option,
                               std::string& wall_slip_option, PetscBool& pack_option_set) {
  PetscFunctionBeginUser;
  SceneParameters& s = p.scene;
  PetscOptionsBegin(comm, nullptr, "mlsls: MLS/level-set particle solver for bubbles and foams",
                    nullptr);
  // Grid and domain.
  PetscCall(PetscOptionsInt("-dim", "Spatial dimension (2 or 3)", nullptr, p.dim, &p.dim, nullptr));
  {
    PetscInt count = 3;
    PetscInt cells[3] = {p.cells[0], p.cells[1], p.cells[2]};
    PetscBool set = PETSC_FALSE;
    PetscCall(PetscOptionsIntArray("-grid_cells",
                                   "Cells per direction nx,ny[,nz] (one value: all directions)",
                                   nullptr, cells, &count, &set));
    if (set) {
      require(count == 1 || count == p.dim, "-grid_cells: give 1 or " + std::to_string(p.dim) +
                                                " values, got " + std::to_string(count));
      for (int d = 0; d < 3; ++d)
        p.cells[d] = cells[count == 1 ? 0 : std::min<PetscInt>(d, count - 1)];
    }
    for (int bound = 0; bound < 2; ++bound) {
      std::array<double, 3>& corner = bound ? p.upper : p.lower;
      PetscReal values[3] = {corner[0], corner[1], corner[2]};
      count = 3;
      set = PETSC_FALSE;
      const char* name = bound ? "-domain_upper" : "-domain_lower";
      PetscCall(PetscOptionsRealArray(
          name, bound ? "Domain upper corner x,y[,z] (m)" : "Domain lower corner x,y[,z] (m)",
          nullptr, values, &count, &set));
      if (set) {
        require(count == p.dim, std::string(name) + ": give " + std::to_string(p.dim) +
                                    " values, got " + std::to_string(count));
        for (int d = 0; d < count; ++d) corner[d] = values[d];
      }
    }
  }
  PetscCall(PetscOptionsInt("-grid_ghost_width",
                            "Ghost layers of the grid (MacCormack needs 2, MLS stencils 3)",
                            nullptr, p.ghost_width, &p.ghost_width, nullptr));
  // Time stepping.
  PetscCall(
      PetscOptionsReal("-end_time", "End time (s)", nullptr, p.end_time, &p.end_time, nullptr));
  PetscCall(
      PetscOptionsInt("-max_steps", "Step limit", nullptr, p.max_steps, &p.max_steps, nullptr));
  PetscCall(PetscOptionsReal("-cfl", "Advection CFL number", nullptr, p.cfl, &p.cfl, nullptr));
  PetscCall(
      PetscOptionsReal("-max_dt", "Largest time step (s)", nullptr, p.max_dt, &p.max_dt, nullptr));
  // Physics.
  {
    PetscReal g[3] = {p.gravity[0], p.gravity[1], p.gravity[2]};
    PetscInt count = 3;
    PetscBool set = PETSC_FALSE;
    PetscCall(PetscOptionsRealArray("-gravity", "Gravity vector gx,gy[,gz] (m/s^2)", nullptr, g,
                                    &count, &set));
    if (set) {
      require(count == p.dim,
              "-gravity: give " + std::to_string(p.dim) + " values, got " + std::to_string(count));
      for (int d = 0; d < count; ++d) p.gravity[d] = g[d];
    }
  }
  PetscCall(PetscOptionsReal("-liquid_density", "Density of liquid regions (kg/m^3)", nullptr,
                             p.liquid_density, &p.liquid_density, nullptr));
  PetscCall(PetscOptionsReal("-gas_density", "Density of gas regions (kg/m^3)", nullptr,
                             p.gas_density, &p.gas_density, nullptr));
  PetscCall(PetscOptionsReal("-surface_tension",
                             "Liquid-gas surface tension gamma (N/m); a gas-gas film has 2 gamma",
                             nullptr, p.surface_tension, &p.surface_tension, nullptr));
  PetscCall(PetscOptionsReal("-liquid_viscosity",
                             "Dynamic viscosity of liquid regions (Pa s); 0 with a zero "
                             "-gas_viscosity: inviscid, as the paper",
                             nullptr, p.liquid_viscosity, &p.liquid_viscosity, nullptr));
  PetscCall(PetscOptionsReal("-gas_viscosity", "Dynamic viscosity of gas regions (Pa s)", nullptr,
                             p.gas_viscosity, &p.gas_viscosity, nullptr));
  PetscCall(bool_option(PetscOptionsObject, "-viscosity_crank_nicolson",
                        "Viscous diffusion by Crank-Nicolson (second order in time) instead "
                        "of backward Euler; stiff modes (nu dt / h^2 >> 1) ring",
                        p.viscosity_crank_nicolson));
  {
    char text[256] = "";
    PetscBool set = PETSC_FALSE;
    PetscCall(PetscOptionsString(
        "-wall_slip",
        "Tangential wall condition with viscosity, one per wall in the order x_lower,x_upper,"
        "y_lower,y_upper[,z_lower,z_upper]: noslip or freeslip (one value: every wall)",
        nullptr, "noslip", text, sizeof(text), &set));
    if (set) wall_slip_option = text;
  }
  PetscCall(bool_option(PetscOptionsObject, "-bubble_csv",
                        "Write bubble.csv every step: the gas regions as one body (volume, "
                        "centroid, rise velocity, surface, circularity), with -flow",
                        p.bubble_csv));
  {
    PetscInt index = static_cast<PetscInt>(p.prescribed_velocity);
    PetscCall(PetscOptionsEList("-prescribed_velocity",
                                "Analytic velocity in place of the flow solver", nullptr,
                                kVelocityNames, 4, kVelocityNames[index], &index, nullptr));
    p.prescribed_velocity = static_cast<PrescribedVelocity>(index);
  }
  {
    // On by default: every scene runs its physics. A prescribed velocity replaces the flow
    // solver, so -prescribed_velocity turns the default off; -flow 0 keeps the geometry still
    // (the initial state only).
    PetscBool flow = p.flow ? PETSC_TRUE : PETSC_FALSE, set = PETSC_FALSE;
    PetscCall(PetscOptionsBool("-flow",
                               "Solve the multiphase flow (paper 5.1: MacCormack advection, "
                               "gravity, surface-tension jumps, variable-density projection); "
                               "default on unless -prescribed_velocity is given",
                               nullptr, flow, &flow, &set));
    p.flow = set ? flow == PETSC_TRUE : p.prescribed_velocity == PrescribedVelocity::none;
  }
  {
    static const char* const kLimiterNames[] = {"none", "clamp", "revert"};
    PetscCall(PetscOptionsReal("-curvature_mls_radius",
                               "MLS kernel radius of the surface-tension curvature fits (cells)",
                               nullptr, p.curvature_mls_radius, &p.curvature_mls_radius, nullptr));
    PetscCall(PetscOptionsReal("-curvature_min_radius",
                               "Smallest radius of curvature of a surface-tension jump (cells): "
                               "|kappa| <= (dim - 1) / (R_min h)",
                               nullptr, p.curvature_min_radius, &p.curvature_min_radius, nullptr));
    PetscCall(PetscOptionsInt("-pressure_reuse_steps",
                              "Steps one pressure preconditioner may serve while the densities "
                              "change (rebuilt sooner when a solve needs twice the iterations); "
                              "0: rebuilt whenever they change",
                              nullptr, p.pressure_reuse_steps, &p.pressure_reuse_steps, nullptr));
    PetscCall(PetscOptionsReal("-volume_control_steps",
                               "Response time of the divergence control that holds each "
                               "region's volume (steps; 0: off)",
                               nullptr, p.volume_control_steps, &p.volume_control_steps, nullptr));
    PetscCall(PetscOptionsReal("-volume_control_damping",
                               "Damping ratio of the divergence control's PI loop: "
                               "k_i = (k_p / (2 zeta))^2 (Kim 2007: 4.2; 1: critical)",
                               nullptr, p.volume_control_damping, &p.volume_control_damping,
                               nullptr));
    PetscCall(PetscOptionsReal("-volume_runaway_factor",
                               "Stop the run when a region holds more than this many times its "
                               "target volume (0: no check)",
                               nullptr, p.volume_runaway_factor, &p.volume_runaway_factor,
                               nullptr));
    PetscCall(PetscOptionsEList("-velocity_limiter",
                                "MacCormack limiter of the velocity advection: none, clamp to the "
                                "stencil's bounds, or revert to semi-Lagrangian there",
                                nullptr, kLimiterNames, 3, kLimiterNames[p.velocity_limiter],
                                &p.velocity_limiter, nullptr));
    PetscCall(bool_option(PetscOptionsObject, "-velocity_extension",
                          "Inviscid scenes, gas at most 1/10 of the liquid's density: "
                          "advect each phase's velocity by itself and "
                          "extend the liquid's over the gas faces next to it after the "
                          "projection (0: one field for all phases)",
                          p.velocity_extension));
    PetscCall(bool_option(PetscOptionsObject, "-velocity_extension_whole",
                          "With -velocity_extension: the gas faces next to the liquid take "
                          "the whole of its extrapolation, tangential part too, as before "
                          "2026-12-23 (0: its normal part; the particles read the whole)",
                          p.velocity_extension_whole));
    PetscCall(bool_option(PetscOptionsObject, "-curvature_remove_fit_bias",
                          "Remove the quadratic MLS fit's own curvature bias from the "
                          "surface-tension curvature: kappa_fit = kappa + b r^2 (kappa^3 + "
                          "kappa_ss / 3) on 2D liquid-gas faces, kappa (1 + b (kappa r / "
                          "(dim - 1))^2) elsewhere (0: the fit as read)",
                          p.curvature_remove_fit_bias));
  }
  PetscCall(PetscOptionsReal(
      "-vortex_period",
      "Period T of the prescribed velocity: single vortex and Enright fields, one turn of "
      "solid_rotation (s)",
      nullptr, p.vortex_period, &p.vortex_period, nullptr));
  // Scene.
  {
    PetscInt index = static_cast<PetscInt>(s.preset);
    PetscCall(PetscOptionsEList("-scene",
                                "Scene: built-in four bubbles, primitives, random pack, double "
                                "bubble",
                                nullptr, kSceneNames, 4, kSceneNames[index], &index, nullptr));
    s.preset = static_cast<ScenePreset>(index);
  }
  PetscCall(read_phase(PetscOptionsObject, "-scene_ambient_phase", "Phase of the ambient region 0",
                       s.ambient_phase));
  PetscCall(read_real_list(PetscOptionsObject, "-scene_liquid_wave",
                           "A cosine wave a,lambda on the tank's surface: height + a cos(2 pi x / "
                           "lambda) (m), the capillary wave",
                           s.liquid_wave));
  PetscCall(PetscOptionsReal("-scene_liquid_below",
                             "Liquid tank below this height along the last axis (m); <0: none",
                             nullptr, s.liquid_below, &s.liquid_below, nullptr));
  PetscCall(read_real_list(PetscOptionsObject, "-scene_boxes",
                           "Boxes lo_x,lo_y[,lo_z],hi_x,hi_y[,hi_z],... (m)", s.boxes));
  PetscCall(read_phase(PetscOptionsObject, "-scene_box_phase", "Phase of the boxes", s.box_phase));
  PetscCall(read_real_list(PetscOptionsObject, "-scene_box_velocities",
                           "Initial box velocities vx,vy[,vz],... (m/s)", s.box_velocities));
  PetscCall(
      read_real_list(PetscOptionsObject, "-scene_spheres", "Spheres x,y[,z],r,... (m)", s.spheres));
  PetscCall(read_phase(PetscOptionsObject, "-scene_sphere_phase", "Phase of the spheres",
                       s.sphere_phase));
  PetscCall(read_real_list(PetscOptionsObject, "-scene_sphere_velocities",
                           "Initial sphere velocities vx,vy[,vz],... (m/s)", s.sphere_velocities));
  PetscCall(read_real_list(PetscOptionsObject, "-scene_sphere_mode",
                           "Shape mode n,epsilon of every sphere of -scene_spheres: r = R (1 + "
                           "epsilon cos n theta) in 2D, R (1 + epsilon P_n(cos theta)) in 3D",
                           s.sphere_mode));
  PetscCall(read_real_list(PetscOptionsObject, "-scene_sphere_cuts",
                           "Boxes lo_x,lo_y[,lo_z],hi_x,hi_y[,hi_z],... cut out of every sphere of "
                           "-scene_spheres they meet, e.g. Zalesak's slot (m)",
                           s.sphere_cuts));
  {
    char path[PETSC_MAX_PATH_LEN] = "";
    PetscBool set = PETSC_FALSE;
    PetscCall(PetscOptionsString("-scene_sphere_file",
                                 "CSV of spheres: x,y[,z],r[,phase[,vx,vy[,vz]]] per line; a "
                                 "relative path from the working directory, else beside the "
                                 "-options_file",
                                 nullptr, path, path, sizeof(path), &set));
    if (set) s.sphere_file = resolve_input_file(path);
  }
  PetscCall(PetscOptionsHasName(nullptr, nullptr, "-scene_bubbles", &pack_option_set));
  if (!pack_option_set)
    PetscCall(PetscOptionsHasName(nullptr, nullptr, "-scene_seed", &pack_option_set));
  if (!pack_option_set)
    PetscCall(PetscOptionsHasName(nullptr, nullptr, "-scene_radius_min", &pack_option_set));
  if (!pack_option_set)
    PetscCall(PetscOptionsHasName(nullptr, nullptr, "-scene_radius_max", &pack_option_set));
  PetscCall(PetscOptionsInt("-scene_bubbles", "random_pack: number of bubbles", nullptr, s.bubbles,
                            &s.bubbles, nullptr));
  PetscCall(PetscOptionsInt("-scene_seed", "random_pack: random seed", nullptr, s.seed, &s.seed,
                            nullptr));
  PetscCall(PetscOptionsReal("-scene_radius_min", "random_pack: smallest radius (m)", nullptr,
                             s.radius_min, &s.radius_min, nullptr));
  PetscCall(PetscOptionsReal("-scene_radius_max", "random_pack: largest radius (m)", nullptr,
                             s.radius_max, &s.radius_max, nullptr));
  PetscCall(PetscOptionsReal("-scene_gap", "random_pack: least gap between bubbles (cells)",
                             nullptr, s.gap, &s.gap, nullptr));
  PetscCall(PetscOptionsReal("-scene_approach_speed",
                             "four_bubbles: initial speed toward the centre (m/s)", nullptr,
                             s.approach_speed, &s.approach_speed, nullptr));
  PetscCall(read_real_list(PetscOptionsObject, "-scene_double_bubble",
                           "double_bubble: outer radii r1,r2 of the two bubbles, centred in the "
                           "domain along x and joined by a flat wall (m)",
                           s.double_bubble));
  // Interface tracking.
  {
    TrackingParameters& t = p.tracking;
    PetscBool enabled = t.enabled ? PETSC_TRUE : PETSC_FALSE;
    PetscCall(PetscOptionsBool("-tracking", "Track interfaces with MLSLS particles (paper 4.2)",
                               nullptr, enabled, &enabled, nullptr));
    t.enabled = enabled == PETSC_TRUE;
    PetscCall(PetscOptionsInt("-tracking_seed_per_cell",
                              "Particles seeded per interface cell n_seed (0: 8 in 2D, 16 in 3D)",
                              nullptr, t.seed_per_cell, &t.seed_per_cell, nullptr));
    PetscCall(PetscOptionsReal("-tracking_band", "Narrow band r_N (cells)", nullptr, t.band,
                               &t.band, nullptr));
    PetscCall(PetscOptionsReal("-tracking_mls_radius", "MLS kernel radius r_mls (cells)", nullptr,
                               t.mls_radius, &t.mls_radius, nullptr));
    PetscBool monitor = t.monitor ? PETSC_TRUE : PETSC_FALSE;
    PetscCall(PetscOptionsBool("-tracking_monitor", "Print tracking counts every step", nullptr,
                               monitor, &monitor, nullptr));
    t.monitor = monitor == PETSC_TRUE;
    PetscCall(PetscOptionsInt("-tracking_settle_passes",
                              "Passes of the particles onto their MLS surfaces each step (default "
                              "8 with -flow, 0 without; fewer once -tracking_settle_tolerance is "
                              "met)",
                              nullptr, t.settle_passes, &t.settle_passes, nullptr));
    PetscCall(PetscOptionsReal("-tracking_settle_tolerance",
                               "A step's settle stops once a pass moves the particles by less "
                               "than this RMS about each region's mean move (cells; 0: every "
                               "pass)",
                               nullptr, t.settle_tolerance, &t.settle_tolerance, nullptr));
    PetscCall(PetscOptionsReal("-tracking_remove_radius",
                               "Particle removal distance r_RM (cells; 0: from n_seed)", nullptr,
                               t.remove_radius, &t.remove_radius, nullptr));
    PetscCall(PetscOptionsReal(
        "-tracking_min_fragment_radius",
        "A piece split off a region joins the region around it below this equivalent radius "
        "(cells; 0: every piece becomes a region)",
        nullptr, t.min_fragment_radius, &t.min_fragment_radius, nullptr));
    PetscCall(PetscOptionsReal(
        "-tracking_min_pocket_radius",
        "A gas piece that films bound (an ambient pocket that bubbles closed around) drains "
        "into the region around it below this equivalent radius (cells; 0: it stays)",
        nullptr, t.min_pocket_radius, &t.min_pocket_radius, nullptr));
    PetscInt backend = static_cast<PetscInt>(t.backend);
    PetscCall(PetscOptionsEList("-mls_backend",
                                "Where the tracking's MLS fits run: auto (the GPU where the build "
                                "has CUDA and a device is visible), cpu or gpu; the same answers",
                                nullptr, kBackendNames, 3, kBackendNames[backend], &backend,
                                nullptr));
    t.backend = static_cast<TrackingParameters::Backend>(backend);
  }
  // Output and restart.
  {
    char path[PETSC_MAX_PATH_LEN] = "";
    PetscBool set = PETSC_FALSE;
    PetscCall(PetscOptionsString("-output_dir", "Output directory (default output/<scene>_<dim>d)",
                                 nullptr, path, path, sizeof(path), &set));
    if (set) output_dir_option = path;
    PetscCall(PetscOptionsInt("-output_every", "Steps between field outputs (0: first and last)",
                              nullptr, p.output_every, &p.output_every, nullptr));
    PetscCall(PetscOptionsInt("-checkpoint_every", "Steps between checkpoints (0: only at the end)",
                              nullptr, p.checkpoint_every, &p.checkpoint_every, nullptr));
    path[0] = '\0';
    set = PETSC_FALSE;
    PetscCall(PetscOptionsString("-restart", "Checkpoint file to continue from", nullptr, path,
                                 path, sizeof(path), &set));
    if (set) p.restart_file = path;
  }
  PetscOptionsEnd();
  PetscFunctionReturn(0);
}

}  // namespace

bool read_parameters(MPI_Comm comm, Parameters& p) {
  PetscBool help = PETSC_FALSE;
  MLSLS_CALL(PetscOptionsHasHelp(nullptr, &help));
  SceneParameters& s = p.scene;
  std::string output_dir_option, wall_slip_option;
  check_numeric_values();
  PetscBool pack_option_set = PETSC_FALSE;
  MLSLS_CALL(process_options(comm, p, output_dir_option, wall_slip_option, pack_option_set));

  if (help) return false;

  // Range checks: each names its option.
  using Backend = TrackingParameters::Backend;
  require(p.tracking.backend != Backend::gpu || mls::mls_gpu_available(),
#ifdef MLSLS_HAVE_CUDA
          "-mls_backend gpu: no CUDA device is visible to this rank");
#else
          "-mls_backend gpu: this build has no CUDA (configure with -DMLSLS_CUDA=ON)");
#endif
  p.tracking.gpu = p.tracking.backend == Backend::gpu ||
                   (p.tracking.backend == Backend::automatic && mls::mls_gpu_available());
  require(p.dim == 2 || p.dim == 3, "-dim: must be 2 or 3, got " + std::to_string(p.dim));
  for (int d = 0; d < p.dim; ++d) {
    require(p.cells[d] >= 4,
            "-grid_cells: need at least 4 cells per direction, got " + std::to_string(p.cells[d]));
    require(p.upper[d] > p.lower[d],
            "-domain_lower/-domain_upper: upper corner must exceed lower corner in direction " +
                std::to_string(d));
  }
  if (p.dim == 2) {
    p.cells[2] = 1;
    p.lower[2] = 0.0;
    p.upper[2] = cell_size(p, 0);
    p.gravity[2] = 0.0;
  }
  const double h = cell_size(p, 0);
  for (int d = 1; d < p.dim; ++d)
    require(std::fabs(cell_size(p, d) - h) <= 1e-10 * h,
            "-grid_cells/-domain_*: cells must be cubes (h = " + std::to_string(h) + " in x but " +
                std::to_string(cell_size(p, d)) + " in direction " + std::to_string(d) + ")");
  require(p.ghost_width >= 2 && p.ghost_width <= 8,
          "-grid_ghost_width: must be 2..8, got " + std::to_string(p.ghost_width));
  require(p.end_time > 0, "-end_time: must be positive");
  require(p.max_steps >= 0, "-max_steps: must be >= 0");
  require(p.cfl > 0 && p.cfl <= 1.0, "-cfl: must be in (0, 1], got " + std::to_string(p.cfl));
  require(p.max_dt > 0, "-max_dt: must be positive");
  require(p.liquid_density > 0, "-liquid_density: must be positive");
  require(p.gas_density > 0, "-gas_density: must be positive");
  require(p.surface_tension >= 0, "-surface_tension: must be >= 0");
  require(p.pressure_reuse_steps >= 0, "-pressure_reuse_steps: must be >= 0");
  require(p.volume_runaway_factor == 0.0 || p.volume_runaway_factor > 1.0,
          "-volume_runaway_factor: must be 0 (no check) or above 1, got " +
              std::to_string(p.volume_runaway_factor));
  require(p.volume_control_steps == 0.0 ||
              (p.volume_control_steps >= 5.0 && p.volume_control_steps <= 1e4),
          "-volume_control_steps: must be 0 (off) or lie in [5, 10000] steps, got " +
              std::to_string(p.volume_control_steps));
  require(p.volume_control_damping >= 0.7 && p.volume_control_damping <= 20.0,
          "-volume_control_damping: must lie in [0.7, 20], got " +
              std::to_string(p.volume_control_damping));
  require(p.liquid_viscosity >= 0, "-liquid_viscosity: must be >= 0");
  require(p.gas_viscosity >= 0, "-gas_viscosity: must be >= 0");
  require(p.flow || (p.liquid_viscosity == 0 && p.gas_viscosity == 0),
          "-liquid_viscosity/-gas_viscosity: viscosity acts in the flow solver (-flow)");
  require(p.flow || !p.bubble_csv, "-bubble_csv: needs the flow solver (-flow)");
  if (!wall_slip_option.empty()) {
    std::vector<std::string> names;
    for (size_t start = 0; start <= wall_slip_option.size();) {
      const size_t comma = std::min(wall_slip_option.find(',', start), wall_slip_option.size());
      names.push_back(wall_slip_option.substr(start, comma - start));
      start = comma + 1;
    }
    require(names.size() == 1 || names.size() == static_cast<size_t>(2 * p.dim),
            "-wall_slip: give 1 or " + std::to_string(2 * p.dim) + " values (x_lower,x_upper,...), "
            "got '" + wall_slip_option + "'");
    for (int w = 0; w < 2 * p.dim; ++w) {
      const std::string& name = names[names.size() == 1 ? 0 : w];
      require(name == "noslip" || name == "freeslip",
              "-wall_slip: '" + name + "' is neither noslip nor freeslip (in '" +
                  wall_slip_option + "')");
      p.walls[w] = name == "noslip" ? WallSlip::no_slip : WallSlip::free_slip;
    }
  }
  require(p.tracking.settle_passes >= -1 && p.tracking.settle_passes <= 16,
          "-tracking_settle_passes: must lie in 0..16, got " +
              std::to_string(p.tracking.settle_passes));
  if (p.tracking.settle_passes < 0) p.tracking.settle_passes = p.flow ? 8 : 0;
  require(p.tracking.settle_tolerance >= 0.0 && p.tracking.settle_tolerance <= 0.1,
          "-tracking_settle_tolerance: must lie in [0, 0.1] cells, got " +
              std::to_string(p.tracking.settle_tolerance));
  require(p.tracking.min_fragment_radius >= 0.0 && p.tracking.min_fragment_radius <= 10.0,
          "-tracking_min_fragment_radius: must lie in [0, 10] cells, got " +
              std::to_string(p.tracking.min_fragment_radius));
  require(p.tracking.min_pocket_radius >= 0.0 && p.tracking.min_pocket_radius <= 10.0,
          "-tracking_min_pocket_radius: must lie in [0, 10] cells, got " +
              std::to_string(p.tracking.min_pocket_radius));
  require(p.curvature_mls_radius >= 1.0 && p.curvature_mls_radius <= 6.0,
          "-curvature_mls_radius: must lie in [1, 6] cells, got " +
              std::to_string(p.curvature_mls_radius));
  require(p.curvature_min_radius >= 0.5 && p.curvature_min_radius <= 100.0,
          "-curvature_min_radius: must lie in [0.5, 100] cells, got " +
              std::to_string(p.curvature_min_radius));
  require(p.vortex_period > 0, "-vortex_period: must be positive");
  require(!(p.flow && p.prescribed_velocity != PrescribedVelocity::none),
          "-flow: the flow solver and -prescribed_velocity exclude each other");
  require(!(p.flow && p.surface_tension > 0 && !p.tracking.enabled),
          "-flow (on by default): surface tension needs the curvature of the tracked particles "
          "(-tracking 1; or -surface_tension 0, or -flow 0 for a still scene)");
  require(!(p.prescribed_velocity == PrescribedVelocity::single_vortex && p.dim != 2),
          "-prescribed_velocity single_vortex: 2D only (use -dim 2)");
  require(!(p.prescribed_velocity == PrescribedVelocity::enright_deformation && p.dim != 3),
          "-prescribed_velocity enright_deformation: 3D only (use -dim 3)");
  require(p.output_every >= 0, "-output_every: must be >= 0");
  require(p.checkpoint_every >= 0, "-checkpoint_every: must be >= 0");
  require(s.boxes.size() % (2 * p.dim) == 0,
          "-scene_boxes: need 2*dim = " + std::to_string(2 * p.dim) + " values per box, got " +
              std::to_string(s.boxes.size()) + " (" + describe(s.boxes) + ")");
  require(s.box_velocities.empty() || s.box_velocities.size() == s.boxes.size() / 2,
          "-scene_box_velocities: need dim values for each of the " +
              std::to_string(s.boxes.size() / (2 * p.dim)) + " boxes");
  require(s.spheres.size() % (p.dim + 1) == 0,
          "-scene_spheres: need dim+1 = " + std::to_string(p.dim + 1) + " values per sphere, got " +
              std::to_string(s.spheres.size()));
  require(s.sphere_velocities.empty() ||
              s.sphere_velocities.size() == s.spheres.size() / (p.dim + 1) * p.dim,
          "-scene_sphere_velocities: need dim values for each of the " +
              std::to_string(s.spheres.size() / (p.dim + 1)) + " spheres");
  require(s.sphere_cuts.size() % (2 * p.dim) == 0,
          "-scene_sphere_cuts: need 2*dim = " + std::to_string(2 * p.dim) +
              " values per box (lo_x,lo_y" + (p.dim == 3 ? ",lo_z" : "") + ",hi_x,hi_y" +
              (p.dim == 3 ? ",hi_z" : "") + "), got " + std::to_string(s.sphere_cuts.size()) +
              " (" + describe(s.sphere_cuts) + ")");
  require(s.liquid_wave.empty() ||
              (s.liquid_wave.size() == 2 && s.liquid_wave[1] > 0 && s.liquid_below >= 0),
          "-scene_liquid_wave: need a,lambda with lambda > 0, on a tank (-scene_liquid_below), "
          "got " +
              describe(s.liquid_wave));
  require(s.sphere_mode.empty() ||
              (s.sphere_mode.size() == 2 && s.sphere_mode[0] >= 1 &&
               s.sphere_mode[0] == std::floor(s.sphere_mode[0]) && std::fabs(s.sphere_mode[1]) < 1),
          "-scene_sphere_mode: need n,epsilon with a whole n >= 1 and |epsilon| < 1, got " +
              describe(s.sphere_mode));
  require(s.sphere_mode.empty() || !s.spheres.empty(),
          "-scene_sphere_mode: the mode applies to the spheres of -scene_spheres, and none is "
          "given");
  require(s.sphere_cuts.empty() || !s.spheres.empty(),
          "-scene_sphere_cuts: cuts apply to the spheres of -scene_spheres, and none is given");
  require(s.bubbles >= 0, "-scene_bubbles: must be >= 0");
  require(!pack_option_set || s.preset == ScenePreset::random_pack,
          "-scene_bubbles, -scene_seed, -scene_radius_min/max apply to -scene random_pack only");
  require(s.radius_min > 0 && s.radius_max >= s.radius_min,
          "-scene_radius_min/-scene_radius_max: need 0 < min <= max");
  require(s.gap >= 0, "-scene_gap: must be >= 0");
  require(s.double_bubble.size() == 2 && s.double_bubble[0] > 0 && s.double_bubble[1] > 0,
          "-scene_double_bubble: need two radii r1,r2 > 0, got " + describe(s.double_bubble));
  PetscBool double_bubble_set = PETSC_FALSE;
  MLSLS_CALL(PetscOptionsHasName(nullptr, nullptr, "-scene_double_bubble", &double_bubble_set));
  require(!double_bubble_set || s.preset == ScenePreset::double_bubble,
          "-scene_double_bubble applies to -scene double_bubble only");

  {
    TrackingParameters& t = p.tracking;
    require(t.seed_per_cell >= 0 && t.seed_per_cell <= 16,
            "-tracking_seed_per_cell: must be 0..16, got " + std::to_string(t.seed_per_cell));
    if (t.seed_per_cell == 0) t.seed_per_cell = p.dim == 2 ? 8 : 16;
    require(t.band >= 2 && t.band <= p.ghost_width + 3,
            "-tracking_band: must be 2..ghost width + 3 cells, got " + std::to_string(t.band));
    require(t.mls_radius >= 1 && t.mls_radius <= 4,
            "-tracking_mls_radius: must be 1..4 cells, got " + std::to_string(t.mls_radius));
    require(t.remove_radius >= 0 && t.remove_radius < 1,
            "-tracking_remove_radius: must be in [0, 1) cells");
    if (t.remove_radius == 0)
      t.remove_radius = p.dim == 2 ? 0.5 / t.seed_per_cell : 0.5 / std::sqrt(t.seed_per_cell);
  }
  if (output_dir_option.empty()) {
    p.output_dir = std::string("output/") + kSceneNames[static_cast<int>(s.preset)] + "_" +
                   std::to_string(p.dim) + "d";
  } else {
    p.output_dir = output_dir_option;
  }
  return true;
}

void claim_solve_time_options(const char* prefix) {
  const char* const read_in_solve[] = {
      "-ksp_converged_reason", "-ksp_converged_rate",    "-ksp_view",
      "-ksp_view_pre",         "-ksp_view_mat",          "-ksp_view_pmat",
      "-ksp_view_rhs",         "-ksp_view_solution",     "-ksp_view_final_residual",
      "-ksp_view_eigenvalues", "-ksp_view_singularvalues"};
  for (const char* name : read_in_solve) {
    PetscBool set = PETSC_FALSE;
    MLSLS_CALL(PetscOptionsHasName(nullptr, prefix, name, &set));  // counts it as used
  }
}

void require_no_unused_options() {
  PetscInt count = 0;
  char** names = nullptr;
  char** values = nullptr;
  MLSLS_CALL(PetscOptionsLeftGet(nullptr, &count, &names, &values));
  std::string unused;
  for (PetscInt i = 0; i < count; ++i) {
    unused += std::string(unused.empty() ? "" : ", ") + "-" + names[i];
  }
  const PetscInt unused_count = count;
  MLSLS_CALL(PetscOptionsLeftRestore(nullptr, &count, &names, &values));
  if (unused_count > 0)
    throw InputError("unknown or unused option" + std::string(unused_count > 1 ? "s " : " ") +
                     unused + " (see -help)");
}

}  // namespace mlsls

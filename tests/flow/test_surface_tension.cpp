// Surface-tension jumps from the MLS curvature of the tracked particles, through the
// variable-density projection: the static drop of VALIDATION.md "Flow". A drop of radius R at
// D/h = 25.6 with density ratio 1000, zero velocity, one projection: the pressure inside minus
// outside is the Laplace jump gamma (d - 1) / R within 1% (the bar), and the velocity that the
// discrete curvature's variation leaves behind is reported in capillary units.
#include <gtest/gtest.h>
#include <petscdmda.h>

#include <algorithm>
#include <cmath>

#include "mlsls/app/simulation.hpp"
#include "mlsls/core/error.hpp"
#include "mlsls/flow/pressure_projection.hpp"
#include "mlsls/flow/surface_tension.hpp"
#include "mlsls/levelset/tracking.hpp"
#include "support/test_support.hpp"

namespace mlsls {
namespace {

struct DropResult {
  double laplace_error = 0.0;       // (p_centre - p_corner) / (gamma (d-1) / R) - 1
  double max_velocity = 0.0;        // |u| after one projection, m/s
  double capillary_velocity = 0.0;  // u_cap = sqrt(gamma / (rho_liquid R))
  SurfaceTensionStats stats;
};

DropResult static_drop(int dim) {
  const double radius = 0.2, gamma = 0.07, h = 2.0 * radius / 25.6;
  const int cells = static_cast<int>(std::lround(1.0 / h));
  const std::string centre = dim == 2 ? "0.5,0.5," : "0.5,0.5,0.5,";
  const Parameters p = testing::parameters_from(
      "-dim " + std::to_string(dim) + " -grid_cells " + std::to_string(cells) +
      " -scene primitives -scene_spheres " + centre + std::to_string(radius) +
      " -scene_sphere_phase liquid -scene_ambient_phase gas -liquid_density 1000 "
      "-gas_density 1 -surface_tension 0.07 -output_every 0 -output_dir " +
      testing::scratch_directory("static_drop_" + std::to_string(dim) + "d"));
  Simulation simulation(PETSC_COMM_WORLD, p);
  simulation.initialize();
  const Grid& grid = simulation.grid();

  Particles particles = simulation.particles();
  const ParticleExchange exchange(grid);
  exchange.exchange_halo(particles, tracking_halo_width(grid, p.tracking));

  Vec jump = nullptr, density = nullptr, velocity = nullptr, pressure = nullptr;
  MLSLS_CALL(DMCreateGlobalVector(grid.face_dm(), &jump));
  MLSLS_CALL(DMCreateGlobalVector(grid.face_dm(), &density));
  MLSLS_CALL(DMCreateGlobalVector(grid.face_dm(), &velocity));
  MLSLS_CALL(DMCreateGlobalVector(grid.cell_dm(), &pressure));
  DropResult result;
  result.stats = surface_tension_jumps(grid, p.tracking, particles, simulation.regions(),
                                       simulation.chi(), simulation.phi(), gamma,
                                       resolvable_curvature(dim, p.curvature_min_radius, h), jump);
  compute_face_density(grid, simulation.phi(), simulation.chi(), simulation.regions().densities(),
                       density);
  MLSLS_CALL(VecSet(velocity, 0.0));
  MLSLS_CALL(VecSet(pressure, 0.0));
  PressureProjection projection(grid);
  projection.set_face_density(density);
  const double dt = 1e-3;
  projection.project(dt, velocity, pressure, jump);

  const std::vector<double> p_natural = testing::gather_natural(grid.cell_dm(), pressure);
  const long n = cells;
  const long middle = n / 2;  // a cell next to the centre: p is flat inside the drop
  const long centre_cell = dim == 2 ? middle * n + middle : (middle * n + middle) * n + middle;
  const double laplace = gamma * (dim - 1) / radius;
  result.laplace_error = (p_natural[centre_cell] - p_natural[0]) / laplace - 1.0;
  PetscReal max_velocity = 0.0;
  MLSLS_CALL(VecNorm(velocity, NORM_INFINITY, &max_velocity));
  result.max_velocity = max_velocity;
  result.capillary_velocity = std::sqrt(gamma / (1000.0 * radius));
  for (Vec v : {jump, density, velocity, pressure}) VecDestroy(&v);
  return result;
}

TEST(SurfaceTension, StaticDropHasTheLaplaceJump2D) {
  const DropResult r = static_drop(2);
  PetscPrintf(PETSC_COMM_WORLD,
              "static drop 2D, D/h 25.6, ratio 1000: Laplace jump error %+.3e, %lld interface "
              "faces (%lld one-sided, %lld without curvature), max |u| after one projection "
              "(dt 1e-3) %.3e = %.3e u_cap\n",
              r.laplace_error, r.stats.interface_faces, r.stats.one_sided, r.stats.no_curvature,
              r.max_velocity, r.max_velocity / r.capillary_velocity);
  EXPECT_LT(std::fabs(r.laplace_error), 1e-2);  // VALIDATION.md: within 1% at D/h 25.6
  EXPECT_GT(r.stats.interface_faces, 100);
  EXPECT_EQ(r.stats.no_curvature, 0);
  EXPECT_EQ(r.stats.bounded, 0);  // a resolved surface never meets the curvature bound
}

TEST(SurfaceTension, StaticDropHasTheLaplaceJump3D) {
  const DropResult r = static_drop(3);
  PetscPrintf(PETSC_COMM_WORLD,
              "static drop 3D, D/h 25.6, ratio 1000: Laplace jump error %+.3e, %lld interface "
              "faces (%lld one-sided, %lld without curvature), max |u| after one projection "
              "(dt 1e-3) %.3e = %.3e u_cap\n",
              r.laplace_error, r.stats.interface_faces, r.stats.one_sided, r.stats.no_curvature,
              r.max_velocity, r.max_velocity / r.capillary_velocity);
  EXPECT_LT(std::fabs(r.laplace_error), 1e-2);
  EXPECT_EQ(r.stats.no_curvature, 0);
  EXPECT_EQ(r.stats.bounded, 0);
}

// The tracking parameters of the surface-tension curvature fits (-curvature_mls_radius), and
// the simulation's particles with the halo that both they and the tracking's fits need, as
// Simulation::solve_flow gathers them.
TrackingParameters curvature_fit_parameters(const Parameters& p) {
  TrackingParameters fit = p.tracking;
  fit.mls_radius = p.curvature_mls_radius;
  return fit;
}

Particles particles_for_curvature_fits(const Simulation& simulation, const Parameters& p) {
  const Grid& grid = simulation.grid();
  Particles particles = simulation.particles();
  const ParticleExchange exchange(grid);
  const double halo = std::max(tracking_halo_width(grid, p.tracking),
                               tracking_halo_width(grid, curvature_fit_parameters(p)));
  exchange.exchange_halo(particles, halo);
  return particles;
}

// The corners of a square are sharper than any grid resolves: their fits give curvatures
// beyond (dim - 1) / (R_min h), which the jumps must not carry (-curvature_min_radius).
TEST(SurfaceTension, CornerCurvatureIsBoundedByTheSmallestResolvedRadius) {
  const double gamma = 0.07;
  const Parameters p = testing::parameters_from(
      "-dim 2 -grid_cells 64 -scene primitives -scene_boxes 0.3,0.3,0.7,0.7 "
      "-scene_box_phase liquid -scene_ambient_phase gas -liquid_density 1000 -gas_density 1 "
      "-surface_tension 0.07 -output_every 0 -output_dir " +
      testing::scratch_directory("corner_curvature"));
  Simulation simulation(PETSC_COMM_WORLD, p);
  simulation.initialize();
  const Grid& grid = simulation.grid();
  const TrackingParameters fit = curvature_fit_parameters(p);
  const Particles particles = particles_for_curvature_fits(simulation, p);
  Vec jump = nullptr;
  MLSLS_CALL(DMCreateGlobalVector(grid.face_dm(), &jump));
  auto largest_jump = [&](double max_curvature, SurfaceTensionStats* stats) {
    *stats = surface_tension_jumps(grid, fit, particles, simulation.regions(), simulation.chi(),
                                   simulation.phi(), gamma, max_curvature, jump);
    PetscReal largest = 0.0;
    MLSLS_CALL(VecNorm(jump, NORM_INFINITY, &largest));
    return largest;
  };
  const double bound = resolvable_curvature(2, p.curvature_min_radius, grid.h());
  SurfaceTensionStats free_stats, bounded_stats;
  const double free = largest_jump(1e300, &free_stats);
  const double bounded = largest_jump(bound, &bounded_stats);
  PetscPrintf(PETSC_COMM_WORLD,
              "square 0.4 x 0.4 at h 1/64: largest |kappa| h unbounded %.3f, bounded %.3f "
              "(bound %.3f, %lld of %lld faces cut)\n",
              free / gamma * grid.h(), bounded / gamma * grid.h(), bound * grid.h(),
              bounded_stats.bounded, bounded_stats.interface_faces);
  EXPECT_GT(free, gamma * bound);  // the corners do exceed it
  EXPECT_LE(bounded, gamma * bound * (1.0 + 1e-12));
  EXPECT_GT(bounded_stats.bounded, 0);
  EXPECT_EQ(free_stats.bounded, 0);
  // Along the flat sides, away from the corners, the fits are untouched.
  EXPECT_LT(bounded_stats.bounded, bounded_stats.interface_faces / 4);
  MLSLS_CALL(VecDestroy(&jump));
}

// The curvature fits gather their neighbours within 1.25 r of the closest particle: in 3D at
// r = 3 h with 16 seeds a cell that is about 490 particles, and where the flow crowds them
// (the poles of the 3D mode-2 drop) over 530, past the old buffer of 512; the faces there lost
// their curvature and the drop blew up. Here a sphere of D/h 12.8 is fitted at r = 3.5 h,
// about 670 neighbours: every interface face must get its curvature from both regions, and
// their mean |kappa| R / 2 is the quadratic fit's own on a sphere at r / R = 0.55, 1.0351
// (Wendland-weighted quadrature; 1.0256 at r = 3 h), within 1%.
TEST(SurfaceTension, CurvatureFitsOfASphereHaveRoomForCrowdedParticles3D) {
  const double radius = 0.2, gamma = 1.0;
  const Parameters p = testing::parameters_from(
      "-dim 3 -grid_cells 32 -scene primitives -scene_spheres 0.5,0.5,0.5,0.2 "
      "-scene_sphere_phase liquid -scene_ambient_phase gas -liquid_density 1 -gas_density 1e-3 "
      "-surface_tension 1 -curvature_mls_radius 3.5 -output_every 0 -output_dir " +
      testing::scratch_directory("crowded_fits_3d"));
  Simulation simulation(PETSC_COMM_WORLD, p);
  simulation.initialize();
  const Grid& grid = simulation.grid();
  const TrackingParameters fit = curvature_fit_parameters(p);
  const Particles particles = particles_for_curvature_fits(simulation, p);
  Vec jump = nullptr;
  MLSLS_CALL(DMCreateGlobalVector(grid.face_dm(), &jump));
  const SurfaceTensionStats stats =
      surface_tension_jumps(grid, fit, particles, simulation.regions(), simulation.chi(),
                            simulation.phi(), gamma, 1e300, jump);
  PetscReal sum = 0.0;
  MLSLS_CALL(VecNorm(jump, NORM_1, &sum));
  const double mean_curvature = sum / gamma / static_cast<double>(stats.interface_faces);
  PetscPrintf(PETSC_COMM_WORLD,
              "sphere D/h 12.8, curvature fits at r = 3.5 h: %lld interface faces, %lld one-sided, "
              "%lld without curvature; mean |kappa| R / 2 = %.4f\n",
              stats.interface_faces, stats.one_sided, stats.no_curvature,
              mean_curvature * radius / 2.0);
  EXPECT_EQ(stats.no_curvature, 0);
  EXPECT_EQ(stats.one_sided, 0);
  EXPECT_NEAR(mean_curvature * radius / 2.0, 1.0351, 0.01);
  MLSLS_CALL(VecDestroy(&jump));
}

// The quadratic fit's own bias on a circle or sphere, kappa_fit = kappa (1 + b (kappa r /
// (dim - 1))^2) (b = 0.0901 in 2D, 0.1140 in 3D: the Wendland kernel's moments), read at
// r = 3 h on a drop of radius 4.8 h (D/h 9.6): exact circles and spheres read 1.036 and 1.046
// there, and the seeded drop's faces 1.041 and 1.055 (mean |kappa| R / (dim - 1)). With the
// bias taken off (-curvature_remove_fit_bias) they read 1.0062 and 1.0092: the rest is the
// seeded particles' own, so the test asks for 1 within 1% and at most a quarter of the
// excess left.
TEST(SurfaceTension, FitBiasOfACircleAndASphereComesOff) {
  for (const int dim : {2, 3}) {
    const double radius = 0.15, gamma = 1.0;
    const std::string centre = dim == 2 ? "0.5,0.5" : "0.5,0.5,0.5";
    const Parameters p = testing::parameters_from(
        "-dim " + std::to_string(dim) + " -grid_cells 32 -scene primitives -scene_spheres " +
        centre + ",0.15 -scene_sphere_phase liquid -scene_ambient_phase gas -liquid_density 1 "
        "-gas_density 1e-3 -surface_tension 1 -output_every 0 -output_dir " +
        testing::scratch_directory("fit_bias_" + std::to_string(dim) + "d"));
    Simulation simulation(PETSC_COMM_WORLD, p);
    simulation.initialize();
    const Grid& grid = simulation.grid();
    const TrackingParameters fit = curvature_fit_parameters(p);
    const Particles particles = particles_for_curvature_fits(simulation, p);
    Vec jump = nullptr;
    MLSLS_CALL(DMCreateGlobalVector(grid.face_dm(), &jump));
    double reading[2];
    for (const bool unbiased : {false, true}) {
      const SurfaceTensionStats stats =
          surface_tension_jumps(grid, fit, particles, simulation.regions(), simulation.chi(),
                                simulation.phi(), gamma, 1e300, jump, unbiased);
      PetscReal sum = 0.0;
      MLSLS_CALL(VecNorm(jump, NORM_1, &sum));
      reading[unbiased] = sum / gamma / static_cast<double>(stats.interface_faces) * radius / (dim - 1);
    }
    PetscPrintf(PETSC_COMM_WORLD,
                "%dD drop of radius 4.8 h, fits at r = 3 h: mean |kappa| R / (dim - 1) %.4f as "
                "fitted, %.4f without the bias\n",
                dim, reading[0], reading[1]);
    EXPECT_GT(reading[0], 1.02) << dim << "D";  // the bias is there to take off
    EXPECT_NEAR(reading[1], 1.0, 0.01) << dim << "D";
    EXPECT_LT(reading[1] - 1.0, 0.25 * (reading[0] - 1.0)) << dim << "D";
    MLSLS_CALL(VecDestroy(&jump));
  }
}

// The fit's smoothing of curvature variations (flow/surface_tension.hpp): on the capillary
// wave (inputs/validation/capillary_wave_2d.opts: a0 = 0.01, wavelength 1, 32 cells a
// wavelength, liquid below) the curvature's cos(k x) mode is a0 k^2 (1 - 3 (a0 k)^2 / 8), and
// the quadratic over r = 3 h reads it low by b (k r)^2 / 3 = 1.04% (kappa_ss = -k^2 kappa; the
// circle's part, kappa^3, is (a0 k)^2 smaller). Read from the jumps of the faces the interface
// crosses (kappa = -jump / gamma, the liquid below): 1.39% low as fitted, and
// -curvature_remove_fit_bias, which takes b r^2 (kappa^3 + kappa_ss / 3) off on 2D liquid-gas
// faces, adds 1.01% to the mode, leaving 0.38% (the series' next term: 1.85%, 0.38%, 0.11%,
// 0.02% at 16, 32, 64, 128 cells a wavelength, against 5.8%, 1.39%, 0.37%, 0.09% as fitted).
TEST(SurfaceTension, FitSmoothingOfACapillaryWaveComesOff2D) {
  const double a0 = 0.01, k = 2.0 * M_PI, gamma = 1.0;
  const Parameters p = testing::parameters_from(
      "-options_file " MLSLS_SOURCE_DIR
      "/inputs/validation/capillary_wave_2d.opts -output_every 0 -output_dir " +
      testing::scratch_directory("fit_smoothing_wave"));
  Simulation simulation(PETSC_COMM_WORLD, p);
  simulation.initialize();
  const Grid& grid = simulation.grid();
  const TrackingParameters fit = curvature_fit_parameters(p);
  const Particles particles = particles_for_curvature_fits(simulation, p);
  Vec jump = nullptr;
  MLSLS_CALL(DMCreateGlobalVector(grid.face_dm(), &jump));
  const long nx = grid.cells()[0], ny = grid.cells()[1];
  const double h = grid.h(), width = nx * h;
  double mode[2];  // (2 / L) sum kappa cos(k x) h over the interface's crossing faces / a0 k^2
  for (const bool unbiased : {false, true}) {
    const SurfaceTensionStats stats =
        surface_tension_jumps(grid, fit, particles, simulation.regions(), simulation.chi(),
                              simulation.phi(), gamma, 1e300, jump, unbiased);
    EXPECT_EQ(stats.no_curvature, 0);
    const std::vector<double> faces = testing::gather_natural(grid.face_dm(), jump);
    double sum = 0.0;
    long crossings = 0;
    for (long i = 0; i < nx; ++i)
      for (long j = 1; j < ny; ++j) {  // the y-face below cell (i, j)
        const double value = faces[2 * (j * (nx + 1) + i) + 1];
        if (value == 0.0) continue;
        sum += -value / gamma * std::cos(k * (grid.lower()[0] + (i + 0.5) * h)) * h;
        ++crossings;
      }
    EXPECT_EQ(crossings, nx);  // one crossing face a column
    mode[unbiased] = 2.0 / width * sum / (a0 * k * k);
  }
  const double exact = 1.0 - 3.0 / 8.0 * (a0 * k) * (a0 * k);  // of a0 k^2
  const double smoothing = 0.0901 * std::pow(k * p.curvature_mls_radius * h, 2) / 3.0;
  PetscPrintf(PETSC_COMM_WORLD,
              "capillary wave, 32 cells a wavelength, fits at r = 3 h: curvature mode %+.3f%% "
              "off as fitted, %+.3f%% without the fit's bias (its smoothing b (k r)^2 / 3: "
              "%.3f%%)\n",
              100 * (mode[0] / exact - 1), 100 * (mode[1] / exact - 1), 100 * smoothing);
  EXPECT_LT(mode[0], exact * (1.0 - 0.5 * smoothing));         // the smoothing is there to take off
  EXPECT_NEAR(mode[1] - mode[0], smoothing, 0.1 * smoothing);  // and that is what comes off
  EXPECT_NEAR(mode[1], exact, 0.5 * smoothing);
  MLSLS_CALL(VecDestroy(&jump));
}

}  // namespace
}  // namespace mlsls

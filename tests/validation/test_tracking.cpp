// Interface tracking (paper 4.2) under prescribed velocities, VALIDATION.md "Geometry": area
// kept, no vacuum or overlap between regions, the same fields on any rank count. Coarse grids
// to keep CI short; the full-resolution cases belong to mlsls-bench.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "mlsls/app/simulation.hpp"
#include "mlsls/core/error.hpp"
#include "mlsls/flow/prescribed_velocity.hpp"
#include "mlsls/levelset/region_surfaces.hpp"
#include "mlsls/mls/gpu.hpp"
#include "support/test_support.hpp"

namespace mlsls {
namespace {

struct TrackingRun {
  std::vector<double> initial_volume, final_volume, final_area, final_target;
  long long worst_overlap = 0, worst_vacuum = 0, lost = 0;
  std::vector<double> chi, phi;
  long long particles = 0;
};

TrackingRun run(const std::string& options, MPI_Comm comm = PETSC_COMM_WORLD) {
  const Parameters p = testing::parameters_from(options, comm);
  Simulation simulation(comm, p);
  simulation.initialize();
  TrackingRun result;
  for (const Region& r : simulation.regions().rows()) result.initial_volume.push_back(r.volume);
  while (simulation.time() < p.end_time - 1e-12) {
    simulation.step();
    const TrackingStats& s = simulation.tracking_stats();
    result.worst_overlap = std::max(result.worst_overlap, s.overlap_cells);
    result.worst_vacuum = std::max(result.worst_vacuum, s.vacuum_cells);
    result.lost += s.lost;
    result.particles = s.particles;
  }
  simulation.run();  // writes the final output, which refreshes the region table
  for (const Region& r : simulation.regions().rows()) {
    result.final_volume.push_back(r.volume);
    result.final_area.push_back(r.area);
    result.final_target.push_back(r.target_volume);
  }
  result.chi = testing::gather_natural(simulation.grid().cell_dm(), simulation.chi());
  result.phi = testing::gather_natural(simulation.grid().cell_dm(), simulation.phi());
  return result;
}

double relative_change(const TrackingRun& r, size_t region) {
  return std::fabs(r.final_volume[region] / r.initial_volume[region] - 1.0);
}

TEST(Tracking, DiskInSolidRotationKeepsItsArea) {
  // A quarter turn of a disk r 0.15 (D/h 19) about the domain centre.
  const TrackingRun r =
      run("-grid_cells 64 -scene primitives -scene_spheres 0.5,0.75,0.15 "
          "-prescribed_velocity solid_rotation -vortex_period 6.283185307179586 "
          "-end_time 1.5707963267948966 -max_dt 1 -output_every 0 -output_dir " +
          testing::scratch_directory("rotation"));
  ASSERT_EQ(r.final_volume.size(), 2u);
  EXPECT_LT(relative_change(r, 1), 2e-3);  // VALIDATION.md: Zalesak bar 0.5%
  EXPECT_EQ(r.worst_overlap, 0);
  EXPECT_EQ(r.worst_vacuum, 0);  // issue 4's bar
  EXPECT_GT(r.particles, 500);
  // The extracted surface's length (regions.csv "area") is the circle's, 2 pi r, within 1%.
  EXPECT_NEAR(r.final_area[1], 2 * M_PI * 0.15, 0.01 * 2 * M_PI * 0.15);
}

TEST(Tracking, SettlePassesLeaveACircleAtRest) {
  // A liquid disk of D/h 12.8 in gas held still (a solid rotation of period 1e9 s), one settle
  // pass a step as with -flow. The quadratic MLS fit's foot lies c kappa^3 r^4 outside a
  // circle (c 0.00144 in 2D, r = 2 h: 8.7e-5 h here, grid_to_particles.cpp). Left in, each
  // pass grew the radius by that much (measured 8.6e-5 h); it must stay below a fifth of it
  // per step, from the end of step 1 (where the level set passes from the scene's to the
  // particles') to step 101. Areas from the region table, which each output refreshes.
  const Parameters p = testing::parameters_from(
      "-grid_cells 64 -scene primitives -scene_spheres 0.5,0.5,0.1 -scene_sphere_phase liquid "
      "-scene_ambient_phase gas -prescribed_velocity "
      "solid_rotation -vortex_period 1e9 -tracking_settle_passes 1 -max_dt 1e-3 -end_time 0.101 "
      "-output_every 0 -output_dir " +
      testing::scratch_directory("settle_at_rest"));
  Simulation simulation(PETSC_COMM_WORLD, p);
  simulation.initialize();
  simulation.step();
  simulation.write_output();
  const double first = simulation.regions()[1].volume;
  while (simulation.time() < p.end_time - 1e-12) simulation.step();
  simulation.write_output();
  const double last = simulation.regions()[1].volume;
  const double radius = 0.1, h = 1.0 / 64, kernel = 2.0 * h;
  const double fit_offset = 0.00144 * std::pow(kernel / radius, 3) * kernel;
  const double steps = static_cast<double>(simulation.step_index() - 1);
  // dA = 2 pi R dR
  const double drift_per_step = (last - first) / (2.0 * M_PI * radius) / steps;
  PetscPrintf(PETSC_COMM_WORLD,
              "settled disk at rest, D/h 12.8: radius drift %+.3e h a step over %d steps (fit "
              "offset %.3e h)\n",
              drift_per_step / h, static_cast<int>(steps), fit_offset / h);
  EXPECT_LT(std::fabs(drift_per_step), 0.2 * fit_offset);
}

TEST(Tracking, FourTouchingRegionsRotateWithoutVacuumOrOverlap) {
  // Four disks r 0.099 at 0.2 spacing, touching their neighbours across a film far thinner
  // than a cell, in ambient gas: every cell belongs to exactly one region at every step.
  const TrackingRun r =
      run("-grid_cells 64 -scene primitives "
          "-scene_spheres 0.4,0.4,0.099,0.6,0.4,0.099,0.4,0.6,0.099,0.6,0.6,0.099 "
          "-prescribed_velocity solid_rotation -vortex_period 6.283185307179586 -end_time 1 "
          "-max_dt 1 -output_every 0 -output_dir " +
          testing::scratch_directory("four_regions"));
  // The ambient gas the four disks enclose is a piece of its own from the start, but films
  // bound it (gas on every side: a foam's cell), so it stays in the ambient (topology.cpp):
  // no region is added.
  ASSERT_EQ(r.final_volume.size(), 5u);
  for (size_t region = 1; region < 5; ++region) {
    PetscPrintf(PETSC_COMM_WORLD, "four touching regions: region %zu area change %+.4f%%\n",
                region, 100.0 * (r.final_volume[region] / r.initial_volume[region] - 1.0));
    EXPECT_LT(relative_change(r, region), 1e-2);
  }
  EXPECT_EQ(r.worst_overlap, 0);
  EXPECT_EQ(r.worst_vacuum, 0);  // issue 4's bar, cusps included
}

TEST(Tracking, SingleVortexEarlyStretchKeepsAreaOnAnyRankCount) {
  // LeVeque's vortex (T = 8) to t = 0.5 at 64^2: the disk stretches into a crescent.
  const std::string options =
      "-grid_cells 64 -scene primitives -scene_spheres 0.5,0.75,0.15 -scene_sphere_phase liquid "
      "-prescribed_velocity single_vortex -vortex_period 8 -end_time 0.5 -max_dt 1 "
      "-output_every 0 -output_dir ";
  const TrackingRun parallel = run(options + testing::scratch_directory("vortex"));
  const std::string serial_dir = testing::scratch_directory("vortex_serial");  // collective
  EXPECT_LT(relative_change(parallel, 1), 5e-3);
  EXPECT_EQ(parallel.lost, 0);
  if (testing::rank() == 0) {
    const TrackingRun serial = run(options + serial_dir, PETSC_COMM_SELF);
    EXPECT_EQ(serial.chi, parallel.chi);
    double worst = 0.0;
    for (size_t c = 0; c < serial.phi.size(); ++c)
      worst = std::max(worst, std::fabs(serial.phi[c] - parallel.phi[c]));
    EXPECT_LT(worst, 1e-12);  // round-off: the fits see the same particles in the same order
  }
}

TEST(Tracking, PrescribedStepsKeepTheCflThroughTheReversal) {
  // LeVeque's vortex scales with cos(pi t / T) and stops at t = T / 2: a step sized by the
  // field at its start took -max_dt there (CFL 54 at 256^2). Every step must keep
  // max |u| dt / h <= CFL over its whole span (sampled at 16 times; 2% for what falls
  // between the samples the step size is checked at).
  const std::string options =
      "-grid_cells 32 -scene primitives -scene_spheres 0.5,0.75,0.15 -scene_sphere_phase liquid "
      "-prescribed_velocity single_vortex -vortex_period 2 -end_time 1.5 -max_dt 1 -cfl 0.5 "
      "-output_every 0 -output_dir " +
      testing::scratch_directory("reversal");
  const Parameters p = testing::parameters_from(options);
  Simulation simulation(PETSC_COMM_WORLD, p);
  simulation.initialize();
  Vec field = nullptr;
  MLSLS_CALL(VecDuplicate(simulation.face_velocity(), &field));
  double worst = 0.0;
  int steps = 0;
  bool crossed = false;
  while (simulation.time() < p.end_time - 1e-12 && steps < 10000) {
    const double start = simulation.time();
    simulation.step();
    ++steps;
    const double dt = simulation.time() - start;
    crossed = crossed || (start < 1.0 && simulation.time() >= 1.0);
    for (int s = 0; s <= 16; ++s) {
      set_prescribed_velocity(simulation.grid(), p, start + dt * s / 16.0, field);
      double speed = 0.0;
      MLSLS_CALL(VecNorm(field, NORM_INFINITY, &speed));
      worst = std::max(worst, speed * dt / simulation.grid().h());
    }
  }
  MLSLS_CALL(VecDestroy(&field));
  EXPECT_TRUE(crossed);
  EXPECT_LE(worst, 1.02 * p.cfl);
  EXPECT_LT(steps, 10000);
}

TEST(Tracking, EnrightDeformationEarlyKeepsVolumeOnAnyRankCount) {
  // The 3D path (particles migrating between ranks in all three directions, halos, fits
  // with 6 coefficients): Enright's field (T = 3) to t = 0.2 at 32^3, sphere r 0.15 (D/h 9.6),
  // before its sheets thin below a cell. Bar: particles seeded on the trilinear interpolant of
  // the exact level set start h^2 kappa / 8 inside the sphere, a volume offset of
  // 3 h^2 / (8 r^2) = 1.6% at this resolution; the tracking must not add to it beyond 2%.
  // The full period at 100^3 belongs to mlsls-bench (-cases enright).
  const std::string options =
      "-dim 3 -grid_cells 32 -scene primitives -scene_spheres 0.35,0.35,0.35,0.15 "
      "-scene_sphere_phase liquid -prescribed_velocity enright_deformation -vortex_period 3 "
      "-end_time 0.2 -max_dt 1 -output_every 0 -output_dir ";
  const TrackingRun parallel = run(options + testing::scratch_directory("enright"));
  const std::string serial_dir = testing::scratch_directory("enright_serial");  // collective
  PetscPrintf(PETSC_COMM_WORLD, "enright 32^3 to t = 0.2: volume change %+.3e, %lld particles\n",
              parallel.final_volume[1] / parallel.initial_volume[1] - 1.0, parallel.particles);
  EXPECT_LT(relative_change(parallel, 1), 2e-2);
  EXPECT_EQ(parallel.worst_vacuum, 0);
  EXPECT_EQ(parallel.worst_overlap, 0);
  if (testing::rank() == 0) {
    const TrackingRun serial = run(options + serial_dir, PETSC_COMM_SELF);
    EXPECT_EQ(serial.chi, parallel.chi);
    double worst = 0.0;
    for (size_t c = 0; c < serial.phi.size(); ++c)
      worst = std::max(worst, std::fabs(serial.phi[c] - parallel.phi[c]));
    EXPECT_LT(worst, 1e-12);
  }
}

// RegionSurfaces::query_batch, the form in which particles_to_grid, the settle, reseeding and
// the surface-tension jumps ask for their fits (on the CPU here, the GPU with -mls_backend
// gpu), answers what query() answers point by point: the 2D default scene's particles,
// every region, at cell centres and off-grid points around the bubbles, and an empty batch.
TEST(Tracking, BatchFitsAnswerAsSingleFits) {
  const Parameters p =
      testing::parameters_from("-grid_cells 64 -mls_backend cpu -output_every 0 -output_dir " +
                               testing::scratch_directory("batch_fits"));
  Simulation simulation(PETSC_COMM_WORLD, p);
  simulation.initialize();
  const Grid& grid = simulation.grid();
  const int region_count = static_cast<int>(simulation.regions().size());
  const RegionSurfaces surfaces(grid, p.tracking, simulation.particles(), region_count);
  long long compared = 0, with_geometry = 0;
  for (int region = 0; region < region_count; ++region) {
    EXPECT_TRUE(surfaces.query_batch(region, {}).empty());
    std::vector<double> points;
    const CellRange& owned = grid.owned();
    for (PetscInt j = owned.begin[1]; j < owned.end[1]; ++j)
      for (PetscInt i = owned.begin[0]; i < owned.end[0]; ++i) {
        const std::array<double, 3> c = grid.cell_centre(i, j, 0);
        points.push_back(c[0] + 0.37 * grid.h() * ((i + j) % 2));  // half off the centres
        points.push_back(c[1]);
      }
    const std::vector<mls::SurfaceResult> batch = surfaces.query_batch(region, points);
    ASSERT_EQ(batch.size(), points.size() / 2);
    if (!surfaces.has_particles(region)) continue;
    for (size_t q = 0; q < batch.size(); ++q) {
      const mls::SurfaceSample<2> single =
          surfaces.query<2>(region, {{points[2 * q], points[2 * q + 1]}});
      ASSERT_EQ(batch[q].status, static_cast<int>(single.status)) << q;
      if (single.status == mls::SurfaceStatus::no_particle_in_range) continue;
      ++compared;
      with_geometry += mls::has_surface_geometry(single.status);
      EXPECT_EQ(batch[q].closest_particle, single.closest_particle);
      EXPECT_EQ(batch[q].signed_distance, single.signed_distance);
      EXPECT_EQ(batch[q].curvature, single.curvature);
      for (int d = 0; d < 2; ++d) {
        EXPECT_EQ(batch[q].foot[d], single.foot[d]);
        EXPECT_EQ(batch[q].normal[d], single.normal[d]);
      }
    }
  }
  long long totals[2] = {compared, with_geometry};
  MPI_Allreduce(MPI_IN_PLACE, totals, 2, MPI_LONG_LONG, MPI_SUM, PETSC_COMM_WORLD);
  PetscPrintf(PETSC_COMM_WORLD, "batch against single fits: %lld points compared, %lld fitted\n",
              totals[0], totals[1]);
  EXPECT_GT(totals[1], 1000);  // the band around four bubbles at 64^2, both sides
}

// -mls_backend gpu runs the fits of particles_to_grid and the settle on the GPU through the
// same inline functions, compiled without fused multiply-adds: the level sets must be the
// CPU's to round-off (the rank-count bar), bitwise where IEEE arithmetic agrees. The 3D
// Enright case above and the default scene's flow (the settle's passes) at 64^2.
TEST(Tracking, GpuFitsGiveTheCpusLevelSets) {
  if (!mls::mls_gpu_available()) GTEST_SKIP() << "no CUDA device (or a build without CUDA)";
  const std::string cases[] = {
      "-dim 3 -grid_cells 32 -scene primitives -scene_spheres 0.35,0.35,0.35,0.15 "
      "-scene_sphere_phase liquid -prescribed_velocity enright_deformation -vortex_period 3 "
      "-end_time 0.2 -max_dt 1 -output_every 0",
      "-grid_cells 64 -end_time 0.05 -output_every 0"};
  int n = 0;
  for (const std::string& options : cases) {
    const std::string name = "gpu_case" + std::to_string(n++);
    const TrackingRun cpu =
        run(options + " -mls_backend cpu -output_dir " + testing::scratch_directory(name + "_cpu"));
    const TrackingRun gpu =
        run(options + " -mls_backend gpu -output_dir " + testing::scratch_directory(name + "_gpu"));
    EXPECT_EQ(cpu.chi, gpu.chi) << options;
    EXPECT_EQ(cpu.particles, gpu.particles) << options;
    double worst = 0.0;
    for (size_t c = 0; c < cpu.phi.size(); ++c)
      worst = std::max(worst, std::fabs(cpu.phi[c] - gpu.phi[c]));
    PetscPrintf(PETSC_COMM_WORLD,
                "GPU against CPU (%s): %lld particles each, largest phi "
                "difference %.3e\n",
                options.c_str(), gpu.particles, worst);
    EXPECT_LT(worst, 1e-12) << options;
  }
}

}  // namespace
}  // namespace mlsls

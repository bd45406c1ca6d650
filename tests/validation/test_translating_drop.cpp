// A water drop translating through air (density ratio 833, inviscid, no gravity): 2D, R = 8 mm
// in a 0.1 m box at 256^2 (R = 20 cells), 0.5 m/s, gamma 0.0728, for 0.02 s (the drop moves
// 26 cells). In potential flow around a moving cylinder the air's speed at the drop is the
// drop's own, U, and nothing slows the drop (d'Alembert): started impulsively in air at rest
// it keeps U rho_l / (rho_l + rho_g), its added mass being the displaced air's (0.4994 m/s).
// Three failures this catches:
// - The gas faces next to the liquid once took the whole of the liquid's extrapolation after
//   each projection, tangential part too (-velocity_extension_whole, flow/velocity_extension
//   .hpp): held to the drop's tangential velocity, a no-slip wall in an inviscid gas, the air
//   shed vorticity every step and sped up in kicks each time the interface crossed a cell, to
//   4.9 U (1.9 m/s at the end); with the normal part only, 2.1 U at most.
// - The faces the liquid takes over ahead of its interface held the gas's tangential velocity
//   (at the flanks, -U in the lab frame) into their first advection: the drop slowed by 5% in
//   0.02 s (8.5% at R = 10 cells). They now start from the liquid's (app/flow_step.cpp).
// - The scene gave a face the interface crosses the velocity at its centre, the gas's zero on
//   the outer half of the interface faces, though their mass is mostly the liquid's: the drop
//   started 2% slow. Faces now start with their two cells' momentum (scene/scene.cpp).
//   Asserted: the largest speed (any face) below 1.6 U over the run and 1.5 U at the end
//   (1.36 U and 1.36 U); the centroid's mean speed within 1% of 0.4994 m/s (0.4989).
#include <gtest/gtest.h>
#include <petscvec.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "mlsls/app/simulation.hpp"
#include "mlsls/core/error.hpp"
#include "support/test_support.hpp"

namespace mlsls {
namespace {

struct Translation {
  double fastest = 0.0;        // largest face speed over the run, m/s
  double last = 0.0;           // largest face speed at the end, m/s
  double drop_velocity = 0.0;  // the drop's volume-averaged vertical velocity at the end, m/s
  double centroid_speed = 0.0;  // the drop's centroid travel / its time, m/s
  long long steps = 0;
};

Translation translate(const std::string& extra) {
  const Parameters p = testing::parameters_from(
      "-dim 2 -grid_cells 256 -domain_lower 0,0 -domain_upper 0.1,0.1 -scene primitives "
      "-scene_spheres 0.05,0.06,0.008 -scene_sphere_velocities 0,-0.5 -scene_sphere_phase "
      "liquid -scene_ambient_phase gas -liquid_density 1000 -gas_density 1.2 "
      "-surface_tension 0.0728 -end_time 0.02 -output_every 0 " +
      extra + " -output_dir " + testing::scratch_directory("translating_drop"));
  Simulation simulation(PETSC_COMM_WORLD, p);
  simulation.initialize();
  Translation result;
  auto drop_centroid = [&] {
    for (const Region& r : simulation.regions().rows())
      if (r.phase == Phase::liquid) return r.centroid[1];
    return 0.0;
  };
  const double start = drop_centroid();
  double measured_at = 0.0;  // the flow step refreshes the region table before it moves
  while (simulation.time() < p.end_time * (1.0 - 1e-12)) {
    measured_at = simulation.time();
    simulation.step();
    PetscReal fastest = 0.0;
    MLSLS_CALL(VecNorm(simulation.face_velocity(), NORM_INFINITY, &fastest));
    result.fastest = std::max(result.fastest, static_cast<double>(fastest));
    result.last = fastest;
  }
  for (const Region& r : simulation.regions().rows())
    if (r.phase == Phase::liquid) result.drop_velocity = r.velocity[1];
  result.centroid_speed = (start - drop_centroid()) / measured_at;
  result.steps = simulation.step_index();
  return result;
}

TEST(TranslatingDrop, KeepsItsSpeedAndTheAirItsOwnTangentialVelocity) {
  const double U = 0.5, liquid_density = 1000.0, gas_density = 1.2;
  const double exact = U * liquid_density / (liquid_density + gas_density);
  const Translation r = translate("");
  PetscPrintf(PETSC_COMM_WORLD,
              "water drop at 0.5 m/s through air, 256^2, %lld steps to t = 0.02 s: largest "
              "speed %.3f m/s = %.2f U over the run, %.2f U at the end; centroid speed %.4f m/s "
              "(%+.2f%% of %.4f); volume-averaged velocity at the end %.4f m/s\n",
              r.steps, r.fastest, r.fastest / U, r.last / U, r.centroid_speed,
              100.0 * (r.centroid_speed / exact - 1.0), exact, -r.drop_velocity);
  EXPECT_LT(r.fastest, 1.6 * U);
  EXPECT_LT(r.last, 1.5 * U);
  EXPECT_NEAR(r.centroid_speed, exact, 0.01 * exact);
}

}  // namespace
}  // namespace mlsls

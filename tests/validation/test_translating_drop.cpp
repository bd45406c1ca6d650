// A water drop translating through air (density ratio 833, inviscid, no gravity): 2D, R = 8 mm
// in a 0.1 m box at 256^2 (R = 20 cells), 0.5 m/s, gamma 0.0728, for 0.02 s (the drop moves
// 26 cells). In potential flow around a moving cylinder the air's speed at the drop is the
// drop's own, U. The gas faces next to the liquid once took the whole of the liquid's
// extrapolation after each projection, tangential part too (-velocity_extension_whole,
// flow/velocity_extension.hpp): held to the drop's tangential velocity, a no-slip wall in an
// inviscid gas, the air shed vorticity every step and sped up in kicks each time the
// interface crossed a cell, to 4.9 U (1.9 m/s at the end); with the normal part only it stays
// at 2.1 U at most (the impulsive start) and 1.4 U at the end.
//   Asserted: the largest speed (any face) below 2.5 U over the run and 1.5 U at the end.
//   Printed, not asserted: the drop's velocity at the end, 8% short of U with or without the
//   extension (d'Alembert: nothing should slow it; an open item of issue 5).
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
  while (simulation.time() < p.end_time * (1.0 - 1e-12)) {
    simulation.step();
    PetscReal fastest = 0.0;
    MLSLS_CALL(VecNorm(simulation.face_velocity(), NORM_INFINITY, &fastest));
    result.fastest = std::max(result.fastest, static_cast<double>(fastest));
    result.last = fastest;
  }
  for (const Region& r : simulation.regions().rows())
    if (r.phase == Phase::liquid) result.drop_velocity = r.velocity[1];
  result.steps = simulation.step_index();
  return result;
}

TEST(TranslatingDrop, AirNextToTheDropKeepsItsOwnTangentialVelocity) {
  const double U = 0.5;
  const Translation r = translate("");
  PetscPrintf(PETSC_COMM_WORLD,
              "water drop at 0.5 m/s through air, 256^2, %lld steps to t = 0.02 s: largest "
              "speed %.3f m/s = %.2f U over the run, %.2f U at the end; drop velocity %.4f m/s "
              "(%+.2f%%)\n",
              r.steps, r.fastest, r.fastest / U, r.last / U, r.drop_velocity,
              100.0 * (-r.drop_velocity / U - 1.0));
  EXPECT_LT(r.fastest, 2.5 * U);
  EXPECT_LT(r.last, 1.5 * U);
}

}  // namespace
}  // namespace mlsls

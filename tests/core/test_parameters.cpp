// Options: defaults, derived values, and a clear InputError naming the option for bad input.
#include <gtest/gtest.h>

#include "mlsls/core/error.hpp"
#include "support/test_support.hpp"

namespace mlsls {
namespace {

using testing::parameters_from;
using testing::ScopedOptions;

// The message of the InputError that reading `options` throws ("" if none).
std::string input_error(const std::string& options) {
  try {
    parameters_from(options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Parameters, DefaultsAreTheFourBubbleScene) {
  const Parameters p = parameters_from("");
  EXPECT_EQ(p.dim, 2);
  EXPECT_EQ(p.cells[0], 128);
  EXPECT_EQ(p.cells[2], 1);  // 2D: one layer of cells
  EXPECT_EQ(p.scene.preset, ScenePreset::four_bubbles);
  EXPECT_EQ(p.output_dir, "output/four_bubbles_2d");
  EXPECT_DOUBLE_EQ(cell_size(p, 0), 1.0 / 128);
  EXPECT_DOUBLE_EQ(p.upper[2] - p.lower[2], 1.0 / 128);  // the 2D layer is one cell thick
  // The default scene runs its physics: the flow solver with a soap film's tension, the
  // configuration of inputs/four_bubbles_2d.opts that test_foam validates.
  EXPECT_TRUE(p.flow);
  EXPECT_DOUBLE_EQ(p.surface_tension, 0.025);
}

TEST(Parameters, APrescribedVelocityTurnsTheFlowSolverOff) {
  EXPECT_FALSE(parameters_from("-prescribed_velocity solid_rotation").flow);
  EXPECT_FALSE(parameters_from("-flow 0").flow);
  EXPECT_TRUE(parameters_from("-flow").flow);
  EXPECT_NE(input_error("-flow 1 -prescribed_velocity solid_rotation").find("exclude"),
            std::string::npos);
}

TEST(Parameters, ReadsEveryKindOfValue) {
  const Parameters p = parameters_from(
      "-dim 3 -grid_cells 32,16,8 -domain_lower 0,0,0 -domain_upper 4,2,1 -gravity 0,0,-9.81 "
      "-gas_density 2 -scene random_pack -scene_spheres 1,1,0.5,0.1 -scene_sphere_phase liquid "
      "-output_dir somewhere");
  EXPECT_EQ(p.cells[1], 16);
  EXPECT_DOUBLE_EQ(p.gravity[2], -9.81);
  EXPECT_DOUBLE_EQ(p.gas_density, 2.0);
  EXPECT_EQ(p.scene.preset, ScenePreset::random_pack);
  ASSERT_EQ(p.scene.spheres.size(), 4u);
  EXPECT_EQ(p.scene.sphere_phase, Phase::liquid);
  EXPECT_EQ(p.output_dir, "somewhere");
}

TEST(Parameters, BadValuesNameTheirOption) {
  EXPECT_NE(input_error("-dim 4").find("-dim"), std::string::npos);
  EXPECT_NE(input_error("-grid_cells -5").find("-grid_cells"), std::string::npos);
  EXPECT_NE(input_error("-grid_cells 0").find("-grid_cells"), std::string::npos);
  EXPECT_NE(input_error("-grid_cells 8,8,8").find("-grid_cells"), std::string::npos);
  EXPECT_NE(input_error("-domain_upper 1,2").find("cubes"), std::string::npos);
  EXPECT_NE(input_error("-cfl 2").find("-cfl"), std::string::npos);
  EXPECT_NE(input_error("-liquid_density -1").find("-liquid_density"), std::string::npos);
  EXPECT_NE(input_error("-scene_spheres 0.5,0.5").find("-scene_spheres"), std::string::npos);
  EXPECT_NE(input_error("-scene_boxes 0,0,1").find("-scene_boxes"), std::string::npos);
  EXPECT_EQ(input_error("-dim 3 -grid_cells 8"), "");
}

TEST(Parameters, UnusedOptionsAreAnError) {
  ScopedOptions scope("-dim 2 -grid_cels 64");
  Parameters p;
  read_parameters(PETSC_COMM_WORLD, p);
  try {
    require_no_unused_options();
    FAIL() << "a misspelt option went unnoticed";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("-grid_cels"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mlsls

// Checkpoints: N steps straight and N/2 + restart + N/2 give identical fields and time.
#include <gtest/gtest.h>

#include "mlsls/app/simulation.hpp"
#include "mlsls/core/error.hpp"
#include "mlsls/io/checkpoint.hpp"
#include "support/test_support.hpp"

namespace mlsls {
namespace {

const char* kScene =
    "-grid_cells 32 -prescribed_velocity single_vortex -vortex_period 2 -end_time 10 "
    "-output_every 4 ";

struct Snapshot {
  std::vector<double> chi, phi, velocity;
  std::vector<std::string> origins;  // the regions' names in messages
  double time = 0;
  PetscInt step = 0;
};

Snapshot run(const std::string& options) {
  const Parameters p = testing::parameters_from(kScene + options);
  Simulation simulation(PETSC_COMM_WORLD, p);
  simulation.initialize();
  simulation.run();
  const Grid& g = simulation.grid();
  std::vector<std::string> origins;
  for (const Region& row : simulation.regions().rows()) origins.push_back(row.origin);
  return {testing::gather_natural(g.cell_dm(), simulation.chi()),
          testing::gather_natural(g.cell_dm(), simulation.phi()),
          testing::gather_natural(g.face_dm(), simulation.face_velocity()),
          origins,
          simulation.time(),
          simulation.step_index()};
}

TEST(Checkpoint, RestartContinuesAsIfNeverStopped) {
  const std::string straight_dir = testing::scratch_directory("straight");
  const std::string split_dir = testing::scratch_directory("split");
  const Snapshot straight = run("-max_steps 20 -output_dir " + straight_dir);
  run("-max_steps 10 -output_dir " + split_dir);
  const Snapshot resumed = run("-max_steps 20 -output_dir " + split_dir + " -restart " + split_dir +
                               "/" + checkpoint_file_name(10));
  EXPECT_EQ(straight.step, 20);
  EXPECT_EQ(resumed.step, 20);
  EXPECT_EQ(straight.time, resumed.time);  // bitwise: same dt sequence
  EXPECT_GT(straight.time, 0.0);
  EXPECT_EQ(straight.velocity, resumed.velocity);
  EXPECT_EQ(straight.chi, resumed.chi);
  EXPECT_EQ(straight.phi, resumed.phi);
  ASSERT_GE(resumed.origins.size(), 2u);
  EXPECT_EQ(straight.origins, resumed.origins);
}

TEST(Checkpoint, BadRestartFilesAreInputErrors) {
  const std::string dir = testing::scratch_directory("bad_restart");
  run("-max_steps 2 -output_dir " + dir);
  auto message = [&](const std::string& options) {
    try {
      run(options);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("-restart " + dir + "/missing.h5").find("missing.h5"), std::string::npos);
  const std::string other_grid =
      message("-grid_cells 16 -restart " + dir + "/" + checkpoint_file_name(2));
  EXPECT_NE(other_grid.find("another grid"), std::string::npos) << other_grid;
}

}  // namespace
}  // namespace mlsls

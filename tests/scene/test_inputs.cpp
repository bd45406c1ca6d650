// Every scene file under inputs/ must build: its options parse and its scene (primitives,
// sphere lists, random packs) is valid at the file's own resolution. The fields themselves
// are built on a grid 4 to 8 times coarser to keep CI short, where the scene has no region
// smaller than that grid's cells.
#include <gtest/gtest.h>

#include <dirent.h>

#include <algorithm>
#include <string>
#include <vector>

#include "mlsls/scene/scene.hpp"
#include "support/test_support.hpp"

namespace mlsls {
namespace {

std::vector<std::string> option_files(const std::string& dir) {
  std::vector<std::string> files;
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d)) {
      const std::string name = e->d_name;
      if (name.size() > 5 && name.substr(name.size() - 5) == ".opts")
        files.push_back(dir + "/" + name);
    }
    closedir(d);
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(Inputs, EverySceneFileBuilds) {
  std::vector<std::string> files = option_files("inputs");
  const std::vector<std::string> validation = option_files("inputs/validation");
  files.insert(files.end(), validation.begin(), validation.end());
  ASSERT_GE(files.size(), 10u) << "run from the repository root";
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    Parameters p;
    {
      testing::ScopedOptions scope("-options_file " + file);
      ASSERT_TRUE(read_parameters(PETSC_COMM_WORLD, p));
      EXPECT_NO_THROW(require_no_unused_options());  // no misspelt option in the file
    }
    Scene scene;
    ASSERT_NO_THROW(scene = make_scene(p));
    EXPECT_GE(scene.primitives.size(), 1u);
    // Fields on a coarse grid, for scenes whose smallest region spans two coarse cells.
    Parameters coarse = p;
    const PetscInt factor = p.cells[0] >= 256 ? 8 : 4;
    for (int d = 0; d < p.dim; ++d) coarse.cells[d] = p.cells[d] / factor;
    double smallest = 1e300;
    for (const Primitive& s : scene.primitives)
      if (s.kind == Primitive::Kind::sphere) smallest = std::min(smallest, s.radius);
    if (smallest < 2 * cell_size(coarse, 0)) continue;
    Grid grid(PETSC_COMM_WORLD, coarse);
    Vec chi, phi, u;
    DMCreateGlobalVector(grid.cell_dm(), &chi);
    DMCreateGlobalVector(grid.cell_dm(), &phi);
    DMCreateGlobalVector(grid.face_dm(), &u);
    RegionTable regions;
    EXPECT_NO_THROW(build_scene(scene, coarse, grid, regions, chi, phi, u));
    EXPECT_EQ(regions.size(), scene.primitives.size() + 1);
    PetscReal most_negative = 0;
    VecMin(phi, nullptr, &most_negative);
    EXPECT_LT(most_negative, 0.0);
    VecDestroy(&chi);
    VecDestroy(&phi);
    VecDestroy(&u);
  }
}

}  // namespace
}  // namespace mlsls

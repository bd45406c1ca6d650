// Grid: aligned decompositions of cells and faces, and face-velocity interpolation that is
// exact for linear fields, on any rank count.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mlsls/core/error.hpp"
#include "mlsls/grid/face_interpolation.hpp"
#include "mlsls/grid/grid.hpp"
#include "mlsls/grid/regions.hpp"
#include "support/test_support.hpp"

namespace mlsls {
namespace {

TEST(Grid, FacesShareTheCellDecomposition) {
  for (const char* options : {"-dim 2 -grid_cells 24", "-dim 3 -grid_cells 12"}) {
    const Parameters p = testing::parameters_from(options);
    Grid grid(PETSC_COMM_WORLD, p);
    PetscInt fs[3], fm[3];
    DMDAGetCorners(grid.face_dm(), &fs[0], &fs[1], &fs[2], &fm[0], &fm[1], &fm[2]);
    for (int d = 0; d < grid.dim(); ++d) {
      EXPECT_EQ(fs[d], grid.owned().begin[d]);
      // The last rank in each direction also owns the upper boundary faces.
      const bool last = grid.owned().end[d] == grid.cells()[d];
      EXPECT_EQ(fs[d] + fm[d], grid.owned().end[d] + (last ? 1 : 0));
    }
    PetscInt total = 0, cells = grid.owned().count();
    MPI_Allreduce(&cells, &total, 1, MPIU_INT, MPI_SUM, PETSC_COMM_WORLD);
    EXPECT_EQ(total, grid.dim() == 2 ? 24 * 24 : 12 * 12 * 12);
  }
}

// u_c(x) = a_c + b_c . x, sampled on each component's own faces, must interpolate exactly.
void check_linear_interpolation(const char* options) {
  const Parameters p = testing::parameters_from(options);
  Grid grid(PETSC_COMM_WORLD, p);
  const int dim = grid.dim();
  const double a[3] = {0.3, -1.2, 0.7};
  const double b[3][3] = {{1.0, -2.0, 0.5}, {0.25, 3.0, -1.5}, {-0.75, 0.5, 2.0}};
  auto exact = [&](int c, const std::array<double, 3>& x) {
    double value = a[c];
    for (int d = 0; d < dim; ++d) value += b[c][d] * x[d];
    return value;
  };
  // Fill owned faces and ghosts alike with the linear field.
  Vec local = nullptr;
  DMCreateLocalVector(grid.face_dm(), &local);
  PetscInt gs[3] = {0, 0, 0}, gm[3] = {1, 1, 1};
  DMDAGetGhostCorners(grid.face_dm(), &gs[0], &gs[1], &gs[2], &gm[0], &gm[1], &gm[2]);
  if (dim == 2) {
    gs[2] = 0;
    gm[2] = 1;
  }
  PetscScalar* u = nullptr;
  VecGetArray(local, &u);
  long index = 0;
  for (PetscInt k = gs[2]; k < gs[2] + gm[2]; ++k)
    for (PetscInt j = gs[1]; j < gs[1] + gm[1]; ++j)
      for (PetscInt i = gs[0]; i < gs[0] + gm[0]; ++i, ++index)
        for (int c = 0; c < dim; ++c) u[dim * index + c] = exact(c, grid.face_centre(c, i, j, k));
  FaceVelocityView view{u,
                        dim,
                        {int(gs[0]), int(gs[1]), int(gs[2])},
                        {int(gm[0]), int(gm[1]), int(gm[2])},
                        {grid.lower()[0], grid.lower()[1], grid.lower()[2]},
                        grid.h()};
  // Random points in this rank's cells.
  std::mt19937_64 engine(7 + testing::rank());
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worst = 0.0;
  for (int sample = 0; sample < 2000; ++sample) {
    std::array<double, 3> x = {0, 0, 0};
    for (int d = 0; d < dim; ++d)
      x[d] = grid.lower()[d] +
             grid.h() * (grid.owned().begin[d] +
                         unit(engine) * (grid.owned().end[d] - grid.owned().begin[d]));
    double velocity[3];
    interpolate_face_velocity(view, x.data(), velocity);
    for (int c = 0; c < dim; ++c) worst = std::max(worst, std::fabs(velocity[c] - exact(c, x)));
  }
  VecRestoreArray(local, &u);
  VecDestroy(&local);
  EXPECT_LT(worst, 1e-13) << options;
}

TEST(Grid, TooFewCellsPerRankIsAnInputError) {
  // 4 x 4 cells: on 2 or more ranks some direction keeps 2 cells per rank, fewer than the 3
  // ghost layers; on one rank the grid is fine.
  const Parameters p = testing::parameters_from("-dim 2 -grid_cells 4");
  if (testing::size() == 1) {
    EXPECT_NO_THROW(Grid(PETSC_COMM_WORLD, p));
  } else {
    try {
      Grid grid(PETSC_COMM_WORLD, p);
      FAIL() << "a grid narrower than its ghost layers was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("fewer than the 3 ghost layers"), std::string::npos)
          << e.what();
    }
  }
}

TEST(Grid, FaceInterpolationIsExactForLinearFields2D) {
  check_linear_interpolation("-dim 2 -grid_cells 20 -domain_lower -1,0.5 -domain_upper 1,2.5");
}

TEST(Grid, FaceInterpolationIsExactForLinearFields3D) {
  check_linear_interpolation("-dim 3 -grid_cells 10");
}

// The runaway check (-volume_runaway_factor) names the first region over the factor, and
// leaves out regions whose target lies below the size floor.
TEST(Regions, RunawayRegionIsTheFirstOverItsFactor) {
  RegionTable table;
  auto add = [&](double target, double volume) {
    Region r;
    r.target_volume = target;
    r.volume = volume;
    table.rows().push_back(r);
  };
  add(0.9, 0.8);     // the ambient, squeezed
  add(0.01, 0.029);  // 2.9 times
  add(0.01, 0.031);  // 3.1 times
  add(1e-5, 1e-3);   // a fragment, 100 times, below the floor
  add(0.0, 0.02);    // no target yet
  EXPECT_EQ(runaway_region(table, 3.0, 1e-4), 2);
  EXPECT_EQ(runaway_region(table, 2.5, 1e-4), 1);
  EXPECT_EQ(runaway_region(table, 3.2, 1e-4), -1);
  EXPECT_EQ(runaway_region(table, 3.0, 0.02), -1);
  EXPECT_EQ(runaway_region(table, 3.0, 1e-6), 2);   // 2 comes before the fragment
  EXPECT_EQ(runaway_region(table, 50.0, 1e-6), 3);  // the fragment, once above the floor
}

}  // namespace
}  // namespace mlsls

// Topological evolution (paper 4.2.4): a region in two pieces splits into two regions; a
// piece too small to resolve joins the region around it. The pieces come from a disk with a
// strip cut out of it (-scene_sphere_cuts), tracked for one step at rest.
#include <gtest/gtest.h>

#include <cmath>

#include "mlsls/app/simulation.hpp"
#include "mlsls/levelset/topology.hpp"
#include "support/test_support.hpp"

namespace mlsls {
namespace {

constexpr double kRadius = 0.2, kCentre = 0.5, kH = 1.0 / 64.0;

// Area of the disk (centre kCentre, radius kRadius) between x = a and x = b, a < b.
double disk_area_between(double a, double b) {
  // Integral of 2 sqrt(r^2 - u^2) du, u = x - centre, clamped to [-r, r].
  auto primitive = [](double u) {
    u = std::clamp(u, -kRadius, kRadius);
    return u * std::sqrt(kRadius * kRadius - u * u) + kRadius * kRadius * std::asin(u / kRadius);
  };
  return primitive(b - kCentre) - primitive(a - kCentre);
}

struct Step {
  std::vector<Region> before, after;
  std::vector<TopologyEvent> events;
  std::vector<double> chi;
  // Smallest and largest particle x of each region after the step.
  std::vector<double> lowest_x, highest_x;
};

Step one_step(const std::string& options, MPI_Comm comm = PETSC_COMM_WORLD) {
  const Parameters p = testing::parameters_from(
      "-grid_cells 64 -scene primitives -scene_spheres 0.5,0.5,0.2 -scene_sphere_phase liquid "
      "-end_time 1 -max_dt 1e-3 -output_every 0 -flow 0 " +
          options,
      comm);
  Simulation simulation(comm, p);
  simulation.initialize();
  Step result;
  result.before = simulation.regions().rows();
  simulation.step();
  result.events = simulation.topology_events();
  result.after = simulation.regions().rows();
  const size_t n = result.after.size();
  result.lowest_x.assign(n, 1e9);
  result.highest_x.assign(n, -1e9);
  const Particles& particles = simulation.particles();
  for (size_t q = 0; q < particles.owned; ++q) {
    const size_t r = static_cast<size_t>(particles.region[q]);
    result.lowest_x[r] = std::min(result.lowest_x[r], particles.position[0][q]);
    result.highest_x[r] = std::max(result.highest_x[r], particles.position[0][q]);
  }
  MPI_Allreduce(MPI_IN_PLACE, result.lowest_x.data(), static_cast<int>(n), MPI_DOUBLE, MPI_MIN,
                comm);
  MPI_Allreduce(MPI_IN_PLACE, result.highest_x.data(), static_cast<int>(n), MPI_DOUBLE, MPI_MAX,
                comm);
  result.chi = testing::gather_natural(simulation.grid().cell_dm(), simulation.chi());
  return result;
}

void expect_one_event(const Step& run, TopologyEvent::Kind kind, int region, int into) {
  ASSERT_EQ(run.events.size(), 1u);
  EXPECT_EQ(run.events[0].kind, kind);
  EXPECT_EQ(run.events[0].region, region);
  EXPECT_EQ(run.events[0].into, into);
}

TEST(Topology, RegionInTwoPiecesSplitsIntoTwoRegions) {
  // Strip 0.40 < x < 0.50 cut out: a left piece (x < 0.4) and a larger right one (x > 0.5).
  const std::string options = "-scene_sphere_cuts 0.4,0,0.5,1 -output_dir ";
  const Step parallel = one_step(options + testing::scratch_directory("split"));
  ASSERT_EQ(parallel.before.size(), 2u);
  ASSERT_EQ(parallel.after.size(), 3u);
  expect_one_event(parallel, TopologyEvent::Kind::split, 1, 2);
  const Region& kept = parallel.after[1];
  const Region& piece = parallel.after[2];
  EXPECT_EQ(piece.phase, Phase::liquid);
  EXPECT_EQ(piece.density, kept.density);
  // The larger piece keeps the region; the targets share the old one by cell counts, which
  // the exact areas match to within the staircase of the cut (a cell column, h / width).
  const double left = disk_area_between(0.0, 0.4), right = disk_area_between(0.5, 1.0);
  EXPECT_NEAR(kept.target_volume + piece.target_volume, parallel.before[1].target_volume,
              1e-12 * parallel.before[1].target_volume);
  EXPECT_NEAR(piece.target_volume / (kept.target_volume + piece.target_volume),
              left / (left + right), 0.02);
  // Particles follow their piece: the left one's stay left of the cut, the right one's right.
  EXPECT_LT(parallel.highest_x[2], 0.4 + kH);
  EXPECT_GT(parallel.lowest_x[1], 0.5 - kH);
  EXPECT_LT(parallel.lowest_x[2], 0.3 + kH);  // the piece kept its whole boundary
  // The same split on one rank.
  const std::string serial_dir = testing::scratch_directory("split_serial");  // collective
  if (testing::rank() == 0) {
    const Step serial = one_step(options + serial_dir, PETSC_COMM_SELF);
    EXPECT_EQ(serial.chi, parallel.chi);
    ASSERT_EQ(serial.after.size(), 3u);
    EXPECT_NEAR(serial.after[2].target_volume, piece.target_volume, 1e-12 * piece.target_volume);
  }
}

TEST(Topology, GasPieceSplitsInLiquidButNotAmongFilms) {
  // The strip cut of the test above, on a gas bubble. In liquid the two pieces are two
  // bubbles; in a gas ambient, films bound them (a foam's cells, paper eq. 2 with k = 2) and
  // they stay one region.
  const std::string cut = "-scene_sphere_cuts 0.4,0,0.5,1 -scene_sphere_phase gas ";
  const Step in_liquid = one_step(cut + "-scene_ambient_phase liquid -output_dir " +
                                  testing::scratch_directory("split_gas_in_liquid"));
  ASSERT_EQ(in_liquid.after.size(), 3u);
  expect_one_event(in_liquid, TopologyEvent::Kind::split, 1, 2);
  EXPECT_EQ(in_liquid.after[2].phase, Phase::gas);
  const Step in_gas = one_step(cut + "-scene_ambient_phase gas -output_dir " +
                               testing::scratch_directory("split_gas_in_gas"));
  EXPECT_EQ(in_gas.after.size(), 2u);
  EXPECT_TRUE(in_gas.events.empty());
}

TEST(Topology, GasPieceAmongFilmsDrainsBelowThePocketRadius) {
  // Strip 0.35 < x < 0.40 cut out of a gas bubble: the left cap (x < 0.35) is about 37
  // cells, 3.4 in radius, above the fragment radius (2.5) and below a pocket radius of 4.5.
  // In liquid it becomes a bubble; among films it drains into the gas around it (the
  // ambient), unless the pocket radius is 0, the default. (The 0.4 cut above leaves 5.7
  // cells: it would stay.)
  const std::string shape = "-scene_sphere_cuts 0.35,0,0.4,1 -scene_sphere_phase gas ";
  const std::string cut = shape + "-tracking_min_pocket_radius 4.5 ";
  const Step in_liquid = one_step(cut + "-scene_ambient_phase liquid -output_dir " +
                                  testing::scratch_directory("pocket_in_liquid"));
  ASSERT_EQ(in_liquid.after.size(), 3u);
  expect_one_event(in_liquid, TopologyEvent::Kind::split, 1, 2);
  const Step in_gas = one_step(cut + "-scene_ambient_phase gas -output_dir " +
                               testing::scratch_directory("pocket_in_gas"));
  ASSERT_EQ(in_gas.after.size(), 2u);
  expect_one_event(in_gas, TopologyEvent::Kind::absorbed, 1, 0);
  if (!in_gas.events.empty()) {
    const double cap = disk_area_between(0.0, 0.35);
    EXPECT_NEAR(static_cast<double>(in_gas.events[0].cells) * kH * kH, cap, 0.25 * cap);
  }
  EXPECT_EQ(in_gas.after[1].target_volume, in_gas.before[1].target_volume);
  EXPECT_GT(in_gas.lowest_x[1], 0.40 - kH);  // the cap's particles are gone
  const Step kept = one_step(shape + "-scene_ambient_phase gas -output_dir " +
                             testing::scratch_directory("pocket_kept"));
  EXPECT_EQ(kept.after.size(), 2u);
  EXPECT_TRUE(kept.events.empty());
}

TEST(Topology, PieceTooSmallToResolveJoinsItsSurroundings) {
  // Strip 0.33 < x < 0.37 cut out: the left cap (x < 0.33, 1.9 cells wide, 17.5 cells)
  // lies below a fragment radius of 3 cells (28 cells) and joins the ambient region.
  const Step run =
      one_step("-scene_sphere_cuts 0.33,0,0.37,1 -tracking_min_fragment_radius 3 -output_dir " +
               testing::scratch_directory("fragment"));
  ASSERT_EQ(run.after.size(), 2u);
  expect_one_event(run, TopologyEvent::Kind::absorbed, 1, 0);
  if (run.events.empty()) return;
  const double cap = disk_area_between(0.0, 0.33);
  const double cells = static_cast<double>(run.events[0].cells);
  EXPECT_NEAR(cells * kH * kH, cap, 0.5 * cap);  // a staircase of a few cells
  // The targets stay (each region's volume is conserved); the cap's particles are gone.
  EXPECT_EQ(run.after[1].target_volume, run.before[1].target_volume);
  EXPECT_EQ(run.after[0].target_volume, run.before[0].target_volume);
  EXPECT_GT(run.lowest_x[1], 0.37 - kH);
}

TEST(Topology, TouchingLiquidRegionsMerge) {
  // Two liquid disks r 0.16 a thousandth apart: their cells meet across six faces.
  const Step run = one_step("-scene_spheres 0.3395,0.5,0.16,0.6605,0.5,0.16 -output_dir " +
                            testing::scratch_directory("merge"));
  ASSERT_EQ(run.before.size(), 3u);
  expect_one_event(run, TopologyEvent::Kind::merged, 2, 1);
  EXPECT_NEAR(run.after[1].target_volume, run.before[1].target_volume + run.before[2].target_volume,
              1e-12 * run.before[1].target_volume);
  EXPECT_EQ(run.after[2].target_volume, 0.0);
  for (double region : run.chi) EXPECT_NE(region, 2.0);
  EXPECT_GT(run.lowest_x[2], run.highest_x[2]);  // region 2 has no particles left
  // Region 1's particles span both disks.
  EXPECT_LT(run.lowest_x[1], 0.1795 + kH);
  EXPECT_GT(run.highest_x[1], 0.8205 - kH);
}

TEST(Topology, VanishedPieceReturnsItsTargetToItsAncestor) {
  // Region 3 split from 2, which split from 1; 4 is a gas bubble of the scene. 2 and 3 have
  // no cell left: 3's target passes over 2 (no cells) to 1, and 2's goes to 1 too; 4, with
  // cells, keeps its own. The total target of the liquid is conserved.
  RegionTable regions;
  auto add = [&](Phase phase, double target, PetscInt parent) {
    Region row;
    row.id = static_cast<PetscInt>(regions.size());
    row.phase = phase;
    row.target_volume = target;
    row.parent = parent;
    regions.rows().push_back(row);
  };
  add(Phase::gas, 0.80, -1);
  add(Phase::liquid, 0.10, -1);
  add(Phase::liquid, 0.03, 1);
  add(Phase::liquid, 0.02, 2);
  add(Phase::gas, 0.05, -1);
  std::vector<TopologyEvent> events;
  return_vanished_targets(regions, {500, 90, 0, 0, 40}, events);
  EXPECT_DOUBLE_EQ(regions[1].target_volume, 0.15);
  EXPECT_EQ(regions[2].target_volume, 0.0);
  EXPECT_EQ(regions[3].target_volume, 0.0);
  EXPECT_EQ(regions[4].target_volume, 0.05);
  EXPECT_EQ(regions[0].target_volume, 0.80);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].kind, TopologyEvent::Kind::vanished);
  EXPECT_EQ(events[0].region, 2);
  EXPECT_EQ(events[0].into, 1);
  EXPECT_EQ(events[1].region, 3);
  EXPECT_EQ(events[1].into, 1);
  // Once returned, nothing is left to return.
  events.clear();
  return_vanished_targets(regions, {500, 90, 0, 0, 40}, events);
  EXPECT_TRUE(events.empty());
  // A scene's region (no ancestor) that vanishes drops its target.
  return_vanished_targets(regions, {500, 90, 0, 0, 0}, events);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].into, -1);
  EXPECT_EQ(regions[4].target_volume, 0.0);
  EXPECT_DOUBLE_EQ(regions[1].target_volume, 0.15);
}

}  // namespace
}  // namespace mlsls

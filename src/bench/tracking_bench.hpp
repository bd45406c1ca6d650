// `mlsls-bench tracking`: the interface tracker (paper 4.2) on the geometry cases of
// VALIDATION.md under their prescribed velocities, one JSON line per case and resolution:
// area (3D: volume) change, L1 shape error where the exact final shape is known, the worst
// vacuum and overlap cells of any step, particles, and the wall time per step of each stage.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace mlsls::bench {

struct TrackingBenchOptions {
  // zalesak, single_vortex, enright, four_regions (inputs/validation/*.opts) and regions
  // (n disks of equal total perimeter for each n of region_counts, built here).
  std::vector<std::string> cases = {"zalesak", "single_vortex", "four_regions", "regions"};
  std::vector<long> grid_cells;               // cells per direction; empty: each input's own
  long max_steps = -1;                        // step limit; < 0: none (regions: 20)
  double end_time = -1.0;                     // s; < 0: the input's
  long output_every = -1;                     // steps between outputs; < 0: the input's
  std::vector<long> region_counts = {4, 64};  // regions: disks per run, square numbers
  std::string inputs = "inputs/validation";   // where the case files are
  std::string output_dir = "output/bench_tracking";
  bool table = true;  // also print a human-readable table ('#' lines)
};

// Parses "-key value" pairs (keys as the fields above, lists comma separated). Returns false
// and sets `error` on an unknown key or a bad value.
bool parse_tracking_bench_args(int argc, const char* const* argv, TrackingBenchOptions& options,
                               std::string& error);

// Runs every case at every resolution (collective); JSON lines on `out` from rank 0. Returns
// 0, or 1 when a case could not run (its line then carries "error").
int run_tracking_bench(const TrackingBenchOptions& options, std::FILE* out);

}  // namespace mlsls::bench

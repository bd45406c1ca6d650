// `mlsls-bench foam`: the soap-film equilibria of VALIDATION.md "Flow" at each resolution
// (app/foam_equilibria): the default scene's Plateau junctions (four bubbles collided
// inviscid, then settled) and the unequal and equal double bubbles of
// inputs/validation/double_bubble_2d.opts (with -dim 3 their 3D versions, the angles those
// of the Plateau borders). One JSON line per case and grid with the worst
// time-averaged junction angle against 120 degrees, the double bubbles' wall curvature
// against 1/r2 - 1/r1 (unequal) or 0 (equal, relative to the bubbles'), the volume drift and
// the time per step.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "mlsls/app/foam_equilibria.hpp"

namespace mlsls::bench {

struct FoamBenchOptions {
  std::vector<std::string> cases = {"plateau", "double_unequal", "double_equal"};
  std::vector<long> resolutions = {64, 128};  // cells per side of the unit box (h = 1/n)
  int dim = 2;  // 3: four_bubbles_3d.opts and validation/double_bubble_3d.opts
  std::string case_options;  // appended to every case's options ("-restart FILE", ...)
  FoamTimes times;           // -settling_viscosity, -average_from, -end_time, -sample_every
  std::string inputs = "inputs";              // four_bubbles_2d.opts, validation/...
  std::string output_dir = "output/bench_foam";
  bool table = true;
};

bool parse_foam_bench_args(int argc, const char* const* argv, FoamBenchOptions& options,
                           std::string& error);

// Collective; JSON lines on `out` from rank 0. Returns 0, or 1 when a run failed.
int run_foam_bench(const FoamBenchOptions& options, std::FILE* out);

}  // namespace mlsls::bench

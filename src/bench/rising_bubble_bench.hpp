// `mlsls-bench rising_bubble`: the viscous rising-bubble benchmarks of Hysing et al. (2009)
// (VALIDATION.md "With optional viscosity"), inputs/validation/rising_bubble_case{1,2}.opts
// at each resolution: one JSON line per case and h with the extrema of the circularity and
// the rise velocity (case 2: its first maximum, before t = 1.5) and their times, the centroid height at the end, each against the
// reference, and the time per step of each stage; then one line per case with the ratio of
// the errors of successive resolutions (about 2 for first order, 4 for second).
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace mlsls::bench {

struct RisingBubbleBenchOptions {
  std::vector<long> cases = {1, 2};
  std::vector<long> resolutions = {40, 80, 160};  // cells per unit length: h = 1 / n
  double end_time = 3.0;                          // s
  std::string inputs = "inputs/validation";
  std::string output_dir = "output/bench_rising_bubble";
  std::string case_options;  // appended to every run's options (-viscosity_crank_nicolson ...)
  bool table = true;
};

bool parse_rising_bubble_bench_args(int argc, const char* const* argv,
                                    RisingBubbleBenchOptions& options, std::string& error);

// Collective; JSON lines on `out` from rank 0. Returns 0, or 1 when a run failed (its line
// then carries "error").
int run_rising_bubble_bench(const RisingBubbleBenchOptions& options, std::FILE* out);

}  // namespace mlsls::bench

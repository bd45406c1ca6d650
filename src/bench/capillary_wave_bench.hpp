// `mlsls-bench capillary_wave`: the viscous capillary wave of VALIDATION.md "Flow"
// (inputs/validation/capillary_wave_viscous_2d.opts, Basilisk's capwave set-up) at each
// resolution: one JSON line per points-per-wavelength with the RMS error of the wave's
// cos(k x) mode amplitude against Prosperetti's solution (scene/capillary_wave.hpp), in units
// of a0, beside Basilisk's figure at that resolution, and the time per step of each stage.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace mlsls::bench {

struct CapillaryWaveBenchOptions {
  std::vector<long> resolutions = {8, 16, 32, 64};  // points per wavelength
  std::string inputs = "inputs/validation";
  std::string output_dir = "output/bench_capillary_wave";
  std::string case_options;  // appended to every run's options (-max_dt 1.1e-3 ...)
  bool table = true;
};

bool parse_capillary_wave_bench_args(int argc, const char* const* argv,
                                     CapillaryWaveBenchOptions& options, std::string& error);

// Collective; JSON lines on `out` from rank 0. Returns 0, or 1 when a run failed (its line
// then carries "error").
int run_capillary_wave_bench(const CapillaryWaveBenchOptions& options, std::FILE* out);

}  // namespace mlsls::bench

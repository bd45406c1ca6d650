// `mlsls-bench advect`: time per step of the MAC velocity advection (advect_velocity.hpp),
// semi-Lagrangian and MacCormack, on the cellular flow of a closed box self-advected at a
// given CFL, one JSON line per grid size and scheme.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace mlsls::bench {

struct AdvectBenchOptions {
  long dim = 3;
  std::vector<long> grid_cells = {64, 128};                              // cells per direction
  std::vector<std::string> schemes = {"semi_lagrangian", "maccormack"};  // limiter: the default
  long steps = 5;     // timed steps (after one untimed)
  double cfl = 1.0;   // dt max|u| / h
  bool table = true;  // also print a human-readable table ('#' lines)
};

bool parse_advect_bench_args(int argc, const char* const* argv, AdvectBenchOptions& options,
                             std::string& error);

// Collective; JSON lines on `out` from rank 0. Returns 0.
int run_advect_bench(const AdvectBenchOptions& options, std::FILE* out);

}  // namespace mlsls::bench

// `mlsls-bench pressure`: the variable-density projection (paper eq. 5) with a few gas
// bubbles in liquid (density ratio 1000), for each grid size and solver choice: set-up time
// (assembly and preconditioner), a cold solve and a warm solve that reuses the operator, with
// iterations, one JSON line each.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace mlsls::bench {

struct PressureBenchOptions {
  long dim = 3;
  std::vector<long> grid_cells = {64, 128};  // cells per direction
  // boomeramg (CG + BoomerAMG), gamg, mg (PCMG on the DMDA levels, Galerkin),
  // mg_hypre (PCMG with BoomerAMG on its coarsest level). The default is mg_hypre in 3D and
  // boomeramg in 2D.
  std::vector<std::string> solvers = {"boomeramg", "gamg", "mg", "mg_hypre"};
  long bubbles = 8;             // gas bubbles of radius 0.08-0.14 of the unit box
  double density_ratio = 1000;  // liquid / gas
  double rtol = 1e-8;           // -pressure_ksp_rtol of every solver
  bool table = true;            // also print a human-readable table ('#' lines)
  // -pressure_* options given to the bench ("-pressure_mg_levels_ksp_type chebyshev ..."),
  // applied to every solver after its own: one option away, as in mlsls.
  std::string pressure_options;
};

bool parse_pressure_bench_args(int argc, const char* const* argv, PressureBenchOptions& options,
                               std::string& error);

// Collective; JSON lines on `out` from rank 0. Returns 0, or 1 when a solver failed (its line
// then carries "error").
int run_pressure_bench(const PressureBenchOptions& options, std::FILE* out);

}  // namespace mlsls::bench

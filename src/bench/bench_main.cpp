// mlsls-bench: accuracy against cost, one JSON object per line plus a short table.
//   mlsls-bench curvature [-dims 2,3] [-d_over_h_2d 12.8,25.6] [-backend cpu|gpu] ...
// Cases join as the stages they measure land (tracking, flow, rising bubbles).
#include <petscsys.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "mlsls/mls/curvature_bench.hpp"

namespace {

const char kUsage[] =
    "usage: mlsls-bench CASE [options]\n"
    "cases:\n"
    "  curvature   MLS curvature, normal and signed-distance error on circles/spheres and\n"
    "              ellipses/ellipsoids at D/h 6.4 ... 102.4 (VALIDATION.md 'curvature').\n"
    "              options: -dims -d_over_h_2d -d_over_h_3d -shapes -normal_noise\n"
    "              -tangential_jitter -spacing_over_h -r_mls -passes -band_over_h\n"
    "              -ellipse_aspect -samples_2d -samples_3d -seed -backend cpu|gpu -table 0|1\n";

int curvature(int argc, char** argv) {
  mlsls::mls::CurvatureBenchOptions options;
  std::string error;
  if (!mlsls::mls::parse_curvature_bench_args(argc, argv, options, error)) {
    std::fprintf(stderr, "mlsls-bench curvature: %s\n%s", error.c_str(), kUsage);
    return 2;
  }
  return mlsls::mls::run_curvature_bench(options, stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string which = argc > 1 ? argv[1] : "";
  if (which == "-help" || which == "--help" || which == "-h") {
    std::fputs(kUsage, stdout);
    return 0;
  }
  // Cases parse their own options; PETSc sees only the program name.
  int petsc_argc = 1;
  char** petsc_argv = argv;
  if (PetscInitialize(&petsc_argc, &petsc_argv, nullptr, nullptr)) return 2;
  int status = 2;
  if (which == "curvature") {
    status = curvature(argc - 2, argv + 2);
  } else {
    std::fprintf(stderr, "mlsls-bench: unknown case '%s'\n%s", which.c_str(), kUsage);
  }
  PetscFinalize();
  return status;
}

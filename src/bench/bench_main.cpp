// mlsls-bench: accuracy against cost, one JSON object per line plus a short table.
//   mlsls-bench curvature [-dims 2,3] [-d_over_h_2d 12.8,25.6] [-backend cpu|gpu] ...
//   mpirun -n 2 mlsls-bench tracking -cases zalesak,four_regions [-grid_cells 100,200] ...
//   mpirun -n 2 mlsls-bench pressure [-dim 3] [-grid_cells 64,128] [-solvers boomeramg,mg]
//   mpirun -n 2 mlsls-bench advect [-dim 3] [-grid_cells 64,128] [-schemes maccormack]
//   mpirun -n 2 mlsls-bench rising_bubble [-cases 1,2] [-resolutions 40,80,160]
//   mpirun -n 2 mlsls-bench foam [-cases plateau,double_unequal] [-resolutions 64,128]
//   mpirun -n 2 mlsls-bench capillary_wave [-resolutions 8,16,32,64]
#include <petscsys.h>

#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "advect_bench.hpp"
#include "capillary_wave_bench.hpp"
#include "foam_bench.hpp"
#include "mlsls/mls/curvature_bench.hpp"
#include "pressure_bench.hpp"
#include "rising_bubble_bench.hpp"
#include "tracking_bench.hpp"

namespace {

const char kUsage[] =
    "usage: mlsls-bench CASE [options]\n"
    "cases:\n"
    "  curvature   MLS curvature, normal and signed-distance error on circles/spheres and\n"
    "              ellipses/ellipsoids at D/h 6.4 ... 102.4 (VALIDATION.md 'curvature').\n"
    "              options: -dims -d_over_h_2d -d_over_h_3d -shapes -normal_noise\n"
    "              -tangential_jitter -spacing_over_h -r_mls -passes -band_over_h\n"
    "              -ellipse_aspect -samples_2d -samples_3d -seed -backend cpu|gpu -table 0|1\n"
    "  tracking    interface tracking under prescribed velocities (VALIDATION.md 'Geometry'),\n"
    "              run from the repository root, on any number of ranks. One JSON line per\n"
    "              case and resolution: volume_change (area in 2D, relative; the region\n"
    "              table's smoothed volume, and sharp_volume_change of phi < 0), l1_shape_error\n"
    "              (symmetric difference with the exact final shape / its initial perimeter;\n"
    "              null where the exact shape is unknown), worst_vacuum/worst_overlap cells of\n"
    "              any step, particles, and s_per_step of each stage (largest over ranks):\n"
    "              advect_particles, particles_to_grid (with redistance), grid_to_particles,\n"
    "              write_output (every output of the run, the first and last and the final\n"
    "              checkpoint included), total. Each step prints a progress line (stderr).\n"
    "              -cases LIST     zalesak (inputs/validation/zalesak.opts, one turn),\n"
    "                              single_vortex (T = 8), enright (3D, 100^3: hours on a\n"
    "                              laptop, so only when named), four_regions (touching disks,\n"
    "                              one turn), regions (n disks of one total perimeter in solid\n"
    "                              rotation, per n of -region_counts: cost against the number\n"
    "                              of regions at equal interface length; 512^2, 20 steps)\n"
    "                              [zalesak,single_vortex,four_regions,regions]\n"
    "              -grid_cells LIST cells per direction [each input's own]\n"
    "              -max_steps N    step limit [none; regions 20]\n"
    "              -end_time T     end time (s) [the input's: a whole period]\n"
    "              -output_every N steps between outputs [the input's]\n"
    "              -region_counts LIST  square numbers [4,64]\n"
    "              -inputs DIR [inputs/validation]  -output_dir DIR [output/bench_tracking]\n"
    "              -table 0|1\n"
    "  pressure    the variable-density pressure projection (paper eq. 5): gas bubbles in\n"
    "              liquid (closed box); per grid size and solver, set-up (assembly and\n"
    "              preconditioner), a cold solve, and a solve that reuses the operator and\n"
    "              starts from the last pressure, with iterations. Any number of ranks.\n"
    "              -dim 2|3 [3]  -grid_cells LIST [64,128]  -bubbles N [8]\n"
    "              -solvers LIST  boomeramg (CG + BoomerAMG), gamg, mg (PCMG on the\n"
    "                             DMDA levels, Galerkin), mg_hypre (PCMG with BoomerAMG\n"
    "                             on the coarsest level) [all four]; the default is\n"
    "                             mg_hypre in 3D, boomeramg in 2D\n"
    "              -density_ratio R [1000]  -rtol R [1e-8]  -table 0|1\n"
    "              -pressure_* OPTION VALUE: PETSc options for every solver, after its\n"
    "                             own (-pressure_mg_levels_ksp_type chebyshev)\n"
    "  advect      MAC velocity advection (advect_velocity.hpp) of the cellular flow of a\n"
    "              closed box by itself: time per step (largest over ranks) and the fraction\n"
    "              of faces limited, per grid size and scheme. Any number of ranks.\n"
    "              -dim 2|3 [3]  -grid_cells LIST [64,128]  -steps N [5]  -cfl C [1]\n"
    "              -schemes LIST  semi_lagrangian, maccormack (clamp limiter) [both]\n"
    "              -table 0|1\n"
    "  rising_bubble  Hysing et al. (2009) rising bubbles with viscosity (VALIDATION.md), from\n"
    "              inputs/validation/rising_bubble_case{1,2}.opts at h = 1/n: circularity\n"
    "              minimum, rise velocity maximum (with their times) and the centroid height\n"
    "              at the end, each against the reference, gas volume drift, s_per_step of\n"
    "              each stage; then per case the ratios error(h) / error(h/2). Any ranks.\n"
    "              -cases LIST [1,2]  -resolutions LIST (n, h = 1/n) [40,80,160]\n"
    "              -end_time T [3]  -inputs DIR [inputs/validation]\n"
    "              -case_options \"OPTIONS\" appended to every run's\n"
    "              -output_dir DIR [output/bench_rising_bubble]  -table 0|1\n"
    "  foam        Soap-film equilibria (VALIDATION.md): the default scene's Plateau\n"
    "              junctions (collided inviscid to t = 1 s, settled with a viscosity) and\n"
    "              the unequal (0.2, 0.1 m) and equal (0.15 m) double bubbles, run to t = 3 s:\n"
    "              worst junction angle against 120 degrees and the wall's curvature against\n"
    "              1/r2 - 1/r1, averaged from t = 2 s; volume drift; s_per_step. Any ranks.\n"
    "              -cases LIST  plateau, double_unequal, double_equal [all]\n"
    "              -resolutions LIST [64,128] (3D: multiples of 4)  -inputs DIR [inputs]\n"
    "              -dim 2|3 [2] (3: the Plateau borders' dihedral angles and the 3D double\n"
    "              bubble of validation/double_bubble_3d.opts in its box at h = 1/n)\n"
    "              -case_options \"OPTIONS\" appended to every case's (-restart FILE ...)\n"
    "              -settling_viscosity PA_S [0.005] (the four bubbles' settling leg)\n"
    "              -average_from T [2]  -end_time T [3]  -sample_every STEPS [20]\n"
    "              -output_dir DIR [output/bench_foam]  -table 0|1\n"
    "  capillary_wave  The viscous capillary wave (VALIDATION.md), inputs/validation/\n"
    "              capillary_wave_viscous_2d.opts (Basilisk's capwave set-up) to omega0 t = 25\n"
    "              at n points per wavelength: the RMS error of the wave's mode amplitude\n"
    "              against Prosperetti's solution (units of a0), Basilisk's beside it,\n"
    "              s_per_step of each stage. Any ranks.\n"
    "              -resolutions LIST [8,16,32,64]  -inputs DIR [inputs/validation]\n"
    "              -case_options \"OPTIONS\" appended to every run's (-max_dt 1.1e-3 ...)\n"
    "              -output_dir DIR [output/bench_capillary_wave]  -table 0|1\n";

// A case's options parsed from its own arguments, then the case run: a usage error returns
// 2, a failure inside the case stops every rank (3).
template <typename Options>
int run_case(const char* name, int argc, char** argv,
             bool (*parse)(int, const char* const*, Options&, std::string&),
             int (*run)(const Options&, std::FILE*)) {
  Options options;
  std::string error;
  if (!parse(argc, argv, options, error)) {
    PetscFPrintf(PETSC_COMM_WORLD, stderr, "mlsls-bench %s: %s\n%s", name, error.c_str(), kUsage);
    return 2;
  }
  try {
    return run(options, stdout);
  } catch (const std::exception& e) {
    int rank = 0;
    MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
    std::fprintf(stderr, "mlsls-bench %s: error on rank %d: %s\n", name, rank, e.what());
    std::fflush(stderr);
    MPI_Abort(PETSC_COMM_WORLD, 3);
  }
  return 3;
}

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
  } else if (which == "pressure") {
    status = run_case("pressure", argc - 2, argv + 2, mlsls::bench::parse_pressure_bench_args,
                      mlsls::bench::run_pressure_bench);
  } else if (which == "advect") {
    status = run_case("advect", argc - 2, argv + 2, mlsls::bench::parse_advect_bench_args,
                      mlsls::bench::run_advect_bench);
  } else if (which == "tracking") {
    status = run_case("tracking", argc - 2, argv + 2, mlsls::bench::parse_tracking_bench_args,
                      mlsls::bench::run_tracking_bench);
  } else if (which == "rising_bubble") {
    status =
        run_case("rising_bubble", argc - 2, argv + 2, mlsls::bench::parse_rising_bubble_bench_args,
                 mlsls::bench::run_rising_bubble_bench);
  } else if (which == "foam") {
    status = run_case("foam", argc - 2, argv + 2, mlsls::bench::parse_foam_bench_args,
                      mlsls::bench::run_foam_bench);
  } else if (which == "capillary_wave") {
    status = run_case("capillary_wave", argc - 2, argv + 2,
                      mlsls::bench::parse_capillary_wave_bench_args,
                      mlsls::bench::run_capillary_wave_bench);
  } else {
    std::fprintf(stderr, "mlsls-bench: unknown case '%s'\n%s", which.c_str(), kUsage);
  }
  PetscFinalize();
  return status;
}

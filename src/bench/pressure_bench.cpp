// mlsls-bench pressure: set-up and solve time of the projection for each solver choice.
#include "pressure_bench.hpp"

#include <petscsys.h>
#include <petsctime.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <sstream>
#include <string>

#include "bench_options.hpp"
#include "mlsls/core/error.hpp"
#include "mlsls/core/parameters.hpp"
#include "mlsls/flow/pressure_projection.hpp"
#include "mlsls/grid/grid.hpp"

namespace mlsls::bench {
namespace {

// Uniform in [-1, 1) from a global face and a seed (splitmix64): rank-independent.
double random_of_face(std::uint64_t seed, int axis, PetscInt i, PetscInt j, PetscInt k) {
  std::uint64_t x = seed * 0x2545f4914f6cdd1dULL ^ (static_cast<std::uint64_t>(axis) << 60) ^
                    (static_cast<std::uint64_t>(i) << 40) ^ (static_cast<std::uint64_t>(j) << 20) ^
                    static_cast<std::uint64_t>(k);
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  x ^= x >> 31;
  return 2.0 * static_cast<double>(x >> 11) / 9007199254740992.0 - 1.0;
}

// PCMG levels: coarsen by 2 down to about 8 cells per direction.
long mg_levels(long cells) {
  long levels = 1;
  while (cells % 2 == 0 && cells / 2 >= 8) cells /= 2, ++levels;
  return levels;
}

std::string solver_options(const std::string& solver, long cells, double rtol) {
  char tolerance[64];
  std::snprintf(tolerance, sizeof tolerance, "-pressure_ksp_rtol %g ", rtol);
  std::string options = tolerance;
  const std::string levels = std::to_string(mg_levels(cells));
  // A closed box: the Galerkin coarse operator is singular, so the coarse LU gets a shift.
  const std::string mg = "-pressure_pc_type mg -pressure_pc_mg_galerkin both ";
  if (solver == "boomeramg") return options + "-pressure_pc_type hypre -pressure_pc_hypre_type boomeramg";
  if (solver == "gamg") return options + "-pressure_pc_type gamg";
  if (solver == "mg")
    return options + mg + "-pressure_pc_mg_levels " + levels +
           " -pressure_mg_coarse_pc_type redundant"
           " -pressure_mg_coarse_redundant_pc_factor_shift_type nonzero";
  if (solver == "mg_hypre")
    return options + mg + "-pressure_pc_mg_levels " +
           std::to_string(std::max(1L, mg_levels(cells) - 2)) +
           " -pressure_mg_coarse_ksp_type preonly -pressure_mg_coarse_pc_type hypre";
  throw InputError("mlsls-bench pressure: unknown solver '" + solver +
                   "' (boomeramg, gamg, mg, mg_hypre)");
}

struct Bubble {
  double centre[3];
  double radius;
};

std::vector<Bubble> make_bubbles(long count) {
  std::vector<Bubble> bubbles;
  for (long b = 0; b < count; ++b) {
    Bubble bubble{};
    for (int d = 0; d < 3; ++d) bubble.centre[d] = 0.5 + 0.3 * random_of_face(11, d, b, 0, 0);
    bubble.radius = 0.11 + 0.03 * random_of_face(12, 0, b, 0, 0);
    bubbles.push_back(bubble);
  }
  return bubbles;
}

struct Row {
  std::string solver, error;
  long cells = 0;
  double setup = 0, first_solve = 0, reuse_solve = 0;
  long first_iterations = 0, reuse_iterations = 0;
  double first_residual = 0, reuse_residual = 0;
};

Row run_one(const PressureBenchOptions& options, long n, const std::string& solver) {
  Row row;
  row.solver = solver;
  row.cells = n;
  ScopedOptions scope(solver_options(solver, n, options.rtol) + " " + options.pressure_options);
  Parameters p;
  p.dim = options.dim;
  const PetscInt cells = static_cast<PetscInt>(n);
  p.cells = {cells, cells, options.dim == 3 ? cells : 1};
  Grid grid(PETSC_COMM_WORLD, p);
  const int dim = grid.dim();
  const std::vector<Bubble> bubbles = make_bubbles(options.bubbles);
  Vec phi = nullptr, chi = nullptr, pressure = nullptr, velocity = nullptr, density = nullptr;
  MLSLS_CALL(DMCreateGlobalVector(grid.cell_dm(), &phi));
  MLSLS_CALL(DMCreateGlobalVector(grid.cell_dm(), &chi));
  MLSLS_CALL(DMCreateGlobalVector(grid.cell_dm(), &pressure));
  MLSLS_CALL(DMCreateGlobalVector(grid.face_dm(), &velocity));
  MLSLS_CALL(DMCreateGlobalVector(grid.face_dm(), &density));
  {
    // chi: 0 liquid, b + 1 inside bubble b; phi_G = -|distance to the nearest surface|.
    PetscScalar *chi_a = nullptr, *phi_a = nullptr;
    MLSLS_CALL(VecGetArray(chi, &chi_a));
    MLSLS_CALL(VecGetArray(phi, &phi_a));
    const CellRange& o = grid.owned();
    long c = 0;
    for (PetscInt k = o.begin[2]; k < o.end[2]; ++k)
      for (PetscInt j = o.begin[1]; j < o.end[1]; ++j)
        for (PetscInt i = o.begin[0]; i < o.end[0]; ++i, ++c) {
          const auto x = grid.cell_centre(i, j, k);
          double nearest = 1e300;
          long region = 0;
          for (size_t b = 0; b < bubbles.size(); ++b) {
            double r2 = 0;
            for (int d = 0; d < dim; ++d)
              r2 += (x[d] - bubbles[b].centre[d]) * (x[d] - bubbles[b].centre[d]);
            const double distance = std::sqrt(r2) - bubbles[b].radius;
            if (distance < 0 && region == 0) region = b + 1;
            nearest = std::min(nearest, std::fabs(distance));
          }
          chi_a[c] = region;
          phi_a[c] = -nearest;
        }
    MLSLS_CALL(VecRestoreArray(phi, &phi_a));
    MLSLS_CALL(VecRestoreArray(chi, &chi_a));
  }
  std::vector<double> region_density(bubbles.size() + 1, 1000.0 / options.density_ratio);
  region_density[0] = 1000.0;
  compute_face_density(grid, phi, chi, region_density, density);
  auto fill_velocity = [&](std::uint64_t seed) {
    PetscInt s[3] = {0, 0, 0}, m[3] = {1, 1, 1};
    MLSLS_CALL(DMDAGetCorners(grid.face_dm(), &s[0], &s[1], &s[2], &m[0], &m[1], &m[2]));
    if (dim == 2) s[2] = 0, m[2] = 1;
    PetscScalar* u = nullptr;
    MLSLS_CALL(VecGetArray(velocity, &u));
    long f = 0;
    for (PetscInt k = s[2]; k < s[2] + m[2]; ++k)
      for (PetscInt j = s[1]; j < s[1] + m[1]; ++j)
        for (PetscInt i = s[0]; i < s[0] + m[0]; ++i, ++f)
          for (int d = 0; d < dim; ++d)
            u[dim * f + d] = 0.1 * random_of_face(seed, d, i, j, k) + (d == dim - 1 ? -0.0981 : 0);
    MLSLS_CALL(VecRestoreArray(velocity, &u));
  };
  const double dt = 1e-2;
  try {
    PressureProjection projection(grid);
    projection.set_face_density(density);
    fill_velocity(1);
    const PressureSolveStats first = projection.project(dt, velocity, pressure);
    // The next step: new u*, same densities: the operator and preconditioner are kept and
    // the solve starts from the last pressure.
    fill_velocity(2);
    projection.set_face_density(density);
    const PressureSolveStats reuse = projection.project(dt, velocity, pressure);
    row.setup = first.setup_seconds;
    row.first_solve = first.solve_seconds;
    row.first_iterations = first.iterations;
    row.first_residual = first.residual_norm / first.rhs_norm;
    row.reuse_solve = reuse.solve_seconds;
    row.reuse_iterations = reuse.iterations;
    row.reuse_residual = reuse.residual_norm / reuse.rhs_norm;
  } catch (const std::exception& e) {
    row.error = e.what();
  }
  for (Vec* v : {&phi, &chi, &pressure, &velocity, &density}) VecDestroy(v);
  return row;
}

}  // namespace

bool parse_pressure_bench_args(int argc, const char* const* argv, PressureBenchOptions& options,
                               std::string& error) {
  for (int a = 0; a < argc; a += 2) {
    const std::string key = argv[a];
    if (a + 1 >= argc) {
      error = "option " + key + " needs a value";
      return false;
    }
    const std::string value = argv[a + 1];
    bool ok = false;
    if (key == "-dim") {
      ok = parse_value(value, options.dim) && (options.dim == 2 || options.dim == 3);
    } else if (key == "-grid_cells") {
      ok = parse_list(value, options.grid_cells);
    } else if (key == "-solvers") {
      ok = parse_list(value, options.solvers);
    } else if (key == "-bubbles") {
      ok = parse_value(value, options.bubbles) && options.bubbles >= 0;
    } else if (key == "-density_ratio") {
      ok = parse_value(value, options.density_ratio) && options.density_ratio > 0;
    } else if (key == "-rtol") {
      ok = parse_value(value, options.rtol) && options.rtol > 0;
    } else if (key == "-table") {
      ok = parse_value(value, options.table);
    } else if (key.rfind("-pressure_", 0) == 0) {
      options.pressure_options += key + " " + value + " ";
      ok = true;
    } else {
      error = "unknown option " + key;
      return false;
    }
    if (!ok) {
      error = "bad value '" + value + "' for " + key;
      return false;
    }
  }
  return true;
}

int run_pressure_bench(const PressureBenchOptions& options, std::FILE* out) {
  int ranks = 1, status = 0;
  MPI_Comm_size(PETSC_COMM_WORLD, &ranks);
  std::vector<Row> rows;
  for (long n : options.grid_cells)
    for (const std::string& solver : options.solvers) {
      const Row row = run_one(options, n, solver);
      char line[1024];
      if (!row.error.empty()) {
        status = 1;
        std::snprintf(line, sizeof line,
                      "{\"case\":\"pressure\",\"dim\":%ld,\"cells\":%ld,\"ranks\":%d,"
                      "\"solver\":\"%s\",\"error\":\"%s\"}\n",
                      options.dim, n, ranks, solver.c_str(), row.error.c_str());
      } else {
        std::snprintf(line, sizeof line,
                      "{\"case\":\"pressure\",\"dim\":%ld,\"cells\":%ld,\"ranks\":%d,"
                      "\"solver\":\"%s\",\"density_ratio\":%g,\"bubbles\":%ld,\"rtol\":%g,"
                      "\"setup_s\":%.4e,\"first_solve_s\":%.4e,\"first_iterations\":%ld,"
                      "\"first_relative_residual\":%.3e,\"reuse_solve_s\":%.4e,"
                      "\"reuse_iterations\":%ld,\"reuse_relative_residual\":%.3e}\n",
                      options.dim, n, ranks, solver.c_str(), options.density_ratio, options.bubbles,
                      options.rtol, row.setup, row.first_solve, row.first_iterations,
                      row.first_residual, row.reuse_solve, row.reuse_iterations,
                      row.reuse_residual);
      }
      emit(out, line);
      rows.push_back(row);
    }
  if (options.table) {
    emit(out, "# cells solver      set-up s  solve s (its)   reused solve s (its)\n");
    for (const Row& row : rows) {
      char line[256];
      if (row.error.empty())
        std::snprintf(line, sizeof line, "# %5ld %-10s %9.3f %8.3f (%3ld) %9.3f (%3ld)\n",
                      row.cells, row.solver.c_str(), row.setup, row.first_solve,
                      row.first_iterations, row.reuse_solve, row.reuse_iterations);
      else
        std::snprintf(line, sizeof line, "# %5ld %-10s failed: %s\n", row.cells, row.solver.c_str(),
                      row.error.c_str());
      emit(out, line);
    }
  }
  return status;
}

}  // namespace mlsls::bench

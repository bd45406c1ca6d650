// mlsls-bench advect: time per step of advect_velocity for each scheme and grid size.
#include "advect_bench.hpp"

#include <petscdmda.h>
#include <petsctime.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "bench_options.hpp"
#include "mlsls/core/error.hpp"
#include "mlsls/core/parameters.hpp"
#include "mlsls/flow/advect_velocity.hpp"
#include "mlsls/grid/grid.hpp"

namespace mlsls::bench {
namespace {

// The cellular flow u = (sin(pi x) cos(pi y), -cos(pi x) sin(pi y), 0) of the unit box:
// u.n = 0 on every wall.
void fill_cellular(const Grid& grid, Vec u) {
  const double pi = 3.14159265358979323846;
  PetscInt s[3] = {0, 0, 0}, m[3] = {1, 1, 1};
  MLSLS_CALL(DMDAGetCorners(grid.face_dm(), &s[0], &s[1], &s[2], &m[0], &m[1], &m[2]));
  if (grid.dim() == 2) s[2] = 0, m[2] = 1;
  MLSLS_CALL(VecSet(u, 0.0));
  PetscScalar* a = nullptr;
  MLSLS_CALL(VecGetArray(u, &a));
  long n = 0;
  for (PetscInt k = s[2]; k < s[2] + m[2]; ++k)
    for (PetscInt j = s[1]; j < s[1] + m[1]; ++j)
      for (PetscInt i = s[0]; i < s[0] + m[0]; ++i, ++n)
        for (int c = 0; c < std::min(grid.dim(), 2); ++c) {
          const std::array<double, 3> x = grid.face_centre(c, i, j, k);
          a[grid.dim() * n + c] = c == 0 ? std::sin(pi * x[0]) * std::cos(pi * x[1])
                                         : -std::cos(pi * x[0]) * std::sin(pi * x[1]);
        }
  MLSLS_CALL(VecRestoreArray(u, &a));
}

struct Row {
  long cells = 0;
  std::string scheme;
  double seconds_per_step = 0.0;  // largest over ranks
  double limited_fraction = 0.0;  // limited faces / faces, last step
};

Row run_one(const AdvectBenchOptions& options, long cells, const std::string& scheme) {
  Parameters p;
  p.dim = static_cast<PetscInt>(options.dim);
  const PetscInt n = static_cast<PetscInt>(cells);
  p.cells = {n, n, n};
  Grid grid(PETSC_COMM_WORLD, p);
  AdvectionParameters parameters;
  if (scheme == "semi_lagrangian")
    parameters.scheme = AdvectionScheme::semi_lagrangian;
  else if (scheme != "maccormack")
    throw InputError("mlsls-bench advect: unknown scheme '" + scheme +
                     "' (semi_lagrangian, maccormack)");
  Vec u = nullptr;
  MLSLS_CALL(DMCreateGlobalVector(grid.face_dm(), &u));
  fill_cellular(grid, u);
  const double dt = options.cfl * grid.h();  // max|u| = 1
  advect_velocity(grid, parameters, dt, u);  // untimed: first touch of the work vectors
  MLSLS_CALL(MPI_Barrier(grid.comm()));
  PetscLogDouble start = 0.0, end = 0.0;
  MLSLS_CALL(PetscTime(&start));
  AdvectionStats stats;
  for (long step = 0; step < options.steps; ++step)
    stats = advect_velocity(grid, parameters, dt, u);
  MLSLS_CALL(PetscTime(&end));
  Row row;
  row.cells = cells;
  row.scheme = scheme;
  row.seconds_per_step = (end - start) / static_cast<double>(std::max(1L, options.steps));
  MLSLS_CALL(
      MPI_Allreduce(MPI_IN_PLACE, &row.seconds_per_step, 1, MPI_DOUBLE, MPI_MAX, grid.comm()));
  row.limited_fraction = static_cast<double>(stats.limited_faces) /
                         (options.dim * std::pow(static_cast<double>(cells), options.dim));
  MLSLS_CALL(VecDestroy(&u));
  return row;
}

}  // namespace

bool parse_advect_bench_args(int argc, const char* const* argv, AdvectBenchOptions& options,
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
    } else if (key == "-schemes") {
      ok = parse_list(value, options.schemes);
    } else if (key == "-steps") {
      ok = parse_value(value, options.steps) && options.steps >= 1;
    } else if (key == "-cfl") {
      ok = parse_value(value, options.cfl) && options.cfl > 0 && options.cfl <= 3;
    } else if (key == "-table") {
      ok = parse_value(value, options.table);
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

int run_advect_bench(const AdvectBenchOptions& options, std::FILE* out) {
  int ranks = 1;
  MPI_Comm_size(PETSC_COMM_WORLD, &ranks);
  std::vector<Row> rows;
  for (long n : options.grid_cells)
    for (const std::string& scheme : options.schemes) {
      const Row row = run_one(options, n, scheme);
      char line[512];
      std::snprintf(line, sizeof line,
                    "{\"case\":\"advect\",\"dim\":%ld,\"cells\":%ld,\"ranks\":%d,"
                    "\"scheme\":\"%s\",\"cfl\":%g,\"steps\":%ld,\"s_per_step\":%.4e,"
                    "\"limited_fraction\":%.4e}\n",
                    options.dim, n, ranks, scheme.c_str(), options.cfl, options.steps,
                    row.seconds_per_step, row.limited_fraction);
      emit(out, line);
      rows.push_back(row);
    }
  if (options.table) {
    emit(out, "# cells scheme            s/step   limited\n");
    for (const Row& row : rows) {
      char line[256];
      std::snprintf(line, sizeof line, "# %5ld %-16s %8.4f  %.2e\n", row.cells, row.scheme.c_str(),
                    row.seconds_per_step, row.limited_fraction);
      emit(out, line);
    }
  }
  return 0;
}

}  // namespace mlsls::bench

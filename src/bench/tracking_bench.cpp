// `mlsls-bench tracking` (tracking_bench.hpp): each case is an ordinary run of the program,
// driven step by step so that the worst step's vacuum and overlap are seen, and measured
// against its exact shape with shape_error.hpp.
#include "tracking_bench.hpp"

#include <petscsys.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

#include "bench_options.hpp"
#include "mlsls/app/simulation.hpp"
#include "mlsls/core/error.hpp"
#include "mlsls/core/parameters.hpp"
#include "mlsls/scene/scene.hpp"
#include "mlsls/scene/shape_error.hpp"

namespace mlsls::bench {

namespace {

const char* const kCases[] = {"zalesak", "single_vortex", "enright", "four_regions", "regions"};

// Disks of the regions case: n = m^2 on an m x m lattice over [0.2, 0.8]^2 (spacing 0.6/m),
// radius 0.48/n, so that every n has the same total perimeter n 2 pi r = 0.96 pi. At n = 4
// (r 0.12) and n = 64 (r 0.0075) neighbours are 0.06 apart, and the lattice turns inside the
// inscribed circle of the unit square.
constexpr double kRegionsPerimeterRadius = 0.48;  // n r
constexpr long kRegionsDefaultCells = 512;
constexpr long kRegionsDefaultSteps = 20;

struct CaseRun {
  std::string name;
  std::string options;  // PETSc options of the run
  long disks = 0;       // regions case: disk count
};

struct Row {
  std::string name;
  int dim = 2;
  long cells = 0, steps = 0, regions = 0;
  double volume_change = 0.0, shape_error_over_h = NAN;
  long long worst_vacuum = 0, worst_overlap = 0, particles = 0;
  double advect = 0, to_grid = 0, to_particles = 0, output = 0, total = 0;  // s per step
};

std::string number(double value) {
  if (!std::isfinite(value)) return "null";
  char text[32];
  std::snprintf(text, sizeof text, "%.4e", value);
  return text;
}

std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += (c == '\n' ? ' ' : c);
  }
  return out + "\"";
}

// The exact shape of `primitive` at time t, where the prescribed velocity makes it known:
// solid rotation at any time (the primitive turned by omega t about the domain centre), the
// single vortex and Enright fields at multiples of their period T (back to the start).
std::optional<ExactShape> exact_shape_at(const Parameters& p, const Primitive& primitive,
                                         double t) {
  const int dim = static_cast<int>(p.dim);
  const double periods = t / p.vortex_period;
  const bool whole_periods = std::fabs(periods - std::round(periods)) < 1e-9;
  switch (p.prescribed_velocity) {
    case PrescribedVelocity::solid_rotation: {
      std::array<double, 3> centre;
      for (int d = 0; d < 3; ++d) centre[d] = 0.5 * (p.lower[d] + p.upper[d]);
      return rotated_shape(primitive, dim, centre, 2.0 * M_PI * periods);
    }
    case PrescribedVelocity::single_vortex:
    case PrescribedVelocity::enright_deformation:
      if (!whole_periods) return std::nullopt;
      break;
    case PrescribedVelocity::none:
      if (t != 0.0) return std::nullopt;
      break;
  }
  return ExactShape([primitive, dim](const std::array<double, 3>& x) {
    return primitive.signed_distance(x, dim);
  });
}

// Sum over the scene's regions of their symmetric difference with the exact shape at time t
// (NaN where it is not known).
double total_symmetric_difference(const Simulation& simulation, const Parameters& p,
                                  const Scene& scene, double t) {
  const int samples = p.dim == 2 ? 16 : 4;
  double total = 0.0;
  for (size_t i = 0; i < scene.primitives.size(); ++i) {
    const std::optional<ExactShape> exact = exact_shape_at(p, scene.primitives[i], t);
    if (!exact) return NAN;
    total +=
        symmetric_difference(simulation.grid(), simulation.chi(), simulation.level_sets()->view(),
                             static_cast<int>(i) + 1, *exact, samples);
  }
  return total;
}

// Sum over the scene's regions of their sharp areas (3D: volumes).
double total_sharp_volume(const Simulation& simulation, const Parameters& p, const Scene& scene) {
  double total = 0.0;
  for (size_t i = 0; i < scene.primitives.size(); ++i)
    total += sharp_volume(simulation.grid(), simulation.chi(), simulation.level_sets()->view(),
                          static_cast<int>(i) + 1, p.dim == 2 ? 16 : 4);
  return total;
}

// One case at one resolution: a JSON line on `out`, its row for the table.
void run_case(const CaseRun& run, int ranks, std::FILE* out, Row& row) {
  const double wall_start = MPI_Wtime();
  Parameters p;
  {
    ScopedOptions scope(run.options);
    read_parameters(PETSC_COMM_WORLD, p);
    require_no_unused_options();
  }
  if (!p.tracking.enabled) throw InputError("the case runs with -tracking off");
  const Scene scene = make_scene(p);
  const int dim = static_cast<int>(p.dim);
  if (run.disks > 0 && kRegionsPerimeterRadius / run.disks < 2 * cell_size(p, 0))
    throw InputError("regions: the radius " + std::to_string(kRegionsPerimeterRadius / run.disks) +
                     " of " + std::to_string(run.disks) +
                     " disks is under 2 cells at -grid_cells " + std::to_string(p.cells[0]) +
                     "; raise -grid_cells");
  double perimeter = 0.0;  // of the exact initial shape, Enright's L
  for (const Primitive& primitive : scene.primitives) perimeter += boundary_measure(primitive, dim);

  StdoutToStderr quiet;
  Simulation simulation(PETSC_COMM_WORLD, p);
  simulation.initialize();
  const std::vector<Region> initial = simulation.regions().rows();
  const double difference_t0 = total_symmetric_difference(simulation, p, scene, 0.0);
  const double sharp_t0 = total_sharp_volume(simulation, p, scene);
  long long worst_vacuum = 0, worst_overlap = 0, lost = 0, disagreeing = 0;
  simulation.run([&](Simulation& stepped) {  // its final output refreshes the region table
    const TrackingStats& s = stepped.tracking_stats();
    worst_vacuum = std::max(worst_vacuum, s.vacuum_cells);
    worst_overlap = std::max(worst_overlap, s.overlap_cells);
    lost += s.lost;
    disagreeing += s.disagreeing;
  });
  const std::vector<Region>& final_rows = simulation.regions().rows();
  // Each scene region's volume now: its own and that of the pieces split from it (paper
  // 4.2.4), wherever they went.
  std::vector<double> descendants(initial.size(), 0.0);
  for (size_t r = 0; r < final_rows.size(); ++r) {
    PetscInt ancestor = static_cast<PetscInt>(r);
    while (final_rows[ancestor].parent >= 0) ancestor = final_rows[ancestor].parent;
    if (static_cast<size_t>(ancestor) < descendants.size())
      descendants[ancestor] += final_rows[r].volume;
  }
  double initial_volume = 0.0, final_volume = 0.0, worst_region_change = 0.0;
  for (size_t r = 1; r < initial.size(); ++r) {
    initial_volume += initial[r].volume;
    final_volume += descendants[r];
    worst_region_change =
        std::max(worst_region_change, std::fabs(descendants[r] / initial[r].volume - 1.0));
  }
  const double difference = total_symmetric_difference(simulation, p, scene, simulation.time());
  const double sharp_change = total_sharp_volume(simulation, p, scene) / sharp_t0 - 1.0;
  const StageTimes seconds = simulation.stage_times();
  const double steps = static_cast<double>(std::max<PetscInt>(1, simulation.step_index()));
  const double h = simulation.grid().h();

  row.name = run.name + (run.disks ? "_" + std::to_string(run.disks) : "");
  row.dim = dim;
  row.cells = static_cast<long>(p.cells[0]);
  row.steps = static_cast<long>(simulation.step_index());
  row.regions = static_cast<long>(scene.primitives.size());
  row.volume_change = final_volume / initial_volume - 1.0;
  row.shape_error_over_h = difference / perimeter / h;
  row.worst_vacuum = worst_vacuum;
  row.worst_overlap = worst_overlap;
  row.particles = simulation.tracking_stats().particles;
  row.advect = seconds.advect_particles / steps;
  row.to_grid = seconds.particles_to_grid / steps;
  row.to_particles = seconds.grid_to_particles / steps;
  row.output = seconds.write_output / steps;
  row.total = (seconds.step + seconds.write_output) / steps;

  std::ostringstream line;
  line << "{\"case\":" << quoted(run.name) << ",\"dim\":" << dim << ",\"cells\":" << row.cells
       << ",\"h\":" << number(h) << ",\"ranks\":" << ranks << ",\"regions\":" << row.regions
       << ",\"steps\":" << row.steps << ",\"time\":" << number(simulation.time())
       << ",\"end_time\":" << number(p.end_time)
       << ",\"volume_change\":" << number(row.volume_change)
       << ",\"worst_region_volume_change\":" << number(worst_region_change)
       << ",\"sharp_volume_change\":" << number(sharp_change)
       << ",\"symmetric_difference\":" << number(difference)
       << ",\"perimeter\":" << number(perimeter)
       << ",\"l1_shape_error\":" << number(difference / perimeter)
       << ",\"l1_shape_error_over_h\":" << number(row.shape_error_over_h)
       << ",\"l1_shape_error_t0_over_h\":" << number(difference_t0 / perimeter / h)
       << ",\"worst_vacuum\":" << worst_vacuum << ",\"worst_overlap\":" << worst_overlap
       << ",\"lost\":" << lost << ",\"disagreeing\":" << disagreeing
       << ",\"particles\":" << row.particles
       << ",\"s_per_step\":{\"prescribed_velocity\":" << number(seconds.prescribed_velocity / steps)
       << ",\"advect_particles\":" << number(row.advect)
       << ",\"particles_to_grid\":" << number(row.to_grid)
       << ",\"grid_to_particles\":" << number(row.to_particles)
       << ",\"write_output\":" << number(row.output) << ",\"total\":" << number(row.total)
       << "},\"wall_s\":" << number(MPI_Wtime() - wall_start) << "}\n";
  emit(out, line.str());
}

// The -scene_spheres list of the regions case for n = m^2 disks.
std::string lattice_of_disks(long n) {
  const long m = std::lround(std::sqrt(static_cast<double>(n)));
  const double spacing = 0.6 / m, radius = kRegionsPerimeterRadius / n;
  std::ostringstream spheres;
  spheres.precision(10);
  for (long j = 0; j < m; ++j)
    for (long i = 0; i < m; ++i)
      spheres << (i || j ? "," : "") << 0.2 + (i + 0.5) * spacing << ","
              << 0.2 + (j + 0.5) * spacing << "," << radius;
  return spheres.str();
}

}  // namespace

bool parse_tracking_bench_args(int argc, const char* const* argv, TrackingBenchOptions& options,
                               std::string& error) {
  const bool parsed = parse_key_values(argc, argv, error, [&](const std::string& key,
                                                              const std::string& value, bool& ok) {
    if (key == "cases") {
      ok = parse_list(value, options.cases);
    } else if (key == "grid_cells") {
      ok = parse_list(value, options.grid_cells);
    } else if (key == "max_steps") {
      ok = parse_value(value, options.max_steps) && options.max_steps >= 0;
    } else if (key == "end_time") {
      ok = parse_value(value, options.end_time) && options.end_time > 0;
    } else if (key == "output_every") {
      ok = parse_value(value, options.output_every) && options.output_every >= 0;
    } else if (key == "region_counts") {
      ok = parse_list(value, options.region_counts);
    } else {
      return parse_shared_key(key, value, options.inputs, options.output_dir, options.table, ok);
    }
    return true;
  });
  if (!parsed) return false;
  for (const std::string& name : options.cases)
    if (std::find(std::begin(kCases), std::end(kCases), name) == std::end(kCases)) {
      error = "unknown case '" + name +
              "' in -cases (zalesak, single_vortex, enright, four_regions, regions)";
      return false;
    }
  for (long cells : options.grid_cells)
    if (cells < 4) {
      error = "-grid_cells: need at least 4 cells per direction";
      return false;
    }
  for (long n : options.region_counts) {
    const long m = std::lround(std::sqrt(static_cast<double>(n)));
    if (n < 1 || m * m != n) {
      error = "-region_counts: each count must be a square number (4, 16, 64, ...), got " +
              std::to_string(n);
      return false;
    }
  }
  return true;
}

int run_tracking_bench(const TrackingBenchOptions& options, std::FILE* out) {
  int ranks = 1;
  MPI_Comm_size(PETSC_COMM_WORLD, &ranks);
  std::vector<CaseRun> runs;
  const std::vector<long> own_cells = {0};  // 0: the input's resolution
  for (const std::string& name : options.cases) {
    const std::vector<long>& resolutions =
        options.grid_cells.empty()
            ? (name == "regions" ? std::vector<long>{kRegionsDefaultCells} : own_cells)
            : options.grid_cells;
    for (long cells : resolutions) {
      std::vector<long> disks = {0};
      if (name == "regions") disks = options.region_counts;
      for (long n : disks) {
        CaseRun run;
        run.name = name;
        run.disks = n;
        std::ostringstream o;
        if (name == "regions") {
          o << "-dim 2 -scene primitives -scene_spheres " << lattice_of_disks(n)
            << " -prescribed_velocity solid_rotation -vortex_period 6.283185307179586"
            << " -end_time 6.283185307179586 -cfl 0.5 -max_dt 1 -output_every 0";
          if (options.max_steps < 0) o << " -max_steps " << kRegionsDefaultSteps;
        } else {
          const std::string file = name == "enright" ? "enright_3d" : name;
          o << "-options_file " << options.inputs << "/" << file << ".opts";
        }
        if (cells > 0) o << " -grid_cells " << cells;
        if (options.max_steps >= 0) o << " -max_steps " << options.max_steps;
        if (options.end_time > 0) o << " -end_time " << options.end_time;
        if (options.output_every >= 0) o << " -output_every " << options.output_every;
        o << " -output_dir " << options.output_dir << "/" << name
          << (n ? "_" + std::to_string(n) : "") << "_"
          << (cells > 0 ? std::to_string(cells) : "input");
        run.options = o.str();
        runs.push_back(run);
      }
    }
  }
  std::vector<Row> rows;
  int status = 0;
  for (const CaseRun& run : runs) {
    Row row;
    try {
      run_case(run, ranks, out, row);
      rows.push_back(row);
    } catch (const std::runtime_error& e) {
      // Input errors (options, scene) and failed steps (RunError: a NaN, found by a global
      // norm) are found alike on every rank; a PETSc failure may not be, and aborts.
      if (dynamic_cast<const PetscFailure*>(&e)) throw;
      emit(out, "{\"case\":" + quoted(run.name) + ",\"options\":" + quoted(run.options) +
                    ",\"error\":" + quoted(e.what()) + "}\n");
      status = 1;
    }
  }
  if (options.table) {
    char text[512];
    std::snprintf(text, sizeof text,
                  "# %-16s %3s %5s %5s %6s %11s %10s %6s %7s %9s | s/step: %9s %9s %9s %9s %9s\n",
                  "case", "dim", "cells", "ranks", "steps", "dV/V", "L1/h", "vacuum", "overlap",
                  "particles", "advect", "p2g", "g2p", "output", "total");
    emit(out, text);
    for (const Row& r : rows) {
      std::snprintf(text, sizeof text,
                    "# %-16s %3d %5ld %5d %6ld %11.3e %10s %6lld %7lld %9lld | s/step: %9.3e "
                    "%9.3e %9.3e %9.3e %9.3e\n",
                    r.name.c_str(), r.dim, r.cells, ranks, r.steps, r.volume_change,
                    number(r.shape_error_over_h).c_str(), r.worst_vacuum, r.worst_overlap,
                    r.particles, r.advect, r.to_grid, r.to_particles, r.output, r.total);
      emit(out, text);
    }
  }
  return status;
}

}  // namespace mlsls::bench

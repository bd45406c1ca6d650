// `mlsls-bench rising_bubble` (rising_bubble_bench.hpp): each run is an ordinary run of the
// input file, stepped here so that the gas body (Simulation::gas_body, bubble.csv's row) is
// measured after every step.
#include "rising_bubble_bench.hpp"

#include <petscsys.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "bench_json.hpp"
#include "bench_options.hpp"
#include "mlsls/app/simulation.hpp"
#include "mlsls/core/error.hpp"
#include "mlsls/core/parameters.hpp"

namespace mlsls::bench {
namespace {

// Hysing et al. (2009): the finest-grid values (VALIDATION.md). Case 2's rise velocity has
// two maxima; the reference is the first (t 0.73), sought before t = 1.5, ahead of the second
// (t ~ 2) and of the skirt's breakup, where the reference codes part.
struct Reference {
  double c_min, t_c_min;  // case 2 has no agreed circularity minimum: NaN
  double v_max, t_v_max;
  double y_end;
  double v_window;  // s: V_max is the largest rise velocity up to this time
};
Reference reference_of(long which) {
  if (which == 1) return {0.9013, 1.9041, 0.2417, 0.9213, 1.0813, INFINITY};
  return {NAN, NAN, 0.2524, 0.7332, 1.1380, 1.5};
}

struct Result {
  long which = 0, n = 0, steps = 0;
  double h = 0;
  double c_min = INFINITY, t_c_min = 0, v_max = -INFINITY, t_v_max = 0, y_end = 0;
  double volume_drift = 0;
  double s_per_step = 0, wall = 0;
};

double relative(double value, double reference) { return value / reference - 1.0; }

Result run_case(long which, long n, const RisingBubbleBenchOptions& options, int ranks,
                std::FILE* out) {
  const double wall_start = MPI_Wtime();
  std::ostringstream o;
  o << "-options_file " << options.inputs << "/rising_bubble_case" << which << ".opts"
    << " -grid_cells " << n << "," << 2 * n << " -end_time " << options.end_time
    << " -bubble_csv 0 -output_every 0 -output_dir " << options.output_dir << "/case" << which
    << "_" << n << " " << options.case_options;
  Parameters p;
  {
    ScopedOptions scope(o.str());
    read_parameters(PETSC_COMM_WORLD, p);
    require_no_unused_options();
  }
  if (p.dim != 2) throw InputError("rising_bubble: the inputs are 2D");
  StdoutToStderr quiet;
  Simulation simulation(PETSC_COMM_WORLD, p);
  simulation.initialize();
  Result r;
  r.which = which;
  r.n = n;
  r.h = simulation.grid().h();
  const Reference ref = reference_of(which);
  const double volume0 = simulation.gas_body().volume;
  double y = 0, volume = volume0;
  simulation.run([&](Simulation& s) {
    const GasBody body = s.gas_body();
    if (body.circularity < r.c_min) r.c_min = body.circularity, r.t_c_min = s.time();
    if (body.velocity[1] > r.v_max && s.time() <= ref.v_window)
      r.v_max = body.velocity[1], r.t_v_max = s.time();
    y = body.centroid[1];
    volume = body.volume;
  });
  r.steps = static_cast<long>(simulation.step_index());
  r.y_end = y;
  r.volume_drift = volume / volume0 - 1.0;
  const StageTimes seconds = simulation.stage_times();
  const double steps = static_cast<double>(std::max<long>(1, r.steps));
  r.s_per_step = seconds.step / steps;
  r.wall = MPI_Wtime() - wall_start;
  std::ostringstream line;
  line << "{\"case\":\"rising_bubble_" << which << "\",\"h\":" << json_number(r.h) << ",\"cells\":["
       << n << "," << 2 * n << "],\"ranks\":" << ranks << ",\"steps\":" << r.steps
       << ",\"end_time\":" << json_number(simulation.time())
       << ",\"c_min\":" << json_number(r.c_min) << ",\"t_c_min\":" << json_number(r.t_c_min)
       << ",\"c_min_error\":" << json_number(relative(r.c_min, ref.c_min))
       << ",\"v_max\":" << json_number(r.v_max) << ",\"t_v_max\":" << json_number(r.t_v_max)
       << ",\"v_max_error\":" << json_number(relative(r.v_max, ref.v_max))
       << ",\"t_v_max_error\":" << json_number(r.t_v_max - ref.t_v_max)
       << ",\"y_end\":" << json_number(r.y_end)
       << ",\"y_end_error\":" << json_number(relative(r.y_end, ref.y_end))
       << ",\"gas_volume_drift\":" << json_number(r.volume_drift)
       << ",\"reference\":{\"c_min\":" << json_number(ref.c_min)
       << ",\"t_c_min\":" << json_number(ref.t_c_min) << ",\"v_max\":" << json_number(ref.v_max)
       << ",\"t_v_max\":" << json_number(ref.t_v_max) << ",\"y_end\":" << json_number(ref.y_end)
       << "}," << stage_seconds_json(seconds, steps) << ",\"wall_s\":" << json_number(r.wall)
       << "}\n";
  emit(out, line.str());
  return r;
}

}  // namespace

bool parse_rising_bubble_bench_args(int argc, const char* const* argv,
                                    RisingBubbleBenchOptions& options, std::string& error) {
  return parse_key_values(argc, argv, error, [&](const std::string& key, const std::string& value,
                                                 bool& ok) {
    if (key == "cases") {
      ok = parse_list(value, options.cases);
      for (long c : options.cases) ok &= c == 1 || c == 2;
    } else if (key == "resolutions") {
      ok = parse_list(value, options.resolutions);
      for (long n : options.resolutions) ok &= n >= 8;
    } else if (key == "case_options") {
      options.case_options = value;
    } else if (key == "end_time") {
      ok = parse_value(value, options.end_time) && options.end_time > 0;
    } else {
      return parse_shared_key(key, value, options.inputs, options.output_dir, options.table, ok);
    }
    return true;
  });
}

int run_rising_bubble_bench(const RisingBubbleBenchOptions& options, std::FILE* out) {
  int ranks = 1;
  MPI_Comm_size(PETSC_COMM_WORLD, &ranks);
  int status = 0;
  std::vector<Result> results;
  for (long which : options.cases) {
    std::vector<Result> runs;
    for (long n : options.resolutions) {
      try {
        runs.push_back(run_case(which, n, options, ranks, out));
      } catch (const std::runtime_error& e) {
        if (dynamic_cast<const PetscFailure*>(&e)) throw;
        std::ostringstream line;
        line << "{\"case\":\"rising_bubble_" << which << "\",\"cells_per_unit\":" << n
             << ",\"error\":\"" << e.what() << "\"}\n";
        emit(out, line.str());
        status = 1;
      }
    }
    // Convergence: error(h) / error(h / 2) for each quantity, successive resolutions.
    const Reference ref = reference_of(which);
    std::ostringstream line;
    line << "{\"case\":\"rising_bubble_" << which << "\",\"convergence\":[";
    for (size_t k = 1; k < runs.size(); ++k) {
      const Result &a = runs[k - 1], &b = runs[k];
      auto ratio = [](double coarse, double fine) { return std::fabs(coarse / fine); };
      line << (k > 1 ? "," : "") << "{\"h\":" << json_number(a.h)
           << ",\"h_fine\":" << json_number(b.h) << ",\"c_min_ratio\":"
           << json_number(ratio(relative(a.c_min, ref.c_min), relative(b.c_min, ref.c_min)))
           << ",\"v_max_ratio\":"
           << json_number(ratio(relative(a.v_max, ref.v_max), relative(b.v_max, ref.v_max)))
           << ",\"y_end_ratio\":"
           << json_number(ratio(relative(a.y_end, ref.y_end), relative(b.y_end, ref.y_end))) << "}";
    }
    line << "]}\n";
    emit(out, line.str());
    results.insert(results.end(), runs.begin(), runs.end());
  }
  if (options.table) {
    char text[512];
    std::snprintf(text, sizeof text,
                  "# %-6s %8s %6s %8s %8s %8s %8s %8s %8s %8s %8s | %9s %8s\n", "case", "h",
                  "steps", "c_min", "err", "V_max", "err", "t(Vmax)", "y_c(T)", "err", "dV/V",
                  "s/step", "wall_s");
    emit(out, text);
    for (const Result& r : results) {
      const Reference ref = reference_of(r.which);
      std::snprintf(text, sizeof text,
                    "# %-6ld %8.5f %6ld %8.5f %7.2f%% %8.5f %7.2f%% %8.4f %8.5f %7.2f%% %7.3f%% | "
                    "%9.3e %8.1f\n",
                    r.which, r.h, r.steps, r.c_min, 100 * relative(r.c_min, ref.c_min), r.v_max,
                    100 * relative(r.v_max, ref.v_max), r.t_v_max, r.y_end,
                    100 * relative(r.y_end, ref.y_end), 100 * r.volume_drift, r.s_per_step,
                    r.wall);
      emit(out, text);
    }
  }
  return status;
}

}  // namespace mlsls::bench

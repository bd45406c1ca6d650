// `mlsls-bench foam` (foam_bench.hpp).
#include "foam_bench.hpp"

#include <petscsys.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "bench_json.hpp"
#include "bench_options.hpp"
#include "mlsls/app/foam_equilibria.hpp"
#include "mlsls/core/error.hpp"
#include "mlsls/core/parameters.hpp"

namespace mlsls::bench {
namespace {

struct Result {
  std::string which;
  long n = 0, steps = 0;
  double angle_error = 0, wall_error = NAN, volume_drift = 0, seconds = 0;
  std::array<double, 3> kappa = {NAN, NAN, NAN};
};

Result run_case(const std::string& which, long n, const FoamBenchOptions& options, int ranks,
                std::FILE* out) {
  std::ostringstream base;
  const bool three_d = options.dim == 3;
  if (which == "plateau") {
    base << "-options_file " << options.inputs << "/four_bubbles_" << options.dim << "d.opts -flow"
         << " -grid_cells " << n;
  } else {
    base << "-options_file " << options.inputs << "/validation/double_bubble_" << options.dim
         << "d.opts -scene_double_bubble " << (which == "double_unequal" ? "0.2,0.1" : "0.15,0.15")
         << " -grid_cells ";
    if (three_d)  // the input file's box, 0.75 x 0.5 x 0.5 m, at h = 1/n
      base << 3 * n / 4 << "," << n / 2 << "," << n / 2;
    else
      base << n;
  }
  base << " -output_every 0 -output_dir " << options.output_dir << "/" << which << "_"
       << options.dim << "d_" << n << " " << options.case_options << " ";
  const CaseParameters make = [&](const std::string& extra) {
    ScopedOptions scope(base.str() + extra);
    Parameters p;
    read_parameters(PETSC_COMM_WORLD, p);
    require_no_unused_options();
    return p;
  };
  StdoutToStderr quiet;
  const SettledFoam foam = which == "plateau" ? settle_four_bubbles(make, options.times)
                                              : settle_double_bubble(make, options.times);
  Result r;
  r.which = which;
  r.n = n;
  r.steps = foam.steps;
  r.seconds = foam.seconds;
  r.angle_error = three_d ? foam.borders.worst_error() : foam.junctions.worst_error();
  r.volume_drift = foam.worst_volume_drift;
  if (which != "plateau") {
    r.kappa = foam.kappa;
    r.wall_error = which == "double_unequal" ? (r.kappa[1] - r.kappa[0]) / r.kappa[2] - 1.0
                                             : r.kappa[2] / r.kappa[0];
  }
  std::ostringstream line;
  line << "{\"case\":\"foam_" << which << "\",\"h\":" << json_number(foam.h) << ",\"cells\":" << n
       << ",\"ranks\":" << ranks << ",\"steps\":" << r.steps << ",\"dim\":" << options.dim
       << ",\"junctions\":"
       << (three_d ? foam.borders.entries().size() : foam.junctions.entries().size())
       << ",\"samples\":" << (three_d ? foam.borders.snapshots() : foam.junctions.samples())
       << ",\"worst_angle_error\":" << json_number(r.angle_error) << ",\"angles\":[";
  std::vector<double> angles;  // each junction's (3D: border's) mean angles
  for (const JunctionAverage::Entry& e : foam.junctions.entries())
    for (int k = 0; k < 3; ++k) angles.push_back(e.mean_angle(k));
  for (const auto& [regions, e] : foam.borders.entries())
    for (int k = 0; k < 3; ++k) angles.push_back(e.mean_angle(k));
  for (size_t a = 0; a < angles.size(); ++a) line << (a ? "," : "") << json_number(angles[a]);
  line << "],\"kappa\":[" << json_number(r.kappa[0]) << "," << json_number(r.kappa[1]) << ","
       << json_number(r.kappa[2]) << "],\"wall_error\":" << json_number(r.wall_error)
       << ",\"volume_drift\":" << json_number(r.volume_drift)
       << ",\"s_per_step\":" << json_number(r.seconds / std::max<long>(1, r.steps))
       << ",\"wall_s\":" << json_number(r.seconds) << "}\n";
  emit(out, line.str());
  return r;
}

}  // namespace

bool parse_foam_bench_args(int argc, const char* const* argv, FoamBenchOptions& options,
                           std::string& error) {
  const bool parsed = parse_key_values(argc, argv, error, [&](const std::string& key,
                                                               const std::string& value, bool& ok) {
    if (key == "cases") {
      ok = parse_list(value, options.cases);
      for (const std::string& c : options.cases)
        ok &= c == "plateau" || c == "double_unequal" || c == "double_equal";
    } else if (key == "resolutions") {
      ok = parse_list(value, options.resolutions);
      for (long n : options.resolutions) ok &= n >= 16;
    } else if (key == "dim") {
      ok = parse_value(value, options.dim) && (options.dim == 2 || options.dim == 3);
    } else if (key == "case_options") {
      options.case_options = value;
    } else if (key == "settling_viscosity") {
      ok = parse_value(value, options.times.settling_viscosity) &&
           options.times.settling_viscosity >= 0.0;
    } else if (key == "average_from") {
      ok = parse_value(value, options.times.average) && options.times.average >= 0.0;
    } else if (key == "end_time") {
      ok = parse_value(value, options.times.end);  // checked against the collision below
    } else if (key == "sample_every") {
      ok = parse_value(value, options.times.sample_every) && options.times.sample_every >= 1;
    } else {
      return parse_shared_key(key, value, options.inputs, options.output_dir, options.table, ok);
    }
    return true;
  });
  if (!parsed) return false;
  if (options.times.average >= options.times.end || options.times.collide >= options.times.end) {
    error = "-average_from and the collision (t = 1 s) must come before -end_time";
    return false;
  }
  for (long n : options.resolutions)
    if (options.dim == 3 && n % 4 != 0) {  // the 3D double bubble's box is 3/4 x 1/2 x 1/2 m
      error = "-resolutions: 3D takes multiples of 4, got " + std::to_string(n);
      return false;
    }
  return true;
}

int run_foam_bench(const FoamBenchOptions& options, std::FILE* out) {
  int ranks = 1;
  MPI_Comm_size(PETSC_COMM_WORLD, &ranks);
  int status = 0;
  std::vector<Result> results;
  for (const std::string& which : options.cases)
    for (long n : options.resolutions) {
      try {
        results.push_back(run_case(which, n, options, ranks, out));
      } catch (const std::runtime_error& e) {
        if (dynamic_cast<const PetscFailure*>(&e)) throw;
        emit(out, "{\"case\":\"foam_" + which + "\",\"cells\":" + std::to_string(n) +
                      ",\"error\":\"" + e.what() + "\"}\n");
        status = 1;
      }
    }
  if (options.table) {
    char text[256];
    std::snprintf(text, sizeof text, "# %-15s %5s %6s %10s %10s %8s | %9s %8s\n", "case", "cells",
                  "steps", "angle_err", "wall_err", "dV/V", "s/step", "wall_s");
    emit(out, text);
    for (const Result& r : results) {
      std::snprintf(text, sizeof text, "# %-15s %5ld %6ld %9.2f%% %9.2f%% %7.3f%% | %9.3e %8.1f\n",
                    r.which.c_str(), r.n, r.steps, 100 * r.angle_error, 100 * r.wall_error,
                    100 * r.volume_drift, r.seconds / std::max<long>(1, r.steps), r.seconds);
      emit(out, text);
    }
  }
  return status;
}

}  // namespace mlsls::bench

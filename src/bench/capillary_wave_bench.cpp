// `mlsls-bench capillary_wave` (capillary_wave_bench.hpp): each run is an ordinary run of the
// input file at 2 n cells across its two wavelengths, stepped here so that the wave's mode is
// read after every step (the step is constant, so the samples are even in time, as Basilisk's).
#include "capillary_wave_bench.hpp"

#include <petscsys.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "bench_json.hpp"
#include "bench_options.hpp"
#include "mlsls/app/simulation.hpp"
#include "mlsls/core/error.hpp"
#include "mlsls/core/parameters.hpp"
#include "mlsls/scene/capillary_wave.hpp"

namespace mlsls::bench {
namespace {

// Basilisk's RMS errors (src/test/capwave.c, VALIDATION.md) at 8, 16 and 32 points per
// wavelength; NaN elsewhere.
double basilisk_rms(long points) {
  if (points == 8) return 0.139;
  if (points == 16) return 0.024;
  if (points == 32) return 0.0069;
  return NAN;
}

struct Result {
  long points = 0, steps = 0;
  double rms = 0, s_per_step = 0, wall = 0;
};

Result run_case(long points, const CapillaryWaveBenchOptions& options, int ranks, std::FILE* out) {
  const double wall_start = MPI_Wtime();
  const double a0 = 0.01, k = 2.0 * M_PI;  // the input's wave (wavelength 1)
  std::ostringstream o;
  o << "-options_file " << options.inputs << "/capillary_wave_viscous_2d.opts -grid_cells "
    << 2 * points << " -output_every 0 -output_dir " << options.output_dir << "/ppw_" << points
    << " " << options.case_options;
  Parameters p;
  {
    ScopedOptions scope(o.str());
    read_parameters(PETSC_COMM_WORLD, p);
    require_no_unused_options();
  }
  StdoutToStderr quiet;
  Simulation simulation(PETSC_COMM_WORLD, p);
  simulation.initialize();
  long liquid = -1;
  for (const Region& r : simulation.regions().rows())
    if (r.phase == Phase::liquid) liquid = r.id;
  if (liquid < 0) throw InputError("capillary_wave: the input has no liquid region");
  const CapillaryWave exact{k, p.liquid_viscosity / p.liquid_density, p.surface_tension,
                            p.liquid_density, p.gas_density};
  CapillaryWaveError error(exact, liquid, a0);
  simulation.run([&](Simulation& s) { error.sample(s.grid(), s.chi(), s.phi(), s.time()); });
  Result r;
  r.points = points;
  r.steps = static_cast<long>(simulation.step_index());
  r.rms = error.rms();
  const StageTimes seconds = simulation.stage_times();
  const double steps = static_cast<double>(std::max<long>(1, r.steps));
  r.s_per_step = seconds.step / steps;
  r.wall = MPI_Wtime() - wall_start;
  std::ostringstream line;
  line << "{\"case\":\"capillary_wave_viscous\",\"points_per_wavelength\":" << points
       << ",\"cells\":[" << 2 * points << "," << 2 * points << "],\"ranks\":" << ranks
       << ",\"steps\":" << r.steps << ",\"end_time\":" << json_number(simulation.time())
       << ",\"rms_error\":" << json_number(r.rms)
       << ",\"basilisk_rms_error\":" << json_number(basilisk_rms(points)) << ","
       << stage_seconds_json(seconds, steps) << ",\"wall_s\":" << json_number(r.wall) << "}\n";
  emit(out, line.str());
  return r;
}

}  // namespace

bool parse_capillary_wave_bench_args(int argc, const char* const* argv,
                                     CapillaryWaveBenchOptions& options, std::string& error) {
  return parse_key_values(argc, argv, error,
                          [&](const std::string& key, const std::string& value, bool& ok) {
                            if (key == "resolutions") {
                              ok = parse_list(value, options.resolutions);
                              for (long n : options.resolutions) ok &= n >= 4;
                            } else if (key == "case_options") {
                              options.case_options = value;
                            } else {
                              return parse_shared_key(key, value, options.inputs,
                                                      options.output_dir, options.table, ok);
                            }
                            return true;
                          });
}

int run_capillary_wave_bench(const CapillaryWaveBenchOptions& options, std::FILE* out) {
  int ranks = 1;
  MPI_Comm_size(PETSC_COMM_WORLD, &ranks);
  int status = 0;
  std::vector<Result> results;
  for (long points : options.resolutions) {
    try {
      results.push_back(run_case(points, options, ranks, out));
    } catch (const std::runtime_error& e) {
      if (dynamic_cast<const PetscFailure*>(&e)) throw;
      std::ostringstream line;
      line << "{\"case\":\"capillary_wave_viscous\",\"points_per_wavelength\":" << points
           << ",\"error\":\"" << e.what() << "\"}\n";
      emit(out, line.str());
      status = 1;
    }
  }
  if (options.table) {
    char text[256];
    std::snprintf(text, sizeof text, "# %6s %6s %10s %10s | %9s %8s\n", "ppw", "steps", "rms/a0",
                  "Basilisk", "s/step", "wall_s");
    emit(out, text);
    for (const Result& r : results) {
      std::snprintf(text, sizeof text, "# %6ld %6ld %10.4f %10.4f | %9.3e %8.1f\n", r.points,
                    r.steps, r.rms, basilisk_rms(r.points), r.s_per_step, r.wall);
      emit(out, text);
    }
  }
  return status;
}

}  // namespace mlsls::bench

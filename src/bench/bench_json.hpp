// The JSON pieces that the flow benchmarks' lines share.
#pragma once

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

#include "mlsls/app/simulation.hpp"

namespace mlsls::bench {

// A number as JSON: %.6e, null where it is not finite.
inline std::string json_number(double value) {
  if (!std::isfinite(value)) return "null";
  char text[32];
  std::snprintf(text, sizeof text, "%.6e", value);
  return text;
}

// "s_per_step":{...}: each flow stage's seconds over `steps` steps, and the whole step's.
inline std::string stage_seconds_json(const StageTimes& seconds, double steps) {
  std::ostringstream o;
  o << "\"s_per_step\":{\"advect_particles\":" << json_number(seconds.advect_particles / steps)
    << ",\"particles_to_grid\":" << json_number(seconds.particles_to_grid / steps)
    << ",\"grid_to_particles\":" << json_number(seconds.grid_to_particles / steps)
    << ",\"advect_velocity\":" << json_number(seconds.advect_velocity / steps)
    << ",\"viscosity\":" << json_number(seconds.viscosity / steps)
    << ",\"projection\":" << json_number(seconds.projection / steps)
    << ",\"step\":" << json_number(seconds.step / steps) << "}";
  return o.str();
}

}  // namespace mlsls::bench

// Sphere lists from CSV files and the random bubble pack.
#include "mlsls/scene/primitives.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

#include "mlsls/core/error.hpp"

namespace mlsls {

namespace {

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

bool parse_number(const std::string& text, double& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  value = std::strtod(text.c_str(), &end);
  return errno == 0 && end == text.c_str() + text.size() && std::isfinite(value);
}

}  // namespace

std::vector<Primitive> read_sphere_file(const std::string& path, int dim, Phase default_phase) {
  std::ifstream in(path);
  if (!in)
    throw InputError("-scene_sphere_file: cannot open '" + path + "': " + std::strerror(errno) +
                     " (a relative path is looked up from the working directory, then beside "
                     "each -options_file)");
  std::vector<Primitive> spheres;
  std::string line;
  int line_number = 0;
  bool seen_data = false;
  while (std::getline(in, line)) {
    ++line_number;
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    line = trim(line);
    if (line.empty()) continue;
    std::vector<std::string> fields;
    std::stringstream stream(line);
    std::string field;
    while (std::getline(stream, field, ',')) fields.push_back(trim(field));
    const std::string where = path + ":" + std::to_string(line_number) + ": ";
    double first = 0.0;
    if (!seen_data && !parse_number(fields[0], first)) {
      seen_data = true;  // a header line of column names
      continue;
    }
    seen_data = true;
    const size_t base = static_cast<size_t>(dim) + 1;
    if (fields.size() != base && fields.size() != base + 1 &&
        fields.size() != base + 1 + static_cast<size_t>(dim))
      throw InputError(where + "expected " + std::to_string(base) + ", " +
                       std::to_string(base + 1) + " or " + std::to_string(base + 1 + dim) +
                       " fields (x,y" + (dim == 3 ? ",z" : "") + ",r[,phase[,velocity]]), got " +
                       std::to_string(fields.size()));
    Primitive s;
    s.kind = Primitive::Kind::sphere;
    s.phase = default_phase;
    s.label = "sphere on " + path + ":" + std::to_string(line_number);
    auto number = [&](size_t index) {
      double value = 0.0;
      if (!parse_number(fields[index], value))
        throw InputError(where + "field " + std::to_string(index + 1) + " '" + fields[index] +
                         "' is not a number");
      return value;
    };
    for (int d = 0; d < dim; ++d) s.centre[d] = number(d);
    s.radius = number(dim);
    if (!(s.radius > 0)) throw InputError(where + "radius must be positive");
    if (fields.size() > base) {
      if (fields[base] == "gas")
        s.phase = Phase::gas;
      else if (fields[base] == "liquid")
        s.phase = Phase::liquid;
      else
        throw InputError(where + "phase '" + fields[base] + "' is neither gas nor liquid");
      for (int d = 0; d < dim && fields.size() > base + 1; ++d)
        s.velocity[d] = number(base + 1 + d);
    }
    spheres.push_back(s);
  }
  if (in.bad()) throw InputError("-scene_sphere_file: error reading '" + path + "'");
  if (spheres.empty()) throw InputError("-scene_sphere_file: '" + path + "' lists no sphere");
  return spheres;
}

std::vector<Primitive> random_pack(int dim, long count, unsigned long long seed, double radius_min,
                                   double radius_max, double gap,
                                   const std::array<double, 3>& lower,
                                   const std::array<double, 3>& upper, Phase phase) {
  // mt19937_64 is fully specified by the standard; converting its output ourselves (53 bits)
  // keeps the pack identical on every platform and compiler.
  std::mt19937_64 engine(seed);
  auto uniform = [&](double a, double b) {
    return a + (b - a) * static_cast<double>(engine() >> 11) * 0x1.0p-53;
  };
  // Buckets of accepted centres, one bucket per largest diameter plus gap.
  const double bucket = 2.0 * radius_max + gap;
  std::array<int, 3> n = {1, 1, 1};
  for (int d = 0; d < dim; ++d)
    n[d] = std::max(1, static_cast<int>(std::ceil((upper[d] - lower[d]) / bucket)));
  std::vector<std::vector<int>> buckets(static_cast<size_t>(n[0]) * n[1] * n[2]);
  auto bucket_of = [&](const std::array<double, 3>& x, std::array<int, 3>& b) {
    for (int d = 0; d < 3; ++d)
      b[d] = d < dim ? std::clamp(static_cast<int>((x[d] - lower[d]) / bucket), 0, n[d] - 1) : 0;
  };
  std::vector<Primitive> spheres;
  const long max_attempts = 2000 * std::max(1L, count);
  for (long attempt = 0; attempt < max_attempts && static_cast<long>(spheres.size()) < count;
       ++attempt) {
    Primitive s;
    s.kind = Primitive::Kind::sphere;
    s.phase = phase;
    s.radius = uniform(radius_min, radius_max);
    bool fits = true;
    for (int d = 0; d < dim; ++d) {
      const double a = lower[d] + s.radius + gap, b = upper[d] - s.radius - gap;
      if (a >= b) fits = false;
      s.centre[d] = fits ? uniform(a, b) : 0.0;
    }
    if (!fits) continue;
    std::array<int, 3> c;
    bucket_of(s.centre, c);
    for (int dz = (dim == 3 ? -1 : 0); dz <= (dim == 3 ? 1 : 0) && fits; ++dz)
      for (int dy = -1; dy <= 1 && fits; ++dy)
        for (int dx = -1; dx <= 1 && fits; ++dx) {
          const int bx = c[0] + dx, by = c[1] + dy, bz = c[2] + dz;
          if (bx < 0 || by < 0 || bz < 0 || bx >= n[0] || by >= n[1] || bz >= n[2]) continue;
          for (int other : buckets[(static_cast<size_t>(bz) * n[1] + by) * n[0] + bx]) {
            const Primitive& o = spheres[other];
            double dist2 = 0.0;
            for (int d = 0; d < dim; ++d)
              dist2 += (s.centre[d] - o.centre[d]) * (s.centre[d] - o.centre[d]);
            const double least = s.radius + o.radius + gap;
            if (dist2 < least * least) {
              fits = false;
              break;
            }
          }
        }
    if (!fits) continue;
    s.label = "random bubble " + std::to_string(spheres.size());
    buckets[(static_cast<size_t>(c[2]) * n[1] + c[1]) * n[0] + c[0]].push_back(
        static_cast<int>(spheres.size()));
    spheres.push_back(s);
  }
  if (static_cast<long>(spheres.size()) < count)
    throw InputError("random_pack: placed only " + std::to_string(spheres.size()) + " of " +
                     std::to_string(count) +
                     " bubbles; lower -scene_bubbles, -scene_radius_max or -scene_gap");
  return spheres;
}

}  // namespace mlsls

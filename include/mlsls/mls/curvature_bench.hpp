// `mlsls-bench curvature`: accuracy and throughput of MLS curvature, normals and signed
// distance on circles/spheres at random centres and axis-aligned ellipses/ellipsoids.
//
// Per case: particles at spacing ~ spacing_over_h * h on the exact surface (exact normals),
// optionally with tangential jitter and normal position noise. Curvature and normals are
// evaluated the way the pressure-jump solver uses them: at the points x_theta where grid lines
// through cell centres cross the surface (Algorithm 1 run at x_theta; the curvature is read at
// its MLS foot point). The signed distance is checked at cell centres with |phi| < band_over_h h.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace mlsls::mls {

struct CurvatureBenchOptions {
  std::vector<int> dims = {2, 3};
  std::vector<double> d_over_h_2d = {6.4, 12.8, 25.6, 51.2, 102.4};  // diameter / h
  std::vector<double> d_over_h_3d = {6.4, 12.8, 25.6, 51.2};
  std::vector<std::string> shapes = {"circle", "ellipse"};  // circle = sphere in 3D
  std::vector<double> normal_noise = {0.0, 0.01};           // position noise std, fraction of h
  double tangential_jitter = 0.25;  // tangential jitter, fraction of particle spacing
  double spacing_over_h = 0.5;      // particle spacing / h
  double r_mls = 2.0;               // MLS kernel radius in cells (kDefaultMlsRadiusCells)
  int passes = 2;                   // 1: fit at closest particle; 2: refit at the foot
  double band_over_h = 4.0;         // signed distance checked for |phi| < band
  double ellipse_aspect = 1.44;     // largest / smallest semi-axis of ellipses/ellipsoids
  int samples_2d = 20;              // random shapes per 2D case
  int samples_3d = 3;               // random shapes per 3D case
  std::uint64_t seed = 2024;
  std::string backend = "cpu";  // cpu or gpu
  bool table = true;            // also print a human-readable table
};

// Parses "-key value" pairs (keys as the fields above; lists comma separated), e.g.
// -dims 2 -d_over_h_2d 12.8,25.6 -normal_noise 0 -r_mls 2 -backend gpu. Returns false and
// sets error on an unknown key or a bad value.
bool parse_curvature_bench_args(int argc, const char* const* argv, CurvatureBenchOptions& options,
                                std::string& error);

// Runs every case; one JSON object per line on out (and the table when options.table).
// Returns 0 on success, 2 when the requested backend is unavailable.
int run_curvature_bench(const CurvatureBenchOptions& options, std::FILE* out);

}  // namespace mlsls::mls

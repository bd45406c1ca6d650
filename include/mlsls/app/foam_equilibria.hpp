// The soap-film equilibria of VALIDATION.md "Flow", run and measured (test_foam and
// `mlsls-bench foam` share them):
// - Plateau junctions: the default scene's four bubbles collide inviscid, as in the paper,
//   to t_collide; by then their films and 8 junctions have formed but the cluster still
//   oscillates (angles off by up to 20%). A restart from that checkpoint with a settling
//   viscosity brings it to rest, and the angles are averaged from t_average to the end.
// - The double bubble (-scene double_bubble): from rest, with the settling viscosity of its
//   input file, the outer arcs' and the wall's curvatures and the rim's angles averaged from
//   t_average to the end.
// Viscosity does not enter the equilibria: equal film tensions give 120 degrees and
// 1/r3 = 1/r2 - 1/r1 whatever the path to rest. Samples every `sample_every` steps.
#pragma once

#include <array>
#include <functional>
#include <string>

#include "mlsls/core/parameters.hpp"
#include "mlsls/levelset/film_geometry.hpp"
#include "mlsls/levelset/film_geometry_3d.hpp"

namespace mlsls {

// Parameters of the case's input file plus `extra` options ("-end_time 1", ...).
using CaseParameters = std::function<Parameters(const std::string& extra)>;

struct FoamTimes {
  double collide = 1.0;   // s: four bubbles' inviscid leg
  double average = 2.0;   // s: averaging starts
  double end = 3.0;       // s
  double settling_viscosity = 0.005;  // Pa s: four bubbles' second leg (gas)
  long sample_every = 20;             // steps
};

struct SettledFoam {
  JunctionAverage junctions;  // 2D
  BorderAverage borders;      // 3D: the Plateau borders' dihedral angles
  // Double bubble: mean curvatures of the bigger bubble's outer arc, the smaller one's, and
  // the wall, 1/m, each from a circle (3D: a sphere) through its film 3 h clear of the rim.
  std::array<double, 3> kappa = {0.0, 0.0, 0.0};
  double worst_volume_drift = 0.0;  // largest |volume / target - 1| over the bubbles at the end
  long steps = 0;                   // of the whole run, both legs
  double seconds = 0.0;             // wall clock, both legs
  double h = 0.0;
};

// Collective, 2D or 3D. The checkpoint of the inviscid leg goes to the output directory of `make("")`.
SettledFoam settle_four_bubbles(const CaseParameters& make, const FoamTimes& times);
SettledFoam settle_double_bubble(const CaseParameters& make, const FoamTimes& times);

}  // namespace mlsls

// Plateau junctions and the double bubble, run to rest and measured (foam_equilibria.hpp).
#include "mlsls/app/foam_equilibria.hpp"

#include <petscsys.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "mlsls/app/simulation.hpp"

namespace mlsls {

namespace {

// Runs to the end time (progress lines, outputs and checkpoints as the options ask), handing
// `sample` the simulation every sample_every steps from t_average on.
template <class Sample>
void run_and_sample(Simulation& simulation, const FoamTimes& times, Sample sample) {
  simulation.run([&](Simulation& s) {
    if (s.time() >= times.average && s.step_index() % times.sample_every == 0) sample(s);
  });
}

// Adds a snapshot's junctions (2D: with h) to `total` and returns that snapshot's own worst
// angle error and junction count, read by the same average.
template <class Average, class... Found>
std::pair<double, size_t> add_snapshot(Average& total, const Found&... found) {
  total.add(found...);
  Average alone;
  alone.add(found...);
  return {alone.worst_error(), alone.entries().size()};
}

// The films' junction angles of a snapshot: 2D junctions or 3D border samples. Each sample
// prints its own worst angle, so that a foam still oscillating under the average shows.
void add_junctions(Simulation& simulation, SettledFoam& result) {
  const bool two_d = simulation.grid().dim() == 2;
  std::pair<double, size_t> sample;  // this snapshot's worst error and junction count
  if (two_d) {
    const InterfaceSnapshot s =
        gather_interfaces(simulation.grid(), simulation.chi(), simulation.particles());
    sample = add_snapshot(result.junctions, plateau_junctions(s), s.h);
  } else {
    sample = add_snapshot(result.borders,
                          plateau_border_samples(gather_interfaces_3d(
                              simulation.grid(), simulation.chi(), simulation.particles())));
  }
  PetscPrintf(simulation.grid().comm(),
              "  foam sample at t = %.4g s: %zu %s, worst angle %.2f%% off 120 degrees\n",
              simulation.time(), sample.second, two_d ? "junctions" : "borders",
              100.0 * sample.first);
}

// Every bubble's |volume / target - 1| at the end (run()'s final output refreshed the region
// table).
double worst_volume_drift(const Simulation& simulation) {
  double worst = 0.0;
  for (size_t r = 1; r < simulation.regions().size(); ++r)
    worst = std::max(worst, std::fabs(simulation.regions()[r].volume /
                                          simulation.regions()[r].target_volume -
                                      1.0));
  return worst;
}

}  // namespace

SettledFoam settle_four_bubbles(const CaseParameters& make, const FoamTimes& times) {
  const double start = MPI_Wtime();
  SettledFoam result;
  std::string checkpoint;
  {
    char extra[64];
    std::snprintf(extra, sizeof extra, "-end_time %.17g", times.collide);
    const Parameters p = make(extra);
    Simulation collision(PETSC_COMM_WORLD, p);
    collision.initialize();
    collision.run();
    char name[64];
    std::snprintf(name, sizeof name, "/checkpoint_%06lld.h5",
                  static_cast<long long>(collision.step_index()));
    checkpoint = p.output_dir + name;
  }
  // At rest the films take the shape their curvature fits say: the fits' own bias on
  // circles and spheres (flow/surface_tension.hpp) moves the equilibrium, so the settle
  // takes it off as the double bubbles' inputs do (the collision keeps it: without it the
  // inviscid collision falls apart). test_foam, 128^2, 1 and 2 ranks: worst averaged angle
  // 0.98% off 120 degrees with it, 2.07% without (the ambient's outer angles ~1.7% short).
  char extra[160];
  std::snprintf(extra, sizeof extra,
                "-gas_viscosity %.17g -curvature_remove_fit_bias 1 -end_time %.17g -restart ",
                times.settling_viscosity, times.end);
  const Parameters p = make(extra + checkpoint);
  Simulation settling(PETSC_COMM_WORLD, p);
  settling.initialize();
  result.h = settling.grid().h();
  run_and_sample(settling, times, [&](Simulation& simulation) { add_junctions(simulation, result); });
  result.worst_volume_drift = worst_volume_drift(settling);
  result.steps = settling.step_index();
  result.seconds = MPI_Wtime() - start;
  return result;
}

SettledFoam settle_double_bubble(const CaseParameters& make, const FoamTimes& times) {
  const double start = MPI_Wtime();
  SettledFoam result;
  char extra[64];
  std::snprintf(extra, sizeof extra, "-end_time %.17g", times.end);
  const Parameters p = make(extra);
  Simulation simulation(PETSC_COMM_WORLD, p);
  simulation.initialize();
  result.h = simulation.grid().h();
  int samples = 0;
  run_and_sample(simulation, times, [&](Simulation& simulation) {
    double k1 = 0.0, k2 = 0.0, k3 = 0.0;  // the outer films of bubbles 1 and 2, the wall
    if (simulation.grid().dim() == 2) {
      const InterfaceSnapshot s =
          gather_interfaces(simulation.grid(), simulation.chi(), simulation.particles());
      const std::vector<Junction> rim = plateau_junctions(s);
      result.junctions.add(rim, s.h);
      k1 = fit_film_circle(s, 0, 1, rim).curvature;
      k2 = fit_film_circle(s, 0, 2, rim).curvature;
      k3 = fit_film_circle(s, 1, 2, rim).curvature;
    } else {
      const InterfaceSnapshot3D s =
          gather_interfaces_3d(simulation.grid(), simulation.chi(), simulation.particles());
      const std::vector<BorderCorner> corners = border_corners(s);  // rim and sphere fits
      result.borders.add(plateau_border_samples(s, corners));
      k1 = fit_film_sphere(s, 0, 1, corners).curvature;
      k2 = fit_film_sphere(s, 0, 2, corners).curvature;
      k3 = fit_film_sphere(s, 1, 2, corners).curvature;
    }
    result.kappa[0] += std::min(k1, k2);  // the bigger bubble's film is the flatter one
    result.kappa[1] += std::max(k1, k2);
    result.kappa[2] += k3;
    ++samples;
  });
  for (double& k : result.kappa) k /= std::max(1, samples);
  result.worst_volume_drift = worst_volume_drift(simulation);
  result.steps = simulation.step_index();
  result.seconds = MPI_Wtime() - start;
  return result;
}

}  // namespace mlsls

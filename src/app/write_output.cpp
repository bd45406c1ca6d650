// write_output stage: derived fields (density, cell-centred velocity), the field files with
// fields.xmf, the region table rows, and checkpoints.
#include <petscdmda.h>

#include <cmath>

#include "mlsls/app/simulation.hpp"
#include "mlsls/core/error.hpp"
#include "mlsls/grid/ghosted_face_velocity.hpp"
#include "mlsls/io/checkpoint.hpp"
#include "mlsls/io/surfaces.hpp"

namespace mlsls {

void Simulation::update_derived_fields() {
  const Grid& g = *grid_;
  const int dim = g.dim();
  // density = rho of the cell's region.
  {
    const PetscScalar* chi = nullptr;
    PetscScalar* rho = nullptr;
    MLSLS_CALL(VecGetArrayRead(chi_, &chi));
    MLSLS_CALL(VecGetArray(density_, &rho));
    const PetscInt n = g.owned().count();
    const long regions = static_cast<long>(regions_.size());
    for (PetscInt c = 0; c < n; ++c) {
      const long region = std::lround(PetscRealPart(chi[c]));
      rho[c] = region >= 0 && region < regions ? regions_[region].density : 0.0;
    }
    MLSLS_CALL(VecRestoreArray(density_, &rho));
    MLSLS_CALL(VecRestoreArrayRead(chi_, &chi));
  }
  // Cell velocity: the mean of each component's two faces, (u_{i-1/2} + u_{i+1/2}) / 2.
  const GhostedFaceVelocity ghosted(g, face_velocity_);
  const FaceVelocityView& u = ghosted.view();
  PetscScalar* cell = nullptr;
  MLSLS_CALL(VecGetArray(cell_velocity_, &cell));
  const CellRange& r = g.owned();
  PetscInt index = 0;
  for (PetscInt k = r.begin[2]; k < r.end[2]; ++k)
    for (PetscInt j = r.begin[1]; j < r.end[1]; ++j)
      for (PetscInt i = r.begin[0]; i < r.end[0]; ++i, ++index) {
        const PetscInt next[3][3] = {{i + 1, j, k}, {i, j + 1, k}, {i, j, k + 1}};
        for (int c = 0; c < 3; ++c)
          cell[3 * index + c] =
              c < dim ? 0.5 * (u.at(c, int(i), int(j), int(k)) +
                               u.at(c, int(next[c][0]), int(next[c][1]), int(next[c][2])))
                      : 0.0;
      }
  MLSLS_CALL(VecRestoreArray(cell_velocity_, &cell));
  if (level_sets_) {
    const SlotView view = level_sets_->view();
    regions_.update_statistics(g, chi_, cell_velocity_, &view);
  } else {
    regions_.update_statistics(g, chi_, cell_velocity_);
  }
}

void Simulation::write_output() {
  if (last_output_step_ == step_ && !field_writer_->history().empty()) return;
  const double start = MPI_Wtime();
  MLSLS_CALL(PetscLogStagePush(stage_write_output_));
  update_derived_fields();
  field_writer_->write(step_, time_, {chi_, phi_, pressure_, density_}, {cell_velocity_});
  SurfaceMesh mesh;
  if (level_sets_) {
    // Region surfaces (marching squares/tetrahedra of phi_i): written below, and their
    // length/area goes into the region table.
    std::vector<int> phases;
    for (const Region& r : regions_.rows()) phases.push_back(static_cast<int>(r.phase));
    mesh = extract_region_surfaces(*grid_, level_sets_->dm(), level_sets_->local(), phases);
    const std::vector<double> measures = region_measures(comm_, mesh);
    for (size_t r = 0; r < regions_.size(); ++r)
      regions_[r].area = r < measures.size() ? measures[r] : 0.0;
  }
  region_csv_->append(step_, time_, regions_);
  if (energy_csv_) {
    std::vector<double> measures;
    for (const Region& r : regions_.rows()) measures.push_back(r.area);
    energy_csv_->append(step_, time_, energy_of(measures));
  }
  if (particle_writer_) {
    ParticleArrays arrays;
    for (size_t p = 0; p < particles_.owned; ++p) {
      for (int d = 0; d < 3; ++d) {
        arrays.position.push_back(particles_.position[d][p]);
        arrays.normal.push_back(particles_.normal[d][p]);
      }
      arrays.region.push_back(particles_.region[p]);
    }
    particle_writer_->write(step_, time_, arrays);
    surface_writer_->write(step_, time_, mesh);
  }
  last_output_step_ = step_;
  MLSLS_CALL(PetscLogStagePop());
  stage_seconds_.write_output += MPI_Wtime() - start;
}

GasBody Simulation::gas_body() {
  update_derived_fields();  // region volumes, centroids and mean velocities
  const std::vector<double> measures = surface_measures();
  GasBody body;
  for (size_t r = 0; r < regions_.size(); ++r) {
    const Region& region = regions_[r];
    if (region.phase != Phase::gas || r == 0) continue;  // region 0 is the scene's ambient
    body.volume += region.volume;
    for (int d = 0; d < 3; ++d) {
      body.centroid[d] += region.volume * region.centroid[d];
      body.velocity[d] += region.volume * region.velocity[d];
    }
    body.surface += r < measures.size() ? measures[r] : 0.0;
  }
  if (body.volume > 0.0) {
    for (int d = 0; d < 3; ++d) {
      body.centroid[d] /= body.volume;
      body.velocity[d] /= body.volume;
    }
  }
  // Surface of the circle (sphere) of the same volume: 2 sqrt(pi A), or pi^(1/3) (6 V)^(2/3).
  const double equivalent = grid_->dim() == 2 ? 2.0 * std::sqrt(M_PI * body.volume)
                                              : std::cbrt(M_PI) * std::pow(6.0 * body.volume, 2.0 / 3.0);
  body.circularity = body.surface > 0.0 ? equivalent / body.surface : 0.0;
  return body;
}

std::vector<double> Simulation::surface_measures() const {
  if (!level_sets_) return std::vector<double>(regions_.size(), 0.0);
  std::vector<int> phases;
  for (const Region& r : regions_.rows()) phases.push_back(static_cast<int>(r.phase));
  return region_measures(
      comm_, extract_region_surfaces(*grid_, level_sets_->dm(), level_sets_->local(), phases));
}

Energy Simulation::energy() const {
  return energy_of(surface_measures());
}

Energy Simulation::energy_of(const std::vector<double>& region_measures) const {
  Energy energy;
  // Surface: every gas region's boundary carries gamma; a liquid-gas interface is counted
  // once (from its gas side), a gas-gas film twice (2 gamma), liquid-liquid never (eq. 2).
  for (size_t r = 0; r < regions_.size() && r < region_measures.size(); ++r)
    if (regions_[r].phase == Phase::gas)
      energy.surface += parameters_.surface_tension * region_measures[r];
  // Kinetic: sum over faces of rho_f u_f^2 h^dim / 2, rho_f as in the projection.
  Vec face_density = nullptr;
  MLSLS_CALL(VecDuplicate(face_velocity_, &face_density));
  compute_face_density(*grid_, phi_, chi_, regions_.densities(), face_density);
  const PetscScalar* u = nullptr;
  const PetscScalar* rho = nullptr;
  PetscInt n = 0;
  MLSLS_CALL(VecGetLocalSize(face_velocity_, &n));
  MLSLS_CALL(VecGetArrayRead(face_velocity_, &u));
  MLSLS_CALL(VecGetArrayRead(face_density, &rho));
  double sum = 0.0;
  for (PetscInt f = 0; f < n; ++f)
    sum += PetscRealPart(rho[f]) * PetscRealPart(u[f]) * PetscRealPart(u[f]);
  MLSLS_CALL(VecRestoreArrayRead(face_density, &rho));
  MLSLS_CALL(VecRestoreArrayRead(face_velocity_, &u));
  MLSLS_CALL(VecDestroy(&face_density));
  MPI_Allreduce(MPI_IN_PLACE, &sum, 1, MPI_DOUBLE, MPI_SUM, comm_);
  energy.kinetic = 0.5 * sum * grid_->cell_volume();
  return energy;
}

void Simulation::write_checkpoint_now() {
  if (last_checkpoint_step_ == step_) return;
  const double start = MPI_Wtime();
  MLSLS_CALL(PetscLogStagePush(stage_write_output_));
  CheckpointState state;
  state.step = step_;
  state.time = time_;
  state.dt = dt_;
  state.grid_fields = {chi_, phi_, face_velocity_, pressure_};
  state.regions = &regions_;
  state.field_outputs = &field_writer_->history();
  if (level_sets_) {
    state.grid_fields.push_back(level_sets_->global());
    state.particles = &particles_;
  }
  write_checkpoint(*grid_, parameters_.output_dir, state);
  last_checkpoint_step_ = step_;
  MLSLS_CALL(PetscLogStagePop());
  stage_seconds_.write_output += MPI_Wtime() - start;
}

}  // namespace mlsls

#include "mlsls/io/checkpoint.hpp"

#include <petscviewerhdf5.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "mlsls/core/error.hpp"

namespace mlsls {

namespace {

// A replicated array as a Vec owned by rank 0, so PETSc's HDF5 viewer can store it.
void write_array(MPI_Comm comm, PetscViewer viewer, const char* name,
                 const std::vector<double>& values) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  Vec v = nullptr;
  const PetscInt local = rank == 0 ? static_cast<PetscInt>(values.size()) : 0;
  MLSLS_CALL(VecCreateMPI(comm, local, PETSC_DETERMINE, &v));
  MLSLS_CALL(PetscObjectSetName(reinterpret_cast<PetscObject>(v), name));
  if (rank == 0 && !values.empty()) {
    PetscScalar* a = nullptr;
    MLSLS_CALL(VecGetArray(v, &a));
    for (size_t i = 0; i < values.size(); ++i) a[i] = values[i];
    MLSLS_CALL(VecRestoreArray(v, &a));
  }
  const PetscInt count = static_cast<PetscInt>(values.size());
  MLSLS_CALL(PetscViewerHDF5WriteAttribute(viewer, "/", (std::string(name) + "_count").c_str(),
                                           PETSC_INT, &count));
  if (count > 0) MLSLS_CALL(VecView(v, viewer));
  MLSLS_CALL(VecDestroy(&v));
}

std::vector<double> read_array(MPI_Comm comm, PetscViewer viewer, const char* name) {
  PetscInt count = 0;
  MLSLS_CALL(PetscViewerHDF5ReadAttribute(viewer, "/", (std::string(name) + "_count").c_str(),
                                          PETSC_INT, nullptr, &count));
  std::vector<double> values(count);
  if (count == 0) return values;
  Vec v = nullptr, all = nullptr;
  MLSLS_CALL(VecCreate(comm, &v));
  MLSLS_CALL(PetscObjectSetName(reinterpret_cast<PetscObject>(v), name));
  MLSLS_CALL(VecLoad(v, viewer));
  VecScatter to_all = nullptr;
  MLSLS_CALL(VecScatterCreateToAll(v, &to_all, &all));
  MLSLS_CALL(VecScatterBegin(to_all, v, all, INSERT_VALUES, SCATTER_FORWARD));
  MLSLS_CALL(VecScatterEnd(to_all, v, all, INSERT_VALUES, SCATTER_FORWARD));
  const PetscScalar* a = nullptr;
  MLSLS_CALL(VecGetArrayRead(all, &a));
  for (PetscInt i = 0; i < count; ++i) values[i] = PetscRealPart(a[i]);
  MLSLS_CALL(VecRestoreArrayRead(all, &a));
  MLSLS_CALL(VecScatterDestroy(&to_all));
  MLSLS_CALL(VecDestroy(&all));
  MLSLS_CALL(VecDestroy(&v));
  return values;
}

// Owned particles as rows of (x, y, z, nx, ny, nz, region, id), ids exact below 2^53.
void write_particles(MPI_Comm comm, PetscViewer viewer, const Particles& particles) {
  hid_t file = -1;
  MLSLS_CALL(PetscViewerHDF5GetFileId(viewer, &file));
  std::vector<double> rows;
  rows.reserve(8 * particles.owned);
  for (size_t p = 0; p < particles.owned; ++p) {
    for (int d = 0; d < 3; ++d) rows.push_back(particles.position[d][p]);
    for (int d = 0; d < 3; ++d) rows.push_back(particles.normal[d][p]);
    rows.push_back(particles.region[p]);
    rows.push_back(static_cast<double>(particles.id[p]));
  }
  if (!write_rows(file, comm, "particles", H5T_NATIVE_DOUBLE, rows.data(),
                  static_cast<long long>(particles.owned), 8))
    throw RunError("checkpoint: writing particles failed");
}

// Every rank reads all rows and keeps those in its cells.
void read_particles(MPI_Comm comm, PetscViewer viewer, const ParticleExchange& exchange,
                    Particles& particles) {
  hid_t file = -1;
  MLSLS_CALL(PetscViewerHDF5GetFileId(viewer, &file));
  size_t count = 0;
  const std::vector<double> rows = read_all_rows(file, "particles", H5T_NATIVE_DOUBLE, count);
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  particles.clear();
  for (size_t p = 0; p < count; ++p) {
    const double* f = &rows[8 * p];
    if (exchange.owner_of(f) != rank) continue;
    particles.push_back(f, f + 3, static_cast<int>(f[6]), static_cast<std::int64_t>(f[7]));
  }
  particles.owned = particles.size();
}

}  // namespace

std::string checkpoint_file_name(PetscInt step) {
  char name[64];
  std::snprintf(name, sizeof(name), "checkpoint_%06d.h5", static_cast<int>(step));
  return name;
}

void write_checkpoint(const Grid& grid, const std::string& dir, const CheckpointState& state) {
  const std::string path = dir + "/" + checkpoint_file_name(state.step);
  const std::string temporary = path + ".tmp";
  PetscViewer viewer = nullptr;
  MLSLS_CALL(PetscViewerHDF5Open(grid.comm(), temporary.c_str(), FILE_MODE_WRITE, &viewer));
  const PetscInt dim = grid.dim();
  MLSLS_CALL(PetscViewerHDF5WriteAttribute(viewer, "/", "dim", PETSC_INT, &dim));
  for (int d = 0; d < 3; ++d) {
    const PetscInt n = grid.cells()[d];
    const std::string name = std::string("cells_") + "xyz"[d];
    MLSLS_CALL(PetscViewerHDF5WriteAttribute(viewer, "/", name.c_str(), PETSC_INT, &n));
  }
  for (int d = 0; d < 3; ++d) {
    const double lower = grid.lower()[d], upper = grid.upper()[d];
    MLSLS_CALL(PetscViewerHDF5WriteAttribute(
        viewer, "/", (std::string("lower_") + "xyz"[d]).c_str(), PETSC_DOUBLE, &lower));
    MLSLS_CALL(PetscViewerHDF5WriteAttribute(
        viewer, "/", (std::string("upper_") + "xyz"[d]).c_str(), PETSC_DOUBLE, &upper));
  }
  const PetscInt tracking = state.particles ? 1 : 0;
  MLSLS_CALL(PetscViewerHDF5WriteAttribute(viewer, "/", "tracking", PETSC_INT, &tracking));
  MLSLS_CALL(PetscViewerHDF5WriteAttribute(viewer, "/", "step", PETSC_INT, &state.step));
  MLSLS_CALL(PetscViewerHDF5WriteAttribute(viewer, "/", "time", PETSC_DOUBLE, &state.time));
  MLSLS_CALL(PetscViewerHDF5WriteAttribute(viewer, "/", "dt", PETSC_DOUBLE, &state.dt));
  for (Vec v : state.grid_fields) MLSLS_CALL(VecView(v, viewer));
  write_array(grid.comm(), viewer, "regions", state.regions->pack());
  const std::string origins = state.regions->pack_origins();
  MLSLS_CALL(
      PetscViewerHDF5WriteAttribute(viewer, "/", "region_origins", PETSC_STRING, origins.c_str()));
  std::vector<double> outputs;
  for (const OutputRecord& r : *state.field_outputs) {
    outputs.push_back(static_cast<double>(r.step));
    outputs.push_back(r.time);
  }
  write_array(grid.comm(), viewer, "field_outputs", outputs);
  if (state.particles) write_particles(grid.comm(), viewer, *state.particles);
  MLSLS_CALL(PetscViewerDestroy(&viewer));
  commit_file(grid.comm(), temporary, path);
}

void read_checkpoint(const Grid& grid, const std::string& path, CheckpointState& state) {
  if (!std::ifstream(path).good()) throw InputError("-restart: cannot open '" + path + "'");
  PetscViewer viewer = nullptr;
  MLSLS_CALL(PetscViewerHDF5Open(grid.comm(), path.c_str(), FILE_MODE_READ, &viewer));
  PetscBool has_step = PETSC_FALSE;
  MLSLS_CALL(PetscViewerHDF5HasAttribute(viewer, "/", "step", &has_step));
  if (!has_step) {
    MLSLS_CALL(PetscViewerDestroy(&viewer));
    throw InputError("-restart: '" + path + "' is not an mlsls checkpoint");
  }
  PetscInt dim = 0;
  MLSLS_CALL(PetscViewerHDF5ReadAttribute(viewer, "/", "dim", PETSC_INT, nullptr, &dim));
  std::string mismatch;
  if (dim != grid.dim()) mismatch = "dim " + std::to_string(dim);
  for (int d = 0; d < 3; ++d) {
    PetscInt n = 0;
    const std::string name = std::string("cells_") + "xyz"[d];
    MLSLS_CALL(PetscViewerHDF5ReadAttribute(viewer, "/", name.c_str(), PETSC_INT, nullptr, &n));
    if (n != grid.cells()[d]) mismatch += " " + name + " " + std::to_string(n);
  }
  for (int d = 0; d < 3; ++d) {
    for (int bound = 0; bound < 2; ++bound) {
      const std::string name = std::string(bound ? "upper_" : "lower_") + "xyz"[d];
      double value = 0.0;
      MLSLS_CALL(
          PetscViewerHDF5ReadAttribute(viewer, "/", name.c_str(), PETSC_DOUBLE, nullptr, &value));
      const double here = bound ? grid.upper()[d] : grid.lower()[d];
      if (std::fabs(value - here) > 1e-12 * (1.0 + std::fabs(here)))
        mismatch += " domain " + name + " " + std::to_string(value);
    }
  }
  PetscInt tracking = 0;
  MLSLS_CALL(PetscViewerHDF5ReadAttribute(viewer, "/", "tracking", PETSC_INT, nullptr, &tracking));
  if ((tracking != 0) != (state.particles != nullptr))
    mismatch += tracking ? " -tracking 1" : " -tracking 0";
  if (!mismatch.empty()) {
    MLSLS_CALL(PetscViewerDestroy(&viewer));
    throw InputError("-restart: '" + path + "' was written for another grid (" + mismatch +
                     "); use the options of the run that wrote it");
  }
  MLSLS_CALL(PetscViewerHDF5ReadAttribute(viewer, "/", "step", PETSC_INT, nullptr, &state.step));
  MLSLS_CALL(PetscViewerHDF5ReadAttribute(viewer, "/", "time", PETSC_DOUBLE, nullptr, &state.time));
  MLSLS_CALL(PetscViewerHDF5ReadAttribute(viewer, "/", "dt", PETSC_DOUBLE, nullptr, &state.dt));
  for (Vec v : state.grid_fields) MLSLS_CALL(VecLoad(v, viewer));
  state.regions->unpack(read_array(grid.comm(), viewer, "regions"));
  PetscBool has_origins = PETSC_FALSE;  // checkpoints before 2026-12-22 have none
  MLSLS_CALL(PetscViewerHDF5HasAttribute(viewer, "/", "region_origins", &has_origins));
  if (has_origins) {
    char* origins = nullptr;
    MLSLS_CALL(
        PetscViewerHDF5ReadAttribute(viewer, "/", "region_origins", PETSC_STRING, nullptr, &origins));
    state.regions->unpack_origins(origins);
    MLSLS_CALL(PetscFree(origins));
  }
  const std::vector<double> outputs = read_array(grid.comm(), viewer, "field_outputs");
  state.field_outputs->clear();
  for (size_t i = 0; i + 1 < outputs.size(); i += 2)
    state.field_outputs->push_back({static_cast<PetscInt>(outputs[i]), outputs[i + 1], 0});
  if (state.particles) read_particles(grid.comm(), viewer, *state.exchange, *state.particles);
  MLSLS_CALL(PetscViewerDestroy(&viewer));
}

}  // namespace mlsls

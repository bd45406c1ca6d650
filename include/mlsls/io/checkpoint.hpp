// Checkpoints: the whole state of a run in one HDF5 file, written to a temporary name and
// renamed, so that `-restart FILE` continues exactly as if the run had never stopped.
#pragma once

#include <petscvec.h>

#include <string>
#include <vector>

#include "mlsls/grid/grid.hpp"
#include "mlsls/grid/regions.hpp"
#include "mlsls/io/output.hpp"
#include "mlsls/particles/particles.hpp"

namespace mlsls {

struct CheckpointState {
  PetscInt step = 0;
  double time = 0.0;
  double dt = 0.0;               // the last step's dt
  std::vector<Vec> grid_fields;  // chi, phi, face velocity, pressure... (named Vecs)
  RegionTable* regions = nullptr;
  std::vector<OutputRecord>* field_outputs = nullptr;
  Particles* particles = nullptr;              // owned particles; null without tracking
  const ParticleExchange* exchange = nullptr;  // decides which rank keeps which on reading
};

std::string checkpoint_file_name(PetscInt step);

// Writes dir/checkpoint_<step>.h5 (collective).
void write_checkpoint(const Grid& grid, const std::string& dir, const CheckpointState& state);

// Reads a checkpoint into `state` (its Vecs must exist, with the names used when writing).
// Throws InputError when the file is missing, unreadable or was written for another grid.
void read_checkpoint(const Grid& grid, const std::string& path, CheckpointState& state);

}  // namespace mlsls

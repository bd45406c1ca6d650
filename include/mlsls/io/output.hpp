// Output a person opens in ParaView: per-step HDF5 files written collectively, indexed by
// XDMF temporal collections (fields.xmf, particles.xmf), and regions.csv. Every file is
// written under a temporary name and renamed, so a killed run never leaves a torn file.
#pragma once

#include <hdf5.h>
#include <petscvec.h>

#include <array>
#include <string>
#include <vector>

#include "mlsls/grid/grid.hpp"
#include "mlsls/grid/regions.hpp"

namespace mlsls {

// One entry of a temporal collection.
struct OutputRecord {
  PetscInt step = 0;
  double time = 0.0;
  PetscInt count = 0;  // particles in that file (particles.xmf only)
};

// Creates the directory (and parents) on rank 0; throws InputError if that fails.
void make_output_directory(MPI_Comm comm, const std::string& dir);

// Writes `text` to `path` through a temporary file and a rename (call on rank 0 only).
void write_text_file(const std::string& path, const std::string& text);

// Renames `from` to `to` on rank 0 after every rank is done with the file.
void commit_file(MPI_Comm comm, const std::string& from, const std::string& to);

// Cell fields at one output step: each Vec (of the cell DM or the cell-vector DM) becomes a
// dataset named after the Vec in fields_<step>.h5.
class FieldWriter {
 public:
  FieldWriter(const Grid& grid, std::string dir) : grid_(grid), dir_(std::move(dir)) {}
  void write(PetscInt step, double time, const std::vector<Vec>& scalars,
             const std::vector<Vec>& vectors);
  std::vector<OutputRecord>& history() { return history_; }
  static std::string file_name(PetscInt step);
  void write_xdmf(const std::vector<std::string>& scalar_names,
                  const std::vector<std::string>& vector_names) const;

 private:
  const Grid& grid_;
  std::string dir_;
  std::vector<OutputRecord> history_;
  std::vector<std::string> scalar_names_, vector_names_;
};

// One dataset of `columns` values per row, this rank's `local_rows` rows placed after those
// of lower ranks (collective; ranks without rows take part with empty selections).
bool write_rows(hid_t file, MPI_Comm comm, const char* name, hid_t type, const void* data,
                long long local_rows, unsigned columns);
// Rows of dataset `name` in the HDF5 file at `path` (rank 0 reads, all ranks get it); -1 if
// the file or dataset does not exist.
long long dataset_rows(MPI_Comm comm, const std::string& path, const char* name);
// A whole dataset converted to `type` (H5T_NATIVE_DOUBLE), on the calling rank.
std::vector<double> read_all_rows(hid_t file, const char* name, hid_t type, size_t& rows);

// Particles as point sets with attributes, in particles_<step>.h5 (hyperslab per rank).
struct ParticleArrays {
  std::vector<double> position;  // 3 per particle
  std::vector<double> normal;    // 3 per particle
  std::vector<int> region;       // 1 per particle
};

class ParticleWriter {
 public:
  ParticleWriter(MPI_Comm comm, std::string dir) : comm_(comm), dir_(std::move(dir)) {}
  void write(PetscInt step, double time, const ParticleArrays& particles);
  std::vector<OutputRecord>& history() { return history_; }
  static std::string file_name(PetscInt step);
  // On restart: the outputs of `steps` (those of the fields) that exist on disk, so that
  // particles.xmf goes on listing them.
  void restore_history(const std::vector<OutputRecord>& steps);

 private:
  void write_xdmf() const;
  MPI_Comm comm_;
  std::string dir_;
  std::vector<OutputRecord> history_;
};

// A CSV table whose rows start with the step, appended by rank 0 at output steps.
class StepCsv {
 public:
  StepCsv(MPI_Comm comm, std::string path, std::string header)
      : comm_(comm), path_(std::move(path)), header_(std::move(header)) {}
  // Starts a new table, or (restart) keeps the whole rows of steps <= last_step.
  void open(bool restart, PetscInt last_step);
  void append_rows(const std::string& rows);

 private:
  MPI_Comm comm_;
  std::string path_;
  std::string header_;  // column names, comma-separated, with its newline
};

// regions.csv: one row per region per output step.
class RegionCsv {
 public:
  RegionCsv(MPI_Comm comm, const std::string& dir);
  void open(bool restart, PetscInt last_step) { table_.open(restart, last_step); }
  void append(PetscInt step, double time, const RegionTable& regions);

 private:
  StepCsv table_;
};

// energy.csv (-flow): kinetic energy sum_f rho_f u_f^2 h^dim / 2 of the MAC velocity, surface
// energy gamma * (area of every gas region's boundary: once for a liquid-gas interface,
// twice, 2 gamma, for a gas-gas film), and their sum; J (2D: J/m). Inviscid flow keeps the
// sum constant, so its drift is the scheme's numerical damping or gain.
struct Energy {
  double kinetic = 0.0;
  double surface = 0.0;
  double total() const { return kinetic + surface; }
};

class EnergyCsv {
 public:
  EnergyCsv(MPI_Comm comm, const std::string& dir);
  void open(bool restart, PetscInt last_step) { table_.open(restart, last_step); }
  void append(PetscInt step, double time, const Energy& energy);

 private:
  StepCsv table_;
};

// bubble.csv (-bubble_csv): the gas regions but the ambient (region 0) taken as one body, every step, for the rising
// bubble benchmarks (Hysing et al. 2009): volume (2D: area), centroid, mean velocity,
// surface (2D: perimeter) and circularity, the surface of the sphere (circle) of the same
// volume over the body's surface.
struct GasBody {
  double volume = 0.0;
  std::array<double, 3> centroid = {0, 0, 0};
  std::array<double, 3> velocity = {0, 0, 0};
  double surface = 0.0;
  double circularity = 0.0;
};

class BubbleCsv {
 public:
  BubbleCsv(MPI_Comm comm, const std::string& dir);
  void open(bool restart, PetscInt last_step) { table_.open(restart, last_step); }
  void append(PetscInt step, double time, const GasBody& body);

 private:
  StepCsv table_;
};

}  // namespace mlsls

// FieldWriter, ParticleWriter, RegionCsv.
#include "mlsls/io/output.hpp"

#include <hdf5.h>
#include <petscviewerhdf5.h>

#include <sys/stat.h>
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "mlsls/core/error.hpp"

namespace mlsls {

namespace {

int rank_of(MPI_Comm comm) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  return rank;
}

std::string step_file(const char* stem, PetscInt step) {
  char name[64];
  std::snprintf(name, sizeof(name), "%s_%06d.h5", stem, static_cast<int>(step));
  return name;
}

const char* kXdmfHeader =
    "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"2.0\">\n"
    " <Domain>\n";

}  // namespace

void write_text_file(const std::string& path, const std::string& text) {
  const std::string temporary = path + ".tmp";
  std::FILE* file = std::fopen(temporary.c_str(), "w");
  if (!file) throw RunError("cannot write '" + temporary + "': " + std::strerror(errno));
  const bool ok = std::fwrite(text.data(), 1, text.size(), file) == text.size();
  if (std::fclose(file) != 0 || !ok) throw RunError("cannot write '" + temporary + "'");
  if (std::rename(temporary.c_str(), path.c_str()) != 0)
    throw RunError("cannot rename '" + temporary + "': " + std::strerror(errno));
}

void make_output_directory(MPI_Comm comm, const std::string& dir) {
  int status = 0;
  std::string message;
  if (rank_of(comm) == 0) {
    std::string partial;
    std::stringstream parts(dir);
    std::string part;
    if (!dir.empty() && dir[0] == '/') partial = "/";
    while (std::getline(parts, part, '/')) {
      if (part.empty()) continue;
      partial += part + "/";
      if (mkdir(partial.c_str(), 0755) != 0 && errno != EEXIST) {
        status = errno;
        break;
      }
    }
    struct stat info;
    if (status == 0 && (stat(dir.c_str(), &info) != 0 || !S_ISDIR(info.st_mode))) status = ENOTDIR;
  }
  MPI_Bcast(&status, 1, MPI_INT, 0, comm);
  if (status != 0)
    throw InputError("-output_dir: cannot create '" + dir + "': " + std::strerror(status));
}

void commit_file(MPI_Comm comm, const std::string& from, const std::string& to) {
  MPI_Barrier(comm);
  int status = 0;
  if (rank_of(comm) == 0 && std::rename(from.c_str(), to.c_str()) != 0) status = errno;
  MPI_Bcast(&status, 1, MPI_INT, 0, comm);
  if (status != 0)
    throw RunError("cannot rename '" + from + "' to '" + to + "': " + std::strerror(status));
}

// --- Fields ----------------------------------------------------------------------------------

std::string FieldWriter::file_name(PetscInt step) {
  return step_file("fields", step);
}

void FieldWriter::write(PetscInt step, double time, const std::vector<Vec>& scalars,
                        const std::vector<Vec>& vectors) {
  const std::string final_path = dir_ + "/" + file_name(step);
  const std::string temporary = final_path + ".tmp";
  PetscViewer viewer = nullptr;
  MLSLS_CALL(PetscViewerHDF5Open(grid_.comm(), temporary.c_str(), FILE_MODE_WRITE, &viewer));
  scalar_names_.clear();
  vector_names_.clear();
  for (Vec v : scalars) {
    const char* name = nullptr;
    MLSLS_CALL(PetscObjectGetName(reinterpret_cast<PetscObject>(v), &name));
    scalar_names_.push_back(name);
    MLSLS_CALL(VecView(v, viewer));
  }
  for (Vec v : vectors) {
    const char* name = nullptr;
    MLSLS_CALL(PetscObjectGetName(reinterpret_cast<PetscObject>(v), &name));
    vector_names_.push_back(name);
    MLSLS_CALL(VecView(v, viewer));
  }
  MLSLS_CALL(PetscViewerHDF5WriteAttribute(viewer, "/", "time", PETSC_DOUBLE, &time));
  MLSLS_CALL(PetscViewerDestroy(&viewer));
  commit_file(grid_.comm(), temporary, final_path);
  while (!history_.empty() && history_.back().step >= step) history_.pop_back();
  history_.push_back({step, time, 0});
  write_xdmf(scalar_names_, vector_names_);
}

void FieldWriter::write_xdmf(const std::vector<std::string>& scalar_names,
                             const std::vector<std::string>& vector_names) const {
  if (rank_of(grid_.comm()) != 0) return;
  const auto& n = grid_.cells();
  const auto& lo = grid_.lower();
  const double h = grid_.h();
  std::ostringstream cells, nodes, origin, spacing;
  cells.precision(17);
  origin.precision(17);
  spacing.precision(17);
  // XDMF lists the slowest axis first: z y x. A 2D grid is written as one layer of cells
  // (ParaView places a 2DCoRectMesh in the y-z plane, not the x-y plane).
  cells << n[2] << " " << n[1] << " " << n[0];
  nodes << n[2] + 1 << " " << n[1] + 1 << " " << n[0] + 1;
  origin << lo[2] << " " << lo[1] << " " << lo[0];
  spacing << h << " " << h << " " << h;
  std::ostringstream x;
  x.precision(17);
  x << kXdmfHeader
    << "  <Grid Name=\"fields\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const OutputRecord& record : history_) {
    const std::string file = file_name(record.step);
    x << "   <Grid Name=\"step_" << record.step << "\" GridType=\"Uniform\">\n"
      << "    <Time Value=\"" << record.time << "\"/>\n"
      << "    <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"" << nodes.str() << "\"/>\n"
      << "    <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n"
      << "     <DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" "
         "Format=\"XML\">"
      << origin.str() << "</DataItem>\n"
      << "     <DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" "
         "Format=\"XML\">"
      << spacing.str() << "</DataItem>\n"
      << "    </Geometry>\n";
    for (const std::string& name : scalar_names)
      x << "    <Attribute Name=\"" << name << "\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
        << "     <DataItem Dimensions=\"" << cells.str()
        << "\" NumberType=\"Float\" "
           "Precision=\"8\" Format=\"HDF\">"
        << file << ":/" << name << "</DataItem>\n"
        << "    </Attribute>\n";
    for (const std::string& name : vector_names)
      x << "    <Attribute Name=\"" << name << "\" AttributeType=\"Vector\" Center=\"Cell\">\n"
        << "     <DataItem Dimensions=\"" << cells.str()
        << " 3\" NumberType=\"Float\" "
           "Precision=\"8\" Format=\"HDF\">"
        << file << ":/" << name << "</DataItem>\n"
        << "    </Attribute>\n";
    x << "   </Grid>\n";
  }
  x << "  </Grid>\n </Domain>\n</Xdmf>\n";
  write_text_file(dir_ + "/fields.xmf", x.str());
}

// --- Particles -------------------------------------------------------------------------------

bool write_rows(hid_t file, MPI_Comm comm, const char* name, hid_t type, const void* data,
                long long local_rows, unsigned columns) {
  long long offset = 0, total = 0;
  MPI_Exscan(&local_rows, &offset, 1, MPI_LONG_LONG, MPI_SUM, comm);
  if (rank_of(comm) == 0) offset = 0;
  MPI_Allreduce(&local_rows, &total, 1, MPI_LONG_LONG, MPI_SUM, comm);
  const int rank = columns > 1 ? 2 : 1;
  const hsize_t file_dims[2] = {static_cast<hsize_t>(total), columns};
  const hid_t file_space = H5Screate_simple(rank, file_dims, nullptr);
  const hid_t dataset =
      H5Dcreate2(file, name, type, file_space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const hsize_t start[2] = {static_cast<hsize_t>(offset), 0};
  const hsize_t count[2] = {static_cast<hsize_t>(local_rows), columns};
  const hid_t memory_space = H5Screate_simple(rank, count, nullptr);
  if (local_rows > 0) {
    H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start, nullptr, count, nullptr);
  } else {
    H5Sselect_none(file_space);
    H5Sselect_none(memory_space);
  }
  const hid_t transfer = H5Pcreate(H5P_DATASET_XFER);
  H5Pset_dxpl_mpio(transfer, H5FD_MPIO_COLLECTIVE);
  // An empty dataset is created but not written (HDF5 rejects a zero-size collective write).
  const bool ok = dataset >= 0 && (total == 0 || H5Dwrite(dataset, type, memory_space, file_space,
                                                          transfer, data) >= 0);
  H5Pclose(transfer);
  H5Sclose(memory_space);
  H5Sclose(file_space);
  if (dataset >= 0) H5Dclose(dataset);
  return ok;
}

long long dataset_rows(MPI_Comm comm, const std::string& path, const char* name) {
  long long rows = -1;
  if (rank_of(comm) == 0) {
    H5E_BEGIN_TRY {
      const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
      if (file >= 0) {
        const hid_t dataset = H5Dopen2(file, name, H5P_DEFAULT);
        if (dataset >= 0) {
          const hid_t space = H5Dget_space(dataset);
          hsize_t dims[2] = {0, 0};
          H5Sget_simple_extent_dims(space, dims, nullptr);
          rows = static_cast<long long>(dims[0]);
          H5Sclose(space);
          H5Dclose(dataset);
        }
        H5Fclose(file);
      }
    }
    H5E_END_TRY;
  }
  MPI_Bcast(&rows, 1, MPI_LONG_LONG, 0, comm);
  return rows;
}

void ParticleWriter::restore_history(const std::vector<OutputRecord>& steps) {
  history_.clear();
  for (const OutputRecord& r : steps) {
    const long long rows = dataset_rows(comm_, dir_ + "/" + file_name(r.step), "region");
    if (rows >= 0) history_.push_back({r.step, r.time, static_cast<PetscInt>(rows)});
  }
}

std::vector<double> read_all_rows(hid_t file, const char* name, hid_t type, size_t& rows) {
  rows = 0;
  const hid_t dataset = H5Dopen2(file, name, H5P_DEFAULT);
  if (dataset < 0) throw InputError(std::string("checkpoint: no dataset '") + name + "'");
  const hid_t space = H5Dget_space(dataset);
  hsize_t dims[2] = {0, 1};
  H5Sget_simple_extent_dims(space, dims, nullptr);
  rows = static_cast<size_t>(dims[0]);
  const int ndims = H5Sget_simple_extent_ndims(space);
  std::vector<double> values(rows * (ndims > 1 ? dims[1] : 1));
  bool ok = true;
  if (!values.empty())
    ok = H5Dread(dataset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) >= 0;
  H5Sclose(space);
  H5Dclose(dataset);
  if (!ok) throw InputError(std::string("checkpoint: cannot read '") + name + "'");
  return values;
}

std::string ParticleWriter::file_name(PetscInt step) {
  return step_file("particles", step);
}

void ParticleWriter::write(PetscInt step, double time, const ParticleArrays& particles) {
  const std::string final_path = dir_ + "/" + file_name(step);
  const std::string temporary = final_path + ".tmp";
  const long long local = static_cast<long long>(particles.region.size());
  if (particles.position.size() != 3 * particles.region.size() ||
      particles.normal.size() != 3 * particles.region.size())
    throw RunError("particle writer: inconsistent particle arrays");
  long long total = 0;
  MPI_Allreduce(&local, &total, 1, MPI_LONG_LONG, MPI_SUM, comm_);

  const hid_t access = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_fapl_mpio(access, comm_, MPI_INFO_NULL);
  const hid_t file = H5Fcreate(temporary.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access);
  H5Pclose(access);
  if (file < 0) throw RunError("cannot create '" + temporary + "'");
  bool ok =
      write_rows(file, comm_, "position", H5T_NATIVE_DOUBLE, particles.position.data(), local, 3);
  ok =
      write_rows(file, comm_, "normal", H5T_NATIVE_DOUBLE, particles.normal.data(), local, 3) && ok;
  ok = write_rows(file, comm_, "region", H5T_NATIVE_INT, particles.region.data(), local, 1) && ok;
  ok = H5Fclose(file) >= 0 && ok;
  int all_ok = ok ? 1 : 0;
  MPI_Allreduce(MPI_IN_PLACE, &all_ok, 1, MPI_INT, MPI_MIN, comm_);
  if (!all_ok) throw RunError("writing particles to '" + temporary + "' failed");
  commit_file(comm_, temporary, final_path);
  while (!history_.empty() && history_.back().step >= step) history_.pop_back();
  history_.push_back({step, time, static_cast<PetscInt>(total)});
  write_xdmf();
}

void ParticleWriter::write_xdmf() const {
  if (rank_of(comm_) != 0) return;
  std::ostringstream x;
  x.precision(17);
  x << kXdmfHeader
    << "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const OutputRecord& record : history_) {
    const std::string file = file_name(record.step);
    const PetscInt n = record.count;
    x << "   <Grid Name=\"step_" << record.step << "\" GridType=\"Uniform\">\n"
      << "    <Time Value=\"" << record.time << "\"/>\n"
      << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\"/>\n"
      << "    <Geometry GeometryType=\"XYZ\">\n"
      << "     <DataItem Dimensions=\"" << n
      << " 3\" NumberType=\"Float\" Precision=\"8\" "
         "Format=\"HDF\">"
      << file << ":/position</DataItem>\n"
      << "    </Geometry>\n"
      << "    <Attribute Name=\"normal\" AttributeType=\"Vector\" Center=\"Node\">\n"
      << "     <DataItem Dimensions=\"" << n
      << " 3\" NumberType=\"Float\" Precision=\"8\" "
         "Format=\"HDF\">"
      << file << ":/normal</DataItem>\n"
      << "    </Attribute>\n"
      << "    <Attribute Name=\"region\" AttributeType=\"Scalar\" Center=\"Node\">\n"
      << "     <DataItem Dimensions=\"" << n
      << "\" NumberType=\"Int\" Precision=\"4\" "
         "Format=\"HDF\">"
      << file << ":/region</DataItem>\n"
      << "    </Attribute>\n"
      << "   </Grid>\n";
  }
  x << "  </Grid>\n </Domain>\n</Xdmf>\n";
  write_text_file(dir_ + "/particles.xmf", x.str());
}

// --- Step tables: regions.csv, energy.csv -------------------------------------------------

void StepCsv::open(bool restart, PetscInt last_step) {
  if (rank_of(comm_) != 0) return;
  std::string kept = header_;
  if (restart) {
    // Keep whole rows of steps up to the checkpoint; drop later or torn rows.
    const size_t columns = static_cast<size_t>(std::count(header_.begin(), header_.end(), ',')) + 1;
    std::ifstream in(path_);
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      char* end = nullptr;
      const long step = std::strtol(line.c_str(), &end, 10);
      const size_t fields = static_cast<size_t>(std::count(line.begin(), line.end(), ',')) + 1;
      if (end != line.c_str() && *end == ',' && step <= last_step && fields == columns)
        kept += line + "\n";
    }
  }
  write_text_file(path_, kept);
}

void StepCsv::append_rows(const std::string& text) {
  if (rank_of(comm_) != 0) return;
  std::FILE* file = std::fopen(path_.c_str(), "a");
  if (!file) throw RunError("cannot append to '" + path_ + "': " + std::strerror(errno));
  const bool ok = std::fwrite(text.data(), 1, text.size(), file) == text.size();
  if (std::fclose(file) != 0 || !ok) throw RunError("cannot append to '" + path_ + "'");
}

RegionCsv::RegionCsv(MPI_Comm comm, const std::string& dir)
    : table_(comm, dir + "/regions.csv",
             "step,time,id,phase,volume,target_volume,centroid_x,centroid_y,centroid_z,"
             "velocity_x,velocity_y,velocity_z,area\n") {}

void RegionCsv::append(PetscInt step, double time, const RegionTable& regions) {
  std::ostringstream rows;
  rows.precision(12);
  for (const Region& r : regions.rows())
    rows << step << "," << time << "," << r.id << "," << phase_name(r.phase) << "," << r.volume
         << "," << r.target_volume << "," << r.centroid[0] << "," << r.centroid[1] << ","
         << r.centroid[2] << "," << r.velocity[0] << "," << r.velocity[1] << "," << r.velocity[2]
         << "," << r.area << "\n";
  table_.append_rows(rows.str());
}

EnergyCsv::EnergyCsv(MPI_Comm comm, const std::string& dir)
    : table_(comm, dir + "/energy.csv", "step,time,kinetic,surface,total\n") {}

void EnergyCsv::append(PetscInt step, double time, const Energy& energy) {
  std::ostringstream row;
  row.precision(12);
  row << step << "," << time << "," << energy.kinetic << "," << energy.surface << ","
      << energy.total() << "\n";
  table_.append_rows(row.str());
}

BubbleCsv::BubbleCsv(MPI_Comm comm, const std::string& dir)
    : table_(comm, dir + "/bubble.csv",
             "step,time,volume,centroid_x,centroid_y,centroid_z,velocity_x,velocity_y,"
             "velocity_z,surface,circularity\n") {}

void BubbleCsv::append(PetscInt step, double time, const GasBody& body) {
  std::ostringstream row;
  row.precision(12);
  row << step << "," << time << "," << body.volume << "," << body.centroid[0] << ","
      << body.centroid[1] << "," << body.centroid[2] << "," << body.velocity[0] << ","
      << body.velocity[1] << "," << body.velocity[2] << "," << body.surface << ","
      << body.circularity << "\n";
  table_.append_rows(row.str());
}

}  // namespace mlsls

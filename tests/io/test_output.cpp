// Output: HDF5 fields in natural order with an XDMF index, particles in per-rank hyperslabs,
// the region table, and no temporary file left behind.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <dirent.h>

#include <fstream>
#include <sstream>

#include "mlsls/io/output.hpp"
#include "support/test_support.hpp"

namespace mlsls {
namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

size_t count_of(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

bool has_temporary_files(const std::string& dir) {
  DIR* d = opendir(dir.c_str());
  bool found = false;
  while (dirent* entry = d ? readdir(d) : nullptr)
    if (std::string(entry->d_name).find(".tmp") != std::string::npos) found = true;
  if (d) closedir(d);
  return found;
}

// Reads a whole double dataset (rank 0, serial HDF5 access).
std::vector<double> read_dataset(const std::string& file, const char* name,
                                 std::vector<hsize_t>* dims = nullptr) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
  const hid_t space = H5Dget_space(d);
  std::vector<hsize_t> shape(H5Sget_simple_extent_ndims(space));
  H5Sget_simple_extent_dims(space, shape.data(), nullptr);
  std::vector<double> values(H5Sget_simple_extent_npoints(space));
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(f);
  if (dims) *dims = shape;
  return values;
}

TEST(Output, FieldsAreWrittenInNaturalOrderWithAnXdmfIndex) {
  const std::string dir = testing::scratch_directory("fields");
  const Parameters p =
      testing::parameters_from("-dim 3 -grid_cells 12,8,6 -domain_upper 1.5,1,0.75");
  Grid grid(PETSC_COMM_WORLD, p);
  Vec f = nullptr;
  DMCreateGlobalVector(grid.cell_dm(), &f);
  PetscObjectSetName(reinterpret_cast<PetscObject>(f), "marker");
  // marker = i + 100 j + 10000 k, so the file order is checkable.
  PetscScalar* a = nullptr;
  VecGetArray(f, &a);
  const CellRange& r = grid.owned();
  PetscInt n = 0;
  for (PetscInt k = r.begin[2]; k < r.end[2]; ++k)
    for (PetscInt j = r.begin[1]; j < r.end[1]; ++j)
      for (PetscInt i = r.begin[0]; i < r.end[0]; ++i) a[n++] = i + 100.0 * j + 10000.0 * k;
  VecRestoreArray(f, &a);
  FieldWriter writer(grid, dir);
  writer.write(0, 0.0, {f}, {});
  writer.write(5, 0.25, {f}, {});
  if (testing::rank() == 0) {
    std::vector<hsize_t> dims;
    const std::vector<double> values = read_dataset(dir + "/fields_000005.h5", "marker", &dims);
    ASSERT_EQ(dims.size(), 3u);
    EXPECT_EQ(dims[0], 6u);  // z slowest
    EXPECT_EQ(dims[2], 12u);
    for (int k = 0; k < 6; ++k)
      for (int j = 0; j < 8; ++j)
        for (int i = 0; i < 12; ++i)
          ASSERT_EQ(values[(k * 8 + j) * 12 + i], i + 100.0 * j + 10000.0 * k);
    const std::string xmf = read_text(dir + "/fields.xmf");
    EXPECT_EQ(count_of(xmf, "<Time Value="), 2u);
    EXPECT_EQ(count_of(xmf, "fields_000005.h5:/marker"), 1u);
    EXPECT_NE(xmf.find("Dimensions=\"7 9 13\""), std::string::npos);  // nodes z y x
    EXPECT_FALSE(has_temporary_files(dir));
  }
  VecDestroy(&f);
}

TEST(Output, ParticlesFromEveryRankLandInOneFile) {
  const std::string dir = testing::scratch_directory("particles");
  const int rank = testing::rank(), size = testing::size();
  // Rank r writes r + 1 particles (rank 0 of a 4-rank run writes 1, ..., and none is empty
  // except where we ask: rank 1 writes none, to exercise empty selections).
  ParticleArrays particles;
  const int count = rank == 1 ? 0 : rank + 1;
  for (int i = 0; i < count; ++i) {
    particles.position.insert(particles.position.end(), {double(rank), double(i), 0.5});
    particles.normal.insert(particles.normal.end(), {0.0, 0.0, 1.0});
    particles.region.push_back(rank);
  }
  ParticleWriter writer(PETSC_COMM_WORLD, dir);
  writer.write(3, 0.1, particles);
  if (rank == 0) {
    int expected = 0;
    for (int r = 0; r < size; ++r) expected += r == 1 ? 0 : r + 1;
    std::vector<hsize_t> dims;
    const std::vector<double> position =
        read_dataset(dir + "/particles_000003.h5", "position", &dims);
    ASSERT_EQ(dims[0], static_cast<hsize_t>(expected));
    ASSERT_EQ(dims[1], 3u);
    size_t row = 0;
    for (int r = 0; r < size; ++r)
      for (int i = 0; i < (r == 1 ? 0 : r + 1); ++i, ++row) {
        EXPECT_EQ(position[3 * row], r);
        EXPECT_EQ(position[3 * row + 1], i);
      }
    const std::string xmf = read_text(dir + "/particles.xmf");
    EXPECT_NE(xmf.find("NumberOfElements=\"" + std::to_string(expected) + "\""), std::string::npos);
  }
}

TEST(Output, RegionTableKeepsWholeRowsUpToARestart) {
  const std::string dir = testing::scratch_directory("regions");
  RegionTable table;
  table.rows().resize(2);
  table[1].id = 1;
  table[1].volume = 0.125;
  RegionCsv csv(PETSC_COMM_WORLD, dir);
  csv.open(false, 0);
  csv.append(0, 0.0, table);
  csv.append(10, 1.0, table);
  csv.append(20, 2.0, table);
  if (testing::rank() == 0) std::ofstream(dir + "/regions.csv", std::ios::app) << "30,3.0,1,ga";
  csv.open(true, 10);  // a restart from step 10 drops steps 20 and the torn row
  if (testing::rank() == 0) {
    const std::string text = read_text(dir + "/regions.csv");
    EXPECT_EQ(count_of(text, "\n"), 1u + 2u * 2u) << text;
    EXPECT_EQ(text.find("\n20,"), std::string::npos);
    EXPECT_NE(text.find("10,1,1,gas,0.125"), std::string::npos) << text;
  }
}

}  // namespace
}  // namespace mlsls

// Thin CUDA launchers: one thread per query point runs evaluate_query(), the same host-device
// function as the CPU loop in src/mls/surface_batch.cpp.
#ifndef MLSLS_HAVE_CUDA
#define MLSLS_HAVE_CUDA 1
#endif

#include <cuda_runtime.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "mlsls/mls/batch.hpp"
#include "mlsls/mls/gpu.hpp"

namespace mlsls::mls {

namespace {

void check(cudaError_t status, const char* what) {
  if (status != cudaSuccess)
    throw std::runtime_error(std::string("mls gpu: ") + what + ": " + cudaGetErrorString(status));
}

// Device buffer freed on scope exit.
template <typename T>
class DeviceArray {
 public:
  explicit DeviceArray(std::size_t count) : count_(count) {
    if (count_ > 0) check(cudaMalloc(&data_, count_ * sizeof(T)), "cudaMalloc");
  }
  DeviceArray(const T* host, std::size_t count) : DeviceArray(count) {
    if (count_ > 0)
      check(cudaMemcpy(data_, host, count_ * sizeof(T), cudaMemcpyHostToDevice), "copy in");
  }
  ~DeviceArray() {
    if (data_) cudaFree(data_);
  }
  DeviceArray(const DeviceArray&) = delete;
  DeviceArray& operator=(const DeviceArray&) = delete;
  T* get() const { return data_; }

 private:
  std::size_t count_;
  T* data_ = nullptr;
};

template <int Dim>
__global__ void surface_query_kernel(CellListView cells, ParticleView particles,
                                     QueryPoints queries, SurfaceParams params,
                                     SurfaceResult* results) {
  const int index = blockIdx.x * blockDim.x + threadIdx.x;
  if (index >= queries.count) return;
  evaluate_query<Dim>(cells, particles, queries, index, params, results[index]);
}

}  // namespace

bool mls_gpu_available() {
  // Asked once per process: every Parameters read asks (-mls_backend auto).
  static const bool available = [] {
    int devices = 0;
    if (cudaGetDeviceCount(&devices) != cudaSuccess) {
      cudaGetLastError();  // clear the sticky "no device" error
      return false;
    }
    return devices > 0;
  }();
  return available;
}

struct GpuSurfaceSet::Impl {
  struct Slice {
    CellListView cells;  // pointers into the device arrays below
    ParticleView particles;
    std::unique_ptr<DeviceArray<int>> cell_start, sorted_particle;
  };
  int dim = 0;
  std::unique_ptr<DeviceArray<double>> positions, normals;  // dim arrays of `count` each
  int count = 0;
  std::vector<Slice> slices;
  // Query buffers, grown as needed and kept between batches.
  std::unique_ptr<DeviceArray<double>> coordinates;
  std::unique_ptr<DeviceArray<SurfaceResult>> results;
  std::size_t capacity = 0;
};

GpuSurfaceSet::GpuSurfaceSet(int dim, const ParticleView& all) : impl_(std::make_unique<Impl>()) {
  if (dim != 2 && dim != 3) throw std::invalid_argument("GpuSurfaceSet: dim");
  impl_->dim = dim;
  impl_->count = all.count;
  const std::size_t n = static_cast<std::size_t>(all.count);
  impl_->positions = std::make_unique<DeviceArray<double>>(dim * n);
  impl_->normals = std::make_unique<DeviceArray<double>>(dim * n);
  if (n == 0) return;
  for (int d = 0; d < dim; ++d) {
    check(cudaMemcpy(impl_->positions->get() + d * n, all.position[d], n * sizeof(double),
                     cudaMemcpyHostToDevice),
          "copy positions");
    check(cudaMemcpy(impl_->normals->get() + d * n, all.normal[d], n * sizeof(double),
                     cudaMemcpyHostToDevice),
          "copy normals");
  }
}

GpuSurfaceSet::~GpuSurfaceSet() = default;

int GpuSurfaceSet::add_slice(const CellListView& cells, int begin, int count) {
  if (begin < 0 || count < 0 || begin + count > impl_->count)
    throw std::invalid_argument("GpuSurfaceSet::add_slice: slice outside the set");
  Impl::Slice slice;
  const std::size_t cell_total =
      static_cast<std::size_t>(cells.cell_count[0]) * cells.cell_count[1] * cells.cell_count[2];
  slice.cell_start = std::make_unique<DeviceArray<int>>(cells.cell_start, cell_total + 1);
  slice.sorted_particle =
      std::make_unique<DeviceArray<int>>(cells.sorted_particle, static_cast<std::size_t>(count));
  slice.cells = cells;
  slice.cells.cell_start = slice.cell_start->get();
  slice.cells.sorted_particle = slice.sorted_particle->get();
  slice.particles.count = count;
  const std::size_t n = static_cast<std::size_t>(impl_->count);
  for (int d = 0; d < impl_->dim; ++d) {
    slice.particles.position[d] = impl_->positions->get() + d * n + begin;
    slice.particles.normal[d] = impl_->normals->get() + d * n + begin;
  }
  impl_->slices.push_back(std::move(slice));
  return static_cast<int>(impl_->slices.size()) - 1;
}

void GpuSurfaceSet::query(int slice, const QueryPoints& queries, const SurfaceParams& params,
                          SurfaceResult* results) const {
  if (slice < 0 || slice >= static_cast<int>(impl_->slices.size()))
    throw std::invalid_argument("GpuSurfaceSet::query: no such slice");
  if (queries.count <= 0) return;
  const int dim = impl_->dim;
  const std::size_t m = static_cast<std::size_t>(queries.count);
  if (m > impl_->capacity) {
    impl_->capacity = 2 * m;
    impl_->coordinates = std::make_unique<DeviceArray<double>>(3 * impl_->capacity);
    impl_->results = std::make_unique<DeviceArray<SurfaceResult>>(impl_->capacity);
  }
  QueryPoints device_queries;
  device_queries.count = queries.count;
  for (int d = 0; d < dim; ++d) {
    device_queries.coordinate[d] = impl_->coordinates->get() + d * m;
    check(cudaMemcpy(impl_->coordinates->get() + d * m, queries.coordinate[d], m * sizeof(double),
                     cudaMemcpyHostToDevice),
          "copy queries");
  }
  const Impl::Slice& s = impl_->slices[static_cast<std::size_t>(slice)];
  const int threads = 128;
  const int blocks = (queries.count + threads - 1) / threads;
  if (dim == 2)
    surface_query_kernel<2>
        <<<blocks, threads>>>(s.cells, s.particles, device_queries, params, impl_->results->get());
  else
    surface_query_kernel<3>
        <<<blocks, threads>>>(s.cells, s.particles, device_queries, params, impl_->results->get());
  check(cudaGetLastError(), "kernel launch");
  check(
      cudaMemcpy(results, impl_->results->get(), m * sizeof(SurfaceResult), cudaMemcpyDeviceToHost),
      "copy results");
}

// The curvature benchmark's one-off batch: the whole set as one slice.
void fit_and_project_batch_gpu(int dim, const CellListView& cells, const ParticleView& particles,
                               const QueryPoints& queries, const SurfaceParams& params,
                               SurfaceResult* results) {
  if (dim != 2 && dim != 3) throw std::invalid_argument("fit_and_project_batch_gpu: dim");
  if (queries.count <= 0) return;
  GpuSurfaceSet set(dim, particles);
  set.query(set.add_slice(cells, 0, particles.count), queries, params, results);
}

}  // namespace mlsls::mls

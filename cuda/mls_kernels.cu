// Thin CUDA launcher: one thread per query point runs evaluate_query(), the same host-device
// function as the CPU loop in src/mls/surface_batch.cpp.
#ifndef MLSLS_HAVE_CUDA
#define MLSLS_HAVE_CUDA 1
#endif

#include <cuda_runtime.h>

#include <stdexcept>
#include <string>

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
  void copy_to_host(T* host) const {
    if (count_ > 0)
      check(cudaMemcpy(host, data_, count_ * sizeof(T), cudaMemcpyDeviceToHost), "copy out");
  }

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
  int devices = 0;
  if (cudaGetDeviceCount(&devices) != cudaSuccess) {
    cudaGetLastError();  // clear the sticky "no device" error
    return false;
  }
  return devices > 0;
}

void fit_and_project_batch_gpu(int dim, const CellListView& cells, const ParticleView& particles,
                               const QueryPoints& queries, const SurfaceParams& params,
                               SurfaceResult* results) {
  if (dim != 2 && dim != 3) throw std::invalid_argument("fit_and_project_batch_gpu: dim");
  if (queries.count <= 0) return;
  const std::size_t particle_count = static_cast<std::size_t>(particles.count);
  const std::size_t cell_total =
      static_cast<std::size_t>(cells.cell_count[0]) * cells.cell_count[1] * cells.cell_count[2];
  // Device copies of every array the views point to.
  DeviceArray<int> cell_start(cells.cell_start, cell_total + 1);
  DeviceArray<int> sorted_particle(cells.sorted_particle, particle_count);
  DeviceArray<double> positions(dim * particle_count), normals(dim * particle_count);
  DeviceArray<double> query_coordinates(dim * static_cast<std::size_t>(queries.count));
  for (int d = 0; d < dim; ++d) {
    check(cudaMemcpy(positions.get() + d * particle_count, particles.position[d],
                     particle_count * sizeof(double), cudaMemcpyHostToDevice),
          "copy positions");
    check(cudaMemcpy(normals.get() + d * particle_count, particles.normal[d],
                     particle_count * sizeof(double), cudaMemcpyHostToDevice),
          "copy normals");
    check(cudaMemcpy(query_coordinates.get() + d * static_cast<std::size_t>(queries.count),
                     queries.coordinate[d], queries.count * sizeof(double), cudaMemcpyHostToDevice),
          "copy queries");
  }
  DeviceArray<SurfaceResult> device_results(static_cast<std::size_t>(queries.count));

  CellListView device_cells = cells;
  device_cells.cell_start = cell_start.get();
  device_cells.sorted_particle = sorted_particle.get();
  ParticleView device_particles;
  device_particles.count = particles.count;
  QueryPoints device_queries;
  device_queries.count = queries.count;
  for (int d = 0; d < dim; ++d) {
    device_particles.position[d] = positions.get() + d * particle_count;
    device_particles.normal[d] = normals.get() + d * particle_count;
    device_queries.coordinate[d] =
        query_coordinates.get() + d * static_cast<std::size_t>(queries.count);
  }

  const int threads = 128;
  const int blocks = (queries.count + threads - 1) / threads;
  if (dim == 2)
    surface_query_kernel<2><<<blocks, threads>>>(device_cells, device_particles, device_queries,
                                                 params, device_results.get());
  else
    surface_query_kernel<3><<<blocks, threads>>>(device_cells, device_particles, device_queries,
                                                 params, device_results.get());
  check(cudaGetLastError(), "kernel launch");
  check(cudaDeviceSynchronize(), "kernel");
  device_results.copy_to_host(results);
}

}  // namespace mlsls::mls

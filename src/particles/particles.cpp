// Particle storage and the two MPI exchanges: migration after advection and halo copies
// before MLS fits.
#include "mlsls/particles/particles.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "mlsls/core/error.hpp"

namespace mlsls {

void Particles::resize(size_t n) {
  for (int d = 0; d < 3; ++d) {
    position[d].resize(n);
    normal[d].resize(n);
  }
  region.resize(n);
  id.resize(n);
}

void Particles::push_back(const double x[3], const double n[3], int region_id,
                          std::int64_t particle_id) {
  for (int d = 0; d < 3; ++d) {
    position[d].push_back(x[d]);
    normal[d].push_back(n[d]);
  }
  region.push_back(region_id);
  id.push_back(particle_id);
}

void Particles::append(const Particles& source, size_t from) {
  const double x[3] = {source.position[0][from], source.position[1][from],
                       source.position[2][from]};
  const double n[3] = {source.normal[0][from], source.normal[1][from], source.normal[2][from]};
  push_back(x, n, source.region[from], source.id[from]);
}

void Particles::keep_owned_where(const std::vector<char>& keep) {
  size_t out = 0;
  for (size_t p = 0; p < owned; ++p) {
    if (!keep[p]) continue;
    for (int d = 0; d < 3; ++d) {
      position[d][out] = position[d][p];
      normal[d][out] = normal[d][p];
    }
    region[out] = region[p];
    id[out] = id[p];
    ++out;
  }
  resize(out);
  owned = out;
}

void Particles::sort_range(size_t begin, size_t end) {
  std::vector<size_t> order(end - begin);
  std::iota(order.begin(), order.end(), begin);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return region[a] != region[b] ? region[a] < region[b] : id[a] < id[b];
  });
  auto permute = [&](auto& values) {
    auto copy = values;
    for (size_t k = 0; k < order.size(); ++k) values[begin + k] = copy[order[k]];
  };
  for (int d = 0; d < 3; ++d) {
    permute(position[d]);
    permute(normal[d]);
  }
  permute(region);
  permute(id);
}

std::vector<size_t> Particles::region_starts(int region_count) const {
  std::vector<size_t> start(region_count + 1, 0);
  for (int r : region)
    if (r >= 0 && r < region_count) ++start[r + 1];
  for (int r = 0; r < region_count; ++r) start[r + 1] += start[r];
  return start;
}

mls::ParticleView Particles::view(size_t begin, size_t end) const {
  mls::ParticleView v;
  v.count = static_cast<int>(end - begin);
  for (int d = 0; d < 3; ++d) {
    v.position[d] = position[d].data() + begin;
    v.normal[d] = normal[d].data() + begin;
  }
  return v;
}

// --- Exchange --------------------------------------------------------------------------------

ParticleExchange::ParticleExchange(const Grid& grid) : grid_(grid) {
  MPI_Comm_rank(grid.comm(), &rank_);
  MPI_Comm_size(grid.comm(), &size_);
  MLSLS_CALL(DMDAGetInfo(grid.cell_dm(), nullptr, nullptr, nullptr, nullptr, &ranks_[0], &ranks_[1],
                         &ranks_[2], nullptr, nullptr, nullptr, nullptr, nullptr, nullptr));
  const PetscInt* ranges[3] = {nullptr, nullptr, nullptr};
  MLSLS_CALL(DMDAGetOwnershipRanges(grid.cell_dm(), &ranges[0], &ranges[1], &ranges[2]));
  for (int d = 0; d < 3; ++d) {
    range_end_[d].assign(ranks_[d], d < grid.dim() ? 0 : 1);
    if (d >= grid.dim()) continue;
    PetscInt sum = 0;
    for (PetscInt r = 0; r < ranks_[d]; ++r) range_end_[d][r] = (sum += ranges[d][r]);
  }
}

int ParticleExchange::rank_coordinate(int axis, PetscInt cell) const {
  const auto& ends = range_end_[axis];
  const auto it = std::upper_bound(ends.begin(), ends.end(), cell);
  return static_cast<int>(std::min<std::ptrdiff_t>(it - ends.begin(), ends.size() - 1));
}

int ParticleExchange::owner_of(const double x[3]) const {
  int coordinate[3] = {0, 0, 0};
  for (int d = 0; d < grid_.dim(); ++d) {
    PetscInt cell = static_cast<PetscInt>(std::floor((x[d] - grid_.lower()[d]) / grid_.h()));
    cell = std::clamp<PetscInt>(cell, 0, grid_.cells()[d] - 1);
    coordinate[d] = rank_coordinate(d, cell);
  }
  return coordinate[0] + static_cast<int>(ranks_[0]) *
                             (coordinate[1] + static_cast<int>(ranks_[1]) * coordinate[2]);
}

void ParticleExchange::send_receive(Particles& particles,
                                    const std::vector<std::vector<size_t>>& outgoing,
                                    bool drop_sent) const {
  // Pack: x(3), n(3), region, id per particle, as doubles (ids < 2^53).
  constexpr int kWidth = 8;
  std::vector<int> send_counts(size_, 0), receive_counts(size_, 0);
  std::vector<int> send_offsets(size_, 0), receive_offsets(size_, 0);
  std::vector<double> send;
  for (int r = 0; r < size_; ++r) {
    send_offsets[r] = static_cast<int>(send.size());
    for (size_t p : outgoing[r]) {
      for (int d = 0; d < 3; ++d) send.push_back(particles.position[d][p]);
      for (int d = 0; d < 3; ++d) send.push_back(particles.normal[d][p]);
      send.push_back(particles.region[p]);
      send.push_back(static_cast<double>(particles.id[p]));
    }
    send_counts[r] = static_cast<int>(send.size()) - send_offsets[r];
  }
  MPI_Alltoall(send_counts.data(), 1, MPI_INT, receive_counts.data(), 1, MPI_INT, grid_.comm());
  int total = 0;
  for (int r = 0; r < size_; ++r) {
    receive_offsets[r] = total;
    total += receive_counts[r];
  }
  std::vector<double> receive(total);
  MPI_Alltoallv(send.data(), send_counts.data(), send_offsets.data(), MPI_DOUBLE, receive.data(),
                receive_counts.data(), receive_offsets.data(), MPI_DOUBLE, grid_.comm());
  if (drop_sent) {
    std::vector<char> keep(particles.owned, 1);
    for (int r = 0; r < size_; ++r)
      for (size_t p : outgoing[r]) keep[p] = 0;
    particles.keep_owned_where(keep);
  }
  for (int at = 0; at < total; at += kWidth) {
    const double* f = &receive[at];
    particles.push_back(f, f + 3, static_cast<int>(f[6]), static_cast<std::int64_t>(f[7]));
  }
}

void ParticleExchange::migrate(Particles& particles) const {
  particles.resize(particles.owned);  // halo copies are stale after advection
  std::vector<std::vector<size_t>> outgoing(size_);
  for (size_t p = 0; p < particles.owned; ++p) {
    const double x[3] = {particles.position[0][p], particles.position[1][p],
                         particles.position[2][p]};
    const int owner = owner_of(x);
    if (owner != rank_) outgoing[owner].push_back(p);
  }
  send_receive(particles, outgoing, true);
  particles.owned = particles.size();
}

void ParticleExchange::exchange_halo(Particles& particles, double width) const {
  particles.resize(particles.owned);
  std::vector<std::vector<size_t>> outgoing(size_);
  const int dim = grid_.dim();
  for (size_t p = 0; p < particles.owned; ++p) {
    // Ranks whose cells come within `width` of the particle.
    int low[3] = {0, 0, 0}, high[3] = {0, 0, 0};
    for (int d = 0; d < dim; ++d) {
      const double x = particles.position[d][p];
      auto cell = [&](double y) {
        return std::clamp<PetscInt>(
            static_cast<PetscInt>(std::floor((y - grid_.lower()[d]) / grid_.h())), 0,
            grid_.cells()[d] - 1);
      };
      low[d] = rank_coordinate(d, cell(x - width));
      high[d] = rank_coordinate(d, cell(x + width));
    }
    for (int k = low[2]; k <= high[2]; ++k)
      for (int j = low[1]; j <= high[1]; ++j)
        for (int i = low[0]; i <= high[0]; ++i) {
          const int r = i + static_cast<int>(ranks_[0]) * (j + static_cast<int>(ranks_[1]) * k);
          if (r != rank_) outgoing[r].push_back(p);
        }
  }
  send_receive(particles, outgoing, false);
}

}  // namespace mlsls

#include "model/parallel/replicated_grid.h"

#include <algorithm>
#include <bit>
#include <limits>
#include <stdexcept>

#include "model/parallel/mpi_util.h"

namespace tribofix::parallel {

ReplicatedGrid::ReplicatedGrid(MPI_Comm comm) {
  mpi_check(MPI_Comm_dup(comm, &comm_), "MPI_Comm_dup");
  rank_ = comm_rank(comm_);
  size_ = comm_size(comm_);
}

ReplicatedGrid::~ReplicatedGrid() {
  if (comm_ == MPI_COMM_NULL) return;
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Comm_free(&comm_);
}

void ReplicatedGrid::sum(std::span<double> values) {
  if (size_ <= 1 || values.empty()) return;
  const std::size_t n = values.size();
  if (n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::runtime_error("ReplicatedGrid::sum: more values than one MPI message holds");
  const auto count = static_cast<int>(n);
  gathered_.resize(n * static_cast<std::size_t>(size_));
  mpi_check(MPI_Allgather(values.data(), count, MPI_DOUBLE, gathered_.data(), count, MPI_DOUBLE, comm_),
            "MPI_Allgather");
  // Every rank adds the same parts in the same order: 0 + v_0 + v_1 + ... (the leading 0 makes
  // a rank's -0.0 a +0.0 on every rank alike).
  std::fill(values.begin(), values.end(), 0.0);
  for (std::size_t r = 0; r < static_cast<std::size_t>(size_); ++r) {
    const double* part = gathered_.data() + r * n;
    for (std::size_t c = 0; c < n; ++c) values[c] += part[c];
  }
}

bool ReplicatedGrid::same_on_every_rank(std::uint64_t fingerprint) const {
  if (size_ <= 1) return true;
  // The maximum of the value and of its complement: both equal on every rank iff min == max.
  std::uint64_t local[2] = {fingerprint, ~fingerprint}, global[2] = {0, 0};
  mpi_check(MPI_Allreduce(local, global, 2, MPI_UINT64_T, MPI_MAX, comm_), "MPI_Allreduce");
  return global[0] == fingerprint && ~global[1] == fingerprint;
}

std::uint64_t fingerprint(std::span<const double> values, std::uint64_t seed) {
  // Each word is mixed in with the splitmix64 finaliser (Steele et al. 2014), whose shifts carry
  // every input bit into every output bit: a plain multiply (FNV over words) never moves a sign
  // bit down, so an even number of sign flips cancelled out.
  std::uint64_t h = seed;
  for (double v : values) {
    std::uint64_t z = h ^ std::bit_cast<std::uint64_t>(v);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    h = z ^ (z >> 31);
  }
  return h;
}

}  // namespace tribofix::parallel

#include "model/fluid/slab_partition.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include "model/parallel/mpi_util.h"

namespace tribofix::fluid {
namespace {
constexpr int kHaloUpTag = 7201;    // a rank's top layer, to the rank above (its lower ghosts)
constexpr int kHaloDownTag = 7202;  // a rank's bottom layer, to the rank below (its upper ghosts)

int checked_int(std::size_t n, const char* what) {
  if (n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::runtime_error(std::string("gas slabs: ") + what + " larger than one MPI message holds");
  return static_cast<int>(n);
}
}  // namespace

using parallel::mpi_check;

SlabPartition::SlabPartition(MPI_Comm comm, int slab_axis, int layers) : slab_axis_(slab_axis), layers_(layers) {
  rank_ = parallel::comm_rank(comm);
  size_ = parallel::comm_size(comm);
  if (layers < size_)
    throw std::invalid_argument("gas slabs: " + std::to_string(layers) + " cell layers along the slab axis for " +
                                std::to_string(size_) + " ranks (each rank needs at least one layer)");
  mpi_check(MPI_Comm_dup(comm, &comm_), "MPI_Comm_dup");
}

SlabPartition::~SlabPartition() {
  if (comm_ == MPI_COMM_NULL) return;
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Comm_free(&comm_);
}

int SlabPartition::first_layer(int r) const {
  return static_cast<int>(static_cast<long long>(layers_) * r / size_);
}
int SlabPartition::end_layer(int r) const { return first_layer(r + 1); }

std::pair<std::size_t, std::size_t> SlabPartition::rows(int r, std::size_t plane, int field_layers) const {
  const int first = first_layer(r);
  const int end = r == size_ - 1 ? field_layers : end_layer(r);
  return {static_cast<std::size_t>(first) * plane, static_cast<std::size_t>(end) * plane};
}

void SlabPartition::sum(std::span<double> values) const {
  if (size_ <= 1 || values.empty()) return;
  const std::size_t n = values.size();
  const int count = checked_int(n, "a sum");
  gathered_.resize(n * static_cast<std::size_t>(size_));
  mpi_check(MPI_Allgather(values.data(), count, MPI_DOUBLE, gathered_.data(), count, MPI_DOUBLE, comm_),
            "MPI_Allgather");
  std::fill(values.begin(), values.end(), 0.0);
  for (std::size_t r = 0; r < static_cast<std::size_t>(size_); ++r)
    for (std::size_t i = 0; i < n; ++i) values[i] += gathered_[r * n + i];
}

double SlabPartition::sum(double value) const {
  sum(std::span<double>(&value, 1));
  return value;
}

void SlabPartition::gather(std::span<double> field, std::size_t plane, int field_layers) const {
  if (size_ <= 1) return;
  if (field.size() != plane * static_cast<std::size_t>(field_layers))
    throw std::logic_error("gas slabs: gather of a field of the wrong size");
  counts_.resize(static_cast<std::size_t>(size_));
  displacements_.resize(static_cast<std::size_t>(size_));
  for (int r = 0; r < size_; ++r) {
    const auto [begin, end] = rows(r, plane, field_layers);
    counts_[static_cast<std::size_t>(r)] = checked_int(end - begin, "a field");
    displacements_[static_cast<std::size_t>(r)] = checked_int(begin, "a field");
  }
  // In place: each rank's own rows are already where they belong.
  mpi_check(MPI_Allgatherv(MPI_IN_PLACE, 0, MPI_DATATYPE_NULL, field.data(), counts_.data(), displacements_.data(),
                           MPI_DOUBLE, comm_),
            "MPI_Allgatherv");
}

void SlabPartition::exchange_halo(std::span<double> local, std::size_t plane) const {
  if (local.size() < 3 * plane) throw std::logic_error("gas slabs: a halo buffer without its two ghost layers");
  double* below = local.data();
  double* above = local.data() + (local.size() - plane);
  std::fill_n(below, plane, 0.0);
  std::fill_n(above, plane, 0.0);
  if (size_ <= 1) return;
  const int count = checked_int(plane, "a layer");
  const double* first_owned = local.data() + plane;
  const double* last_owned = above - plane;
  MPI_Request requests[4];
  int n = 0;
  if (rank_ > 0) {
    mpi_check(MPI_Irecv(below, count, MPI_DOUBLE, rank_ - 1, kHaloUpTag, comm_, &requests[n++]), "MPI_Irecv");
    mpi_check(MPI_Isend(first_owned, count, MPI_DOUBLE, rank_ - 1, kHaloDownTag, comm_, &requests[n++]), "MPI_Isend");
  }
  if (rank_ < size_ - 1) {
    mpi_check(MPI_Irecv(above, count, MPI_DOUBLE, rank_ + 1, kHaloDownTag, comm_, &requests[n++]), "MPI_Irecv");
    mpi_check(MPI_Isend(last_owned, count, MPI_DOUBLE, rank_ + 1, kHaloUpTag, comm_, &requests[n++]), "MPI_Isend");
  }
  mpi_check(MPI_Waitall(n, requests, MPI_STATUSES_IGNORE), "MPI_Waitall");
}

}  // namespace tribofix::fluid

#include "model/parallel/load_balance.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "model/parallel/mpi_util.h"

namespace tribofix::parallel {

LoadReport load_report(std::span<const std::int64_t> per_rank) {
  LoadReport r;
  r.per_rank.assign(per_rank.begin(), per_rank.end());
  if (per_rank.empty()) return r;
  r.max = r.min = per_rank[0];
  for (std::size_t i = 0; i < per_rank.size(); ++i) {
    r.total += per_rank[i];
    if (per_rank[i] > r.max) {
      r.max = per_rank[i];
      r.busiest = static_cast<int>(i);
    }
    r.min = std::min(r.min, per_rank[i]);
  }
  r.mean = static_cast<double>(r.total) / static_cast<double>(per_rank.size());
  r.imbalance = r.total > 0 ? static_cast<double>(r.max) / r.mean : 1.0;
  return r;
}

LoadReport load_report(const OwnershipMap& map, std::span<const std::int64_t> per_cell) {
  if (per_cell.size() != map.cell_count())
    throw std::invalid_argument("load report: " + std::to_string(per_cell.size()) + " counts for " +
                                std::to_string(map.cell_count()) + " cells");
  std::vector<std::int64_t> per_rank(static_cast<std::size_t>(map.ranks()), 0);
  for (std::size_t c = 0; c < per_cell.size(); ++c) per_rank[static_cast<std::size_t>(map.owner(c))] += per_cell[c];
  return load_report(per_rank);
}

LoadReport gather_load(MPI_Comm comm, std::int64_t local_count) {
  std::vector<std::int64_t> per_rank(static_cast<std::size_t>(comm_size(comm)));
  mpi_check(MPI_Allgather(&local_count, 1, MPI_INT64_T, per_rank.data(), 1, MPI_INT64_T, comm), "MPI_Allgather");
  return load_report(per_rank);
}

std::string format_load(const LoadReport& report, const char* what) {
  char text[256];
  std::snprintf(text, sizeof text, "%zu ranks: %s per rank min %lld max %lld mean %.6g, imbalance max/mean %.4g (rank %d)",
                report.per_rank.size(), what, static_cast<long long>(report.min), static_cast<long long>(report.max),
                report.mean, report.imbalance, report.busiest);
  return text;
}

RebalancePolicy::RebalancePolicy(double threshold, std::optional<double> interval, double start_time)
    : threshold_(threshold), interval_(interval), last_check_(start_time) {
  if (!(threshold >= 1.0)) throw std::invalid_argument("re-balance threshold must be >= 1 (max/mean)");
  if (interval && !(*interval > 0.0)) throw std::invalid_argument("re-balance interval must be positive");
}

bool RebalancePolicy::due(double time) const {
  // A relative tolerance so that a check at n * DLB_DT is not missed by round-off of the sum of
  // time steps.
  return interval_ && time - last_check_ >= *interval_ * (1.0 - 1e-9);
}

bool RebalancePolicy::decide(double time, const LoadReport& report) {
  if (!due(time)) return false;
  last_check_ = time;
  return report.imbalance > threshold_;
}

}  // namespace tribofix::parallel

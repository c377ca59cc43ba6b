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

OwnershipMap keep_owners(const OwnershipMap& before, const OwnershipMap& fresh, std::span<const std::int64_t> per_cell) {
  if (before.cells() != fresh.cells() || before.ranks() != fresh.ranks())
    throw std::invalid_argument("keep_owners: the two maps differ in cells or ranks");
  if (per_cell.size() != fresh.cell_count())
    throw std::invalid_argument("keep_owners: " + std::to_string(per_cell.size()) + " counts for " +
                                std::to_string(fresh.cell_count()) + " cells");
  const auto ranks = static_cast<std::size_t>(fresh.ranks());
  std::vector<std::int64_t> overlap(ranks * ranks, 0);  // [old rank][new part]
  for (std::size_t c = 0; c < per_cell.size(); ++c)
    overlap[static_cast<std::size_t>(before.owner(c)) * ranks + static_cast<std::size_t>(fresh.owner(c))] += per_cell[c];
  std::vector<std::size_t> order(overlap.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return overlap[a] > overlap[b]; });
  std::vector<int> rank_of_part(ranks, -1);
  std::vector<std::uint8_t> rank_taken(ranks, 0);
  for (std::size_t k : order) {
    const std::size_t old_rank = k / ranks, part = k % ranks;
    if (overlap[k] == 0) break;  // the rest is paired in order below
    if (rank_taken[old_rank] || rank_of_part[part] >= 0) continue;
    rank_of_part[part] = static_cast<int>(old_rank);
    rank_taken[old_rank] = 1;
  }
  std::size_t next = 0;
  for (std::size_t part = 0; part < ranks; ++part) {
    if (rank_of_part[part] >= 0) continue;
    while (rank_taken[next]) ++next;
    rank_of_part[part] = static_cast<int>(next);
    rank_taken[next] = 1;
  }
  std::vector<int> owners(fresh.cell_count());
  for (std::size_t c = 0; c < owners.size(); ++c) owners[c] = rank_of_part[static_cast<std::size_t>(fresh.owner(c))];
  return OwnershipMap::from_owners(fresh.cells(), fresh.ranks(), std::move(owners));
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

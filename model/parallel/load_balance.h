// Load imbalance of a decomposition and the re-balance decision (design.md §6).
//
// Imbalance = max over ranks of the particles a rank owns / mean over ranks (1 = perfect; 2 =
// the busiest rank does twice the average work, so the run goes at half the speed a balanced one
// would). The decision: every DLB_DT of simulated time the imbalance is measured, and when it
// exceeds DLB_IMBALANCE the map is recomputed (METIS with the current particle counts per cell).
#pragma once

#include <mpi.h>

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "model/parallel/ownership_map.h"

namespace tribofix::parallel {

struct LoadReport {
  std::vector<std::int64_t> per_rank;  // particles (or any work count) per rank
  std::int64_t total = 0;
  std::int64_t max = 0;
  std::int64_t min = 0;
  int busiest = 0;                     // lowest rank holding max
  double mean = 0.0;
  double imbalance = 1.0;              // max / mean; 1 when there is nothing to balance
};

LoadReport load_report(std::span<const std::int64_t> per_rank);
// Per-rank totals of per-cell counts under map (serial; the same on every rank).
LoadReport load_report(const OwnershipMap& map, std::span<const std::int64_t> per_cell);
// Collective: gathers every rank's local count.
LoadReport gather_load(MPI_Comm comm, std::int64_t local_count);

// A new map (a re-partition) with its parts renumbered so that the ranks keep as many of their
// particles as they can: METIS numbers its parts freely, so without this a re-partition can move
// nearly every particle (on the reduced Sippola at 2 ranks, 69 000 migrations in 12 checks).
// The pairs (old rank, new part) are taken by decreasing particle overlap (per_cell: the
// particles of each cell), greedily, ties to the lower old rank then the lower part; the same on
// every rank. Parts and ranks left over are paired in increasing order.
OwnershipMap keep_owners(const OwnershipMap& before, const OwnershipMap& fresh, std::span<const std::int64_t> per_cell);

// "4 ranks: particles per rank min 100 max 400 mean 250, imbalance max/mean 1.6 (rank 3)"
std::string format_load(const LoadReport& report, const char* what = "particles");

class RebalancePolicy {
 public:
  // threshold: DLB_IMBALANCE (> 1); interval: DLB_DT in simulated seconds, nullopt = never.
  RebalancePolicy(double threshold, std::optional<double> interval, double start_time = 0.0);

  // True when a check is due at this time (time - last check >= interval).
  bool due(double time) const;
  // At a due check: records the check time and says whether the map should be recomputed
  // (imbalance > threshold). Not due: false, nothing recorded.
  bool decide(double time, const LoadReport& report);

  double threshold() const { return threshold_; }
  std::optional<double> interval() const { return interval_; }

 private:
  double threshold_;
  std::optional<double> interval_;
  double last_check_;
};

}  // namespace tribofix::parallel

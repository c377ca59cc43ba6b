// The DEM's contact history in a restart file keyed by particle ids, written collectively by N
// ranks (docs/parallel.md "The DEM on N ranks", Restart). The serial restart stores the history
// in the order of the neighbour list rebuilt from the restored particles (one slot per pair of
// that list); N ranks have no common list, so they write one row per pair with history instead:
//   <group>/  attributes layout = "pair_ids", entries (global row count)
//   ids       int64   (entries, 2): the pair's ids, lower first
//   spring    float64 (entries, 3): the tangential spring, oriented from the lower id to the higher
//   state     float64 (entries, 2): the contact state
// Rows: rank 0's entries, then rank 1's, ... (offsets from MPI_Exscan); each pair once. A reader
// on any rank count applies them by id to the list it builds (DemParallel::apply_history).
#pragma once

#include <hdf5.h>
#include <mpi.h>

#include <vector>

#include "model/parallel/dem_parallel.h"

namespace tribofix::parallel {

inline constexpr const char* kPairHistoryLayout = "pair_ids";

// Collective, into an open group of a file opened with an MPI-IO file access list: every rank's
// entries (each pair on one rank only). Throws tribofix::io::RestartError naming the dataset.
void write_pair_history_collective(MPI_Comm comm, hid_t group, const std::vector<PairHistory>& mine);

// Any group: true when it holds the id-keyed layout above (the attribute layout = "pair_ids").
bool is_pair_history(hid_t group);
// Serial (every rank reads the whole group): the entries. Throws RestartError naming the file
// and the dataset when a dataset is missing or has another shape or type.
std::vector<PairHistory> read_pair_history(hid_t group);

}  // namespace tribofix::parallel

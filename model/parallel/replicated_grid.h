// The gas grid replicated on every rank for CFD-DEM (docs/parallel.md "CFD-DEM on N ranks", the
// first stage of issue 7 item 6; the distributed gas solve is item 2). Each rank deposits its
// owned particles into whole-grid arrays, ReplicatedGrid::sum adds them over the ranks with the
// same bits on every rank, every rank then runs the same gas step (same inputs, same bits), and
// same_on_every_rank checks that cheaply after each step (a fingerprint of the fields).
#pragma once

#include <mpi.h>

#include <cstdint>
#include <span>
#include <vector>

namespace tribofix::parallel {

class ReplicatedGrid {
 public:
  explicit ReplicatedGrid(MPI_Comm comm);  // works on a duplicate: its messages never meet others'
  ~ReplicatedGrid();
  ReplicatedGrid(const ReplicatedGrid&) = delete;
  ReplicatedGrid& operator=(const ReplicatedGrid&) = delete;

  int rank() const { return rank_; }
  int ranks() const { return size_; }

  // Collective, the same length on every rank: values[c] = sum over the ranks of their values[c].
  // One MPI_Allgather brings every rank's part to every rank, and each adds them in rank order
  // (((0 + v_0) + v_1) + ...), so the result is the same bits on every rank and does not depend
  // on the MPI library's reduction tree (MPI_Allreduce promises neither). One collective per
  // call (a Reduce + Bcast would be two); each rank holds ranks x n values meanwhile, which is
  // small for the grids CFD-DEM runs replicated.
  void sum(std::span<double> values);
  // Collective: true on every rank when every rank passed the same fingerprint.
  bool same_on_every_rank(std::uint64_t fingerprint) const;

 private:
  MPI_Comm comm_ = MPI_COMM_NULL;
  int rank_ = 0, size_ = 1;
  std::vector<double> gathered_;  // ranks x n
};

// A 64-bit fingerprint of the bit patterns of values (each 8-byte word mixed in with the
// splitmix64 finaliser), chained through seed: equal fields give equal fingerprints; one
// differing bit almost surely does not.
std::uint64_t fingerprint(std::span<const double> values, std::uint64_t seed = 0x9e3779b97f4a7c15ull);

}  // namespace tribofix::parallel

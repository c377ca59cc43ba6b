// Which rank owns each cell of the Cartesian grid (design.md §6). Two kinds of map:
//   Cartesian blocks: NODESI x NODESJ x NODESK boxes of cells (MFIX's layout, mfix.md §4.10);
//     along each axis the n cells are split into p runs as evenly as possible (run b holds cells
//     [b n / p, (b+1) n / p)), and block (bi, bj, bk) is rank bi + NODESI (bj + NODESJ bk).
//   General maps: one owner per cell, e.g. from METIS (metis_partition.h).
// Cells are numbered as in grid::CartesianGrid: id = i + IMAX (j + JMAX k), 0-based.
// A map is the same on every rank (built identically or broadcast), so owner() needs no messages.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "model/grid/cartesian_grid.h"

namespace tribofix::parallel {

class OwnershipMap {
 public:
  OwnershipMap() = default;

  // Blocks; throws std::invalid_argument when a count is < 1 or exceeds the cells on its axis
  // (an empty block; the keyword check in decomposition_settings.h reports this to the user).
  static OwnershipMap cartesian(std::array<int, 3> cells, std::array<int, 3> nodes);
  // One owner per cell in [0, ranks); throws std::invalid_argument on a bad owner or size.
  static OwnershipMap from_owners(std::array<int, 3> cells, int ranks, std::vector<int> owners);

  int ranks() const { return ranks_; }
  std::array<int, 3> cells() const { return cells_; }
  std::size_t cell_count() const { return owner_.size(); }
  std::size_t cell_id(int i, int j, int k) const {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(cells_[0]) * (static_cast<std::size_t>(j) + static_cast<std::size_t>(cells_[1]) * k);
  }
  grid::CellIndex cell_index(std::size_t id) const;
  bool inside(int i, int j, int k) const {
    return i >= 0 && j >= 0 && k >= 0 && i < cells_[0] && j < cells_[1] && k < cells_[2];
  }
  int owner(std::size_t cell) const { return owner_[cell]; }
  int owner(int i, int j, int k) const { return owner_[cell_id(i, j, k)]; }
  std::span<const int> owners() const { return owner_; }

  // Cartesian block maps: the blocks per axis and rank r's cell range [lo, hi) per axis.
  bool is_block() const { return block_; }
  std::array<int, 3> nodes() const { return nodes_; }
  std::array<int, 3> block_lo(int rank) const;
  std::array<int, 3> block_hi(int rank) const;

  // The cells of a rank, in increasing id; the number of cells of every rank.
  std::vector<std::size_t> cells_of(int rank) const;
  std::vector<std::int64_t> cell_counts() const;

 private:
  std::array<int, 3> cells_{1, 1, 1};
  std::array<int, 3> nodes_{1, 1, 1};
  int ranks_ = 1;
  bool block_ = false;
  std::vector<int> owner_{0};
};

// Start of run b of p along n cells (run b is [split_start(n,p,b), split_start(n,p,b+1))).
inline int split_start(int n, int p, int b) {
  return static_cast<int>(static_cast<std::int64_t>(b) * n / p);
}

}  // namespace tribofix::parallel

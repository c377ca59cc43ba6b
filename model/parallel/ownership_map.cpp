#include "model/parallel/ownership_map.h"

#include <stdexcept>
#include <string>

namespace tribofix::parallel {

OwnershipMap OwnershipMap::cartesian(std::array<int, 3> cells, std::array<int, 3> nodes) {
  OwnershipMap map;
  for (int a = 0; a < 3; ++a) {
    const auto s = static_cast<std::size_t>(a);
    if (cells[s] < 1) throw std::invalid_argument("ownership map: a grid axis has no cells");
    if (nodes[s] < 1 || nodes[s] > cells[s])
      throw std::invalid_argument("ownership map: " + std::to_string(nodes[s]) + " blocks along axis " +
                                  std::to_string(a) + " of " + std::to_string(cells[s]) + " cells");
  }
  map.cells_ = cells;
  map.nodes_ = nodes;
  map.ranks_ = nodes[0] * nodes[1] * nodes[2];
  map.block_ = true;
  // Block index of every cell coordinate, per axis.
  std::array<std::vector<int>, 3> block_of;
  for (std::size_t a = 0; a < 3; ++a) {
    block_of[a].resize(static_cast<std::size_t>(cells[a]));
    for (int b = 0; b < nodes[a]; ++b)
      for (int c = split_start(cells[a], nodes[a], b); c < split_start(cells[a], nodes[a], b + 1); ++c)
        block_of[a][static_cast<std::size_t>(c)] = b;
  }
  map.owner_.assign(static_cast<std::size_t>(cells[0]) * cells[1] * cells[2], 0);
  for (int k = 0; k < cells[2]; ++k)
    for (int j = 0; j < cells[1]; ++j)
      for (int i = 0; i < cells[0]; ++i)
        map.owner_[map.cell_id(i, j, k)] =
            block_of[0][static_cast<std::size_t>(i)] +
            nodes[0] * (block_of[1][static_cast<std::size_t>(j)] + nodes[1] * block_of[2][static_cast<std::size_t>(k)]);
  return map;
}

OwnershipMap OwnershipMap::from_owners(std::array<int, 3> cells, int ranks, std::vector<int> owners) {
  if (ranks < 1) throw std::invalid_argument("ownership map: fewer than one rank");
  if (cells[0] < 1 || cells[1] < 1 || cells[2] < 1) throw std::invalid_argument("ownership map: a grid axis has no cells");
  if (owners.size() != static_cast<std::size_t>(cells[0]) * cells[1] * cells[2])
    throw std::invalid_argument("ownership map: " + std::to_string(owners.size()) + " owners for " +
                                std::to_string(static_cast<std::size_t>(cells[0]) * cells[1] * cells[2]) + " cells");
  for (int o : owners)
    if (o < 0 || o >= ranks) throw std::invalid_argument("ownership map: owner " + std::to_string(o) + " outside [0, " +
                                                         std::to_string(ranks) + ")");
  OwnershipMap map;
  map.cells_ = cells;
  map.ranks_ = ranks;
  map.block_ = false;
  map.owner_ = std::move(owners);
  return map;
}

grid::CellIndex OwnershipMap::cell_index(std::size_t id) const {
  grid::CellIndex c;
  c.i = static_cast<int>(id % static_cast<std::size_t>(cells_[0]));
  id /= static_cast<std::size_t>(cells_[0]);
  c.j = static_cast<int>(id % static_cast<std::size_t>(cells_[1]));
  c.k = static_cast<int>(id / static_cast<std::size_t>(cells_[1]));
  return c;
}

std::array<int, 3> OwnershipMap::block_lo(int rank) const {
  if (!block_) throw std::logic_error("block_lo of a map that is not a Cartesian block map");
  const int b[3] = {rank % nodes_[0], (rank / nodes_[0]) % nodes_[1], rank / (nodes_[0] * nodes_[1])};
  std::array<int, 3> lo{};
  for (std::size_t a = 0; a < 3; ++a) lo[a] = split_start(cells_[a], nodes_[a], b[a]);
  return lo;
}

std::array<int, 3> OwnershipMap::block_hi(int rank) const {
  if (!block_) throw std::logic_error("block_hi of a map that is not a Cartesian block map");
  const int b[3] = {rank % nodes_[0], (rank / nodes_[0]) % nodes_[1], rank / (nodes_[0] * nodes_[1])};
  std::array<int, 3> hi{};
  for (std::size_t a = 0; a < 3; ++a) hi[a] = split_start(cells_[a], nodes_[a], b[a] + 1);
  return hi;
}

std::vector<std::size_t> OwnershipMap::cells_of(int rank) const {
  std::vector<std::size_t> out;
  for (std::size_t c = 0; c < owner_.size(); ++c)
    if (owner_[c] == rank) out.push_back(c);
  return out;
}

std::vector<std::int64_t> OwnershipMap::cell_counts() const {
  std::vector<std::int64_t> counts(static_cast<std::size_t>(ranks_), 0);
  for (int o : owner_) ++counts[static_cast<std::size_t>(o)];
  return counts;
}

}  // namespace tribofix::parallel

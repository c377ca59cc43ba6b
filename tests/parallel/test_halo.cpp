// Halo exchange of cell fields over block and METIS maps, 1 and 2 layers, face and box
// stencils, at 1, 2 and 4 ranks: every owned cell holds its global index, and after the
// exchange every ghost must hold its own global index, and the ghost set must be exactly the
// foreign cells a brute-force search over the stencil finds.
#include <gtest/gtest.h>

#include <cstdlib>
#include <set>

#include "model/parallel/halo_exchange.h"
#include "model/parallel/metis_partition.h"
#include "parallel/mpi_test_support.h"

namespace tribofix::parallel {
namespace {

using testing::world_rank;
using testing::world_size;

std::vector<OwnershipMap> maps_to_try(std::array<int, 3> cells) {
  std::vector<OwnershipMap> maps;
  for (const auto& nodes : testing::block_layouts(world_size()))
    if (nodes[0] <= cells[0] && nodes[1] <= cells[1] && nodes[2] <= cells[2])
      maps.push_back(OwnershipMap::cartesian(cells, nodes));
  const std::size_t n = static_cast<std::size_t>(cells[0]) * cells[1] * cells[2];
  std::vector<std::int64_t> fluid(n, 1), particles(n, 0);
  for (std::size_t c = 0; c < n; ++c) particles[c] = static_cast<std::int64_t>((c * 7919) % 13);  // uneven
  maps.push_back(metis_map(MPI_COMM_WORLD, cells, fluid, particles));
  return maps;
}

// Brute force: the foreign cells within the stencil of a cell this rank owns.
std::set<std::size_t> expected_ghosts(const OwnershipMap& map, int layers, Stencil stencil) {
  std::set<std::size_t> out;
  const int rank = world_rank();
  const auto n = map.cells();
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        if (map.owner(i, j, k) == rank) continue;
        bool near = false;
        for (int k2 = 0; k2 < n[2] && !near; ++k2)
          for (int j2 = 0; j2 < n[1] && !near; ++j2)
            for (int i2 = 0; i2 < n[0] && !near; ++i2) {
              if (map.owner(i2, j2, k2) != rank) continue;
              const int di = std::abs(i - i2), dj = std::abs(j - j2), dk = std::abs(k - k2);
              near = stencil == Stencil::Faces ? di + dj + dk <= layers : std::max({di, dj, dk}) <= layers;
            }
        if (near) out.insert(map.cell_id(i, j, k));
      }
  return out;
}

// The brute-force ghost set of every rank (each rank computes all of them from the map).
std::vector<std::set<std::size_t>> all_ghost_sets(const OwnershipMap& map, int layers, Stencil stencil) {
  std::vector<std::set<std::size_t>> out(static_cast<std::size_t>(map.ranks()));
  const auto n = map.cells();
  for (std::size_t c = 0; c < map.cell_count(); ++c) {
    const grid::CellIndex at = map.cell_index(c);
    for (int dk = -layers; dk <= layers; ++dk)
      for (int dj = -layers; dj <= layers; ++dj)
        for (int di = -layers; di <= layers; ++di) {
          const int i = at.i + di, j = at.j + dj, k = at.k + dk;
          if (i < 0 || j < 0 || k < 0 || i >= n[0] || j >= n[1] || k >= n[2]) continue;
          if (stencil == Stencil::Faces && std::abs(di) + std::abs(dj) + std::abs(dk) > layers) continue;
          const int r = map.owner(i, j, k);  // rank r owns a cell within the stencil of c
          if (r != map.owner(c)) out[static_cast<std::size_t>(r)].insert(c);
        }
  }
  return out;
}

TEST(HaloExchange, GhostsHoldTheirGlobalIndex) {
  for (const std::array<int, 3> cells : {std::array<int, 3>{9, 8, 4}, std::array<int, 3>{10, 12, 1}}) {
    for (const OwnershipMap& map : maps_to_try(cells)) {
      for (int layers : {1, 2}) {
        for (Stencil stencil : {Stencil::Faces, Stencil::Box}) {
          const HaloExchange halo(MPI_COMM_WORLD, map, layers, stencil);
          const std::set<std::size_t> expected = expected_ghosts(map, layers, stencil);
          const std::set<std::size_t> got(halo.ghost_cells().begin(), halo.ghost_cells().end());
          EXPECT_EQ(got, expected) << "layers " << layers << (map.is_block() ? " block" : " metis");
          EXPECT_EQ(halo.owned_count(), map.cells_of(world_rank()).size());
          // One component and three, ghosts poisoned first.
          for (int components : {1, 3}) {
            const auto w = static_cast<std::size_t>(components);
            std::vector<double> field(halo.local_count() * w, -1.0);
            for (std::size_t l = 0; l < halo.owned_count(); ++l)
              for (std::size_t c = 0; c < w; ++c) field[l * w + c] = static_cast<double>(halo.owned_cells()[l] * w + c);
            halo.exchange(field, components);
            std::size_t wrong = 0;
            for (std::size_t g = 0; g < halo.ghost_count(); ++g)
              for (std::size_t c = 0; c < w; ++c)
                if (field[(halo.owned_count() + g) * w + c] != static_cast<double>(halo.ghost_cells()[g] * w + c)) ++wrong;
            EXPECT_EQ(wrong, 0u) << "layers " << layers << " components " << components;
            // Owned values are untouched.
            for (std::size_t l = 0; l < halo.owned_count(); ++l)
              EXPECT_EQ(field[l * w], static_cast<double>(halo.owned_cells()[l] * w));
          }
          // Reverse: every rank puts rank + 1 into each of its ghost cells; an owned cell then
          // gains the sum of rank + 1 over the ranks that hold it as a ghost (brute force).
          {
            std::vector<double> field(halo.local_count(), 0.0);
            for (std::size_t g = 0; g < halo.ghost_count(); ++g) field[halo.owned_count() + g] = world_rank() + 1.0;
            halo.reverse_add(field);
            const std::vector<std::set<std::size_t>> ghosts_of = all_ghost_sets(map, layers, stencil);
            std::size_t wrong = 0;
            for (std::size_t l = 0; l < halo.owned_count(); ++l) {
              double expected_sum = 0.0;
              for (int r = 0; r < world_size(); ++r)
                if (ghosts_of[static_cast<std::size_t>(r)].count(halo.owned_cells()[l])) expected_sum += r + 1.0;
              if (field[l] != expected_sum) ++wrong;
            }
            EXPECT_EQ(wrong, 0u) << "reverse_add, layers " << layers;
          }
          // Local numbering is consistent.
          for (std::size_t g = 0; g < halo.ghost_count(); ++g)
            EXPECT_EQ(halo.local_index(halo.ghost_cells()[g]), static_cast<std::int64_t>(halo.owned_count() + g));
        }
      }
    }
  }
}

TEST(HaloExchange, RefusesBadFields) {
  const OwnershipMap map = OwnershipMap::cartesian({6, 6, 1}, {1, world_size(), 1});
  const HaloExchange halo(MPI_COMM_WORLD, map, 1);
  std::vector<double> field(halo.local_count() + 1);
  EXPECT_THROW(halo.exchange(field), std::invalid_argument);
  EXPECT_THROW(HaloExchange(MPI_COMM_WORLD, map, 0), std::invalid_argument);
}

}  // namespace
}  // namespace tribofix::parallel

// Particle migration and ghosts over block and METIS maps at 1, 2 and 4 ranks: a seeded random
// particle set, dealt out to the ranks without regard to cells, keeps its count, ids, mass and
// every column bit for bit through migration; every particle ends on the owner of its cell; the
// ghosts are exactly the set a brute-force test over all cells predicts; refresh() updates them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include "model/parallel/load_balance.h"
#include "model/parallel/metis_partition.h"
#include "model/parallel/mpi_util.h"
#include "model/parallel/particle_migration.h"
#include "parallel/mpi_test_support.h"

namespace tribofix::parallel {
namespace {

using testing::world_rank;
using testing::world_size;

constexpr std::size_t kParticles = 3000;

std::vector<OwnershipMap> maps_to_try(const grid::CartesianGrid& grid, const des::ParticleStore& reference) {
  std::vector<OwnershipMap> maps;
  for (const auto& nodes : testing::block_layouts(world_size()))
    maps.push_back(OwnershipMap::cartesian(grid.cells(), nodes));
  std::vector<std::int64_t> fluid(grid.cell_count(), 1), per_cell(grid.cell_count(), 0);
  for (std::size_t p = 0; p < reference.size(); ++p)
    ++per_cell[grid.cell(grid.cell_of({reference.real(des::Real::X)[p], reference.real(des::Real::Y)[p],
                                       reference.real(des::Real::Z)[p]}))];
  maps.push_back(metis_map(MPI_COMM_WORLD, grid.cells(), fluid, per_cell));
  return maps;
}

// Rank r starts with the particles whose id % size == r (scattered over the whole box).
des::ParticleStore dealt_out(const des::ParticleStore& reference) {
  des::ParticleStore store;
  store.add_column("charge");
  for (std::size_t p = 0; p < reference.size(); ++p)
    if (reference.integer(des::Int::Id)[p] % world_size() == world_rank()) testing::append_particle(store, reference, p);
  return store;
}

std::array<double, 3> position(const des::ParticleStore& s, std::size_t p) {
  return {s.real(des::Real::X)[p], s.real(des::Real::Y)[p], s.real(des::Real::Z)[p]};
}

TEST(Migration, EveryParticleEndsOnItsOwnerUnchanged) {
  const grid::CartesianGrid grid = testing::test_grid();
  const des::ParticleStore reference = testing::reference_particles(kParticles);
  double reference_mass = 0.0;
  for (std::size_t p = 0; p < reference.size(); ++p) reference_mass += reference.real(des::Real::Mass)[p];
  for (const OwnershipMap& map : maps_to_try(grid, reference)) {
    des::ParticleStore store = dealt_out(reference);
    const MigrationCounts moved = migrate_particles(MPI_COMM_WORLD, map, grid, store);
    if (world_size() == 1) {
      EXPECT_EQ(moved.sent + moved.received, 0u);
    }
    const std::vector<int> owners = particle_owners(map, grid, store, store.size());
    std::size_t misplaced = 0, changed = 0;
    std::set<std::int64_t> ids;
    double mass = 0.0;
    std::int64_t id_sum = 0;
    for (std::size_t p = 0; p < store.size(); ++p) {
      if (owners[p] != world_rank()) ++misplaced;
      const std::int64_t id = store.integer(des::Int::Id)[p];
      ids.insert(id);
      id_sum += id;
      mass += store.real(des::Real::Mass)[p];
      if (!testing::same_particle(store, p, reference, static_cast<std::size_t>(id - 1))) ++changed;
    }
    EXPECT_EQ(misplaced, 0u);
    EXPECT_EQ(changed, 0u);
    EXPECT_EQ(ids.size(), store.size()) << "a particle twice on one rank";
    const auto n = static_cast<std::int64_t>(kParticles);
    EXPECT_EQ(sum_over_ranks(MPI_COMM_WORLD, static_cast<std::int64_t>(store.size())), n);
    EXPECT_EQ(sum_over_ranks(MPI_COMM_WORLD, id_sum), n * (n + 1) / 2);
    double total_mass = 0.0;
    MPI_Allreduce(&mass, &total_mass, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    EXPECT_NEAR(total_mass, reference_mass, 1e-13 * reference_mass);  // summation order differs
    // A second migration moves nothing.
    const MigrationCounts again = migrate_particles(MPI_COMM_WORLD, map, grid, store);
    EXPECT_EQ(again.sent, 0u);
    EXPECT_EQ(again.received, 0u);
  }
}

// Brute force: ids of the foreign particles within distance of some cell this rank owns.
std::set<std::int64_t> expected_ghost_ids(const OwnershipMap& map, const grid::CartesianGrid& grid,
                                          const des::ParticleStore& reference, double distance) {
  const std::vector<int> owners = particle_owners(map, grid, reference, reference.size());
  const std::vector<std::size_t> mine = map.cells_of(world_rank());
  std::set<std::int64_t> out;
  for (std::size_t p = 0; p < reference.size(); ++p) {
    if (owners[p] == world_rank()) continue;
    for (std::size_t c : mine) {
      const grid::CellIndex at = map.cell_index(c);
      const std::array<double, 3> lo{grid.face_position(0, at.i), grid.face_position(1, at.j), grid.face_position(2, at.k)};
      const std::array<double, 3> hi{grid.face_position(0, at.i + 1), grid.face_position(1, at.j + 1),
                                     grid.face_position(2, at.k + 1)};
      if (within_distance(position(reference, p), lo, hi, distance)) {
        out.insert(reference.integer(des::Int::Id)[p]);
        break;
      }
    }
  }
  return out;
}

TEST(Ghosts, ExactlyTheParticlesNearThisRanksCells) {
  const grid::CartesianGrid grid = testing::test_grid();
  const des::ParticleStore reference = testing::reference_particles(kParticles);
  for (const OwnershipMap& map : maps_to_try(grid, reference)) {
    for (double distance : {0.0, 0.013, 0.1, 0.25}) {
      des::ParticleStore store = dealt_out(reference);
      migrate_particles(MPI_COMM_WORLD, map, grid, store);
      const std::size_t owned = store.size();
      GhostParticles ghosts(MPI_COMM_WORLD, map, grid, store, distance);
      EXPECT_EQ(ghosts.owned(), owned);
      EXPECT_EQ(store.size(), owned + ghosts.ghosts());
      std::set<std::int64_t> got;
      std::size_t changed = 0;
      for (std::size_t g = owned; g < store.size(); ++g) {
        const std::int64_t id = store.integer(des::Int::Id)[g];
        EXPECT_TRUE(got.insert(id).second) << "ghost " << id << " twice";
        if (!testing::same_particle(store, g, reference, static_cast<std::size_t>(id - 1))) ++changed;
      }
      EXPECT_EQ(changed, 0u);
      EXPECT_EQ(got, expected_ghost_ids(map, grid, reference, distance))
          << "distance " << distance << (map.is_block() ? " block map" : " METIS map");
      if (world_size() > 1 && distance >= 0.1) {
        EXPECT_GT(ghosts.ghosts(), 0u);
      }

      // Per-substep update: owners move their particles and change the charge; refresh() of
      // x and charge carries the new values to every ghost copy and nothing else.
      const std::size_t charge = *store.find_column("charge");
      for (std::size_t p = 0; p < owned; ++p) {
        store.real(des::Real::X)[p] += 1e-6;
        store.column(charge)[p] = static_cast<double>(store.integer(des::Int::Id)[p]);
      }
      ColumnSelection moved;
      moved.reals = {static_cast<std::size_t>(des::Real::X), charge};
      ghosts.refresh(MPI_COMM_WORLD, store, moved);
      std::size_t stale = 0;
      for (std::size_t g = owned; g < store.size(); ++g) {
        const std::int64_t id = store.integer(des::Int::Id)[g];
        const auto row = static_cast<std::size_t>(id - 1);
        if (store.real(des::Real::X)[g] != reference.real(des::Real::X)[row] + 1e-6 ||
            store.column(charge)[g] != static_cast<double>(id) ||
            store.real(des::Real::VY)[g] != reference.real(des::Real::VY)[row])
          ++stale;
      }
      EXPECT_EQ(stale, 0u);
      // Reverse communication: every rank puts a force (1, rank + 1, 0) on each ghost copy; the
      // owners add them up, so FX gains the number of ranks holding a copy and FY the sum of
      // their rank + 1, both exact in floating point.
      for (std::size_t p = 0; p < owned; ++p) {
        store.real(des::Real::FX)[p] = 0.0;
        store.real(des::Real::FY)[p] = 0.0;
      }
      for (std::size_t g = owned; g < store.size(); ++g) {
        store.real(des::Real::FX)[g] = 1.0;
        store.real(des::Real::FY)[g] = world_rank() + 1.0;
      }
      const std::size_t force[2] = {static_cast<std::size_t>(des::Real::FX), static_cast<std::size_t>(des::Real::FY)};
      ghosts.reverse_add(MPI_COMM_WORLD, store, force);
      std::size_t wrong_sum = 0;
      for (std::size_t p = 0; p < owned; ++p) {
        double copies = 0.0, ranks = 0.0;
        for (int r = 0; r < world_size(); ++r) {  // brute force: ranks with a cell within distance
          if (r == world_rank()) continue;
          for (std::size_t c : map.cells_of(r)) {
            const grid::CellIndex at = map.cell_index(c);
            const std::array<double, 3> lo{grid.face_position(0, at.i), grid.face_position(1, at.j),
                                           grid.face_position(2, at.k)};
            const std::array<double, 3> hi{grid.face_position(0, at.i + 1), grid.face_position(1, at.j + 1),
                                           grid.face_position(2, at.k + 1)};
            // The position the ghosts were built from (refresh above moved the particles).
            const auto row = static_cast<std::size_t>(store.integer(des::Int::Id)[p] - 1);
            if (within_distance(position(reference, row), lo, hi, distance)) {
              copies += 1.0;
              ranks += r + 1.0;
              break;
            }
          }
        }
        if (store.real(des::Real::FX)[p] != copies || store.real(des::Real::FY)[p] != ranks) ++wrong_sum;
      }
      EXPECT_EQ(wrong_sum, 0u);
      // permute_owned (the parallel DEM puts the particles that are ghosts elsewhere last): the
      // owned rows reversed, the ghosts elsewhere still get their own particle's values.
      std::vector<std::uint32_t> reversed(owned);
      for (std::size_t k = 0; k < owned; ++k) reversed[k] = static_cast<std::uint32_t>(owned - 1 - k);
      ghosts.permute_owned(store, reversed);
      for (std::size_t p = 0; p < owned; ++p)
        store.column(charge)[p] = 2.0 * static_cast<double>(store.integer(des::Int::Id)[p]);
      ghosts.refresh(MPI_COMM_WORLD, store, moved);
      std::size_t wrong_after_permute = 0;
      for (std::size_t g = owned; g < store.size(); ++g)
        if (store.column(charge)[g] != 2.0 * static_cast<double>(store.integer(des::Int::Id)[g])) ++wrong_after_permute;
      EXPECT_EQ(wrong_after_permute, 0u);
      ghosts.drop(store);
      EXPECT_EQ(store.size(), owned);
    }
  }
}

// The re-balance flow the solver will run every DLB_DT: y slabs over a bed are unbalanced, the
// policy asks for a new map, METIS with the current counts per cell gives one, migration moves
// the particles, and the imbalance drops below the threshold.
TEST(Rebalance, MetisFixesSlabsOverABed) {
  const grid::CartesianGrid grid = testing::test_grid();
  const des::ParticleStore reference = testing::reference_particles(kParticles);  // dense at the bottom
  const OwnershipMap slabs = OwnershipMap::cartesian(grid.cells(), {1, world_size(), 1});
  des::ParticleStore store = dealt_out(reference);
  migrate_particles(MPI_COMM_WORLD, slabs, grid, store);
  const LoadReport before = gather_load(MPI_COMM_WORLD, static_cast<std::int64_t>(store.size()));
  const std::vector<std::int64_t> per_cell = global_cell_counts(MPI_COMM_WORLD, grid, store, store.size());
  std::int64_t counted = 0;
  for (std::int64_t c : per_cell) counted += c;
  EXPECT_EQ(counted, static_cast<std::int64_t>(kParticles));
  EXPECT_DOUBLE_EQ(load_report(slabs, per_cell).imbalance, before.imbalance);
  RebalancePolicy policy(1.2, 0.01);
  const bool rebalance = policy.decide(0.01, before);
  EXPECT_EQ(rebalance, world_size() > 1) << format_load(before);
  if (!rebalance) return;  // one rank: nothing to balance (same on every rank: before is global)
  const std::vector<std::int64_t> fluid(grid.cell_count(), 1);
  const OwnershipMap balanced = metis_map(MPI_COMM_WORLD, grid.cells(), fluid, per_cell);
  migrate_particles(MPI_COMM_WORLD, balanced, grid, store);
  const LoadReport after = gather_load(MPI_COMM_WORLD, static_cast<std::int64_t>(store.size()));
  EXPECT_EQ(after.total, static_cast<std::int64_t>(kParticles));
  EXPECT_LT(after.imbalance, 1.2) << format_load(after);
  EXPECT_LT(after.imbalance, before.imbalance);
}

TEST(Migration, DifferentColumnsAreRefused) {
  des::ParticleStore store;
  if (world_rank() == world_size() - 1) store.add_column("extra");
  const grid::CartesianGrid grid = testing::test_grid();
  const OwnershipMap map = OwnershipMap::cartesian(grid.cells(), {1, world_size(), 1});
  if (world_size() == 1) {
    EXPECT_NO_THROW(migrate_particles(MPI_COMM_WORLD, map, grid, store));
  } else {
    try {
      migrate_particles(MPI_COMM_WORLD, map, grid, store);
      ADD_FAILURE() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("particle columns differ between ranks"), std::string::npos) << e.what();
    }
  }
}

// Owners passed in (the rebuild's) give the same migration as owners found here; a list of the
// wrong length is refused on every rank.
TEST(Migration, OwnersPassedInMigrateAlike) {
  const grid::CartesianGrid grid = testing::test_grid();
  const des::ParticleStore reference = testing::reference_particles(kParticles);
  const OwnershipMap map = OwnershipMap::cartesian(grid.cells(), {1, world_size(), 1});
  des::ParticleStore found = dealt_out(reference), given = dealt_out(reference);
  const MigrationCounts a = migrate_particles(MPI_COMM_WORLD, map, grid, found);
  const MigrationCounts b = migrate_particles(MPI_COMM_WORLD, map, grid, given, particle_owners(map, grid, given, given.size()));
  EXPECT_EQ(a.sent, b.sent);
  EXPECT_EQ(a.received, b.received);
  ASSERT_EQ(found.size(), given.size());
  for (std::size_t p = 0; p < found.size(); ++p)
    EXPECT_EQ(found.integer(des::Int::Id)[p], given.integer(des::Int::Id)[p]) << "row " << p;
  EXPECT_THROW(migrate_particles(MPI_COMM_WORLD, map, grid, given, std::vector<int>(given.size() + 1, 0)),
               std::invalid_argument);
}

}  // namespace
}  // namespace tribofix::parallel

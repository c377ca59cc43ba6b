// Ownership maps (Cartesian blocks, METIS), the decomposition keywords, load reports and the
// re-balance decision, at 1, 2 and 4 ranks.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <set>

#include "model/input/core_keywords.h"
#include "model/input/deck.h"
#include "model/input/diagnostics.h"
#include "model/parallel/decomposition_settings.h"
#include "model/parallel/load_balance.h"
#include "model/parallel/metis_partition.h"
#include "model/parallel/ownership_map.h"
#include "parallel/mpi_test_support.h"

namespace tribofix::parallel {
namespace {

using testing::block_layouts;
using testing::world_size;

TEST(CartesianMap, BlocksCoverTheGridAndMatchTheirRanges) {
  const std::array<int, 3> cells{12, 10, 6};
  for (const auto& nodes : block_layouts(world_size())) {
    const OwnershipMap map = OwnershipMap::cartesian(cells, nodes);
    EXPECT_EQ(map.ranks(), world_size());
    std::int64_t covered = 0;
    for (int r = 0; r < map.ranks(); ++r) {
      const auto lo = map.block_lo(r), hi = map.block_hi(r);
      std::int64_t in_block = 1;
      for (std::size_t a = 0; a < 3; ++a) {
        // Even split: block sizes differ by at most one cell.
        EXPECT_LE(hi[a] - lo[a], cells[a] / nodes[a] + 1);
        EXPECT_GE(hi[a] - lo[a], cells[a] / nodes[a]);
        in_block *= hi[a] - lo[a];
      }
      for (int k = lo[2]; k < hi[2]; ++k)
        for (int j = lo[1]; j < hi[1]; ++j)
          for (int i = lo[0]; i < hi[0]; ++i) EXPECT_EQ(map.owner(i, j, k), r);
      EXPECT_EQ(map.cell_counts()[static_cast<std::size_t>(r)], in_block);
      covered += in_block;
    }
    EXPECT_EQ(covered, 12 * 10 * 6);
  }
}

TEST(CartesianMap, RankNumberingIsIFastest) {
  const OwnershipMap map = OwnershipMap::cartesian({4, 4, 4}, {2, 2, 1});
  EXPECT_EQ(map.owner(0, 0, 0), 0);
  EXPECT_EQ(map.owner(3, 0, 0), 1);
  EXPECT_EQ(map.owner(0, 3, 0), 2);
  EXPECT_EQ(map.owner(3, 3, 3), 3);
  EXPECT_THROW(OwnershipMap::cartesian({4, 4, 4}, {5, 1, 1}), std::invalid_argument);
}

// A deck of the core keywords with some elements set as from mfix.dat line `line`.
struct TestDeck {
  input::KeywordRegistry registry;
  input::Deck deck{registry};
  TestDeck() { input::add_core_keywords(registry); }
  void set(const char* name, input::Value value, int line) {
    deck.set(*registry.find(name), {}, std::move(value), input::SourceLocation{"mfix.dat", line});
  }
};

std::string first_error(const input::Diagnostics& d) {
  for (const auto& item : d.all())
    if (item.severity == input::Severity::Error) return item.format();
  return "";
}

TEST(DecompositionSettings, ProductMustEqualTheRankCount) {
  TestDeck t;
  t.set("NODESI", 2L, 3);
  t.set("NODESJ", 3L, 4);
  input::Diagnostics d;
  EXPECT_FALSE(read_decomposition(t.deck, 4, {12, 10, 6}, d));
  EXPECT_EQ(first_error(d),
            "mfix.dat:3: NODESI: NODESI x NODESJ x NODESK = 6 but the run has 4 ranks; expected a product equal to "
            "the number of MPI ranks");
  input::Diagnostics ok;
  const auto s = read_decomposition(t.deck, 6, {12, 10, 6}, ok);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->method, DecompositionMethod::Cartesian);
  EXPECT_EQ(s->nodes, (std::array<int, 3>{2, 3, 1}));
}

TEST(DecompositionSettings, DefaultsAndMetis) {
  {
    TestDeck t;
    input::Diagnostics d;
    const auto s = read_decomposition(t.deck, world_size(), {12, 10, 6}, d);
    ASSERT_TRUE(s);
    EXPECT_EQ(s->nodes, (std::array<int, 3>{1, world_size(), 1}));  // undefined: slabs along y
    EXPECT_DOUBLE_EQ(s->imbalance_threshold, 1.2);
    EXPECT_FALSE(s->rebalance_interval);
  }
  {
    TestDeck t;
    t.set("DOMAIN_DECOMPOSITION", std::string("METIS"), 2);
    t.set("DLB_DT", 0.05, 3);
    t.set("DLB_IMBALANCE", 1.5, 4);
    input::Diagnostics d;
    const auto s = read_decomposition(t.deck, 4, {12, 10, 6}, d);
    ASSERT_TRUE(s);
    EXPECT_EQ(s->method, DecompositionMethod::Metis);
    EXPECT_EQ(*s->rebalance_interval, 0.05);
    EXPECT_EQ(s->imbalance_threshold, 1.5);
    t.set("NODESJ", 4L, 5);
    input::Diagnostics bad;
    EXPECT_FALSE(read_decomposition(t.deck, 4, {12, 10, 6}, bad));
    EXPECT_NE(first_error(bad).find("mfix.dat:5: NODESJ: NODESJ is set but DOMAIN_DECOMPOSITION = 'METIS'"),
              std::string::npos)
        << first_error(bad);
  }
  {
    TestDeck t;
    t.set("NODESK", 8L, 7);
    input::Diagnostics d;
    EXPECT_FALSE(read_decomposition(t.deck, 8, {12, 10, 6}, d));
    EXPECT_EQ(first_error(d), "mfix.dat:7: NODESK: NODESK = 8 blocks of KMAX = 6 cells; expected at most one block per cell");
    TestDeck c;
    c.set("DLB_DT", 0.1, 9);
    input::Diagnostics dlb;
    EXPECT_FALSE(read_decomposition(c.deck, 1, {12, 10, 6}, dlb));
    EXPECT_NE(first_error(dlb).find("mfix.dat:9: DLB_DT: dynamic load balancing re-partitions with METIS"), std::string::npos);
  }
}

// Particles per cell of a settled bed: dense in the bottom rows of cells, dilute above.
std::vector<std::int64_t> bed_counts(std::array<int, 3> cells) {
  std::vector<std::int64_t> counts(static_cast<std::size_t>(cells[0]) * cells[1] * cells[2]);
  for (int k = 0; k < cells[2]; ++k)
    for (int j = 0; j < cells[1]; ++j)
      for (int i = 0; i < cells[0]; ++i)
        counts[static_cast<std::size_t>(i + cells[0] * (j + cells[1] * k))] = j < 3 ? 200 : 2;
  return counts;
}

TEST(MetisMap, OnePartNeverCallsMetisAndManyPartsCoverTheGrid) {
  const std::array<int, 3> cells{12, 10, 6};
  const std::vector<std::int64_t> fluid(12 * 10 * 6, 1), particles = bed_counts(cells);
  const std::vector<int> one = metis_partition(cells, fluid, particles, 1);
  EXPECT_TRUE(std::all_of(one.begin(), one.end(), [](int o) { return o == 0; }));
  EXPECT_THROW(metis_partition(cells, fluid, particles, 721), std::invalid_argument);
  EXPECT_THROW(metis_partition(cells, std::vector<std::int64_t>(3, 1), particles, 2), std::invalid_argument);

  const OwnershipMap map = metis_map(MPI_COMM_WORLD, cells, fluid, particles);
  EXPECT_EQ(map.ranks(), world_size());
  EXPECT_FALSE(map.is_block());
  const std::vector<std::int64_t> per_rank = map.cell_counts();
  for (std::int64_t c : per_rank) EXPECT_GT(c, 0);
  // The map is the same on every rank (broadcast): compare a checksum with rank 0's.
  std::int64_t sum = 0;
  for (std::size_t c = 0; c < map.cell_count(); ++c) sum += static_cast<std::int64_t>(c % 97) * map.owner(c);
  std::int64_t root = sum;
  MPI_Bcast(&root, 1, MPI_INT64_T, 0, MPI_COMM_WORLD);
  EXPECT_EQ(sum, root);
  // Both constraints balanced: METIS's default tolerance is a few percent per constraint; allow 10 %.
  const LoadReport fluid_load = load_report(map, fluid), particle_load = load_report(map, particles);
  EXPECT_LE(fluid_load.imbalance, 1.10);
  EXPECT_LE(particle_load.imbalance, 1.10);
  // Deterministic for a fixed seed.
  EXPECT_EQ(metis_partition(cells, fluid, particles, world_size()), metis_partition(cells, fluid, particles, world_size()));
}

TEST(MetisMap, NoParticlesMeansOneConstraint) {
  const std::array<int, 3> cells{8, 8, 1};
  const std::vector<std::int64_t> fluid(64, 1), none(64, 0);
  const std::vector<int> parts = metis_partition(cells, fluid, none, 4);
  std::vector<int> per(4, 0);
  for (int p : parts) ++per[static_cast<std::size_t>(p)];
  for (int c : per) EXPECT_EQ(c, 16);
}

TEST(LoadBalance, ReportAndDecision) {
  const std::vector<std::int64_t> per_rank{100, 400, 250, 250};
  const LoadReport r = load_report(per_rank);
  EXPECT_EQ(r.total, 1000);
  EXPECT_EQ(r.max, 400);
  EXPECT_EQ(r.min, 100);
  EXPECT_EQ(r.busiest, 1);
  EXPECT_DOUBLE_EQ(r.mean, 250.0);
  EXPECT_DOUBLE_EQ(r.imbalance, 1.6);
  EXPECT_EQ(format_load(r), "4 ranks: particles per rank min 100 max 400 mean 250, imbalance max/mean 1.6 (rank 1)");
  EXPECT_DOUBLE_EQ(load_report(std::vector<std::int64_t>{0, 0}).imbalance, 1.0);

  // Y slabs of a bed are unbalanced: the bottom slab holds nearly everything.
  const std::array<int, 3> cells{12, 10, 6};
  const OwnershipMap slabs = OwnershipMap::cartesian(cells, {1, 2, 1});
  const LoadReport bed = load_report(slabs, bed_counts(cells));
  EXPECT_NEAR(bed.imbalance, 2.0 * (3 * 200 + 2 * 2) / (3 * 200 + 7 * 2.0), 1e-12);

  RebalancePolicy never(1.2, std::nullopt);
  EXPECT_FALSE(never.decide(10.0, bed));
  RebalancePolicy every(1.2, 0.1);
  EXPECT_FALSE(every.due(0.05));
  EXPECT_FALSE(every.decide(0.05, bed));         // not due
  EXPECT_TRUE(every.decide(0.1, bed));           // due and 1.96 > 1.2
  EXPECT_FALSE(every.decide(0.15, bed));         // next check at 0.2
  EXPECT_FALSE(every.decide(0.2, load_report(std::vector<std::int64_t>{10, 11})));  // due, 1.05 <= 1.2
  EXPECT_THROW(RebalancePolicy(0.9, 0.1), std::invalid_argument);

  // Collective report of the local counts: rank r holds r + 1.
  const LoadReport g = gather_load(MPI_COMM_WORLD, testing::world_rank() + 1);
  EXPECT_EQ(g.total, world_size() * (world_size() + 1) / 2);
  EXPECT_EQ(g.max, world_size());
  EXPECT_EQ(g.busiest, world_size() - 1);
}

// A re-partition renumbered to keep the particles where they are: the same split with its two
// halves' numbers swapped comes back as the old map exactly (no particle moves); a split shifted
// by one column keeps each rank on the side it held; four parts keep the most particles a
// greedy pairing can. The result is always a valid map of the same parts.
TEST(LoadBalance, KeepOwnersRenumbersANewPartitionToMoveTheFewestParticles) {
  const std::array<int, 3> cells{6, 4, 1};
  std::vector<std::int64_t> per_cell(24);
  for (std::size_t c = 0; c < per_cell.size(); ++c) per_cell[c] = static_cast<std::int64_t>(c % 5 + 1);
  auto split = [&](int at, bool swapped) {
    std::vector<int> owners(24);
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 6; ++i) owners[static_cast<std::size_t>(i + 6 * j)] = (i < at) != swapped ? 0 : 1;
    return OwnershipMap::from_owners(cells, 2, owners);
  };
  const OwnershipMap before = split(3, false);
  const OwnershipMap same = keep_owners(before, split(3, true), per_cell);
  for (std::size_t c = 0; c < 24; ++c) EXPECT_EQ(same.owner(c), before.owner(c)) << "cell " << c;
  const OwnershipMap shifted = keep_owners(before, split(4, true), per_cell);
  for (int j = 0; j < 4; ++j) {
    EXPECT_EQ(shifted.owner(0, j, 0), 0);
    EXPECT_EQ(shifted.owner(5, j, 0), 1);
  }
  // Four parts: quadrants of the old map renumbered 3, 2, 1, 0 come back as 0, 1, 2, 3.
  auto quadrants = [&](bool reversed) {
    std::vector<int> owners(24);
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 6; ++i) {
        const int q = (i < 3 ? 0 : 1) + (j < 2 ? 0 : 2);
        owners[static_cast<std::size_t>(i + 6 * j)] = reversed ? 3 - q : q;
      }
    return OwnershipMap::from_owners(cells, 4, owners);
  };
  const OwnershipMap four = keep_owners(quadrants(false), quadrants(true), per_cell);
  for (std::size_t c = 0; c < 24; ++c) EXPECT_EQ(four.owner(c), quadrants(false).owner(c)) << "cell " << c;
  // No particles at all: a valid renumbering still (every part gets a distinct rank).
  const OwnershipMap empty = keep_owners(before, split(3, true), std::vector<std::int64_t>(24, 0));
  EXPECT_NE(empty.owner(0), empty.owner(5));
  EXPECT_THROW(keep_owners(before, quadrants(false), per_cell), std::invalid_argument);
  EXPECT_THROW(keep_owners(before, split(3, true), std::vector<std::int64_t>(3, 1)), std::invalid_argument);
}

}  // namespace
}  // namespace tribofix::parallel

// The replicated gas grid of CFD-DEM on N ranks (model/parallel/replicated_grid.h, docs/parallel.md
// "CFD-DEM on N ranks") at 1, 2 and 4 ranks: ReplicatedGrid::sum gives every rank the same bits,
// equal to the rank-order sum ((0 + v_0) + v_1) + ... that every rank can compute here from the
// seeded parts; values that round differently in another order show that the order is fixed;
// same_on_every_rank is true for equal fingerprints and false on every rank when one differs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "model/parallel/replicated_grid.h"
#include "parallel/mpi_test_support.h"

namespace tribofix::parallel {
namespace {

using testing::world_rank;
using testing::world_size;

// Rank r's deposit: seeded, zero in most cells (a rank's particles touch few cells), with
// magnitudes spread over 16 decades so the sum order matters in the last bits.
std::vector<double> part_of(int rank, std::size_t n) {
  std::mt19937_64 random(1234u + static_cast<unsigned>(rank));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> v(n, 0.0);
  for (std::size_t c = 0; c < n; ++c)
    if (unit(random) < 0.4) v[c] = std::pow(10.0, -8.0 + 16.0 * unit(random)) * (unit(random) < 0.5 ? -1.0 : 1.0);
  return v;
}

TEST(ReplicatedGrid, SumIsTheRankOrderSumWithTheSameBitsOnEveryRank) {
  const std::size_t n = 4 * 6 * 4 * 4;  // the fluid_bed grid, four arrays (f_gs, sources)
  ReplicatedGrid grid(MPI_COMM_WORLD);
  EXPECT_EQ(grid.ranks(), world_size());
  std::vector<double> values = part_of(world_rank(), n);
  grid.sum(values);
  std::vector<double> expected(n, 0.0);
  for (int r = 0; r < world_size(); ++r) {
    const std::vector<double> part = part_of(r, n);
    for (std::size_t c = 0; c < n; ++c) expected[c] += part[c];
  }
  EXPECT_EQ(0, std::memcmp(values.data(), expected.data(), n * sizeof(double)));
  // The same bits on every rank: rank 0's values against everyone's.
  std::vector<double> root = values;
  MPI_Bcast(root.data(), static_cast<int>(n), MPI_DOUBLE, 0, MPI_COMM_WORLD);
  EXPECT_EQ(0, std::memcmp(values.data(), root.data(), n * sizeof(double)));
  EXPECT_TRUE(grid.same_on_every_rank(fingerprint(values)));
}

TEST(ReplicatedGrid, FingerprintsThatDifferOnOneRankAreSeenOnEveryRank) {
  ReplicatedGrid grid(MPI_COMM_WORLD);
  std::vector<double> field(96, 101325.0);
  EXPECT_TRUE(grid.same_on_every_rank(fingerprint(field)));
  if (world_rank() == world_size() - 1) field[17] = std::nextafter(field[17], 2e5);  // one bit on the last rank
  EXPECT_EQ(grid.same_on_every_rank(fingerprint(field)), world_size() == 1);
  // The chain over several fields depends on every field.
  const std::vector<double> a(8, 1.0), b(8, 2.0);
  EXPECT_NE(fingerprint(b, fingerprint(a)), fingerprint(a, fingerprint(b)));
  EXPECT_NE(fingerprint(a), fingerprint(std::vector<double>(8, -1.0)));
}

}  // namespace
}  // namespace tribofix::parallel

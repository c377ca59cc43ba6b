// The DEM work per particle the METIS partition balances (model/parallel/partition_weights.h):
// contacts from positions (start-up) and from the solver's list and wall states (re-partitions)
// against a hand-counted chain of touching beads, and the weights. Serial functions, run at 1, 2
// and 4 ranks like the other decomposition tests (each rank alike).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>
#include <vector>

#include "des/contact/collision_time.h"
#include "des/dem_solver.h"
#include "model/parallel/partition_weights.h"

namespace tribofix::parallel {
namespace {

namespace des = tribofix::des;

class NoHooks final : public des::DesHooks {
 public:
  bool call(des::DesCallPoint, double, double) override { return true; }
  bool wants_contact_events() const override { return false; }
  bool contact_events(std::span<const tfx_contact_event>) override { return true; }
};

constexpr double kRadius = 1.0e-3;

// Beads of radius 1 mm in a 10 mm walled box: a chain of three along x (neighbours 1e-6 m into
// each other), its first bead 1e-6 m into the x = 0 wall; a pair along z in the middle of the box;
// a lone bead; a bead in a corner (three walls). Expected half contacts, by row.
des::ParticleStore beads() {
  des::ParticleStore store;
  const double d = 2.0 * kRadius - 1.0e-6;
  const double x0 = kRadius - 1.0e-6;
  store.add(x0, 5e-3, 5e-3, kRadius, 2500.0, 1);          // wall + bead 1
  store.add(x0 + d, 5e-3, 5e-3, kRadius, 2500.0, 1);      // beads 0 and 2
  store.add(x0 + 2 * d, 5e-3, 5e-3, kRadius, 2500.0, 1);  // bead 1
  store.add(5e-3, 2e-3 + 1e-4, 2e-3, kRadius, 2500.0, 1);     // bead 4 (clear of the floor by 0.1 mm)
  store.add(5e-3, 2e-3 + 1e-4, 2e-3 + d, kRadius, 2500.0, 1);  // bead 3
  store.add(8e-3, 8e-3, 6e-3, kRadius, 2500.0, 1);         // alone, 1 mm clear of the x+ and y+ walls
  store.add(9e-3 + 1e-6, 1e-3 - 1e-6, 9e-3 + 1e-6, kRadius, 2500.0, 1);  // x+, floor and z+ walls
  return store;
}
const std::vector<std::int64_t> kExpected = {1 + 2, 2, 1, 1, 1, 0, 6};

TEST(PartitionWeights, TouchingContactsFromPositionsAsCountedByHand) {
  const des::ParticleStore store = beads();
  const des::Domain box = des::Domain::box({0, 0, 0}, {10e-3, 10e-3, 10e-3});
  EXPECT_EQ(touching_half_contacts(store, store.size(), box), kExpected);
  // Rows past `rows` are not looked at (their partners lose those pairs).
  const std::vector<std::int64_t> first_two = touching_half_contacts(store, 2, box);
  EXPECT_EQ(first_two, (std::vector<std::int64_t>{3, 1}));
  // A box without walls: the pairs only.
  const des::Domain open = des::Domain::box({0, 0, 0}, {10e-3, 10e-3, 10e-3}, false);
  EXPECT_EQ(touching_half_contacts(store, store.size(), open), (std::vector<std::int64_t>{1, 2, 1, 1, 1, 0, 0}));
  EXPECT_THROW(touching_half_contacts(store, store.size() + 1, box), std::invalid_argument);
  EXPECT_TRUE(touching_half_contacts(store, 0, box).empty());
}

// The solver's own record of the substep (list state, wall states) gives the same counts as the
// positions: two independent paths to one number.
TEST(PartitionWeights, ListedContactsAfterASubstepMatchThePositions) {
  const des::contact::PairContact lsd = des::contact::make_lsd(1.0e3, 2.0 / 7.0, 0.5, 0.9, 0.0, 0.0);
  des::ParticleStore store = beads();
  const double m = store.real(des::Real::Mass)[0];
  des::DemSettings settings;
  settings.collision_time = des::contact::lsd_collision_time(lsd, m);
  settings.dtsolid = settings.collision_time / 50.0;
  settings.skin = 0.2 * kRadius;
  des::DemSolver dem(std::move(store), des::Domain::box({0, 0, 0}, {10e-3, 10e-3, 10e-3}),
                     des::contact::ContactTable(1, {lsd}, {lsd}), settings);
  dem.prepare(false);
  NoHooks hooks;
  ASSERT_TRUE(dem.advance(0.0, settings.dtsolid, {0.0, 0.0, 0.0}, hooks)) << dem.failure();
  const std::size_t n = dem.particles().size();
  const std::vector<std::int64_t> listed = listed_half_contacts(dem, n);
  const std::vector<std::int64_t> touching = touching_half_contacts(dem.particles(), n, dem.domain());
  EXPECT_EQ(listed, touching);
  // The solver may have re-sorted its rows: the counts as a multiset.
  std::vector<std::int64_t> sorted_listed = listed, sorted_expected = kExpected;
  std::sort(sorted_listed.begin(), sorted_listed.end());
  std::sort(sorted_expected.begin(), sorted_expected.end());
  EXPECT_EQ(sorted_listed, sorted_expected);
  EXPECT_THROW(listed_half_contacts(dem, n + 1), std::invalid_argument);
}

TEST(PartitionWeights, WorkIsAHundredPerParticleAndFiftyKPerHalfContact) {
  const std::vector<std::int64_t> half = {0, 1, 3, 6};
  EXPECT_EQ(particle_work(half, 6.0), (std::vector<std::int64_t>{100, 400, 1000, 1900}));
  EXPECT_EQ(particle_work(half, 0.0), (std::vector<std::int64_t>{100, 100, 100, 100}));
  EXPECT_EQ(particle_work(half, 0.5), (std::vector<std::int64_t>{100, 125, 175, 250}));
  EXPECT_THROW(particle_work(half, -1.0), std::invalid_argument);
  EXPECT_THROW(particle_work(half, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
}

}  // namespace
}  // namespace tribofix::parallel

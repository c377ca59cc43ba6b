// NeighborList: the half list against a brute-force O(N²) pair set, the displacement trigger,
// payloads carried by id across rebuilds and re-sorts, and the re-sort keeping every column.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "des/neighbor_list.h"
#include "des/particle_store.h"
#include "usr/tribofix_usr.h"

namespace tribofix::des {
namespace {

using IdPair = std::pair<std::int64_t, std::int64_t>;

IdPair ordered(std::int64_t a, std::int64_t b) { return a < b ? IdPair{a, b} : IdPair{b, a}; }

// The list's pairs as id pairs; also checks the CSR shape: each pair once, j > i, rows sorted.
std::set<IdPair> list_pairs(const NeighborList& list, const ParticleStore& store) {
  const auto offsets = list.offsets();
  const auto partners = list.partners();
  const std::int64_t* id = store.integer(Int::Id);
  EXPECT_EQ(offsets.size(), store.size() + 1);
  EXPECT_EQ(offsets.front(), 0u);
  EXPECT_EQ(offsets.back(), partners.size());
  std::set<IdPair> pairs;
  for (std::size_t i = 0; i < store.size(); ++i) {
    for (std::uint32_t s = offsets[i]; s < offsets[i + 1]; ++s) {
      EXPECT_GT(partners[s], i);
      EXPECT_LT(partners[s], store.size());
      if (s > offsets[i]) {
        EXPECT_LT(partners[s - 1], partners[s]) << "row " << i << " not sorted";
      }
      const bool fresh = pairs.insert(ordered(id[i], id[partners[s]])).second;
      EXPECT_TRUE(fresh) << "pair listed twice";
    }
  }
  EXPECT_EQ(pairs.size(), list.pair_count());
  return pairs;
}

// Brute force: pairs with |x_i - x_j| < r_i + r_j + skin. Pairs within a relative 1e-12 of the
// cutoff may go either way (rounding), they are returned separately.
struct BruteForce {
  std::set<IdPair> sure;
  std::set<IdPair> borderline;
};
BruteForce brute_force(const ParticleStore& store, double skin) {
  BruteForce out;
  const double *x = store.real(Real::X), *y = store.real(Real::Y), *z = store.real(Real::Z);
  const double* r = store.real(Real::Radius);
  const std::int64_t* id = store.integer(Int::Id);
  for (std::size_t i = 0; i < store.size(); ++i)
    for (std::size_t j = i + 1; j < store.size(); ++j) {
      const double dx = x[i] - x[j], dy = y[i] - y[j], dz = z[i] - z[j];
      const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
      const double cut = r[i] + r[j] + skin;
      if (d < cut * (1.0 - 1e-12))
        out.sure.insert(ordered(id[i], id[j]));
      else if (d < cut * (1.0 + 1e-12))
        out.borderline.insert(ordered(id[i], id[j]));
    }
  return out;
}

void expect_matches_brute_force(const NeighborList& list, const ParticleStore& store, double skin) {
  const std::set<IdPair> got = list_pairs(list, store);
  const BruteForce want = brute_force(store, skin);
  for (const IdPair& p : want.sure) EXPECT_TRUE(got.count(p)) << "missing pair " << p.first << "-" << p.second;
  for (const IdPair& p : got)
    EXPECT_TRUE(want.sure.count(p) || want.borderline.count(p)) << "extra pair " << p.first << "-" << p.second;
}

// A random polydisperse packing in the box [0, L]^3, radii in [r_min, 3 r_min], plus particles
// placed on cell faces, edges and corners of the grid the list will use, and outside the box.
ParticleStore random_packing(std::size_t n, double length, double r_min, double skin, unsigned seed) {
  ParticleStore store;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> pos(0.0, length), rad(r_min, 3.0 * r_min);
  for (std::size_t k = 0; k < n; ++k) store.add(pos(rng), pos(rng), pos(rng), rad(rng), 2500.0, 1);
  // The largest radius is 3 r_min at most: force it so that the cell width is known.
  store.add(0.5 * length, 0.5 * length, 0.5 * length, 3.0 * r_min, 2500.0, 1);
  const double cutoff = 6.0 * r_min + skin;
  const double width = length / std::floor(length / cutoff);
  std::uniform_int_distribution<int> cell(0, static_cast<int>(std::floor(length / cutoff)));
  for (int k = 0; k < 60; ++k) {  // on cell corners (and so on faces and edges)
    const double cx = cell(rng) * width, cy = cell(rng) * width, cz = cell(rng) * width;
    store.add(cx, cy, cz, rad(rng), 2500.0, 1);
    store.add(cx + 0.5 * width, cy, cz, rad(rng), 2500.0, 1);  // on an edge
    store.add(cx + 0.5 * width, cy + 0.5 * width, cz, rad(rng), 2500.0, 1);  // on a face
  }
  // Outside the box: just beyond each face (pairs across the face with particles inside), far
  // away, and two close together far outside.
  std::uniform_real_distribution<double> out(0.0, 2.0 * r_min);
  for (int k = 0; k < 30; ++k) {
    store.add(-out(rng), pos(rng), pos(rng), rad(rng), 2500.0, 1);
    store.add(length + out(rng), pos(rng), pos(rng), rad(rng), 2500.0, 1);
    store.add(pos(rng), pos(rng), -out(rng), rad(rng), 2500.0, 1);
    store.add(pos(rng), length + out(rng), length + out(rng), rad(rng), 2500.0, 1);
  }
  store.add(1e3 * length, -1e3 * length, 5.0 * length, r_min, 2500.0, 1);
  store.add(1e3 * length + 2.0 * r_min, -1e3 * length, 5.0 * length, r_min, 2500.0, 1);
  store.add(-7.0 * length, -7.0 * length, -7.0 * length, r_min, 2500.0, 1);
  return store;
}

SearchBox cube(double length) { return SearchBox{{0.0, 0.0, 0.0}, {length, length, length}}; }

TEST(NeighborList, MatchesBruteForceOnRandomPolydispersePackings) {
  const double length = 1e-2, r_min = 1.5e-4, skin = 3e-5;
  for (unsigned seed : {1u, 2u, 3u}) {
    for (long sort_interval : {0L, 1L}) {
      ParticleStore store = random_packing(1500, length, r_min, skin, seed);
      NeighborList list({skin, 0, sort_interval});
      list.build(store, cube(length));
      SCOPED_TRACE("seed " + std::to_string(seed) + ", sort interval " + std::to_string(sort_interval));
      expect_matches_brute_force(list, store, skin);
      EXPECT_GT(list.pair_count(), 500u);
      EXPECT_EQ(list.stats().sorts, sort_interval > 0 ? 1 : 0);
    }
  }
}

// The rule that gives each pair across a rank boundary to one of its two ranks: for every pair
// exactly one side says yes, and along a boundary the pairs split about evenly whatever the ids'
// layout. The seeded lattice numbers particles along x, then z, then y (layer by layer): neighbours
// across a boundary differ by a constant stride. The lower id alone gives a horizontal boundary's
// pairs all to the rank below (share 1.0), and the parity of the id sum gives an even stride's
// pairs all to one side too; both fail here.
TEST(CrossPairRule, OneSideOfEveryPairAndAnEvenSplitAlongABoundary) {
  for (const std::int64_t stride : {1, 2, 56, 3136, 4096, 1 << 20}) {
    std::size_t lower_side = 0, pairs = 0;
    for (std::int64_t a = 0; a < 20000; ++a) {
      const std::int64_t b = a + stride;
      const int here = tfx_computes_cross_pair(a, b), there = tfx_computes_cross_pair(b, a);
      ASSERT_EQ(here + there, 1) << a << "-" << b;
      lower_side += static_cast<std::size_t>(here);
      ++pairs;
    }
    const double share = static_cast<double>(lower_side) / static_cast<double>(pairs);
    EXPECT_NEAR(share, 0.5, 0.02) << "stride " << stride;
  }
  // Large ids (up to the 2^32 the list allows) and the order of the arguments.
  EXPECT_EQ(tfx_computes_cross_pair(4294967295LL, 7) + tfx_computes_cross_pair(7, 4294967295LL), 1);
}

// The parallel DEM's rule (set_paired_rows with cross_pairs_once): rows from `own` on are copies;
// no copy-copy pair, and a pair of an own row and a copy only when tfx_computes_cross_pair gives
// it to the own row's rank. Rows are shuffled so that row order and id order differ.
TEST(NeighborList, PairsWithCopiesOnlyWhereTheRuleGivesThem) {
  const double length = 1e-2, r_min = 1.5e-4, skin = 3e-5;
  ParticleStore store = random_packing(1500, length, r_min, skin, 7u);
  std::vector<std::uint32_t> order(store.size());
  std::iota(order.begin(), order.end(), 0u);
  std::shuffle(order.begin(), order.end(), std::mt19937(11u));
  store.permute(order);
  const std::size_t own = store.size() / 2;
  std::map<std::int64_t, std::size_t> row_of;
  for (std::size_t i = 0; i < store.size(); ++i) row_of[store.integer(Int::Id)[i]] = i;
  NeighborList list({skin, 0, 0});
  list.set_paired_rows(own, true);
  list.build(store, cube(length));
  const std::set<IdPair> got = list_pairs(list, store);
  const BruteForce all = brute_force(store, skin);
  // Kept: both own, or one own and the rule gives the pair to it.
  const auto kept = [&](const IdPair& p) {
    const bool first_own = row_of[p.first] < own, second_own = row_of[p.second] < own;
    if (first_own && second_own) return true;
    if (first_own) return tfx_computes_cross_pair(p.first, p.second) == 1;
    if (second_own) return tfx_computes_cross_pair(p.second, p.first) == 1;
    return false;
  };
  std::size_t cross = 0;
  for (const IdPair& p : all.sure) {
    EXPECT_EQ(got.count(p), kept(p) ? 1u : 0u) << p.first << "-" << p.second;
    if (kept(p) && (row_of[p.first] < own) != (row_of[p.second] < own)) ++cross;
  }
  for (const IdPair& p : got) EXPECT_TRUE((all.sure.count(p) || all.borderline.count(p)) && kept(p));
  EXPECT_GT(cross, 100u);  // the rule was exercised
  // Both sides of the rule occur: pairs kept under the lower id and under the higher.
  std::size_t under_higher = 0;
  for (const IdPair& p : got)
    if ((row_of[p.first] < own) != (row_of[p.second] < own) && row_of[p.second] < own) ++under_higher;
  EXPECT_GT(under_higher, 20u);
}

// The exact CSR arrays the rules give, in O(N^2): row i < paired lists every j > i with
// dx² + dy² + dz² < (r_i + skin + r_j)² (the list's expression, so the same pairs bit for bit),
// in increasing j; with cross_pairs_once, a copy j >= paired only when the rule gives i the pair. Pairs in cells
// that do not touch are at least one cell width (>= the largest cutoff) apart, so the list's
// cell search does not change the set.
struct Csr {
  std::vector<std::uint32_t> offsets, partners;
};
Csr reference_csr(const ParticleStore& store, double skin, std::size_t paired, bool cross_pairs_once) {
  const double *x = store.real(Real::X), *y = store.real(Real::Y), *z = store.real(Real::Z);
  const double* r = store.real(Real::Radius);
  const std::int64_t* id = store.integer(Int::Id);
  Csr out;
  out.offsets.push_back(0);
  for (std::size_t i = 0; i < store.size(); ++i) {
    for (std::size_t j = i + 1; j < store.size() && i < paired; ++j) {
      const double dx = x[i] - x[j], dy = y[i] - y[j], dz = z[i] - z[j];
      const double cut = r[i] + skin + r[j];
      if (!(dx * dx + dy * dy + dz * dz < cut * cut)) continue;
      if (cross_pairs_once && j >= paired && !tfx_computes_cross_pair(id[i], id[j])) continue;
      out.partners.push_back(static_cast<std::uint32_t>(j));
    }
    out.offsets.push_back(static_cast<std::uint32_t>(out.partners.size()));
  }
  return out;
}

void shuffle_rows(ParticleStore& store, unsigned seed) {
  std::vector<std::uint32_t> order(store.size());
  std::iota(order.begin(), order.end(), 0u);
  std::shuffle(order.begin(), order.end(), std::mt19937(seed));
  store.permute(order);
}

// Rows not in cell order (the parallel DEM's case: sort interval 0, so the list never re-sorts)
// give exactly the CSR arrays of the rules, row by row and partner by partner, whatever the
// paired rows and the lower-id rule; in a cube with particles on cell corners, faces and outside
// the box, in slabs one cell thick (in z, and in y and z), and in a degenerate box (one cell).
TEST(NeighborList, ShuffledRowsGiveTheExactCsrOfTheRules) {
  struct Case {
    const char* name;
    ParticleStore store;
    SearchBox box;
    double skin;
  };
  std::vector<Case> cases;
  {
    const double length = 1e-2, r_min = 1.5e-4, skin = 3e-5;
    ParticleStore store = random_packing(2500, length, r_min, skin, 21u);
    // Non-finite positions and radius: never paired.
    store.add(std::numeric_limits<double>::quiet_NaN(), 5e-3, 5e-3, r_min, 2500.0, 1);
    store.add(5e-3, std::numeric_limits<double>::infinity(), 5e-3, r_min, 2500.0, 1);
    const std::size_t nan_radius = store.add(5e-3, 5e-3, 5e-3, r_min, 2500.0, 1);
    store.real(Real::Radius)[nan_radius] = std::numeric_limits<double>::quiet_NaN();
    cases.push_back({"cube with particles outside", std::move(store), cube(length), skin});
  }
  for (int thin_axes : {1, 2}) {
    const double r = 1e-4, skin = 2e-5, length = 5e-3;
    ParticleStore store;
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<double> pos(0.0, length), thin(0.0, r), rad(0.5 * r, r);
    for (int k = 0; k < 1500; ++k)
      store.add(pos(rng), thin_axes == 2 ? thin(rng) : pos(rng), thin(rng), rad(rng), 2500.0, 1);
    // A few outside the slab on either side of its thin axis.
    for (int k = 0; k < 40; ++k) store.add(pos(rng), pos(rng), k % 2 ? -thin(rng) : 2.0 * r + thin(rng), r, 2500.0, 1);
    const SearchBox box{{0.0, 0.0, 0.0}, {length, thin_axes == 2 ? 2.0 * r : length, 2.0 * r}};
    cases.push_back({thin_axes == 1 ? "slab one cell thick in z" : "slab one cell thick in y and z", store, box, skin});
    if (thin_axes == 1)
      cases.push_back({"degenerate box", std::move(store), SearchBox{{0.0, 0.0, 0.0}, {length, length, 0.0}}, skin});
  }
  {
    // Pairs at the rounding edge of the cutoff: (r_a + skin) + r_b and (r_b + skin) + r_a differ
    // by one ulp and the distance is the smaller one, so a pair is listed exactly when the lower
    // row's radius comes first (the expression of the list). Each pair straddles a cell face
    // (a in x cell 1, b in x cell 2), so the cell scan meets b from a whatever their rows.
    const double skin = 2e-5;
    std::mt19937_64 rng(13);
    std::uniform_real_distribution<double> rad(1e-4, 2e-4);
    ParticleStore store;
    const double c_max = 2.0 * 2e-4 + skin;  // the grid's cutoff at most
    for (int k = 0; k < 400;) {
      const double ra = rad(rng), rb = rad(rng);
      const double c1 = (ra + skin) + rb, c2 = (rb + skin) + ra;
      const double dx = std::min(c1, c2), c_hi = std::max(c1, c2);
      if (c1 == c2 || !(dx * dx < c_hi * c_hi)) continue;
      const double y = (k % 20) * 3.0 * c_max, z = (k / 20) * 3.0 * c_max;
      store.add(0.0, y, z, ra, 2500.0, 1);
      store.add(dx, y, z, rb, 2500.0, 1);
      ++k;
    }
    double r_max = 0.0;
    for (std::size_t i = 0; i < store.size(); ++i) r_max = std::max(r_max, store.real(Real::Radius)[i]);
    const double cutoff = 2.0 * r_max + skin, face = 0.5 * (2.0 * 1e-4 + skin);  // below every dx
    // Four cells of 1.1 cutoffs along x, the middle face at x = face.
    const SearchBox box{{face - 2.2 * cutoff, 0.0, 0.0}, {face + 2.2 * cutoff, 60.0 * c_max, 60.0 * c_max}};
    cases.push_back({"pairs at the rounding edge", std::move(store), box, skin});
  }
  {
    // Large particles among many small ones: rows of far more than a few dozen partners.
    const double skin = 2e-5;
    ParticleStore store;
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> pos(0.0, 4e-3), u(-1.0, 1.0);
    for (int big = 0; big < 4; ++big) {
      const double cx = 1e-3 + 2e-3 * (big % 2), cy = 1e-3 + 2e-3 * (big / 2);
      store.add(cx, cy, 1e-3, 5e-4, 2500.0, 1);
      for (int k = 0; k < 300; ++k)  // all within the large one's cutoff (sqrt(3) 3e-4 < 5.4e-4)
        store.add(cx + 3e-4 * u(rng), cy + 3e-4 * u(rng), 1e-3 + 3e-4 * u(rng), 2e-5, 2500.0, 1);
    }
    for (int k = 0; k < 400; ++k) store.add(pos(rng), pos(rng), 2e-3 + 2e-3 * 0.5 * (1.0 + u(rng)), 2e-5, 2500.0, 1);
    cases.push_back({"long rows", std::move(store), cube(4e-3), skin});
  }
  for (Case& c : cases) {
    shuffle_rows(c.store, 5u);
    const std::size_t n = c.store.size();
    for (std::size_t paired : {n, n / 2, n - n / 5, std::size_t{0}, std::size_t{7}}) {
      for (bool cross_pairs_once : {false, true}) {
        SCOPED_TRACE(std::string(c.name) + ", paired rows " + std::to_string(paired) +
                     (cross_pairs_once ? ", cross pairs once" : ""));
        NeighborList list({c.skin, 0, 0});
        if (paired != n || cross_pairs_once) list.set_paired_rows(paired, cross_pairs_once);
        list.build(c.store, c.box);
        const std::size_t bytes = list.bytes();
        const std::uint32_t* held = list.partners().data();
        list.build(c.store, c.box);  // a second build, into the kept buffers, gives the same
        EXPECT_EQ(list.bytes(), bytes);
        EXPECT_EQ(list.partners().data(), held);
        const Csr want = reference_csr(c.store, c.skin, paired, cross_pairs_once);
        const std::vector<std::uint32_t> offsets(list.offsets().begin(), list.offsets().end());
        const std::vector<std::uint32_t> partners(list.partners().begin(), list.partners().end());
        EXPECT_EQ(offsets, want.offsets);
        EXPECT_EQ(partners, want.partners);
        const bool edge = std::string(c.name) == "pairs at the rounding edge";
        if (std::string(c.name) == "long rows" && paired == n && !cross_pairs_once) {
          std::uint32_t longest = 0;
          for (std::size_t i = 0; i < n; ++i) longest = std::max(longest, want.offsets[i + 1] - want.offsets[i]);
          EXPECT_GT(longest, 64u);  // the rows the per-row insertion sort hands to std::sort
        }
        if (edge && paired == n && !cross_pairs_once) {
          // Sensitive: some pairs are listed, some not (the order of the sum decides).
          EXPECT_GT(want.partners.size(), n / 8);
          EXPECT_LT(want.partners.size(), 3 * n / 8);
        }
        if (!edge && std::string(c.name) != "long rows" && paired == n / 2) {
          EXPECT_GT(want.partners.size(), n / 2);  // the case has pairs to find
        }
      }
    }
  }
}

TEST(NeighborList, DenseLatticeWithTouchingNeighbours) {
  // Spheres on a cubic lattice a little closer than their diameter: every lattice neighbour is a
  // pair, diagonals are not; many particles sit exactly on cell faces.
  const double d = 2.76e-4, a = 0.999 * d, skin = 0.1 * d;
  ParticleStore store;
  const int side = 9;
  for (int k = 0; k < side; ++k)
    for (int j = 0; j < side; ++j)
      for (int i = 0; i < side; ++i) store.add((i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a, 0.5 * d, 2500.0, 1);
  NeighborList list({skin, 0, 20});
  list.build(store, cube(side * a));
  expect_matches_brute_force(list, store, skin);
  EXPECT_EQ(list.pair_count(), static_cast<std::size_t>(3 * side * side * (side - 1)));
}

TEST(NeighborList, EmptyAndSingleParticle) {
  ParticleStore store;
  NeighborList list({1e-5, 0, 1});
  list.build(store, cube(1e-2));
  EXPECT_EQ(list.pair_count(), 0u);
  ASSERT_EQ(list.offsets().size(), 1u);
  EXPECT_EQ(list.offsets()[0], 0u);
  EXPECT_FALSE(list.update(store, cube(1e-2), 1));

  store.add(5e-3, 5e-3, 5e-3, 1e-4, 2500.0, 1);
  EXPECT_TRUE(list.update(store, cube(1e-2), 2));  // the count changed
  EXPECT_EQ(list.pair_count(), 0u);
  ASSERT_EQ(list.offsets().size(), 2u);
  EXPECT_FALSE(list.update(store, cube(1e-2), 3));
  store.real(Real::X)[0] += 1e-5;
  EXPECT_TRUE(list.update(store, cube(1e-2), 4));
}

TEST(NeighborList, SlabOneCellThick) {
  // A 2-D-like bed: the box is thinner than one cell in z, and in y for a second case.
  const double r = 1e-4, skin = 2e-5, length = 5e-3;
  for (int thin_axes : {1, 2}) {
    ParticleStore store;
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> pos(0.0, length), thin(0.0, r);
    for (int k = 0; k < 800; ++k)
      store.add(pos(rng), thin_axes == 2 ? thin(rng) : pos(rng), thin(rng), r, 2500.0, 1);
    const SearchBox box{{0.0, 0.0, 0.0}, {length, thin_axes == 2 ? 2.0 * r : length, 2.0 * r}};
    NeighborList list({skin, 0, 1});
    list.build(store, box);
    SCOPED_TRACE(thin_axes);
    expect_matches_brute_force(list, store, skin);
    // A degenerate box (zero or negative extent) still works, as one cell.
    NeighborList flat({skin, 0, 0});
    flat.build(store, SearchBox{{0.0, 0.0, 0.0}, {length, length, 0.0}});
    expect_matches_brute_force(flat, store, skin);
  }
}

TEST(NeighborList, ParticlesOutsideTheBoxAndNonFiniteValues) {
  const double r = 1e-4, skin = 2e-5;
  ParticleStore store;
  store.add(-1.0, -1.0, -1.0, r, 2500.0, 1);  // far below the box, two together
  store.add(-1.0 + 1.5 * r, -1.0, -1.0, r, 2500.0, 1);
  store.add(1e6, 1e6, 1e6, r, 2500.0, 1);  // far above
  store.add(5e-4, 5e-4, 5e-4, r, 2500.0, 1);
  store.add(std::numeric_limits<double>::quiet_NaN(), 5e-4, 5e-4, r, 2500.0, 1);
  store.add(std::numeric_limits<double>::infinity(), 5e-4, 5e-4, r, 2500.0, 1);
  store.add(5e-4 + 2.1 * r, 5e-4, 5e-4, r, 2500.0, 1);
  NeighborList list({skin, 0, 1});
  list.build(store, cube(1e-3));
  const std::set<IdPair> got = list_pairs(list, store);
  EXPECT_EQ(got, (std::set<IdPair>{{1, 2}, {4, 7}}));
  // A box with NaN bounds: one cell, still exact.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  list.build(store, SearchBox{{nan, 0.0, 0.0}, {1e-3, nan, 1e-3}});
  EXPECT_EQ(list_pairs(list, store), (std::set<IdPair>{{1, 2}, {4, 7}}));
}

TEST(NeighborList, HugeBoxAroundFewParticles) {
  // The cell count is bounded by the particle count, not by the box volume.
  ParticleStore store = random_packing(200, 1e-3, 2e-5, 4e-6, 11);
  NeighborList list({4e-6, 0, 1});
  list.build(store, SearchBox{{-1e3, -1e3, -1e3}, {1e3, 1e3, 1e3}});
  expect_matches_brute_force(list, store, 4e-6);
  EXPECT_LT(list.bytes(), std::size_t{1} << 22);
}

TEST(NeighborList, RebuildExactlyWhenAParticleMovesMoreThanHalfTheSkin) {
  const double length = 4e-3, r = 1e-4, skin = 4e-5;
  ParticleStore store = random_packing(300, length, r / 3.0, skin, 5);
  NeighborList list({skin, 0, 0});
  list.build(store, cube(length));
  EXPECT_EQ(list.stats().builds, 1);
  double* x = store.real(Real::X);
  double* z = store.real(Real::Z);
  const double x_start = x[17], z_start = z[40];
  x[17] = x_start + 0.499 * skin;
  EXPECT_FALSE(list.update(store, cube(length), 1));
  // Displacements count from the last build, not from the last step.
  x[17] = x_start + 0.501 * skin;
  EXPECT_TRUE(list.update(store, cube(length), 2));
  EXPECT_EQ(list.stats().builds, 2);
  EXPECT_FALSE(list.update(store, cube(length), 3));
  // Diagonal motion: the length counts, not a component.
  const double c = 0.5 * skin / std::sqrt(2.0);
  x[40] += 0.999 * c;
  z[40] = z_start - 0.999 * c;
  EXPECT_FALSE(list.update(store, cube(length), 4));
  x[40] += 0.002 * c;
  z[40] = z_start - 1.001 * c;
  EXPECT_TRUE(list.update(store, cube(length), 5));
  // Small random motions of everyone below the limit: no rebuild.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> jitter(-0.49 * skin, 0.49 * skin);  // along x only
  std::vector<double> x0(x, x + store.size());
  for (std::size_t i = 0; i < store.size(); ++i) x[i] = x0[i] + jitter(rng);
  EXPECT_FALSE(list.update(store, cube(length), 6));
  EXPECT_EQ(list.stats().builds, 3);
  // The last particle counts too (the check runs in chunks).
  x[store.size() - 1] = x0[store.size() - 1] + 0.51 * skin;
  EXPECT_TRUE(list.update(store, cube(length), 7));
}

TEST(NeighborList, DisplacementOfARangeAndAnUpdateThatTakesTheAnswer) {
  const double length = 4e-3, r = 1e-4, skin = 4e-5;
  ParticleStore store = random_packing(300, length, r / 3.0, skin, 5);
  NeighborList list({skin, 0, 0});
  list.build(store, cube(length));
  store.real(Real::Y)[120] += 0.501 * skin;
  EXPECT_FALSE(list.displaced_beyond_half_skin(store, 0, 120));
  EXPECT_TRUE(list.displaced_beyond_half_skin(store, 100, 121));
  EXPECT_FALSE(list.displaced_beyond_half_skin(store, 121, store.size()));
  // The caller's answer replaces the check (here deliberately the wrong one, to see it is used).
  EXPECT_FALSE(list.update(store, cube(length), 1, false));
  EXPECT_EQ(list.stats().builds, 1);
  EXPECT_TRUE(list.update(store, cube(length), 2, true));
  EXPECT_EQ(list.stats().builds, 2);
  EXPECT_FALSE(list.update(store, cube(length), 3));
}

TEST(NeighborList, RebuildInterval) {
  ParticleStore store = random_packing(100, 2e-3, 5e-5, 1e-5, 9);
  NeighborList list({1e-5, 5, 0});
  std::vector<long> built;
  for (long step = 1; step <= 16; ++step)
    if (list.update(store, cube(2e-3), step)) built.push_back(step);
  EXPECT_EQ(built, (std::vector<long>{1, 6, 11, 16}));
  // After a direct build, the interval counts from the next substep.
  list.build(store, cube(2e-3));
  built.clear();
  for (long step = 20; step <= 30; ++step)
    if (list.update(store, cube(2e-3), step)) built.push_back(step);
  EXPECT_EQ(built, (std::vector<long>{24, 29}));
}

// Payload value of a pair, from its ids.
double tag(std::int64_t a, std::int64_t b, int component) {
  const IdPair p = ordered(a, b);
  return static_cast<double>(p.first * 100000 + p.second) + 0.25 * component;
}

TEST(NeighborList, PayloadsFollowPairsAcrossRebuildsAndResorts) {
  const double length = 3e-3, r = 1e-4, skin = 4e-5;
  for (long sort_interval : {0L, 1L, 2L}) {
    SCOPED_TRACE("sort interval " + std::to_string(sort_interval));
    ParticleStore store = random_packing(1500, length, r / 3.0, skin, 21);
    NeighborList list({skin, 0, sort_interval});
    const std::size_t spring = list.add_pair_payload(3);
    const std::size_t state = list.add_pair_payload(1);
    EXPECT_EQ(list.payload_width(spring), 3u);
    EXPECT_EQ(list.payload_width(state), 1u);
    list.build(store, cube(length));

    std::mt19937_64 rng(4);
    std::uniform_real_distribution<double> move(-0.4 * skin, 0.4 * skin);
    for (int round = 0; round < 4; ++round) {
      // Tag every other pair (the rest keep a zero payload, i.e. no history).
      std::map<IdPair, bool> tagged;
      {
        const std::int64_t* id = store.integer(Int::Id);
        double* sp = list.payload(spring);
        double* st = list.payload(state);
        const auto offsets = list.offsets();
        const auto partners = list.partners();
        for (std::size_t i = 0; i < store.size(); ++i)
          for (std::uint32_t s = offsets[i]; s < offsets[i + 1]; ++s) {
            const std::int64_t a = id[i], b = id[partners[s]];
            const bool on = (a + b + round) % 2 == 0;
            tagged[ordered(a, b)] = on;
            for (int c = 0; c < 3; ++c) sp[3 * s + c] = on ? tag(a, b, c) : 0.0;
            // Only the second handle non-zero on some pairs: still carried, spring stays zero.
            st[s] = on || (a * b) % 7 == 0 ? tag(a, b, 5) : 0.0;
            if (!on && st[s] != 0.0) tagged[ordered(a, b)] = true;
          }
      }
      // Move everyone (pairs appear and vanish), then force a rebuild; sometimes shuffle the
      // store as well (as an insertion or a restart would) and rebuild directly.
      double* x = store.real(Real::X);
      double* y = store.real(Real::Y);
      for (std::size_t i = 0; i < store.size(); ++i) {
        x[i] += move(rng);
        y[i] += move(rng);
      }
      if (round % 2 == 1) {
        std::vector<std::uint32_t> order(store.size());
        std::iota(order.begin(), order.end(), 0u);
        std::shuffle(order.begin(), order.end(), rng);
        store.permute(order);
      }
      list.build(store, cube(length));
      expect_matches_brute_force(list, store, skin);

      const std::int64_t* id = store.integer(Int::Id);
      const double* sp = list.payload(spring);
      const double* st = list.payload(state);
      const auto offsets = list.offsets();
      const auto partners = list.partners();
      std::size_t kept = 0, fresh = 0;
      for (std::size_t i = 0; i < store.size(); ++i)
        for (std::uint32_t s = offsets[i]; s < offsets[i + 1]; ++s) {
          const std::int64_t a = id[i], b = id[partners[s]];
          const auto old = tagged.find(ordered(a, b));
          if (old != tagged.end() && old->second) {
            ++kept;
            const bool spring_on = (a + b + round) % 2 == 0;
            for (int c = 0; c < 3; ++c) EXPECT_EQ(sp[3 * s + c], spring_on ? tag(a, b, c) : 0.0);
            EXPECT_EQ(st[s], tag(a, b, 5));
          } else {
            if (old == tagged.end()) ++fresh;
            for (int c = 0; c < 3; ++c) EXPECT_EQ(sp[3 * s + c], 0.0) << "new or untagged pair with a payload";
            EXPECT_EQ(st[s], 0.0);
          }
        }
      EXPECT_GT(kept, 100u);
      EXPECT_GT(fresh, 5u);
    }
    EXPECT_EQ(list.stats().sorts, sort_interval == 0 ? 0 : sort_interval == 1 ? 5 : 3);
  }
}

TEST(NeighborList, ResortKeepsEveryColumnConsistent) {
  const double length = 3e-3, r = 1e-4, skin = 4e-5;
  ParticleStore store = random_packing(700, length, r / 3.0, skin, 33);
  const std::size_t charge = store.add_column("charge");
  const std::size_t usr = store.add_column("des_usr_var(1)", -1.0);
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> any(-1.0, 1.0);
  // Every real column gets a distinct value, derived from nothing but randomness.
  std::map<std::int64_t, std::vector<double>> reals;
  std::map<std::int64_t, std::int64_t> phases;
  for (std::size_t i = 0; i < store.size(); ++i) {
    for (std::size_t c = 0; c < store.real_column_count(); ++c)
      if (c != static_cast<std::size_t>(Real::X) && c != static_cast<std::size_t>(Real::Y) &&
          c != static_cast<std::size_t>(Real::Z) && c != static_cast<std::size_t>(Real::Radius))
        store.column(c)[i] = any(rng);
    store.integer(Int::Phase)[i] = static_cast<std::int64_t>(1 + i % 3);
  }
  for (std::size_t i = 0; i < store.size(); ++i) {
    std::vector<double> row;
    for (std::size_t c = 0; c < store.real_column_count(); ++c) row.push_back(store.column(c)[i]);
    reals[store.integer(Int::Id)[i]] = row;
    phases[store.integer(Int::Id)[i]] = store.integer(Int::Phase)[i];
  }
  NeighborList list({skin, 0, 1});
  list.build(store, cube(length));
  EXPECT_EQ(list.stats().sorts, 1);
  ASSERT_EQ(store.size(), reals.size());
  std::set<std::int64_t> seen;
  bool moved = false;
  for (std::size_t k = 0; k < store.size(); ++k) {
    const std::int64_t id = store.integer(Int::Id)[k];
    ASSERT_TRUE(reals.count(id));
    EXPECT_TRUE(seen.insert(id).second);
    moved = moved || id != static_cast<std::int64_t>(k + 1);
    for (std::size_t c = 0; c < store.real_column_count(); ++c)
      EXPECT_EQ(store.column(c)[k], reals[id][c]) << store.real_column_name(c) << " of particle " << id;
    EXPECT_EQ(store.integer(Int::Phase)[k], phases[id]);
  }
  EXPECT_TRUE(moved) << "the sort did not reorder a random packing";
  EXPECT_NE(store.column(charge)[0], 0.0);
  EXPECT_NE(store.column(usr)[0], -1.0);
  // In cell order, consecutive particles are close: the path through the store is much shorter
  // than through the random order it had before.
  auto path = [&] {
    const double* x = store.real(Real::X);
    const double* y = store.real(Real::Y);
    const double* z = store.real(Real::Z);
    double length_sum = 0.0;
    for (std::size_t k = 0; k + 1 < store.size(); ++k) {
      const double dx = x[k + 1] - x[k], dy = y[k + 1] - y[k], dz = z[k + 1] - z[k];
      length_sum += std::min(std::sqrt(dx * dx + dy * dy + dz * dz), length);  // far outliers count as L
    }
    return length_sum;
  };
  const double sorted_path = path();
  std::vector<std::uint32_t> by_id(store.size());
  for (std::size_t k = 0; k < store.size(); ++k) by_id[static_cast<std::size_t>(store.integer(Int::Id)[k] - 1)] = static_cast<std::uint32_t>(k);
  store.permute(by_id);  // back to the generation (random) order
  const double random_path = path();
  EXPECT_LT(sorted_path, 0.5 * random_path);
  list.build(store, cube(length));
  expect_matches_brute_force(list, store, skin);
}

TEST(NeighborList, SteadyStateKeepsItsBuffers) {
  const double length = 3e-3, skin = 4e-5;
  ParticleStore store = random_packing(500, length, 3e-5, skin, 2);
  NeighborList list({skin, 0, 1});
  const std::size_t spring = list.add_pair_payload(3);
  list.build(store, cube(length));
  double* sp = list.payload(spring);
  for (std::size_t s = 0; s < list.pair_count(); ++s) sp[3 * s] = 1.0;
  list.build(store, cube(length));  // carried payloads need the table once
  const std::size_t bytes = list.bytes();
  const std::uint32_t* partners = list.partners().data();
  const double* payload = list.payload(spring);
  for (int k = 0; k < 5; ++k) {
    list.build(store, cube(length));
    EXPECT_EQ(list.bytes(), bytes);
    EXPECT_EQ(list.partners().data(), partners);
    EXPECT_EQ(list.payload(spring), payload);
    EXPECT_EQ(list.payload(spring)[0], 1.0);
  }
}

// A re-sort that lists a pair the other way round (the partner becomes the row) must turn an
// antisymmetric payload (the tangential spring: the row's displacement relative to its partner)
// and copy a symmetric one (the contact state) unchanged.
TEST(NeighborList, TurnedPairNegatesAntisymmetricPayloads) {
  ParticleStore store;
  store.add(1.0e-3, 1.0e-3, 1.0e-3, 1e-4, 2500.0, 1);
  store.add(1.19e-3, 1.0e-3, 1.0e-3, 1e-4, 2500.0, 1);
  NeighborList list({2e-5, 0, 0});
  const std::size_t spring = list.add_pair_payload(3, NeighborList::Orientation::Antisymmetric);
  const std::size_t state = list.add_pair_payload(2);
  list.build(store, cube(3e-3));
  ASSERT_EQ(list.pair_count(), 1u);
  const auto row_id = [&] {
    const auto offsets = list.offsets();
    for (std::size_t i = 0; i + 1 < offsets.size(); ++i)
      if (offsets[i + 1] > offsets[i]) return store.integer(Int::Id)[i];
    return std::int64_t{-1};
  };
  const std::int64_t first_row = row_id();
  double* sp = list.payload(spring);
  sp[0] = 1.0, sp[1] = -2.0, sp[2] = 3.0;
  double* st = list.payload(state);
  st[0] = 1.0, st[1] = 5e-6;
  const std::uint32_t swap[2] = {1, 0};
  store.permute(swap);
  list.build(store, cube(3e-3));
  ASSERT_EQ(list.pair_count(), 1u);
  const double sign = row_id() == first_row ? 1.0 : -1.0;
  EXPECT_EQ(sign, -1.0) << "the swap was meant to turn the pair round";
  EXPECT_EQ(list.payload(spring)[0], sign * 1.0);
  EXPECT_EQ(list.payload(spring)[1], sign * -2.0);
  EXPECT_EQ(list.payload(spring)[2], sign * 3.0);
  EXPECT_EQ(list.payload(state)[0], 1.0);
  EXPECT_EQ(list.payload(state)[1], 5e-6);
}

TEST(NeighborList, RejectsBadSettingsAndIds) {
  ParticleStore store;
  store.add(0.0, 0.0, 0.0, 1e-4, 2500.0, 1);
  NeighborList no_skin;
  EXPECT_THROW(no_skin.build(store, cube(1e-3)), std::invalid_argument);
  NeighborList list({1e-5, 0, 0});
  EXPECT_THROW(list.add_pair_payload(0), std::invalid_argument);
  store.integer(Int::Id)[0] = std::int64_t{1} << 40;
  EXPECT_THROW(list.build(store, cube(1e-3)), std::out_of_range);
}

}  // namespace
}  // namespace tribofix::des

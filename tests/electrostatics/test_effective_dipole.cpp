// Effective dipole model kernels (electrostatics/effective_dipole.h) against the seed's own form of
// eq. 8, the closed forms of physics.md §2, the seed's Fig. 1 and the physics.md §2 wall table.
// Expected numbers come from the seed and physics.md, never from this code's output.
#include "electrostatics/effective_dipole.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

namespace es = tribofix::electrostatics;

namespace {

// Written independently of the kernel: K from eps0 (physics.md "Units").
const double kCoulomb = 1.0 / (4.0 * std::acos(-1.0) * 8.8541878128e-12);

// Seed eq. 8 exactly as printed: f_ij = ((k_i-1)/3)(r_i/h)^3 q_j/q_i, y = (k_i-1)(k_j-1)/9 (r_i r_j/h^2)^3,
// F = K q_i q_j/h^2 [1 - 2(f_ij + f_ji)(1 + 2y) + 2y(3 + 4y)]/(1 - 4y)^2. Needs q_i, q_j != 0.
double seed_eq8(double q_i, double q_j, double r_i, double r_j, double k_i, double k_j, double h) {
  const double f_ij = (k_i - 1.0) / 3.0 * std::pow(r_i / h, 3) * q_j / q_i;
  const double f_ji = (k_j - 1.0) / 3.0 * std::pow(r_j / h, 3) * q_i / q_j;
  const double y = (k_i - 1.0) * (k_j - 1.0) / 9.0 * std::pow(r_i * r_j / (h * h), 3);
  EXPECT_NEAR(y, f_ij * f_ji, 1e-15 * (1.0 + y));  // the seed's y = f_ij f_ji
  return kCoulomb * q_i * q_j / (h * h) * (1.0 - 2.0 * (f_ij + f_ji) * (1.0 + 2.0 * y) + 2.0 * y * (3.0 + 4.0 * y)) /
         ((1.0 - 4.0 * y) * (1.0 - 4.0 * y));
}

// Size of the largest term of eq. 8 (relative tolerances near a sign change are taken against it).
double eq8_term_scale(double q_i, double q_j, double r_i, double r_j, double k_i, double k_j, double h) {
  const double beta_i = (k_i - 1.0) / 3.0 * std::pow(r_i / h, 3);
  const double beta_j = (k_j - 1.0) / 3.0 * std::pow(r_j / h, 3);
  const double y = beta_i * beta_j;
  return kCoulomb / (h * h) *
         (std::abs(q_i * q_j) * (1.0 + 6.0 * y + 8.0 * y * y) +
          2.0 * (1.0 + 2.0 * y) * (beta_i * q_j * q_j + beta_j * q_i * q_i)) /
         ((1.0 - 4.0 * y) * (1.0 - 4.0 * y));
}

double bisect_root(const std::function<double(double)>& f, double lo, double hi) {
  double f_lo = f(lo);
  EXPECT_LT(f_lo * f(hi), 0.0) << "root not bracketed";
  for (int i = 0; i < 200 && hi - lo > 1e-15 * std::abs(hi); ++i) {
    const double mid = 0.5 * (lo + hi);
    const double f_mid = f(mid);
    if ((f_mid < 0.0) == (f_lo < 0.0)) {
      lo = mid;
      f_lo = f_mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

struct Pair {
  double q_i, q_j, r_i, r_j, k_i, k_j;
};

std::vector<Pair> charged_pairs() {
  return {
      {1e-13, 1e-13, 138e-6, 138e-6, 2.25, 2.25},   // PE pair, like charges
      {1e-13, -3e-14, 138e-6, 69e-6, 2.25, 2.25},   // opposite, size ratio 2
      {0.5e-12, 5e-12, 200e-6, 50e-6, 3.0, 3.0},    // seed Fig. 1
      {-2e-12, -1e-14, 300e-6, 100e-6, 4.0, 6.0},   // strongly unequal charges
      {3e-15, 7e-13, 20e-6, 250e-6, 1.5, 10.0},     // unequal materials
      {1e-12, 1e-12, 100e-6, 100e-6, 12.0, 12.0},   // high k, still below the pole threshold
  };
}

}  // namespace

TEST(EffectiveDipole, ConstantsAreSI) {
  EXPECT_NEAR(es::coulomb_constant / kCoulomb, 1.0, 1e-15);
  EXPECT_DOUBLE_EQ(es::vacuum_permittivity, 8.8541878128e-12);
  static_assert(es::effective_dipole_y_max < 0.25, "the pole guard must stay below the pole y = 1/4");
}

TEST(EffectiveDipole, CoulombPairForce) {
  EXPECT_NEAR(es::coulomb_pair_force(2e-12, -3e-12, 1e-3) / (kCoulomb * -6e-24 / 1e-6), 1.0, 1e-14);
  // physics.md §4 example: 276 um PE pair at q = 1e-13 C, contact: 1.18e-9 N.
  EXPECT_NEAR(es::coulomb_pair_force(1e-13, 1e-13, 276e-6), 1.18e-9, 0.005e-9);
}

TEST(EffectiveDipole, EqualsSeedEq8ForChargedPairs) {
  for (const Pair& p : charged_pairs()) {
    const double contact = p.r_i + p.r_j;
    for (double factor : {1.0, 1.001, 1.05, 1.2, 1.5, 2.0, 3.5, 10.0}) {
      const double h = factor * contact;
      const double expected = seed_eq8(p.q_i, p.q_j, p.r_i, p.r_j, p.k_i, p.k_j, h);
      const double scale = eq8_term_scale(p.q_i, p.q_j, p.r_i, p.r_j, p.k_i, p.k_j, h);
      const double got = es::effective_dipole_pair_force(p.q_i, p.q_j, p.r_i, p.r_j, p.k_i, p.k_j, h);
      EXPECT_NEAR(got, expected, 1e-12 * scale) << "q_i=" << p.q_i << " q_j=" << p.q_j << " h/contact=" << factor;
      // symmetric in the exchange of the two particles
      EXPECT_NEAR(es::effective_dipole_pair_force(p.q_j, p.q_i, p.r_j, p.r_i, p.k_j, p.k_i, h), got, 1e-14 * scale);
      // the split adds up and its charge-charge part is Coulomb
      const auto split = es::effective_dipole_pair_force_split(p.q_i, p.q_j, p.r_i, p.r_j, p.k_i, p.k_j, h);
      EXPECT_NEAR(split.total, got, 1e-14 * scale);
      EXPECT_NEAR(split.charge_charge + split.polarisation, got, 1e-13 * scale);
      EXPECT_NEAR(split.charge_charge, kCoulomb * p.q_i * p.q_j / (h * h), 1e-14 * scale);
    }
  }
}

TEST(EffectiveDipole, NeutralNextToChargedAttractsWithTheClosedForm) {
  // physics.md §2: q_j = 0 gives F = -2K(1+2y) beta_j q_i^2 / (h^2 (1-4y)^2).
  const double q_i = 2e-13, r_i = 138e-6, r_j = 90e-6, k_i = 2.25, k_j = 4.0;
  for (double factor : {1.0, 1.1, 1.5, 3.0}) {
    const double h = factor * (r_i + r_j);
    const double beta_i = (k_i - 1.0) / 3.0 * std::pow(r_i / h, 3);
    const double beta_j = (k_j - 1.0) / 3.0 * std::pow(r_j / h, 3);
    const double y = beta_i * beta_j;
    const double expected = -2.0 * kCoulomb * (1.0 + 2.0 * y) * beta_j * q_i * q_i / (h * h * (1.0 - 4.0 * y) * (1.0 - 4.0 * y));
    const double got = es::effective_dipole_pair_force(q_i, 0.0, r_i, r_j, k_i, k_j, h);
    EXPECT_LT(got, 0.0);
    EXPECT_NEAR(got / expected, 1.0, 1e-12);
    // and with the roles exchanged (the charged particle second)
    EXPECT_NEAR(es::effective_dipole_pair_force(0.0, q_i, r_j, r_i, k_j, k_i, h) / expected, 1.0, 1e-12);
    EXPECT_TRUE(std::isfinite(es::effective_dipole_pair_force_split(q_i, 0.0, r_i, r_j, k_i, k_j, h).polarisation));
  }
  EXPECT_EQ(es::effective_dipole_pair_force(0.0, 0.0, 1e-4, 1e-4, 2.25, 2.25, 3e-4), 0.0);
}

TEST(EffectiveDipole, CoulombLimitAtLargeDistance) {
  for (const Pair& p : charged_pairs()) {
    const double h = 1e3 * (p.r_i + p.r_j);
    const double coulomb = es::coulomb_pair_force(p.q_i, p.q_j, h);
    EXPECT_NEAR(es::effective_dipole_pair_force(p.q_i, p.q_j, p.r_i, p.r_j, p.k_i, p.k_j, h) / coulomb, 1.0, 1e-6);
  }
  // k = 1 (no polarisability) is Coulomb at every distance
  EXPECT_NEAR(es::effective_dipole_pair_force(1e-13, 2e-13, 1e-4, 2e-4, 1.0, 1.0, 3e-4) /
                  es::coulomb_pair_force(1e-13, 2e-13, 3e-4),
              1.0, 1e-14);
}

TEST(EffectiveDipole, SeedFigure1SignChange) {
  // Seed Fig. 1: r_i = 200 um, r_j = 50 um, q_i = 0.5 pC, q_j = 5 pC, k = 3; attraction below ~225 um
  // surface separation (224.25 +- 0.5 um).
  const double r_i = 200e-6, r_j = 50e-6, q_i = 0.5e-12, q_j = 5e-12;
  auto force_at_separation = [&](double separation) {
    return es::effective_dipole_pair_force(q_i, q_j, r_i, r_j, 3.0, 3.0, r_i + r_j + separation);
  };
  EXPECT_LT(force_at_separation(0.0), 0.0);       // like charges attract at contact
  EXPECT_GT(force_at_separation(1000e-6), 0.0);  // and repel far away
  EXPECT_LT(force_at_separation(0.0), -es::coulomb_pair_force(q_i, q_j, r_i + r_j));  // |attraction| > Coulomb
  const double root = bisect_root(force_at_separation, 1e-6, 1000e-6);
  EXPECT_NEAR(root, 224.25e-6, 0.5e-6);
}

TEST(EffectiveDipole, OverlapIsEvaluatedAtContact) {
  const double q_i = 1e-13, q_j = -4e-14, r_i = 138e-6, r_j = 100e-6, k = 2.25;
  const double contact = r_i + r_j;
  const double at_contact = es::effective_dipole_pair_force(q_i, q_j, r_i, r_j, k, k, contact);
  // continuous from outside
  EXPECT_NEAR(es::effective_dipole_pair_force(q_i, q_j, r_i, r_j, k, k, contact * (1.0 + 1e-10)) / at_contact, 1.0,
              1e-8);
  // any overlap, down to coincident centres, gives the contact value
  for (double factor : {1.0 - 1e-12, 0.99, 0.7, 0.1, 0.0}) {
    const double f = es::effective_dipole_pair_force(q_i, q_j, r_i, r_j, k, k, factor * contact);
    EXPECT_TRUE(std::isfinite(f));
    EXPECT_EQ(f, at_contact) << "h/contact = " << factor;
  }
  const auto split = es::effective_dipole_pair_force_split(q_i, q_j, r_i, r_j, k, k, 0.5 * contact);
  EXPECT_EQ(split.total, at_contact);
  EXPECT_NEAR(split.charge_charge, kCoulomb * q_i * q_j / (contact * contact), 1e-14 * std::abs(split.charge_charge));
  // the wall version: a sphere pressed into the wall sees the contact value
  EXPECT_EQ(es::effective_dipole_wall_force(q_i, r_i, k, 0.8 * r_i), es::effective_dipole_wall_force(q_i, r_i, k, r_i));
}

TEST(EffectiveDipole, PoleGuard) {
  // physics.md §3: the pole y = 1/4 is reachable at contact iff (k_i-1)(k_j-1) >= 144.
  EXPECT_TRUE(es::effective_dipole_pole_reachable(100.0, 100.0));
  EXPECT_TRUE(es::effective_dipole_pole_reachable(13.0, 13.0));
  EXPECT_FALSE(es::effective_dipole_pole_reachable(12.9, 12.9));
  EXPECT_FALSE(es::effective_dipole_pole_reachable(2.25, 2.25));  // PE
  EXPECT_TRUE(es::effective_dipole_pole_reachable(3.0, 73.0));
  // k = 100 at contact (y = 99^2/576 = 17 unclamped, beyond the pole): finite, and finite when deeper
  for (double factor : {1.0, 1.2, 0.5}) {
    const double r = 100e-6, h = factor * 2.0 * r;
    for (double q_j : {1e-13, 1e-14, 0.0, -1e-13}) {
      const double f = es::effective_dipole_pair_force(1e-13, q_j, r, r, 100.0, 100.0, h);
      EXPECT_TRUE(std::isfinite(f)) << "h/contact=" << factor << " q_j=" << q_j;
      const auto split = es::effective_dipole_pair_force_split(1e-13, q_j, r, r, 100.0, 100.0, h);
      EXPECT_TRUE(std::isfinite(split.total) && std::isfinite(split.polarisation));
    }
  }
  // exactly at the pole (k = 13, equal radii, contact: y = 144/576 = 1/4) the force is still finite
  EXPECT_TRUE(std::isfinite(es::effective_dipole_pair_force(1e-13, 1e-13, 1e-4, 1e-4, 13.0, 13.0, 2e-4)));
  // PE never reaches the clamp: the kernel equals the seed form at contact
  EXPECT_NEAR(es::effective_dipole_pair_force(1e-13, 1e-13, 1e-4, 1e-4, 2.25, 2.25, 2e-4) /
                  seed_eq8(1e-13, 1e-13, 1e-4, 1e-4, 2.25, 2.25, 2e-4),
              1.0, 1e-13);
}

TEST(EffectiveDipole, GroundedWallMatchesPhysicsTable) {
  // physics.md §2 grounded conducting wall, PE, "EDM image" row: F / (K q^2/(2s)^2) (attraction).
  struct Entry {
    double gap_over_a, normalised;
  };
  const double q = 1e-13, a = 138e-6, k = 2.25;
  for (const Entry& e : {Entry{0.0, 1.2528}, Entry{0.1, 1.1806}, Entry{1.0, 1.0266}}) {
    const double s = a * (1.0 + e.gap_over_a);
    const double point_image = kCoulomb * q * q / (4.0 * s * s);
    const double f = es::effective_dipole_wall_force(q, a, k, s);
    EXPECT_LT(f, 0.0);
    EXPECT_NEAR(-f / point_image, e.normalised, 0.5e-4) << "gap/a = " << e.gap_over_a;
  }
  // physics.md §2: the wall factor is [1 + 4b(1+2b^2) + 2b^2(3+4b^2)]/(1-4b^2)^2, b = ((k-1)/3)(r/2s)^3
  const double s = 1.3 * a;
  const double b = (k - 1.0) / 3.0 * std::pow(a / (2.0 * s), 3);
  const double factor = (1.0 + 4.0 * b * (1.0 + 2.0 * b * b) + 2.0 * b * b * (3.0 + 4.0 * b * b)) /
                        std::pow(1.0 - 4.0 * b * b, 2);
  EXPECT_NEAR(-es::effective_dipole_wall_force(q, a, k, s) / (kCoulomb * q * q / (4.0 * s * s)), factor, 1e-12);
}

TEST(EffectiveDipole, PointImageWall) {
  const double q = -3e-13, s = 2e-4;
  const double conductor_image = -kCoulomb * q * q / (4.0 * s * s);
  EXPECT_NEAR(es::point_image_wall_force(q, s, es::conductor_permittivity) / conductor_image, 1.0, 1e-15);
  EXPECT_NEAR(es::point_image_wall_force(q, s, 3.0) / conductor_image, 0.5, 1e-15);  // (3-1)/(3+1)
  EXPECT_NEAR(es::point_image_wall_force(q, s, 2.25) / conductor_image, 1.25 / 3.25, 1e-15);
  EXPECT_EQ(es::point_image_wall_force(q, s, 1.0), 0.0);  // no wall
  EXPECT_LT(es::point_image_wall_force(q, s, 4.0), 0.0);  // attraction toward the wall
}

// Exact two-sphere multipole solution (electrostatics/exact/two_sphere.h) against every validation value
// of physics.md §4, and the EDM-error and grounded-wall tables of physics.md §2. The expected numbers are
// physics.md's (derived there by two independent methods), not this code's output.
#include "electrostatics/exact/two_sphere.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <stdexcept>

#include "electrostatics/effective_dipole.h"

namespace es = tribofix::electrostatics;
namespace ex = tribofix::electrostatics::exact;

namespace {

const double kCoulomb = 1.0 / (4.0 * std::acos(-1.0) * 8.8541878128e-12);

// Relative tolerance for physics.md §4 values printed with >= 10 significant digits.
constexpr double kRelative = 1e-8;

ex::TwoSphereProblem problem(double q1, double q2, double a1, double a2, double k1, double k2, double h) {
  ex::TwoSphereProblem p;
  p.q1 = q1;
  p.q2 = q2;
  p.a1 = a1;
  p.a2 = a2;
  p.k1 = k1;
  p.k2 = k2;
  p.h = h;
  return p;
}

double converged_force(const ex::TwoSphereProblem& p) {
  const ex::TwoSphereResult r = ex::two_sphere_force_dimensionless(p);
  EXPECT_TRUE(r.converged) << "L = " << r.order << ", last change " << r.last_change;
  EXPECT_LE(r.last_change, 1e-8);
  return r.force;
}

double bisect_root(const std::function<double(double)>& f, double lo, double hi, double width) {
  double f_lo = f(lo);
  EXPECT_LT(f_lo * f(hi), 0.0) << "root not bracketed";
  while (hi - lo > width) {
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

}  // namespace

TEST(TwoSphereExact, PointChargeAgainstNeutralDielectricSphere) {
  // physics.md §4 built-in check 1: a2 -> 0, k2 = 1, k1 = 2.25, a = 1, h = 1.5: F = -0.215898564.
  EXPECT_NEAR(converged_force(problem(0.0, 1.0, 1.0, 0.0, 2.25, 1.0, 1.5)), -0.215898564, 0.5e-9);
  // and the series F = -q^2 sum_n beta_n (n+1)/h^(2n+3), beta_n = n(k-1)a^(2n+1)/(nk+n+1), summed here
  double series = 0.0;
  for (int n = 1; n < 400; ++n) {
    const double nd = n;
    series -= nd * 1.25 / (nd * 2.25 + nd + 1.0) * (nd + 1.0) / std::pow(1.5, 2 * n + 3);
  }
  EXPECT_NEAR(converged_force(problem(0.0, 1.0, 1.0, 0.0, 2.25, 1.0, 1.5)) / series, 1.0, 1e-10);
}

TEST(TwoSphereExact, PointChargeAgainstNeutralConductor) {
  // physics.md §4 built-in check 2: F = -q^2 a [h/(h^2-a^2)^2 - 1/h^3] = -0.6637037 for a = 1, h = 1.5.
  const double force = converged_force(problem(0.0, 1.0, 1.0, 0.0, ex::conductor, 1.0, 1.5));
  EXPECT_NEAR(force, -0.6637037, 0.5e-7);
  EXPECT_NEAR(force / -(1.5 / std::pow(1.5 * 1.5 - 1.0, 2) - 1.0 / std::pow(1.5, 3)), 1.0, 1e-10);
}

TEST(TwoSphereExact, TwoConductorsAgainstKelvinImages) {
  // physics.md §4 built-in check 3 (Kelvin image-charge iteration, agreement 1e-13).
  struct Entry {
    double q1, q2, a1, a2, h, force;
  };
  const Entry table[] = {
      {1, 1, 1, 1, 3.0, 0.0944369397},  {1, 1, 1, 1, 2.5, 0.1210910308},   {1, 0.2, 1, 1, 2.2, -0.0249171213},
      {1, 1, 1, 0.5, 2.0, 0.1536901243}, {1, -1, 1, 1, 2.5, -0.2406473287},
  };
  for (const Entry& e : table) {
    const double force = converged_force(problem(e.q1, e.q2, e.a1, e.a2, ex::conductor, ex::conductor, e.h));
    EXPECT_NEAR(force / e.force, 1.0, kRelative) << "q2=" << e.q2 << " a2=" << e.a2 << " h=" << e.h;
  }
}

TEST(TwoSphereExact, DielectricValidationTable) {
  // physics.md §4 "Dielectric validation values" (K = 1, a1 = 1).
  struct Entry {
    double q1, q2, a2, k, h, force;
  };
  const Entry table[] = {
      {1, 1, 1, 2.25, 2.0, 0.2048066931},   {1, 0.1, 1, 2.25, 2.0, -7.405580984e-3},
      {1, -1, 1, 2.25, 2.0, -0.3425165711}, {1, 0, 1, 2.25, 2.0, -3.442746950e-2},
      {1, 1, 0.5, 2.25, 1.5, 0.2277188703}, {1, 1, 1, 4.0, 2.2, 0.1641447438},
  };
  for (const Entry& e : table) {
    const double force = converged_force(problem(e.q1, e.q2, 1.0, e.a2, e.k, e.k, e.h));
    EXPECT_NEAR(force / e.force, 1.0, kRelative) << "q2=" << e.q2 << " a2=" << e.a2 << " k=" << e.k << " h=" << e.h;
  }
}

TEST(TwoSphereExact, TruncationTable) {
  // physics.md §4 truncation table: contact, equal spheres, q2/q1 = 0.1; each to its printed digits.
  struct Entry {
    double k;
    int order;
    double force, half_last_digit;
  };
  const Entry table[] = {
      {2.25, 10, -7.3495e-3, 0.5e-7},     {2.25, 20, -7.4046e-3, 0.5e-7},    {2.25, 40, -7.405579e-3, 0.5e-9},
      {2.25, 80, -7.4055810e-3, 0.5e-10}, {2.25, 160, -7.4055810e-3, 0.5e-10}, {4.0, 10, -4.1754e-2, 0.5e-6},
      {4.0, 20, -4.2789e-2, 0.5e-6},      {4.0, 40, -4.28576e-2, 0.5e-7},     {4.0, 80, -4.285855e-2, 0.5e-8},
      {4.0, 160, -4.285855e-2, 0.5e-8},   {10.0, 80, -0.174528, 0.5e-6},      {10.0, 160, -0.174545, 0.5e-6},
  };
  for (const Entry& e : table) {
    const double force = ex::two_sphere_force_dimensionless_at_order(problem(1, 0.1, 1, 1, e.k, e.k, 2.0), e.order);
    EXPECT_NEAR(force, e.force, e.half_last_digit) << "k=" << e.k << " L=" << e.order;
  }
}

TEST(TwoSphereExact, HighPermittivityAtContactIsFlaggedNotConverged) {
  // physics.md §4: k = 100 at contact converges algebraically; L = 160 gives -4.531 and is not converged.
  ex::TruncationOptions options;
  options.max_order = 160;
  const ex::TwoSphereResult r = ex::two_sphere_force_dimensionless(problem(1, 0.1, 1, 1, 100, 100, 2.0), options);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.order, 160);
  EXPECT_NEAR(r.force, -4.531, 0.5e-3);
  EXPECT_GT(r.last_change, 1e-8);
}

TEST(TwoSphereExact, EdmErrorTable) {
  // physics.md §2 "Error of the EDM against the exact solution", PE k = 2.25, a1 = 1, forces / Coulomb.
  struct Row {
    double size_ratio, charge_ratio, gap, exact_over_coulomb, edm_over_coulomb;
  };
  const Row table[] = {
      {1, 1, 0, 0.8192, 0.8247},       {1, 1, 0.25, 0.8727, 0.8706},   {1, 1, 1.0, 0.9494, 0.9415},
      {1, 0.3, 0, 0.5943, 0.6498},     {1, 0.1, 0, -0.2962, -0.0424},  {1, 0.1, 0.25, 0.2435, 0.2700},
      {1, -1, 0, 1.3701, 1.2528},      {1, -1, 0.25, 1.1834, 1.1672},  {0.5, 1, 0, 0.5124, 0.7439},
      {0.5, 1, 0.25, 0.7797, 0.8344},  {0.5, 0.1, 0, 0.7263, 0.6873},  {0.5, -1, 0, 1.6700, 1.3102},
      {0.5, -1, 0.25, 1.2541, 1.1869},
  };
  constexpr double four_digits = 0.5e-4 + 1e-12;
  for (const Row& row : table) {
    const double h = 1.0 + row.size_ratio + row.gap;
    const double coulomb = row.charge_ratio / (h * h);
    const double exact = converged_force(problem(1.0, row.charge_ratio, 1.0, row.size_ratio, 2.25, 2.25, h));
    const double edm = es::effective_dipole_pair_force(1.0, row.charge_ratio, 1.0, row.size_ratio, 2.25, 2.25, h) /
                       es::coulomb_constant;
    EXPECT_NEAR(exact / coulomb, row.exact_over_coulomb, four_digits)
        << "a2/a1=" << row.size_ratio << " q2/q1=" << row.charge_ratio << " gap=" << row.gap;
    EXPECT_NEAR(edm / coulomb, row.edm_over_coulomb, four_digits)
        << "a2/a1=" << row.size_ratio << " q2/q1=" << row.charge_ratio << " gap=" << row.gap;
  }
}

TEST(TwoSphereExact, NeutralSphereAtContactAndEdmDeficit) {
  // physics.md §2: charged against neutral equal PE sphere at contact: exact -0.03443 K q^2/a^2, EDM -0.0268.
  const double exact = converged_force(problem(1, 0, 1, 1, 2.25, 2.25, 2.0));
  const double edm = es::effective_dipole_pair_force(1, 0, 1, 1, 2.25, 2.25, 2.0) / es::coulomb_constant;
  EXPECT_NEAR(exact, -0.03443, 0.5e-5);
  EXPECT_NEAR(edm, -0.0268, 0.5e-4);
  EXPECT_NEAR(1.0 - edm / exact, 0.22, 0.01);  // "22 % low"
}

TEST(TwoSphereExact, LikeChargeAttractionThreshold) {
  // physics.md §2: equal PE spheres attract for q2/q1 < 0.128 at contact (exact) and 0.101 at gap 0.1a;
  // the EDM gives 0.104 and 0.090.
  struct Entry {
    double gap, exact_threshold, edm_threshold;
  };
  for (const Entry& e : {Entry{0.0, 0.128, 0.104}, Entry{0.1, 0.101, 0.090}}) {
    const double h = 2.0 + e.gap;
    const double exact = bisect_root(
        [&](double ratio) { return ex::two_sphere_force_dimensionless(problem(1, ratio, 1, 1, 2.25, 2.25, h)).force; },
        0.05, 0.3, 1e-5);
    const double edm = bisect_root(
        [&](double ratio) { return es::effective_dipole_pair_force(1, ratio, 1, 1, 2.25, 2.25, h); }, 0.05, 0.3, 1e-6);
    EXPECT_NEAR(exact, e.exact_threshold, 0.5e-3) << "gap " << e.gap;
    EXPECT_NEAR(edm, e.edm_threshold, 0.5e-3) << "gap " << e.gap;
  }
}

TEST(TwoSphereExact, GroundedWallRow) {
  // physics.md §2 grounded conducting wall, PE, "exact" row: -F / (K q^2/(2s)^2).
  struct Entry {
    double gap, normalised;
  };
  for (const Entry& e : {Entry{0.0, 1.3701}, Entry{0.1, 1.2054}, Entry{1.0, 1.0209}}) {
    const double s = 1.0 + e.gap;
    const ex::TwoSphereResult r = ex::grounded_wall_force_dimensionless(1.0, 1.0, 2.25, s);
    EXPECT_TRUE(r.converged);
    EXPECT_NEAR(-r.force * 4.0 * s * s, e.normalised, 0.5e-4 + 1e-12) << "gap/a " << e.gap;
  }
  // SI: a 138 um PE sphere with 1e-13 C touching the wall
  const double a = 138e-6, q = 1e-13;
  const ex::TwoSphereResult si = ex::grounded_wall_force(q, a, 2.25, a);
  EXPECT_NEAR(-si.force / (kCoulomb * q * q / (4.0 * a * a)), 1.3701, 0.5e-4);
}

TEST(TwoSphereExact, SIUnitsScaleTheDimensionlessTable) {
  // physics.md §4: SI = tabulated F x K Q_ref^2 / a1^2. 276 um PE pair, q = 1e-13 C, contact.
  const double a = 138e-6, q = 1e-13;
  const ex::TwoSphereResult r = ex::two_sphere_force(problem(q, q, a, a, 2.25, 2.25, 2.0 * a));
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(r.force / (kCoulomb * q * q / (a * a) * 0.2048066931), 1.0, kRelative);
  const ex::TwoSphereResult neutral = ex::two_sphere_force(problem(q, 0.0, a, a, 2.25, 2.25, 2.0 * a));
  EXPECT_NEAR(neutral.force / (kCoulomb * q * q / (a * a) * -3.442746950e-2), 1.0, kRelative);
}

TEST(TwoSphereExact, SymmetriesAndLimits) {
  // exchanging the spheres leaves the force unchanged
  const double forward = converged_force(problem(1.0, -0.4, 1.0, 0.6, 2.25, 4.0, 1.7));
  const double backward = converged_force(problem(-0.4, 1.0, 0.6, 1.0, 4.0, 2.25, 1.7));
  EXPECT_NEAR(backward / forward, 1.0, 1e-10);
  // the force is a quadratic form in the charges: scaling both by s scales F by s^2
  EXPECT_NEAR(converged_force(problem(3.0, -1.2, 1.0, 0.6, 2.25, 4.0, 1.7)) / forward, 9.0, 1e-9);
  // k = 1 on both: exactly Coulomb
  EXPECT_NEAR(converged_force(problem(1.0, 2.0, 1.0, 0.5, 1.0, 1.0, 1.5)) / (2.0 / 2.25), 1.0, 1e-14);
  // a very large k approaches the conductor
  const double conductor = converged_force(problem(1, 1, 1, 1, ex::conductor, ex::conductor, 3.0));
  EXPECT_NEAR(converged_force(problem(1, 1, 1, 1, 1e7, 1e7, 3.0)) / conductor, 1.0, 1e-5);
  // far apart: Coulomb
  EXPECT_NEAR(converged_force(problem(1.0, 0.5, 1.0, 1.0, 2.25, 2.25, 200.0)) / (0.5 / 40000.0), 1.0, 1e-6);
  // no charge, no force
  const ex::TwoSphereResult zero = ex::two_sphere_force_dimensionless(problem(0, 0, 1, 1, 2.25, 2.25, 2.0));
  EXPECT_EQ(zero.force, 0.0);
  EXPECT_TRUE(zero.converged);
}

TEST(TwoSphereExact, RefusesInvalidInput) {
  EXPECT_THROW((void)ex::two_sphere_force_dimensionless(problem(1, 1, 1, 1, 2.25, 2.25, 1.9)), std::invalid_argument);
  EXPECT_THROW((void)ex::two_sphere_force_dimensionless(problem(1, 1, 0, 1, 2.25, 2.25, 3.0)), std::invalid_argument);
  EXPECT_THROW((void)ex::two_sphere_force_dimensionless(problem(1, 1, 1, -1, 2.25, 2.25, 3.0)), std::invalid_argument);
  EXPECT_THROW((void)ex::two_sphere_force_dimensionless(problem(1, 1, 1, 1, -2, 2.25, 3.0)), std::invalid_argument);
  EXPECT_THROW((void)ex::two_sphere_force_dimensionless(problem(1, NAN, 1, 1, 2.25, 2.25, 3.0)), std::invalid_argument);
  EXPECT_THROW((void)ex::two_sphere_force_dimensionless_at_order(problem(1, 1, 1, 1, 2.25, 2.25, 3.0), 0),
               std::invalid_argument);
  EXPECT_THROW((void)ex::grounded_wall_force_dimensionless(1.0, 1.0, 2.25, 0.9), std::invalid_argument);
}

// The normal contact law against analytic values: restitution of a head-on binary collision
// (LSD and Hertz, e = 1, 0.9, 0.6, 0.3), the LSD contact duration π/ω_d and the elastic Hertz
// duration 2.868 (m*²/(R* E*² v))^{1/5}. The pair is integrated here with the semi-implicit
// Euler of MFIX (v += F/m dt, x += v dt) at dt = t_coll/50.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "des/contact/collision_time.h"
#include "des/contact/contact_force.h"

namespace contact = tribofix::des::contact;
using contact::ContactGeometry;
using contact::PairContact;
using contact::Vec3;

namespace {

constexpr double kRadius = 5e-4;   // m
constexpr double kDensity = 2500;  // kg/m^3
const double kMass = kDensity * 4.0 / 3.0 * std::numbers::pi * kRadius * kRadius * kRadius;

struct Outcome {
  double restitution = 0;  // separation / approach speed
  double duration = 0;     // first touch to separation, s (interpolated)
};

enum class Scheme { Euler, Verlet, VerletPredicted };

// Two equal spheres approaching head-on at ±v/2 along x, `gap` apart at t = 0 (they touch at
// t = gap/v, which sets the phase of the contact's start within a step).
// Euler (MFIX): v += F(x, v)/m dt; x += v dt.
// Velocity Verlet (TriboFIX's VELOCITY_VERLET, des/integrator.h): v += F/m dt/2; x += v dt;
// F = F(x, v) with the half-step v; v += F/m dt/2.
// Velocity Verlet, predicted: the same, but the dashpot sees the velocity predicted at the new
// time, v_half + F_old/m dt/2, so position and velocity of the force are at one time level (the
// half-step lag of the dashpot velocity is a first-order error).
Outcome head_on(const PairContact& p, double v, double dt, double gap,
                Scheme scheme = Scheme::VerletPredicted) {
  double xi = -kRadius - 0.5 * gap, xj = kRadius + 0.5 * gap;
  double vi = 0.5 * v, vj = -0.5 * v;
  double spring[3] = {0, 0, 0};
  const double m_eff = 0.5 * kMass;
  double f = 0.0;  // force on i
  bool touched = false;
  auto force = [&](double dvi) {
    f = 0.0;
    ContactGeometry g;
    if (!contact::pair_geometry(kRadius, kRadius, Vec3{xj - xi, 0, 0}, g)) return;
    touched = true;
    const Vec3 vc = contact::contact_velocity(g, {vi + dvi, 0, 0}, {vj - dvi, 0, 0}, {}, {});
    f = contact::contact_force(p, g, m_eff, vc, {}, {}, dt, spring).force.x;
  };
  double t = 0.0;
  double prev_gap = gap;
  for (long step = 0; step < 10'000'000; ++step) {
    const double now_gap = (xj - xi) - 2 * kRadius;
    if (touched && now_gap >= 0.0) {
      // Separated between the last two steps: interpolate the gap's zero crossing.
      const double frac = -prev_gap / (now_gap - prev_gap);
      return {(vj - vi) / v, t - dt + frac * dt - gap / v};
    }
    prev_gap = now_gap;
    if (scheme == Scheme::Euler) {
      force(0.0);
      vi += f / kMass * dt;
      vj -= f / kMass * dt;
      xi += vi * dt;
      xj += vj * dt;
    } else {
      vi += 0.5 * f / kMass * dt;
      vj -= 0.5 * f / kMass * dt;
      xi += vi * dt;
      xj += vj * dt;
      force(scheme == Scheme::VerletPredicted ? 0.5 * f / kMass * dt : 0.0);
      vi += 0.5 * f / kMass * dt;
      vj -= 0.5 * f / kMass * dt;
    }
    t += dt;
  }
  return {};
}

// The outcome over kPhases evenly spaced start phases of the contact within a step: the
// restitution and duration errors relative to `e` and `t_ref` (mean and worst). The phase part
// is the integrator's O(dt) error at the ends of the contact (the LSD dashpot force jumps from
// 0 to η v when a contact starts); the mean is what the contact law gives.
struct Errors {
  double e_mean = 0, e_worst = 0, t_mean = 0, t_worst = 0;
};
constexpr int kPhases = 16;
Errors over_phases(const PairContact& p, double v, double dt, double e, double t_ref,
                   Scheme scheme = Scheme::VerletPredicted) {
  Errors r;
  for (int k = 0; k < kPhases; ++k) {
    const Outcome o = head_on(p, v, dt, (k + 0.5) / kPhases * v * dt, scheme);
    const double de = o.restitution / e - 1, dtc = o.duration / t_ref - 1;
    r.e_mean += de / kPhases;
    r.t_mean += dtc / kPhases;
    if (std::fabs(de) > std::fabs(r.e_worst)) r.e_worst = de;
    if (std::fabs(dtc) > std::fabs(r.t_worst)) r.t_worst = dtc;
  }
  return r;
}

PairContact lsd(double e) { return contact::make_lsd(1.0e3, 2.0 / 7.0, 0.5, e, 0.3, 0.0); }
PairContact hertz(double e) {
  return contact::make_hertz(1.0e8, 0.3, 1.0e8, 0.3, e, e, 0.3, 0.0);
}

}  // namespace

class HeadOn : public ::testing::TestWithParam<double> {};

TEST_P(HeadOn, LsdRestitutionWithinOnePercent) {
  const double e = GetParam();
  const PairContact p = lsd(e);
  const double t_coll = contact::lsd_collision_time(p, 0.5 * kMass);
  const Errors r = over_phases(p, 1.0, t_coll / 50, e, t_coll);
  EXPECT_LT(std::fabs(r.e_mean), 0.01) << "LSD e = " << e;
  EXPECT_LT(std::fabs(r.e_worst), 0.05) << "LSD e = " << e;
}

TEST_P(HeadOn, HertzRestitutionWithinOnePercent) {
  const double e = GetParam();
  const PairContact p = hertz(e);
  for (double v : {0.1, 1.0, 10.0}) {  // the Hertz model's e does not depend on the speed
    const double t_coll = contact::hertz_collision_time(p, 0.5 * kMass, 0.5 * kRadius, v);
    const Errors r = over_phases(p, v, t_coll / 50, e, t_coll);
    EXPECT_LT(std::fabs(r.e_mean), 0.01) << "Hertz e = " << e << " v = " << v;
    EXPECT_LT(std::fabs(r.e_worst), 0.02) << "Hertz e = " << e << " v = " << v;
  }
}

TEST_P(HeadOn, LsdDurationIsPiOverDampedFrequency) {
  const double e = GetParam();
  const PairContact p = lsd(e);
  const double m_eff = 0.5 * kMass;
  const double eta = p.damp_n * std::sqrt(m_eff * p.kn);
  const double analytic =
      std::numbers::pi / std::sqrt(p.kn / m_eff - eta * eta / (4 * m_eff * m_eff));
  EXPECT_NEAR(contact::lsd_collision_time(p, m_eff), analytic, 1e-12 * analytic);
  const Errors r = over_phases(p, 1.0, analytic / 50, e, analytic);
  EXPECT_LT(std::fabs(r.t_mean), 0.01) << "LSD e = " << e;
}

TEST_P(HeadOn, HertzDampedDurationMatchesTheDimensionlessSolution) {
  const double e = GetParam();
  const PairContact p = hertz(e);
  const double t = contact::hertz_collision_time(p, 0.5 * kMass, 0.5 * kRadius, 1.0);
  const Errors r = over_phases(p, 1.0, t / 50, e, t);
  EXPECT_LT(std::fabs(r.t_mean), 0.02) << "Hertz e = " << e;
}

INSTANTIATE_TEST_SUITE_P(Restitutions, HeadOn, ::testing::Values(1.0, 0.9, 0.6, 0.3));

TEST(HertzDuration, ElasticMatchesTheClassicalFormulaWithinTwoPercent) {
  const PairContact p = hertz(1.0);
  const double m_eff = 0.5 * kMass;
  const double r_eff = 0.5 * kRadius;
  for (double v : {0.1, 1.0, 10.0}) {
    // t_c = 2.868 (m*² / (R* E*² v))^{1/5} (Johnson, Contact Mechanics, §11.4).
    const double analytic =
        2.868 * std::pow(m_eff * m_eff / (r_eff * p.e_star * p.e_star * v), 0.2);
    EXPECT_NEAR(contact::hertz_elastic_collision_time(p, m_eff, r_eff, v), analytic,
                1e-3 * analytic);
    const Errors r = over_phases(p, v, analytic / 50, 1.0, analytic);
    EXPECT_LT(std::fabs(r.t_worst), 0.02) << "v = " << v;
    EXPECT_LT(std::fabs(r.e_worst), 0.01) << "v = " << v;
  }
  EXPECT_NEAR(contact::hertz_elastic_duration_constant(), 3.2180654597, 1e-9);
}

TEST(HertzDamping, MfixFactorGivesBackTheRestitution) {
  // MFIX's sqrt(5)|ln e|/sqrt(π² + ln² e) against the exact restitution of the δ^{1/4} dashpot
  // (the dimensionless collision integrated with RK4).
  std::printf("Hertz damping factor f(e) and the restitution it really gives\n");
  for (double e : {0.99, 0.95, 0.9, 0.7, 0.5, 0.3, 0.1}) {
    const double f = contact::hertz_damping_factor(e);
    const double back = contact::hertz_restitution(f);
    std::printf("  e %.2f  f %.6f  e(f) %.7f  rel. error %+.1e\n", e, f, back, back / e - 1);
    EXPECT_NEAR(back, e, 5e-5 * e);  // the integration resolves ~1e-5
  }
  EXPECT_EQ(contact::hertz_damping_factor(1.0), 0.0);
  EXPECT_LT(contact::hertz_restitution(contact::hertz_damping_factor(0.0)), 1e-3);
}

TEST(LsdDamping, FactorIsMfixs) {
  const double e = 0.7;
  const double l = std::log(e);
  EXPECT_DOUBLE_EQ(contact::lsd_damping_factor(e),
                   2 * std::fabs(l) / std::sqrt(std::numbers::pi * std::numbers::pi + l * l));
  EXPECT_DOUBLE_EQ(contact::lsd_damping_factor(0.0), 2.0);
  EXPECT_DOUBLE_EQ(contact::lsd_damping_factor(1.0), 0.0);
}

// The measured errors at dt = t_coll/50, for the record (the asserts are above). MFIX's Euler and
// the plain velocity Verlet lag the dashpot velocity by half a step: first order, shown and
// asserted at 2.5 % (mean) only.
TEST(HeadOnReport, MeasuredErrors) {
  std::printf("restitution error (mean / worst over %d phases), duration error (mean)\n",
              kPhases);
  for (double e : {1.0, 0.9, 0.6, 0.3}) {
    const PairContact pl = lsd(e), ph = hertz(e);
    const double tl = contact::lsd_collision_time(pl, 0.5 * kMass);
    const double th = contact::hertz_collision_time(ph, 0.5 * kMass, 0.5 * kRadius, 1.0);
    for (Scheme s : {Scheme::VerletPredicted, Scheme::Verlet, Scheme::Euler}) {
      const Errors a = over_phases(pl, 1.0, tl / 50, e, tl, s);
      const Errors b = over_phases(ph, 1.0, th / 50, e, th, s);
      std::printf("  e %.1f %-16s LSD %+.2e / %+.2e, t %+.2e | Hertz %+.2e / %+.2e, t %+.2e\n",
                  e, s == Scheme::Euler ? "Euler" : s == Scheme::Verlet ? "Verlet" : "Verlet pred.",
                  a.e_mean, a.e_worst, a.t_mean, b.e_mean, b.e_worst, b.t_mean);
      EXPECT_LT(std::fabs(a.e_mean), 0.025);
      EXPECT_LT(std::fabs(b.e_mean), 0.025);
    }
  }
}

// The tangential contact law (spring, Coulomb limit, rolling resistance) against analytic
// rigid-body results: an oblique impact on a wall in the sticking and the sliding regime (MFIX
// DEM05 physics), a sphere sliding into rolling on a rough plane (DEM04), a sphere rolling to a
// stop under rolling resistance (DEM07), and the rotation of the stored spring with the contact.
// One sphere on the plane y = 0 (the wall is below it), integrated here with MFIX's semi-implicit
// Euler (v += F/m dt, x += v dt, ω += T/I dt).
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

constexpr double kRadius = 1e-3;   // m
constexpr double kDensity = 2500;  // kg/m^3
constexpr double kG = 9.81;        // m/s^2
const double kMass = kDensity * 4.0 / 3.0 * std::numbers::pi * kRadius * kRadius * kRadius;
const double kInertia = 0.4 * kMass * kRadius * kRadius;

struct Sphere {
  Vec3 x, v, w;
  contact::ContactState state;
  bool touching = false;
  double arm = kRadius;  // centre to contact point at the last contact
};

// One Euler step of the sphere against the floor y = 0, gravity g downwards.
void step(Sphere& s, const PairContact& wall, double dt, double g) {
  Vec3 f{0.0, -kMass * g, 0.0};
  Vec3 torque{};
  ContactGeometry geo;
  s.touching = contact::wall_geometry(kRadius, Vec3{0, -1, 0}, s.x.y, geo);
  if (s.touching) {
    const Vec3 vc = contact::contact_velocity(geo, s.v, {}, s.w, {});
    const contact::ContactForce cf =
        contact::contact_force(wall, geo, kMass, vc, s.w, {}, dt, s.state.spring);
    f = f + cf.force;
    torque = cf.torque_i;
    s.arm = geo.arm_i;
  } else {
    s.state = {};
  }
  s.v = s.v + (dt / kMass) * f;
  s.x = s.x + dt * s.v;
  s.w = s.w + (dt / kInertia) * torque;
}

// Slip velocity of the contact point (x component; the floor is at rest).
double slip(const Sphere& s) { return s.v.x + s.arm * s.w.z; }

struct Rebound {
  double vt = 0, wr = 0, vn = 0;  // tangential velocity, spin·radius (ω_z r), normal velocity
};

// A sphere hits the floor at (u0, -vn0) without spin, no gravity, touching at t = 0.
Rebound oblique(const PairContact& wall, double u0, double vn0, double dt) {
  Sphere s;
  s.x = {0.0, kRadius, 0.0};
  s.v = {u0, -vn0, 0.0};
  bool was = false;
  for (long i = 0; i < 10'000'000; ++i) {
    step(s, wall, dt, 0.0);
    if (was && !s.touching) break;
    was = was || s.touching;
  }
  return {s.v.x, s.w.z * kRadius, s.v.y};
}

}  // namespace

// DEM05 physics, sticking regime. With LSD, KT_W_FAC = 2/7 and DES_ETAT_W_FAC = 2/7, the
// tangential spring-dashpot acting on the reduced tangential mass (2/7)m obeys the same equation
// as the normal one, so ξ(t) = (u0/v_n) δ(t) and F_t/F_n = (2/7) u0/v_n throughout: the contact
// sticks for μ ≥ (2/7) u0/v_n and the slip u = v_t + ω r comes back as -e u0 (Walton's
// tangential restitution β = e). The rigid-body impulse balance (Δu = (7/2) J_t/m) then gives
//   v_t' = u0 (1 - (2/7)(1 + e)),   ω' r = -(5/7)(1 + e) u0
// (β = 0, the "rolling without slip" limit, would give v_t' = ω' r = 5/7 u0).
TEST(ObliqueImpact, StickingMatchesTheRigidBodyImpulseWithTangentialRestitution) {
  for (double e : {1.0, 0.9, 0.6}) {
    const PairContact wall = contact::make_lsd(1.0e5, 2.0 / 7.0, 2.0 / 7.0, e, 1.0, 0.0);
    const double u0 = 0.1, vn0 = 0.1;  // μ = 1 > (2/7) u0/v_n: sticks
    const double dt = contact::lsd_collision_time(wall, kMass) / 50;
    const Rebound r = oblique(wall, u0, vn0, dt);
    const double vt = u0 * (1 - 2.0 / 7.0 * (1 + e));
    const double wr = -5.0 / 7.0 * (1 + e) * u0;
    std::printf("sticking e %.1f: v_t %.5f (analytic %.5f), w r %.5f (analytic %.5f)\n", e, r.vt,
                vt, r.wr, wr);
    EXPECT_NEAR(r.vt, vt, 0.01 * u0) << "e = " << e;
    EXPECT_NEAR(r.wr, wr, 0.01 * std::fabs(wr)) << "e = " << e;
  }
}

// DEM05 physics, sliding regime: for μ < (2/7) u0/v_n the contact slides from the first step,
// and if the slip never reaches zero ((7/2) μ (1 + e) v_n < u0) the friction impulse is μ J_n,
// J_n = m (1 + e) v_n:  Δv_t = -μ (1 + e) v_n,  ω' r = -(5/2) μ (1 + e) v_n. Elastic (e = 1) so
// that |F_n| = F_n (with damping the LSD/Hertz dashpot pulls at the end of a contact and the
// friction limit μ|F_n| adds a little; e = 0.9 is checked at 3 %).
TEST(ObliqueImpact, SlidingMatchesTheCoulombImpulse) {
  const double u0 = 1.0, vn0 = 0.1, mu = 0.2;
  for (double e : {1.0, 0.9}) {
    const PairContact lsd = contact::make_lsd(1.0e5, 2.0 / 7.0, 0.5, e, mu, 0.0);
    const PairContact hertz = contact::make_hertz(1e8, 0.3, 1e9, 0.3, e, e, mu, 0.0);
    for (const PairContact& wall : {lsd, hertz}) {
      const double dt = contact::collision_time(wall, kMass, kRadius, vn0) / 50;
      const Rebound r = oblique(wall, u0, vn0, dt);
      const double dv = -mu * (1 + e) * vn0;
      const double wr = -2.5 * mu * (1 + e) * vn0;
      std::printf("sliding %s e %.1f: dv_t %.6f (analytic %.6f), w r %.6f (analytic %.6f)\n",
                  wall.model == contact::ContactModel::Hertz ? "Hertz" : "LSD", e, r.vt - u0, dv,
                  r.wr, wr);
      const double tol = e == 1.0 ? 0.01 : 0.03;
      EXPECT_NEAR(r.vt - u0, dv, tol * std::fabs(dv));
      EXPECT_NEAR(r.wr, wr, tol * std::fabs(wr));
    }
  }
}

// DEM04: a sphere put on a rough plane with v0 and no spin slides with friction μ m g until
// v = ω r: v(t) = v0 - μ g t, ω r = (5/2) μ g t, so pure rolling at t = 2 v0/(7 μ g) with
// v = 5/7 v0 (and 5/7 v0 for ever after: the angular momentum about the contact point is
// conserved).
TEST(SlipToRoll, TimeAndFinalVelocityWithinOnePercent) {
  const double v0 = 0.5, mu = 0.3;
  for (bool hertz : {false, true}) {
    const PairContact wall = hertz ? contact::make_hertz(1e8, 0.3, 1e9, 0.3, 0.9, 0.9, mu, 0.0)
                                   : contact::make_lsd(1.0e4, 2.0 / 7.0, 0.5, 0.9, mu, 0.0);
    // At rest on the plane: the static overlap.
    double overlap = kMass * kG / wall.kn;
    if (hertz) overlap = std::pow(kMass * kG / (wall.kn * std::sqrt(kRadius)), 2.0 / 3.0);
    const double dt = contact::collision_time(wall, kMass, kRadius, 0.1) / 50;
    Sphere s;
    s.x = {0.0, kRadius - overlap, 0.0};
    s.v = {v0, 0.0, 0.0};
    const double t_roll = 2 * v0 / (7 * mu * kG);
    double t = 0.0, t_measured = -1.0, u_prev = slip(s);
    while (t < 2.0 * t_roll) {
      step(s, wall, dt, kG);
      t += dt;
      const double u = slip(s);
      if (t_measured < 0 && u <= 0.0) t_measured = t - dt * u / (u - u_prev);
      u_prev = u;
    }
    std::printf("slip-to-roll %s: t %.6f (analytic %.6f), v %.6f (analytic %.6f), w r %.6f\n",
                hertz ? "Hertz" : "LSD", t_measured, t_roll, s.v.x, 5.0 / 7.0 * v0,
                -s.w.z * kRadius);
    EXPECT_NEAR(t_measured, t_roll, 0.01 * t_roll);
    EXPECT_NEAR(s.v.x, 5.0 / 7.0 * v0, 0.01 * 5.0 / 7.0 * v0);
    EXPECT_NEAR(-s.w.z * s.arm, s.v.x, 0.01 * s.v.x);
  }
}

// DEM07: a sphere rolling without slip on a plane with rolling resistance MEW_RW = μ_r. The
// model (contact_force.h) puts the torque μ_r d k_n δ = μ_r d m g against ω on the sphere; with
// the friction F at the contact point and the rolling constraint v = -ω_z a (a = r - δ ≈ r):
//   m v' = F,  I ω_z' = a F + μ_r d m g  =>  v' = -μ_r d g / (a (1 + I/(m a²))) = -(10/7) μ_r g,
// so v(t) = v0 - (10/7) μ_r g t and the sphere stops at t = 7 v0/(10 μ_r g).
TEST(RollingResistance, DecelerationIsTenSeventhsMuRG) {
  const double v0 = 0.2, mu_r = 0.02;
  for (bool hertz : {false, true}) {
    const PairContact wall = hertz ? contact::make_hertz(1e8, 0.3, 1e9, 0.3, 0.9, 0.9, 0.5, mu_r)
                                   : contact::make_lsd(1.0e4, 2.0 / 7.0, 0.5, 0.9, 0.5, mu_r);
    double overlap = kMass * kG / wall.kn;
    if (hertz) overlap = std::pow(kMass * kG / (wall.kn * std::sqrt(kRadius)), 2.0 / 3.0);
    const double dt = contact::collision_time(wall, kMass, kRadius, 0.1) / 50;
    Sphere s;
    s.x = {0.0, kRadius - overlap, 0.0};
    s.v = {v0, 0.0, 0.0};
    s.w = {0.0, 0.0, -v0 / (kRadius - overlap)};
    const double arm = kRadius - overlap;
    const double a = mu_r * 2 * kRadius * kG / (arm * (1 + kInertia / (kMass * arm * arm)));
    const double t_stop = v0 / a;
    const double t1 = 0.1 * t_stop, t2 = 0.8 * t_stop;
    double t = 0.0, v1 = 0.0, v2 = 0.0, w2 = 0.0;
    while (t < t2) {
      step(s, wall, dt, kG);
      t += dt;
      if (v1 == 0.0 && t >= t1) v1 = s.v.x;
    }
    v2 = s.v.x;
    w2 = s.w.z;
    const double measured = (v1 - v2) / (t2 - t1);
    std::printf("rolling resistance %s: deceleration %.6f (analytic %.6f = 10/7 mu_r g %.6f)\n",
                hertz ? "Hertz" : "LSD", measured, a, 10.0 / 7.0 * mu_r * kG);
    EXPECT_NEAR(measured, a, 0.01 * a);
    EXPECT_NEAR(-w2 * arm, v2, 0.01 * v2);  // still rolling
    // Stopped (the remaining motion is model A's chatter at rest).
    while (t < 1.2 * t_stop) {
      step(s, wall, dt, kG);
      t += dt;
    }
    EXPECT_LT(std::fabs(s.v.x), 0.01 * v0);
  }
}

// The stored spring follows the contact: a touching pair rotating rigidly (no relative motion
// at the contact point) by 90° in small steps keeps its spring's length, and the spring turns
// with the pair (the in-plane part exactly, the part along the rotation axis stays).
TEST(TangentialSpring, RotatesWithThePairAndKeepsItsLength) {
  const double r = kRadius, overlap = 1e-6, dist = 2 * r - overlap;
  const PairContact p = contact::make_lsd(1.0e4, 2.0 / 7.0, 0.5, 0.9, 1.0, 0.0);
  const double omega = 10.0;  // rad/s about z
  const int steps = 2000;
  const double dt = (0.5 * std::numbers::pi / omega) / steps;
  const double a = 2e-7, b = 1e-7;  // in-plane and axial parts, |k_t ξ| < μ k_n δ
  // θ = 0: n = x̂ (from i to j), in-plane tangent ŷ.
  double spring[3] = {0.0, a, b};
  const Vec3 w{0, 0, omega};
  double max_vt = 0.0;
  for (int k = 1; k <= steps; ++k) {
    const double th = omega * dt * k;
    const Vec3 n{std::cos(th), std::sin(th), 0.0};
    const Vec3 xi = -(0.5 * dist) * n, xj = (0.5 * dist) * n;
    ContactGeometry g;
    ASSERT_TRUE(contact::pair_geometry(r, r, xj - xi, g));
    const Vec3 vc =
        contact::contact_velocity(g, contact::cross(w, xi), contact::cross(w, xj), w, w);
    max_vt = std::fmax(max_vt, contact::norm(vc));
    const contact::ContactForce cf =
        contact::contact_force(p, g, 0.5 * kMass, vc, w, w, dt, spring);
    ASSERT_FALSE(cf.sliding);
  }
  EXPECT_LT(max_vt, 1e-12);
  // θ = 90°: n = ŷ, the in-plane tangent is -x̂.
  const double len = std::sqrt(a * a + b * b);
  const Vec3 got{spring[0], spring[1], spring[2]};
  EXPECT_NEAR(contact::norm(got), len, 1e-10 * len);  // round-off of 2000 steps
  EXPECT_NEAR(got.y, 0.0, 1e-9 * len);  // in the new tangent plane
  EXPECT_NEAR(got.x, -a, 1e-3 * len);
  EXPECT_NEAR(got.z, b, 1e-3 * len);

  // One call with the normal turned by 30° in the plane of the spring: exactly rotated.
  double s2[3] = {0.0, a, 0.0};
  const double th = std::numbers::pi / 6;
  ContactGeometry g;
  ASSERT_TRUE(contact::pair_geometry(r, r, dist * Vec3{std::cos(th), std::sin(th), 0.0}, g));
  contact::contact_force(p, g, 0.5 * kMass, Vec3{}, {}, {}, dt, s2);
  EXPECT_NEAR(s2[0], -a * std::sin(th), 1e-12 * a);
  EXPECT_NEAR(s2[1], a * std::cos(th), 1e-12 * a);
}

// The Coulomb limit truncates the spring to μ|F_n|/k_t along the sliding direction.
TEST(TangentialSpring, CoulombLimitTruncatesTheSpring) {
  const PairContact p = contact::make_lsd(1.0e4, 2.0 / 7.0, 0.0, 1.0, 0.3, 0.0);
  ContactGeometry g;
  ASSERT_TRUE(contact::wall_geometry(kRadius, Vec3{0, -1, 0}, kRadius - 1e-6, g));
  double spring[3] = {0, 0, 0};
  const contact::ContactForce cf =
      contact::contact_force(p, g, kMass, Vec3{1.0, 0, 0}, {}, {}, 1e-3, spring);
  EXPECT_TRUE(cf.sliding);
  const double fn = p.kn * 1e-6;
  EXPECT_NEAR(cf.normal, fn, 1e-9 * fn);
  EXPECT_NEAR(cf.force.x, -0.3 * fn, 1e-9 * fn);
  EXPECT_NEAR(cf.force.y, fn, 1e-9 * fn);  // pushes the sphere up, away from the wall
  EXPECT_NEAR(spring[0], 0.3 * fn / p.kt, 1e-9 * fn / p.kt);
  // Torque on the sphere: arm (−ŷ) × F_t(−x̂) → spins it backwards (ω_z < 0).
  EXPECT_LT(cf.torque_i.z, 0.0);
}

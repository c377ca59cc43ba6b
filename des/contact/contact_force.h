// The contact law of the DEM (issue 3 item 2): one inline kernel per contact, no allocation,
// no virtual call. Particle-particle and particle-wall contacts use the same kernel; a wall is
// a body of infinite mass and radius (m* = m_i, R* = r_i, r_j = 0 in the geometry, ω_j = 0,
// v_j = wall velocity at the contact point) with the wall's PairContact.
//
// Conventions (all SI):
//   n      unit normal from the centre of i towards j (wall: from the centre towards the wall)
//   δ      overlap r_i + r_j - |x_j - x_i| (wall: r_i - distance to the wall plane), > 0
//   arm_i  distance from the centre of i to the contact point along n; the contact point lies on
//          the radical plane of the two spheres (as MFIX): arm_i = |d|/2 + (r_i² - r_j²)/(2|d|),
//          arm_j = |d| - arm_i; wall: arm_i = r_i - δ (the radical plane's limit r_j → ∞, i.e.
//          the contact point is on the wall plane), arm_j = 0.
//   v_c    relative velocity of i with respect to j at the contact point,
//          v_c = v_i - v_j + (arm_i ω_i + arm_j ω_j) × n;  v_n = v_c·n (> 0 approaching),
//          v_t = v_c - v_n n.
//
// Force on i (j gets the opposite force):
//   normal      F_n = -(k_n(δ) δ + η_n v_n) n       (not clipped at zero, as MFIX: the dashpot
//               may pull at the end of a contact; with it LSD gives back exactly e)
//   tangential  ξ ← R(ξ) + v_t dt, F_t = -k_t(δ) ξ - η_t v_t,
//               R(ξ) = the stored spring projected onto the current tangent plane and rescaled to
//               its old length: the rotation of the spring with the contact (exact for the part
//               in the plane in which the normal turned, the part along the turning axis is kept;
//               error O(Δθ²) per step for a mixed spring; a 90° turn in a single step cannot be
//               followed). MFIX does not rotate: it projects without rescaling (S16) or not at
//               all (S25, mfix.md §5.1), which shrinks or tilts the spring as the pair rolls.
//   Coulomb     if |F_t| > μ|F_n|: F_t ← μ|F_n| F_t/|F_t| and ξ ← -(μ|F_n|/k_t) F_t/|F_t| (the
//               spring is truncated to the sliding value along the sliding direction, as MFIX
//               S25; the direction is that of the trial force, spring + dashpot).
// Torques: T_i = arm_i n × F_t, T_j = arm_j n × F_t, plus rolling resistance.
// Rolling resistance (Zhou et al. 1999 model A, as MFIX; μ_r = MEW_R / MEW_RW is Zhou's length
// coefficient divided by the diameter): on each particle its own
//   T_roll,i = -μ_r d_i k_n(δ) δ ω̂_i,   d_i = 2 r_i   (ω̂_i = ω_i/|ω_i|, nothing when ω_i = 0)
// i.e. the elastic normal force times the arm μ_r d_i (d_i is the particle's own diameter, so a
// monodisperse pair and a sphere on a wall both use d). A sphere rolling on a plane then
// decelerates at a = (10/7) μ_r g. The torque does not vanish as ω → 0 (model A): a sphere at rest
// chatters at |Δω| ≤ μ_r d k_n δ Δt/I per step, as in MFIX.
// Note the first step of a contact integrates v_t over the whole dt (MFIX uses min(dt, δ/|v_t|)).
//
// For the integrator: the dashpots want the velocity at the time of the positions. MFIX's Euler
// and a velocity Verlet that passes the half-step velocity lag it by dt/2, a first-order error:
// at dt = t_coll/50 the restitution comes out ~1.5 % low at e = 0.3 (mean over contact phases),
// and the LSD dashpot's jump from 0 to η v at the start of a contact adds a phase-dependent
// ±1-4 % at e ≤ 0.6. Passing the velocity predicted at the new time (v_half + F_old/m dt/2)
// brings the mean to 0.2 % (tests/des/test_contact_collision.cpp prints the table).
#pragma once

#include <cmath>

#include "des/contact/contact_parameters.h"

namespace tribofix::des::contact {

struct Vec3 {
  double x = 0.0, y = 0.0, z = 0.0;
};
inline Vec3 operator+(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator-(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator-(const Vec3& a) { return {-a.x, -a.y, -a.z}; }
inline Vec3 operator*(double s, const Vec3& a) { return {s * a.x, s * a.y, s * a.z}; }
inline double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }

// Tangential history of one contact. Pair contacts keep it as the neighbour list's 3-double
// payload (pass that slot's pointer as `spring`); wall contacts keep a ContactState each.
// Zero it when the contact ends (no overlap).
struct ContactState {
  double spring[3] = {0.0, 0.0, 0.0};
};

// Geometry of one contact.
struct ContactGeometry {
  Vec3 n;               // unit normal from i to j (wall: towards the wall)
  double overlap = 0;   // δ > 0
  double arm_i = 0;     // centre of i to the contact point
  double arm_j = 0;     // centre of j to the contact point (wall: 0)
  double r_i = 0;       // radius of i
  double r_j = 0;       // radius of j (wall: 0, i.e. no rolling torque on the wall)
  double r_eff = 0;     // R* = r_i r_j/(r_i + r_j) (wall: r_i)
};

// Pair geometry from the radii and d = x_j - x_i. False (g untouched) when the spheres do not
// overlap or coincide.
inline bool pair_geometry(double r_i, double r_j, const Vec3& d, ContactGeometry& g) {
  const double dist2 = dot(d, d);
  const double reach = r_i + r_j;
  if (dist2 >= reach * reach || dist2 <= 0.0) return false;
  const double dist = std::sqrt(dist2);
  const double inv = 1.0 / dist;
  g.n = inv * d;
  g.overlap = reach - dist;
  g.arm_i = 0.5 * dist + 0.5 * (r_i * r_i - r_j * r_j) * inv;
  g.arm_j = dist - g.arm_i;
  g.r_i = r_i;
  g.r_j = r_j;
  g.r_eff = r_i * r_j / reach;
  return true;
}

// Wall geometry from the radius, the unit normal towards the wall and the distance from the
// centre to the wall plane. False when not touching.
inline bool wall_geometry(double r_i, const Vec3& n_to_wall, double distance, ContactGeometry& g) {
  if (distance >= r_i) return false;
  g.n = n_to_wall;
  g.overlap = r_i - distance;
  g.arm_i = distance;  // = r_i - δ
  g.arm_j = 0.0;
  g.r_i = r_i;
  g.r_j = 0.0;
  g.r_eff = r_i;
  return true;
}

// Relative velocity of i w.r.t. j at the contact point (see the top of the file).
inline Vec3 contact_velocity(const ContactGeometry& g, const Vec3& v_i, const Vec3& v_j,
                             const Vec3& w_i, const Vec3& w_j) {
  return (v_i - v_j) + cross(g.arm_i * w_i + g.arm_j * w_j, g.n);
}

struct ContactForce {
  Vec3 force;          // total contact force on i (normal + tangential); j gets -force
  Vec3 torque_i;       // torque on i (tangential + rolling)
  Vec3 torque_j;       // torque on j (tangential + rolling); ignore for walls
  double normal = 0;   // signed normal force k_n δ + η_n v_n (> 0 repulsive)
  bool sliding = false;
};

// The kernel, one model at compile time. m_eff = m_i m_j/(m_i + m_j) (wall: m_i); v_c from
// contact_velocity; w_i, w_j only feed the rolling resistance; spring = 3 doubles, updated.
template <ContactModel Model>
inline ContactForce contact_force_model(const PairContact& p, const ContactGeometry& g,
                                        double m_eff, const Vec3& v_c, const Vec3& w_i,
                                        const Vec3& w_j, double dt, double* spring) {
  // Stiffnesses and dampings of this contact.
  double kn = p.kn;
  double kt = p.kt;
  if constexpr (Model == ContactModel::Hertz) {
    const double s = std::sqrt(g.r_eff * g.overlap);
    kn *= s;
    kt *= s;
  }
  const double root = std::sqrt(m_eff * kn);
  const double eta_n = p.damp_n * root;
  const double eta_t = p.damp_t * root;

  // Normal.
  const Vec3& n = g.n;
  const double vn = dot(v_c, n);
  const Vec3 vt = v_c - vn * n;
  const double f_elastic = kn * g.overlap;
  const double fn = f_elastic + eta_n * vn;

  // Tangential spring: rotate the stored one onto the current tangent plane, keep its length.
  Vec3 xi{spring[0], spring[1], spring[2]};
  const double len2 = dot(xi, xi);
  if (len2 > 0.0) {
    xi = xi - dot(xi, n) * n;
    const double proj2 = dot(xi, xi);
    if (proj2 > 0.0) xi = std::sqrt(len2 / proj2) * xi;
  }
  xi = xi + dt * vt;
  Vec3 ft = -(kt * xi + eta_t * vt);

  ContactForce out;
  const double ft2 = dot(ft, ft);
  const double limit = p.mu * std::fabs(fn);
  if (ft2 > limit * limit) {
    const double inv = 1.0 / std::sqrt(ft2);
    const Vec3 dir = inv * ft;  // direction of the (trial) tangential force
    ft = limit * dir;
    xi = kt > 0.0 ? (-limit / kt) * dir : Vec3{};
    out.sliding = true;
  }
  spring[0] = xi.x;
  spring[1] = xi.y;
  spring[2] = xi.z;

  out.normal = fn;
  out.force = ft - fn * n;
  const Vec3 nxft = cross(n, ft);
  out.torque_i = g.arm_i * nxft;
  out.torque_j = g.arm_j * nxft;

  if (p.mu_r > 0.0) {
    const double arm = p.mu_r * 2.0 * f_elastic;  // μ_r d k_n δ per unit radius
    const double wi = norm(w_i);
    if (wi > 0.0) out.torque_i = out.torque_i - (arm * g.r_i / wi) * w_i;
    const double wj = norm(w_j);
    if (wj > 0.0 && g.r_j > 0.0) out.torque_j = out.torque_j - (arm * g.r_j / wj) * w_j;
  }
  return out;
}

// Runtime dispatch (one predictable branch; hoist it out of the pair loop when that matters).
inline ContactForce contact_force(const PairContact& p, const ContactGeometry& g, double m_eff,
                                  const Vec3& v_c, const Vec3& w_i, const Vec3& w_j, double dt,
                                  double* spring) {
  if (p.model == ContactModel::Hertz)
    return contact_force_model<ContactModel::Hertz>(p, g, m_eff, v_c, w_i, w_j, dt, spring);
  return contact_force_model<ContactModel::LinearSpringDashpot>(p, g, m_eff, v_c, w_i, w_j, dt,
                                                                spring);
}

}  // namespace tribofix::des::contact

// Effective dipole model (EDM) pair and wall forces: seed eqs. 7-8 (Giordano et al., after Chan 2020)
// in the zero-charge-safe form of physics.md §2, plus the point-charge Coulomb force and the wall
// images. Header-only kernels for the DEM inner loop: inline, no allocation, no exceptions; the only
// branches are the overlap and pole guards below.
//
// Conventions (physics.md, "Units"): SI; K = 1/(4 pi eps0); h is the CENTRE-TO-CENTRE distance; the
// returned scalar is the force on either particle along the line of centres, positive = repulsion,
// negative = attraction (for a wall: negative = toward the wall).
#pragma once

#include <algorithm>
#include <cmath>

namespace tribofix::electrostatics {

inline constexpr double vacuum_permittivity = 8.8541878128e-12;  // eps0 [F/m]
inline constexpr double pi = 3.14159265358979323846;
inline constexpr double coulomb_constant = 1.0 / (4.0 * pi * vacuum_permittivity);  // K [N m^2/C^2]

// Relative permittivity of a perfect conductor, for point_image_wall_force (k_wall -> infinity).
inline constexpr double conductor_permittivity = HUGE_VAL;

// Upper bound on y = beta_i beta_j used inside the kernel (physics.md §3: the point-dipole force has
// a pole at y = 1/4, the "polarisation catastrophe" of the self-consistent dipoles). At or beyond
// contact y <= (k_i-1)(k_j-1)/576, so the clamp is inactive for every material pair with
// (k_i-1)(k_j-1) < 0.24*576 = 138.24 (e.g. PE, glass, any k <= 12.7 pair). For pairs that can get
// there, input validation should refuse the material (effective_dipole_pole_reachable); the clamp only
// guarantees a finite force: 1/(1-4y)^2 <= 625.
inline constexpr double effective_dipole_y_max = 0.24;

// The pole guard of the kernels: when y = beta_i beta_j passes effective_dipole_y_max, both betas
// are scaled by the same factor sqrt(y_max / y), so that y = y_max and the force stays the EDM of
// two (less polarisable) spheres. Clamping y alone, as before issue 8, left beta_i, beta_j at their
// full size in the numerator: with k = 12.99 at contact, equal like charges, that gave -35 x Coulomb
// (attraction) where seed eq. 8 without the clamp is +0.38 x and the exact force +0.66 x
// (tests/hard/test_hard_electrostatics.cpp). Continuous in h (the factor is 1 at y = y_max); only
// materials with (k_i-1)(k_j-1) > 138.24 ever take the branch. Returns the y to use.
[[nodiscard]] inline double effective_dipole_pole_guard(double& beta_i, double& beta_j) noexcept {
  const double y = beta_i * beta_j;
  if (y <= effective_dipole_y_max) return y;
  const double scale = std::sqrt(effective_dipole_y_max / y);
  beta_i *= scale;
  beta_j *= scale;
  return effective_dipole_y_max;
}

// True when y = beta_i beta_j can reach the pole 1/4 at contact (physics.md §3): with h >= r_i + r_j,
// y <= (k_i-1)(k_j-1)/576, equality for equal radii, so the pole is reachable iff (k_i-1)(k_j-1) >= 144
// (k >= 13 for equal materials). For such materials the EDM is meaningless near contact.
[[nodiscard]] inline constexpr bool effective_dipole_pole_reachable(double k_i, double k_j) noexcept {
  return (k_i - 1.0) * (k_j - 1.0) >= 144.0;
}

// Point-charge Coulomb force K q_i q_j / h^2 (positive = repulsive). h > 0 is the caller's contract.
[[nodiscard]] inline double coulomb_pair_force(double q_i, double q_j, double h) noexcept {
  return coulomb_constant * q_i * q_j / (h * h);
}

// The EDM force split into the point-charge (Coulomb) part and the polarisation part (everything the
// induced dipoles add: charge-dipole and dipole-dipole terms). total = charge_charge + polarisation.
struct EffectiveDipoleForce {
  double charge_charge = 0.0;  // K q_i q_j / h_eval^2
  double polarisation = 0.0;   // EDM minus Coulomb, at the same h_eval
  double total = 0.0;
};

// Seed eq. 8 in the zero-charge-safe form (physics.md §2):
//   F = K/h^2 [ q_i q_j (1 + 6y + 8y^2) - 2(1+2y)(beta_i q_j^2 + beta_j q_i^2) ] / (1-4y)^2,
//   beta_i = ((k_i-1)/3)(r_i/h)^3 (seed eq. 7 polarisability, NOT Clausius-Mossotti), y = beta_i beta_j.
// Subtracting Coulomb exactly, (1+6y+8y^2) - (1-4y)^2 = y(14 - 8y), so the polarisation part is
//   F_pol = K/h^2 [ q_i q_j y(14 - 8y) - 2(1+2y)(beta_i q_j^2 + beta_j q_i^2) ] / (1-4y)^2.
//
// Overlap guard: a soft-sphere overlap (h < r_i + r_j) is evaluated at contact, h = r_i + r_j. The
// point-charge-plus-point-dipole model has no meaning once the spheres interpenetrate, beta grows as
// 1/h^3 and y as 1/h^6 toward the pole, and K/h^2 is unbounded as h -> 0; holding the contact value
// keeps the force bounded and continuous in h (the contact force model carries the overlap physics).
// Pole guard: y is held at effective_dipole_y_max < 1/4 (effective_dipole_pole_guard), so the result is
// always finite.
[[nodiscard]] inline EffectiveDipoleForce effective_dipole_pair_force_split(double q_i, double q_j, double r_i,
                                                                           double r_j, double k_i, double k_j,
                                                                           double h) noexcept {
  const double h_eval = std::max(h, r_i + r_j);  // overlap guard
  const double inv_h = 1.0 / h_eval;
  const double rho_i = r_i * inv_h;
  const double rho_j = r_j * inv_h;
  double beta_i = ((k_i - 1.0) / 3.0) * rho_i * rho_i * rho_i;  // seed eq. 7 / physics.md §2
  double beta_j = ((k_j - 1.0) / 3.0) * rho_j * rho_j * rho_j;
  const double y = effective_dipole_pole_guard(beta_i, beta_j);  // physics.md §3
  const double one_minus_4y = 1.0 - 4.0 * y;
  const double denominator = one_minus_4y * one_minus_4y;
  const double qq = q_i * q_j;
  const double induced = 2.0 * (1.0 + 2.0 * y) * (beta_i * q_j * q_j + beta_j * q_i * q_i);
  EffectiveDipoleForce force;
  force.charge_charge = coulomb_constant * inv_h * inv_h * qq;
  force.polarisation = coulomb_constant * inv_h * inv_h * (qq * y * (14.0 - 8.0 * y) - induced) / denominator;
  // seed eq. 8, the same arithmetic as effective_dipole_pair_force (bit-identical totals)
  force.total = coulomb_constant * inv_h * inv_h * (qq * (1.0 + 6.0 * y + 8.0 * y * y) - induced) / denominator;
  return force;
}

// Seed eq. 8 (see effective_dipole_pair_force_split for the form, the guards and the conventions).
[[nodiscard]] inline double effective_dipole_pair_force(double q_i, double q_j, double r_i, double r_j, double k_i,
                                                        double k_j, double h) noexcept {
  const double h_eval = std::max(h, r_i + r_j);  // overlap guard
  const double inv_h = 1.0 / h_eval;
  const double rho_i = r_i * inv_h;
  const double rho_j = r_j * inv_h;
  double beta_i = ((k_i - 1.0) / 3.0) * rho_i * rho_i * rho_i;
  double beta_j = ((k_j - 1.0) / 3.0) * rho_j * rho_j * rho_j;
  const double y = effective_dipole_pole_guard(beta_i, beta_j);
  const double one_minus_4y = 1.0 - 4.0 * y;
  const double denominator = one_minus_4y * one_minus_4y;
  const double qq = q_i * q_j;
  const double induced = 2.0 * (1.0 + 2.0 * y) * (beta_i * q_j * q_j + beta_j * q_i * q_i);
  return coulomb_constant * inv_h * inv_h * (qq * (1.0 + 6.0 * y + 8.0 * y * y) - induced) / denominator;
}

// EDM force between a sphere (charge q, radius r, permittivity k) and a grounded conducting plane at
// centre distance s (physics.md §2, wall version): the mirror sphere has charge -q, the same r and k,
// at h = 2s, so F = F_SR(q, -q, r, r, k, k, 2s). Negative = attraction toward the wall. The overlap
// guard of the pair kernel holds s >= r (sphere pressed into the wall = evaluated at contact).
[[nodiscard]] inline double effective_dipole_wall_force(double q, double r, double k, double s) noexcept {
  return effective_dipole_pair_force(q, -q, r, r, k, k, 2.0 * s);
}

// Point-charge image force of a charge q at distance s (> 0) from a plane wall of relative permittivity
// k_wall (physics.md §2): image -q (k_w-1)/(k_w+1) at 2s. Written as 1 - 2/(k_w+1) so that
// k_wall = conductor_permittivity (+inf) gives the conductor image -q exactly. Negative = attraction.
// The usual approximation for an insulating wall (no exact finite image exists for a dielectric
// half-space and a finite sphere; the wall's own surface charge belongs to the long-range solver).
[[nodiscard]] inline double point_image_wall_force(double q, double s, double k_wall) noexcept {
  const double image_fraction = 1.0 - 2.0 / (k_wall + 1.0);  // (k_w-1)/(k_w+1)
  const double two_s = 2.0 * s;
  return -coulomb_constant * q * q * image_fraction / (two_s * two_s);
}

}  // namespace tribofix::electrostatics

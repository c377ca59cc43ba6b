// Exact electrostatic force between two charged dielectric (or conducting) spheres by axisymmetric
// multipole re-expansion (physics.md §4; the same physics as Bichoutskaia et al. 2010). The reference
// that the effective dipole model (seed eq. 8) is measured against; not for the DEM inner loop.
//
// Free charges are uniform on the sphere surfaces, medium = vacuum/air (k_m = 1). Force on sphere 2
// along the line of centres, positive = repulsion (same sign convention as effective_dipole.h).
#pragma once

#include <limits>

namespace tribofix::electrostatics::exact {

// Relative permittivity of a perfect conductor: beta_n = a^(2n+1) (physics.md §4), total charge kept.
inline constexpr double conductor = std::numeric_limits<double>::infinity();

// Two spheres: sphere 1 at the origin, sphere 2 at centre distance h. Radii a1 > 0, a2 >= 0 (a2 = 0
// with k2 = 1 is a point charge), permittivities k >= 1 or `conductor`, h >= a1 + a2 (touching is
// allowed; overlapping is refused).
struct TwoSphereProblem {
  double a1 = 1.0;
  double a2 = 1.0;
  double q1 = 1.0;
  double q2 = 1.0;
  double k1 = 2.25;
  double k2 = 2.25;
  double h = 2.0;
};

// Truncation control (physics.md §4 "Truncation": double L until |dF/F| < 1e-8).
struct TruncationOptions {
  int initial_order = 10;       // first L
  int max_order = 640;          // cap; the result says converged = false when it is reached
  double relative_tolerance = 1e-8;
};

struct TwoSphereResult {
  double force = 0.0;       // at the last order used (K = 1 units or SI, as the entry point says)
  int order = 0;            // L: multipoles n = 0..L on each sphere (2L unknowns)
  bool converged = false;   // |F(L) - F(L/2)| <= tol |F(L)| reached before the cap
  double last_change = 0.0; // |F(L) - F(L/2)| / |F(L)| (0 when F = 0 exactly)
};

// K = 1, any consistent units (F in units of Q^2/length^2). Throws std::invalid_argument for bad input.
[[nodiscard]] TwoSphereResult two_sphere_force_dimensionless(const TwoSphereProblem& problem,
                                                             const TruncationOptions& options = {});

// The same at a fixed truncation order L (no convergence loop; converged is false, last_change 0).
[[nodiscard]] double two_sphere_force_dimensionless_at_order(const TwoSphereProblem& problem, int order);

// SI: radii and h in m, charges in C, force in N (K = 1/(4 pi eps0), eps0 = 8.8541878128e-12).
[[nodiscard]] TwoSphereResult two_sphere_force(const TwoSphereProblem& problem,
                                               const TruncationOptions& options = {});

// Sphere (charge q, radius a, permittivity k) at centre distance s >= a from a grounded conducting plane:
// the two-sphere problem with the mirror sphere (-q, a, k) at h = 2s (physics.md §4). Negative = toward
// the wall. K = 1 and SI versions.
[[nodiscard]] TwoSphereResult grounded_wall_force_dimensionless(double q, double a, double k, double s,
                                                                const TruncationOptions& options = {});
[[nodiscard]] TwoSphereResult grounded_wall_force(double q, double a, double k, double s,
                                                  const TruncationOptions& options = {});

}  // namespace tribofix::electrostatics::exact

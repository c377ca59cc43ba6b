// Convection schemes of DISCRETIZE (mfix.md §4.8): first-order upwind and TVD limiters. The
// high-order face value enters as a deferred correction (the matrix keeps upwind coefficients,
// the source carries F (phi_face - phi_upwind) from the latest iterate), so every momentum matrix
// stays an M-matrix; at convergence of the outer iterations the face values are the limited ones.
#pragma once

#include <algorithm>
#include <cmath>

namespace tribofix::fluid {

enum class Limiter { Upwind, Superbee, Muscl, VanLeer, Minmod };

// MFIX's DISCRETIZE number -> limiter; false for schemes not implemented (3 Smart, 4 ULTRA-QUICK,
// 5 QUICKEST, 9 central).
bool limiter_from_discretize(long number, Limiter& limiter);
const char* limiter_name(Limiter limiter);

// psi(r) with r = (phi_U - phi_UU) / (phi_D - phi_U) (Sweby's form).
inline double limiter_value(Limiter limiter, double r) {
  switch (limiter) {
    case Limiter::Upwind: return 0.0;
    case Limiter::Superbee: return std::max({0.0, std::min(2.0 * r, 1.0), std::min(r, 2.0)});
    case Limiter::Muscl: return std::max(0.0, std::min({2.0 * r, 0.5 * (1.0 + r), 2.0}));
    case Limiter::VanLeer: return (r + std::fabs(r)) / (1.0 + std::fabs(r));
    case Limiter::Minmod: return std::max(0.0, std::min(r, 1.0));
  }
  return 0.0;
}

// Face value between the upwind value phi_u and the downwind value phi_d, with phi_uu the value
// upstream of phi_u (uniform grid): phi_u + psi(r)/2 (phi_d - phi_u).
inline double limited_face_value(Limiter limiter, double phi_uu, double phi_u, double phi_d) {
  const double delta = phi_d - phi_u;
  if (limiter == Limiter::Upwind || std::fabs(delta) < 1e-300) return phi_u;
  const double r = (phi_u - phi_uu) / delta;
  return phi_u + 0.5 * limiter_value(limiter, r) * delta;
}

}  // namespace tribofix::fluid

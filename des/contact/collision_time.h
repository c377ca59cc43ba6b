// Collision times and the DEM time step DTSOLID (mfix.md §5.2).
//
// LSD: t_coll = π/ω_d, ω_d = sqrt(kn/m* - η_n²/(4 m*²)), exactly MFIX's formula (the duration of
// the damped half oscillation).
//
// Hertz: MFIX plugs the Hertz coefficient (4/3)E*√R* (N/m^{3/2}) into the LSD formula as if it
// were a stiffness, which makes its automatic DTSOLID depend on the unit of length (it is the
// collision time of a spring as stiff as the Hertz contact at 1 m of overlap, far too short).
// TriboFIX uses the physical duration of a Hertz collision at impact speed v instead:
//   elastic: t_c = c (m*/K)^{2/5} v^{-1/5}, K = (4/3)E*√R*,
//            c = (5/4)^{2/5}·2∫₀¹(1 - x^{5/2})^{-1/2}dx = 3.21807
//            (i.e. t_c = 2.86827 (m*²/(R* E*² v))^{1/5}),
//   damped (the δ^{1/4} dashpot of the kernel): t_c times a factor that depends on e only
//            (found by integrating the dimensionless collision, hertz_duration_ratio).
// The impact speed for the automatic DTSOLID is kHertzReferenceVelocity; since t_c ∝ v^{-1/5}, a
// collision ten times faster still gets t_c/1.58, i.e. ~32 steps at DTSOLID_FACTOR = 50.
#pragma once

#include <optional>
#include <span>
#include <string>

#include "des/contact/contact_parameters.h"

namespace tribofix::input {
class Deck;
class Diagnostics;
}  // namespace tribofix::input

namespace tribofix::des::contact {

// The dimensionless Hertz collision y'' = -y^{3/2} - f y^{1/4} y', y(0) = 0, y'(0) = 1 (the
// kernel's Hertz law with δ = δ0 y, t = τ s, δ0 = v τ, τ = (m*/(K v^{1/2}))^{2/5}): the
// restitution -y'(end) and the duration in units of τ depend on f = damp_n only (RK4,
// h = 1e-3, relative error ~1e-5, limited by the y^{1/4} singularity at the ends). Duration and
// restitution are inf and 0 when the pair has not separated by s = 200 (f near sqrt 5).
struct HertzCollision {
  double restitution = 1.0;
  double duration = 0.0;
};
HertzCollision hertz_dimensionless_collision(double damping_factor);

// Impact speed at which the automatic Hertz DTSOLID is evaluated, m/s.
inline constexpr double kHertzReferenceVelocity = 1.0;
// c of the elastic Hertz duration t_c = c (m*/K)^{2/5} v^{-1/5}, K = (4/3)E*√R*.
double hertz_elastic_duration_constant();

// LSD: π/sqrt(kn/m* - η_n²/(4m*²)); infinite when overdamped (e = 0: critical damping).
double lsd_collision_time(const PairContact& p, double m_eff);
// Hertz: the duration of a collision at impact speed v with this pair's damping.
double hertz_collision_time(const PairContact& p, double m_eff, double r_eff, double v);
// Hertz, elastic (e = 1) closed form.
double hertz_elastic_collision_time(const PairContact& p, double m_eff, double r_eff, double v);
// Hertz damped duration / elastic duration, as a function of the damping factor damp_n.
double hertz_duration_ratio(double damping_factor);
// Either model (v only used for Hertz).
double collision_time(const PairContact& p, double m_eff, double r_eff,
                      double v = kHertzReferenceVelocity);

struct DemTimeStep {
  double collision_time = 0.0;  // smallest over particle-particle phase pairs, s
  int phase_i = 0, phase_j = 0; // the pair that gave it (1-based)
  double dtsolid = 0.0;         // the DEM time step, s
  bool from_keyword = false;    // DTSOLID was given
};

// Phase properties are per phase, 0-based arrays of size table.phases(): diameter (m), density
// (kg/m³). The minimum runs over particle-particle phase pairs only (as MFIX; walls are
// not included). dtsolid = collision_time/factor unless `dtsolid` is given.
DemTimeStep dem_time_step(const ContactTable& table, std::span<const double> diameters,
                          std::span<const double> densities, std::optional<double> dtsolid,
                          double factor, double v_ref = kHertzReferenceVelocity);

// Same from the keywords D_P0(m), RO_S0(m), DTSOLID, DTSOLID_FACTOR; missing D_P0/RO_S0 are
// errors through diag ("file:line: D_P0: ..."); the result is then not to be used.
DemTimeStep dem_time_step_from_deck(const input::Deck& deck, const ContactTable& table,
                                    input::Diagnostics& diag, const std::string& input_file);

}  // namespace tribofix::des::contact

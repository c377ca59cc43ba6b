// Contact parameters of the DEM (issue 3 item 2): what every phase pair and every phase-wall
// pair needs, derived once from the keywords (MFIX semantics, mfix.md §4.5 and §5.1) and then
// read by the contact kernel (des/contact/contact_force.h) for every contact.
//
// Per pair the kernel gets the actual m* = m_i m_j/(m_i+m_j) and R* = r_i r_j/(r_i+r_j) of the
// two particles (wall: m* = m_i, R* = r_i), so the constants here are "particle-agnostic" and
// polydisperse phases need no extra table.
//
// Stiffness and damping, with k_n(δ) the secant normal stiffness of the current contact:
//   LSD:   k_n = kn,            k_t = kt                         (N/m)
//   Hertz: k_n = kn·sqrt(R* δ), k_t = kt·sqrt(R* δ), kn = 4/3 E*, kt = 8 G*   (kn, kt in Pa)
//   η_n = damp_n·sqrt(m* k_n(δ)),   η_t = damp_t·sqrt(m* k_n(δ))
// (both dampings on k_n so the kernel needs one square root; for Hertz damp_t carries the
// constant factor sqrt(kt/kn)).
#pragma once

#include <string>
#include <vector>

namespace tribofix::input {
class Deck;
class Diagnostics;
}  // namespace tribofix::input

namespace tribofix::des::contact {

enum class ContactModel { LinearSpringDashpot, Hertz };

struct PairContact {
  ContactModel model = ContactModel::LinearSpringDashpot;
  double kn = 0.0;      // LSD: normal stiffness, N/m.  Hertz: 4/3 E*, Pa
  double kt = 0.0;      // LSD: tangential stiffness, N/m.  Hertz: 8 G*, Pa
  double damp_n = 0.0;  // η_n = damp_n·sqrt(m* k_n(δ)), dimensionless
  double damp_t = 0.0;  // η_t = damp_t·sqrt(m* k_n(δ)), dimensionless
  double mu = 0.0;      // Coulomb friction coefficient (MEW / MEW_W)
  double mu_r = 0.0;    // rolling friction coefficient per diameter (MEW_R / MEW_RW)
  // Kept for collision times and reports (not read by the kernel):
  double en = 1.0;      // normal restitution asked for
  double et = 1.0;      // tangential restitution (Hertz only; 1 for LSD)
  double e_star = 0.0;  // Hertz E*, Pa (0 for LSD)
  double g_star = 0.0;  // Hertz G*, Pa (0 for LSD)
};

// ---- parameter derivation (pure functions, also used by the tests) ----

// LSD damping factor (MFIX): η_n = f·sqrt(m* kn), f = 2|ln e|/sqrt(π² + ln² e); e = 0 → 2
// (critical damping). Exact for the linear spring-dashpot: the pair separates with e·v.
double lsd_damping_factor(double restitution);
// Hertz damping factor (MFIX): η_n = f·sqrt(m* k_n(δ)), k_n(δ) = (4/3)E* sqrt(R*δ),
// f = sqrt(5)|ln e|/sqrt(π² + ln² e) (e = 0 → sqrt 5). The restitution of this δ^{1/4} dashpot
// depends on f only (not on the impact speed); integrating the collision (hertz_restitution)
// shows that this f gives back e to within 3e-5 (the integration's resolution) for e in
// [0.1, 1] (tests/des/test_contact_collision.cpp), so TriboFIX keeps MFIX's closed form.
double hertz_damping_factor(double restitution);
// Restitution of the dimensionless Hertz collision y'' = -y^{3/2} - f y^{1/4} y'
// (collision_time.h), i.e. what a given damping factor really gives.
double hertz_restitution(double damping_factor);

// Effective Hertz moduli (mfix.md §5.1): 1/E* = (1-ν_i²)/E_i + (1-ν_j²)/E_j,
// G = E/(2(1+ν)), G* = G_i G_j/(G_i(2-ν_j) + G_j(2-ν_i)).
double hertz_e_star(double e_i, double nu_i, double e_j, double nu_j);
double hertz_g_star(double e_i, double nu_i, double e_j, double nu_j);

// Builders from explicit values (tests, and what from_deck uses).
// LSD: kt = kt_fac·kn, damp_n = lsd_damping_factor(en), damp_t = etat_fac·damp_n.
PairContact make_lsd(double kn, double kt_fac, double etat_fac, double en, double mu,
                     double mu_r);
// Hertz between two materials (the wall is a material too): kn = 4/3 E*, kt = 8 G*,
// damp_n = hertz_damping_factor(en), damp_t = sqrt(5)·|ln et|/sqrt(π²+ln² et)·sqrt(2/7)
// ·sqrt(kt/kn) (MFIX's tangential damping with the 2/7 m* reduced mass, re-expressed on k_n).
PairContact make_hertz(double e_i, double nu_i, double e_j, double nu_j, double en, double et,
                       double mu, double mu_r);

// ---- the table of one run ----

class ContactTable {
 public:
  ContactTable() = default;
  // Explicit values: pairs[] is the upper triangle by rows (11, 12, .. 1M, 22, .. MM), as
  // DES_EN_INPUT; walls[m-1] is phase m against the walls.
  ContactTable(int phases, std::vector<PairContact> pairs, std::vector<PairContact> walls);

  // From the keywords (MMAX, DES_COLL_MODEL, KN, KN_W, KT_FAC, KT_W_FAC, DES_ETAT_FAC,
  // DES_ETAT_W_FAC, E_YOUNG, V_POISSON, EW_YOUNG, VW_POISSON, DES_EN_INPUT, DES_EN_WALL_INPUT,
  // DES_ET_INPUT, DES_ET_WALL_INPUT, MEW, MEW_W, MEW_R, MEW_RW). Missing or inconsistent
  // keywords are reported through diag as "file:line: KEYWORD: message" (the line of
  // DES_COLL_MODEL, or input_file when that is the default); the returned table is then
  // incomplete and must not be used.
  static ContactTable from_deck(const input::Deck& deck, input::Diagnostics& diag,
                                const std::string& input_file);

  int phases() const { return phases_; }
  ContactModel model() const {
    return pairs_.empty() ? ContactModel::LinearSpringDashpot : pairs_[0].model;
  }
  // Phases are 1-based (MFIX's M), either order.
  const PairContact& pair(int phase_i, int phase_j) const {
    return pairs_[static_cast<std::size_t>(pair_index(phase_i, phase_j))];
  }
  const PairContact& wall(int phase) const { return walls_[static_cast<std::size_t>(phase - 1)]; }
  // Position of (i, j) in the upper-triangular list (0-based), as DES_EN_INPUT orders it.
  int pair_index(int phase_i, int phase_j) const;

 private:
  int phases_ = 0;
  std::vector<PairContact> pairs_;
  std::vector<PairContact> walls_;
};

}  // namespace tribofix::des::contact

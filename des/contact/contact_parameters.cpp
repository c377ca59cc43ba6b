#include "des/contact/contact_parameters.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "des/contact/collision_time.h"
#include "model/input/deck.h"
#include "model/input/diagnostics.h"

namespace tribofix::des::contact {

namespace {

// |ln e|/sqrt(π² + ln² e), 1 at e = 0 (the common factor of every restitution-based damping).
double restitution_beta(double e) {
  if (e <= 0.0) return 1.0;
  if (e >= 1.0) return 0.0;
  const double l = std::log(e);
  return std::fabs(l) / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
}

}  // namespace

double lsd_damping_factor(double restitution) { return 2.0 * restitution_beta(restitution); }

double hertz_damping_factor(double restitution) {
  return std::sqrt(5.0) * restitution_beta(restitution);
}

double hertz_restitution(double damping_factor) {
  return hertz_dimensionless_collision(damping_factor).restitution;
}

double hertz_e_star(double e_i, double nu_i, double e_j, double nu_j) {
  return 1.0 / ((1.0 - nu_i * nu_i) / e_i + (1.0 - nu_j * nu_j) / e_j);
}

double hertz_g_star(double e_i, double nu_i, double e_j, double nu_j) {
  const double g_i = e_i / (2.0 * (1.0 + nu_i));
  const double g_j = e_j / (2.0 * (1.0 + nu_j));
  return g_i * g_j / (g_i * (2.0 - nu_j) + g_j * (2.0 - nu_i));
}

PairContact make_lsd(double kn, double kt_fac, double etat_fac, double en, double mu,
                     double mu_r) {
  PairContact p;
  p.model = ContactModel::LinearSpringDashpot;
  p.kn = kn;
  p.kt = kt_fac * kn;
  p.damp_n = lsd_damping_factor(en);
  p.damp_t = etat_fac * p.damp_n;
  p.mu = mu;
  p.mu_r = mu_r;
  p.en = en;
  p.et = 1.0;
  return p;
}

PairContact make_hertz(double e_i, double nu_i, double e_j, double nu_j, double en, double et,
                       double mu, double mu_r) {
  PairContact p;
  p.model = ContactModel::Hertz;
  p.e_star = hertz_e_star(e_i, nu_i, e_j, nu_j);
  p.g_star = hertz_g_star(e_i, nu_i, e_j, nu_j);
  p.kn = 4.0 / 3.0 * p.e_star;
  p.kt = 8.0 * p.g_star;
  p.damp_n = hertz_damping_factor(en);
  // MFIX: η_t = sqrt(5)·β_t·sqrt((2/7) m* k_t(δ)); on k_n(δ): times sqrt(kt/kn).
  p.damp_t = std::sqrt(5.0 * 2.0 / 7.0) * restitution_beta(et) * std::sqrt(p.kt / p.kn);
  p.mu = mu;
  p.mu_r = mu_r;
  p.en = en;
  p.et = et;
  return p;
}

// ---- ContactTable ----

ContactTable::ContactTable(int phases, std::vector<PairContact> pairs,
                           std::vector<PairContact> walls)
    : phases_(phases), pairs_(std::move(pairs)), walls_(std::move(walls)) {
  if (phases < 1) throw std::invalid_argument("ContactTable: at least one phase");
  const auto n = static_cast<std::size_t>(phases);
  if (pairs_.size() != n * (n + 1) / 2 || walls_.size() != n)
    throw std::invalid_argument("ContactTable: need M(M+1)/2 pairs and M walls");
  for (const PairContact& p : pairs_)
    if (p.model != pairs_[0].model) throw std::invalid_argument("ContactTable: one model only");
}

int ContactTable::pair_index(int phase_i, int phase_j) const {
  const int a = std::min(phase_i, phase_j);
  const int b = std::max(phase_i, phase_j);
  return (a - 1) * phases_ - (a - 1) * (a - 2) / 2 + (b - a);
}

namespace {

using input::Deck;
using input::Diagnostics;
using input::Index;
using input::SourceLocation;

struct Reader {
  const Deck& deck;
  Diagnostics& diag;
  const std::string& file;
  std::string model_text;     // "DES_COLL_MODEL = 'LSD'"
  SourceLocation model_where;  // where DES_COLL_MODEL was set (or the file)

  SourceLocation at(const std::string& name, const Index& index = {}) const {
    SourceLocation w = deck.where(name, index);
    if (w.is_default()) return SourceLocation{file, 0};
    return w;
  }

  // A required real; reports and returns nullopt when missing.
  std::optional<double> need(const std::string& name, const Index& index, const std::string& why) {
    std::optional<double> v = deck.real_if_defined(name, index);
    if (!v) diag.error(model_where, name, why);
    return v;
  }

  // Elements of `name` set beyond `count` (1-D keywords) are an error.
  void no_extra(const std::string& name, int count, const std::string& why) {
    for (const auto& [key, entry] : deck.entries()) {
      if (key.first != name || key.second.at[0] <= count) continue;
      diag.error(entry.where, name,
                 name + key.second.to_string(1) + " is set, but " + why);
    }
  }

  // Keywords that the other model needs are ignored: warn.
  void ignored(const std::string& name) {
    for (const auto& [key, entry] : deck.entries()) {
      if (key.first != name) continue;
      diag.warning(entry.where, name, name + " has no effect with " + model_text);
      return;
    }
  }
};

std::string format_real(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

std::string pair_list(int m) {
  std::string s;
  for (int i = 1; i <= m; ++i)
    for (int j = i; j <= m; ++j) {
      if (!s.empty()) s += ' ';
      s += 'e' + std::to_string(i) + std::to_string(j);
      if (s.size() > 60) return s + " ..";
    }
  return s;
}

}  // namespace

ContactTable ContactTable::from_deck(const input::Deck& deck, input::Diagnostics& diag,
                                     const std::string& input_file) {
  Reader r{deck, diag, input_file, "", {}};
  const long mmax = deck.integer("MMAX");
  const std::string coll = deck.string("DES_COLL_MODEL");
  const bool hertz = coll == "HERTZIAN";
  r.model_text = "DES_COLL_MODEL = '" + coll + "'";
  r.model_where = r.at("DES_COLL_MODEL");
  if (mmax < 1) {
    diag.error(r.at("MMAX"), "MMAX", "DEM needs at least one solids phase (MMAX >= 1)");
    return {};
  }
  const int m = static_cast<int>(mmax);
  const int npairs = m * (m + 1) / 2;
  const std::string m_text = "MMAX = " + std::to_string(m);
  const std::string pairs_text = m_text + " needs " + std::to_string(npairs) +
                                 " restitution coefficient(s), upper triangle by rows (" +
                                 pair_list(m) + ")";
  const std::string walls_text = m_text + " needs one per phase";
  const int errors_before = diag.error_count();

  auto pair_values = [&](const std::string& name, const std::string& who) {
    std::vector<double> v(static_cast<std::size_t>(npairs), 0.0);
    for (int k = 1; k <= npairs; ++k) {
      auto x = r.need(name, Index(k), who + " needs " + name + "(" + std::to_string(k) + "): " +
                                          pairs_text);
      if (x) v[static_cast<std::size_t>(k - 1)] = *x;
    }
    r.no_extra(name, npairs, pairs_text);
    return v;
  };
  auto phase_values = [&](const std::string& name, const std::string& who) {
    std::vector<double> v(static_cast<std::size_t>(m), 0.0);
    for (int k = 1; k <= m; ++k) {
      auto x = r.need(name, Index(k),
                      who + " needs " + name + "(" + std::to_string(k) + ") (" + walls_text + ")");
      if (x) v[static_cast<std::size_t>(k - 1)] = *x;
    }
    r.no_extra(name, m, walls_text);
    return v;
  };
  auto scalar = [&](const std::string& name, const std::string& who) {
    return r.need(name, {}, who + " needs " + name).value_or(0.0);
  };

  const std::string dem = "DEM";
  const std::vector<double> en = pair_values("DES_EN_INPUT", dem);
  const std::vector<double> en_w = phase_values("DES_EN_WALL_INPUT", dem);
  const double mu = scalar("MEW", dem);
  const double mu_w = scalar("MEW_W", dem);
  const double mu_r = deck.real("MEW_R");
  const double mu_rw = deck.real("MEW_RW");

  std::vector<PairContact> pairs(static_cast<std::size_t>(npairs));
  std::vector<PairContact> walls(static_cast<std::size_t>(m));

  if (!hertz) {
    const double kn = scalar("KN", r.model_text);
    const double kn_w = scalar("KN_W", r.model_text);
    const double kt_fac = deck.real("KT_FAC");
    const double kt_w_fac = deck.real("KT_W_FAC");
    const double etat = deck.real_if_defined("DES_ETAT_FAC").value_or(0.5);
    const double etat_w = deck.real_if_defined("DES_ETAT_W_FAC").value_or(0.5);
    for (const char* name : {"E_YOUNG", "V_POISSON", "EW_YOUNG", "VW_POISSON", "DES_ET_INPUT",
                             "DES_ET_WALL_INPUT"})
      r.ignored(name);
    if (diag.error_count() != errors_before) return {};
    for (int k = 0; k < npairs; ++k)
      pairs[static_cast<std::size_t>(k)] =
          make_lsd(kn, kt_fac, etat, en[static_cast<std::size_t>(k)], mu, mu_r);
    for (int k = 0; k < m; ++k)
      walls[static_cast<std::size_t>(k)] =
          make_lsd(kn_w, kt_w_fac, etat_w, en_w[static_cast<std::size_t>(k)], mu_w, mu_rw);
    return ContactTable(m, std::move(pairs), std::move(walls));
  }

  const std::vector<double> young = phase_values("E_YOUNG", r.model_text);
  const std::vector<double> poisson = phase_values("V_POISSON", r.model_text);
  const double young_w = scalar("EW_YOUNG", r.model_text);
  const double poisson_w = scalar("VW_POISSON", r.model_text);
  const std::vector<double> et = pair_values("DES_ET_INPUT", r.model_text);
  const std::vector<double> et_w = phase_values("DES_ET_WALL_INPUT", r.model_text);
  for (const char* name : {"KN", "KN_W", "KT_FAC", "KT_W_FAC", "DES_ETAT_FAC", "DES_ETAT_W_FAC"})
    r.ignored(name);
  auto check_poisson = [&](const std::string& name, const Index& index, double nu) {
    if (deck.defined(name, index) && (nu <= -1.0 || nu > 0.5))
      diag.error(r.at(name, index), name,
                 "Poisson's ratio must lie in (-1, 0.5], got " + format_real(nu));
  };
  for (int k = 1; k <= m; ++k)
    check_poisson("V_POISSON", Index(k), poisson[static_cast<std::size_t>(k - 1)]);
  check_poisson("VW_POISSON", {}, poisson_w);
  if (diag.error_count() != errors_before) return {};

  ContactTable shape(m, std::vector<PairContact>(static_cast<std::size_t>(npairs)),
                     std::vector<PairContact>(static_cast<std::size_t>(m)));
  for (int i = 1; i <= m; ++i)
    for (int j = i; j <= m; ++j) {
      const auto k = static_cast<std::size_t>(shape.pair_index(i, j));
      const auto a = static_cast<std::size_t>(i - 1);
      const auto b = static_cast<std::size_t>(j - 1);
      pairs[k] = make_hertz(young[a], poisson[a], young[b], poisson[b], en[k], et[k], mu, mu_r);
    }
  for (int i = 0; i < m; ++i) {
    const auto a = static_cast<std::size_t>(i);
    walls[a] = make_hertz(young[a], poisson[a], young_w, poisson_w, en_w[a], et_w[a], mu_w, mu_rw);
  }
  return ContactTable(m, std::move(pairs), std::move(walls));
}

}  // namespace tribofix::des::contact

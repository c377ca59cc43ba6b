// ContactTable::from_deck and the DEM time step from the keywords: LSD and Hertz decks parsed
// with the real parser and registry give the expected stiffnesses and damping factors (MFIX
// semantics, mfix.md §4.5, §5.1, §5.2); missing or inconsistent keywords are file:line errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "des/contact/collision_time.h"
#include "des/contact/contact_parameters.h"
#include "model/input/deck.h"
#include "model/input/diagnostics.h"
#include "model/input/mfix_parser.h"
#include "model/run/module_table.h"

namespace contact = tribofix::des::contact;
namespace input = tribofix::input;

namespace {

const input::KeywordRegistry& registry() {
  static const input::KeywordRegistry r = tribofix::run::build_registry();
  return r;
}

struct Parsed {
  input::Deck deck{registry()};
  input::Diagnostics diag;
};

void parse(Parsed& p, const std::string& text) {
  input::parse_mfix_text(text, "mfix.dat", p.deck, p.diag);
}

std::string messages(const input::Diagnostics& d) {
  std::string s;
  for (const auto& x : d.all()) s += x.format() + "\n";
  return s;
}

bool has(const input::Diagnostics& d, const std::string& text) {
  return std::any_of(d.all().begin(), d.all().end(),
                     [&](const input::Diagnostic& x) { return x.format() == text; });
}

const char* kLsd =
    "MMAX = 2\n"
    "DES_COLL_MODEL = 'LSD'\n"
    "KN = 1000.0\n"
    "KN_W = 2000.0\n"
    "KT_FAC = 0.3\n"
    "DES_ETAT_FAC = 0.4\n"
    "MEW = 0.3\n"
    "MEW_W = 0.2\n"
    "MEW_R = 0.01\n"
    "DES_EN_INPUT = 0.9 0.8 0.7\n"
    "DES_EN_WALL_INPUT = 0.6 0.5\n"
    "D_P0 = 1.0e-3 2.0e-3\n"
    "RO_S0 = 2500.0 2500.0\n";

const char* kHertz =
    "MMAX = 2\n"
    "DES_COLL_MODEL = 'HERTZIAN'\n"
    "E_YOUNG = 1.0e8 2.0e8\n"
    "V_POISSON = 0.3 0.25\n"
    "EW_YOUNG = 1.0e9\n"
    "VW_POISSON = 0.2\n"
    "MEW = 0.3\n"
    "MEW_W = 0.2\n"
    "MEW_RW = 0.02\n"
    "DES_EN_INPUT = 0.9 0.8 0.7\n"
    "DES_EN_WALL_INPUT = 0.6 0.5\n"
    "DES_ET_INPUT = 0.5 0.4 0.3\n"
    "DES_ET_WALL_INPUT = 0.2 1.0\n"
    "D_P0 = 1.0e-3 2.0e-3\n"
    "RO_S0 = 2500.0 2000.0\n";

double beta(double e) {
  const double l = std::log(e);
  return std::fabs(l) / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
}

}  // namespace

TEST(ContactTableFromDeck, LinearSpringDashpot) {
  Parsed p;
  parse(p, kLsd);
  ASSERT_FALSE(p.diag.has_errors()) << messages(p.diag);
  const contact::ContactTable t = contact::ContactTable::from_deck(p.deck, p.diag, "mfix.dat");
  ASSERT_FALSE(p.diag.has_errors()) << messages(p.diag);
  EXPECT_TRUE(p.diag.all().empty()) << messages(p.diag);
  ASSERT_EQ(t.phases(), 2);
  EXPECT_EQ(t.model(), contact::ContactModel::LinearSpringDashpot);
  EXPECT_EQ(&t.pair(1, 2), &t.pair(2, 1));
  const double en[3] = {0.9, 0.8, 0.7};
  const int pairs[3][2] = {{1, 1}, {1, 2}, {2, 2}};
  for (int k = 0; k < 3; ++k) {
    const contact::PairContact& c = t.pair(pairs[k][0], pairs[k][1]);
    EXPECT_EQ(c.model, contact::ContactModel::LinearSpringDashpot);
    EXPECT_DOUBLE_EQ(c.kn, 1000.0);
    EXPECT_DOUBLE_EQ(c.kt, 300.0);
    EXPECT_DOUBLE_EQ(c.en, en[k]);
    // MFIX: η_n = 2 sqrt(kn m*) |ln e|/sqrt(π² + ln² e), η_t = DES_ETAT_FAC η_n.
    EXPECT_DOUBLE_EQ(c.damp_n, 2 * beta(en[k]));
    EXPECT_DOUBLE_EQ(c.damp_t, 0.4 * 2 * beta(en[k]));
    EXPECT_DOUBLE_EQ(c.mu, 0.3);
    EXPECT_DOUBLE_EQ(c.mu_r, 0.01);
  }
  const double en_w[2] = {0.6, 0.5};
  for (int m = 1; m <= 2; ++m) {
    const contact::PairContact& w = t.wall(m);
    EXPECT_DOUBLE_EQ(w.kn, 2000.0);
    EXPECT_NEAR(w.kt, 2.0 / 7.0 * 2000.0, 1e-9);    // KT_W_FAC default 2/7
    EXPECT_DOUBLE_EQ(w.damp_n, 2 * beta(en_w[m - 1]));
    EXPECT_DOUBLE_EQ(w.damp_t, 0.5 * w.damp_n);  // DES_ETAT_W_FAC undefined -> 0.5
    EXPECT_DOUBLE_EQ(w.mu, 0.2);
    EXPECT_DOUBLE_EQ(w.mu_r, 0.0);
  }

  // Time step: the smallest particle-particle collision time is the (1,1) pair (lightest m*).
  const contact::DemTimeStep ts = contact::dem_time_step_from_deck(p.deck, t, p.diag, "mfix.dat");
  ASSERT_FALSE(p.diag.has_errors()) << messages(p.diag);
  const double m1 = 2500.0 * std::numbers::pi / 6 * 1e-9;
  const double m_eff = 0.5 * m1;
  const double eta = 2 * beta(0.9) * std::sqrt(1000.0 * m_eff);
  const double t_coll =
      std::numbers::pi / std::sqrt(1000.0 / m_eff - eta * eta / (4 * m_eff * m_eff));
  EXPECT_NEAR(ts.collision_time, t_coll, 1e-12 * t_coll);
  EXPECT_EQ(ts.phase_i, 1);
  EXPECT_EQ(ts.phase_j, 1);
  EXPECT_NEAR(ts.dtsolid, t_coll / 50, 1e-12 * t_coll);
  EXPECT_FALSE(ts.from_keyword);

  Parsed q;
  parse(q, std::string(kLsd) + "DTSOLID = 1.0e-6\nDTSOLID_FACTOR = 20\n");
  ASSERT_FALSE(q.diag.has_errors()) << messages(q.diag);
  const contact::ContactTable tq = contact::ContactTable::from_deck(q.deck, q.diag, "mfix.dat");
  const contact::DemTimeStep tsq = contact::dem_time_step_from_deck(q.deck, tq, q.diag, "mfix.dat");
  EXPECT_TRUE(tsq.from_keyword);
  EXPECT_DOUBLE_EQ(tsq.dtsolid, 1.0e-6);
}

TEST(ContactTableFromDeck, Hertz) {
  Parsed p;
  parse(p, kHertz);
  ASSERT_FALSE(p.diag.has_errors()) << messages(p.diag);
  const contact::ContactTable t = contact::ContactTable::from_deck(p.deck, p.diag, "mfix.dat");
  ASSERT_FALSE(p.diag.has_errors()) << messages(p.diag);
  EXPECT_TRUE(p.diag.all().empty()) << messages(p.diag);
  EXPECT_EQ(t.model(), contact::ContactModel::Hertz);
  const double young[2] = {1e8, 2e8}, nu[2] = {0.3, 0.25};
  const double en[3] = {0.9, 0.8, 0.7}, et[3] = {0.5, 0.4, 0.3};
  const int pairs[3][2] = {{1, 1}, {1, 2}, {2, 2}};
  for (int k = 0; k < 3; ++k) {
    const int i = pairs[k][0] - 1, j = pairs[k][1] - 1;
    const double e_star = 1 / ((1 - nu[i] * nu[i]) / young[i] + (1 - nu[j] * nu[j]) / young[j]);
    const double gi = young[i] / (2 * (1 + nu[i])), gj = young[j] / (2 * (1 + nu[j]));
    const double g_star = gi * gj / (gi * (2 - nu[j]) + gj * (2 - nu[i]));
    const contact::PairContact& c = t.pair(i + 1, j + 1);
    EXPECT_NEAR(c.e_star, e_star, 1e-9 * e_star);
    EXPECT_NEAR(c.g_star, g_star, 1e-9 * g_star);
    EXPECT_NEAR(c.kn, 4.0 / 3.0 * e_star, 1e-9 * e_star);
    EXPECT_NEAR(c.kt, 8.0 * g_star, 1e-9 * g_star);
    // MFIX: η_n = sqrt(5) β_n sqrt(m* k_n(δ)); η_t = sqrt(10/7) β_t sqrt(m* k_t(δ)), here on k_n.
    EXPECT_NEAR(c.damp_n, std::sqrt(5.0) * beta(en[k]), 1e-12);
    EXPECT_NEAR(c.damp_t, std::sqrt(10.0 / 7.0) * beta(et[k]) * std::sqrt(c.kt / c.kn), 1e-12);
    EXPECT_DOUBLE_EQ(c.mu, 0.3);
    EXPECT_DOUBLE_EQ(c.mu_r, 0.0);
  }
  const contact::PairContact& w = t.wall(2);
  const double e_star_w = 1 / ((1 - 0.25 * 0.25) / 2e8 + (1 - 0.2 * 0.2) / 1e9);
  EXPECT_NEAR(w.e_star, e_star_w, 1e-9 * e_star_w);
  EXPECT_NEAR(w.damp_n, std::sqrt(5.0) * beta(0.5), 1e-12);
  EXPECT_DOUBLE_EQ(w.damp_t, 0.0);  // DES_ET_WALL_INPUT(2) = 1
  EXPECT_DOUBLE_EQ(w.mu, 0.2);
  EXPECT_DOUBLE_EQ(w.mu_r, 0.02);

  // Hertz time step: the physical duration at 1 m/s, smallest over the three pairs.
  const contact::DemTimeStep ts = contact::dem_time_step_from_deck(p.deck, t, p.diag, "mfix.dat");
  ASSERT_FALSE(p.diag.has_errors()) << messages(p.diag);
  const double r[2] = {0.5e-3, 1.0e-3}, rho[2] = {2500, 2000};
  double best = 1e30;
  for (int k = 0; k < 3; ++k) {
    const int i = pairs[k][0] - 1, j = pairs[k][1] - 1;
    const double mi = rho[i] * 4.0 / 3.0 * std::numbers::pi * r[i] * r[i] * r[i];
    const double mj = rho[j] * 4.0 / 3.0 * std::numbers::pi * r[j] * r[j] * r[j];
    best = std::min(best, contact::hertz_collision_time(t.pair(i + 1, j + 1), mi * mj / (mi + mj),
                                                        r[i] * r[j] / (r[i] + r[j]), 1.0));
  }
  EXPECT_DOUBLE_EQ(ts.collision_time, best);
  EXPECT_DOUBLE_EQ(ts.dtsolid, best / 50);
}

TEST(ContactTableFromDeck, MissingKnIsAFileLineError) {
  std::string text = kLsd;
  text.erase(text.find("KN = 1000.0\n"), std::string("KN = 1000.0\n").size());
  Parsed p;
  parse(p, text);
  ASSERT_FALSE(p.diag.has_errors()) << messages(p.diag);
  (void)contact::ContactTable::from_deck(p.deck, p.diag, "mfix.dat");
  EXPECT_EQ(p.diag.error_count(), 1) << messages(p.diag);
  EXPECT_TRUE(has(p.diag, "mfix.dat:2: KN: DES_COLL_MODEL = 'LSD' needs KN")) << messages(p.diag);
}

TEST(ContactTableFromDeck, DefaultModelErrorsNameTheFile) {
  // DES_COLL_MODEL left at its default 'LSD': the error names the file, without a line.
  Parsed p;
  parse(p, "DES_EN_INPUT = 0.9\nDES_EN_WALL_INPUT = 0.9\nMEW = 0.1\nMEW_W = 0.1\nKN_W = 10.0\n");
  ASSERT_FALSE(p.diag.has_errors()) << messages(p.diag);
  (void)contact::ContactTable::from_deck(p.deck, p.diag, "case.mfx");
  EXPECT_TRUE(has(p.diag, "case.mfx: KN: DES_COLL_MODEL = 'LSD' needs KN")) << messages(p.diag);
}

TEST(ContactTableFromDeck, RestitutionListsMustMatchMmax) {
  std::string text = kLsd;
  const std::string en = "DES_EN_INPUT = 0.9 0.8 0.7\n";
  text.replace(text.find(en), en.size(), "DES_EN_INPUT = 0.9 0.8\nDES_EN_INPUT(5) = 0.5\n");
  Parsed p;
  parse(p, text);
  ASSERT_FALSE(p.diag.has_errors()) << messages(p.diag);
  (void)contact::ContactTable::from_deck(p.deck, p.diag, "mfix.dat");
  EXPECT_EQ(p.diag.error_count(), 2) << messages(p.diag);
  EXPECT_TRUE(has(p.diag,
                  "mfix.dat:2: DES_EN_INPUT: DEM needs DES_EN_INPUT(3): MMAX = 2 needs 3 "
                  "restitution coefficient(s), upper triangle by rows (e11 e12 e22)"))
      << messages(p.diag);
  EXPECT_TRUE(has(p.diag,
                  "mfix.dat:11: DES_EN_INPUT: DES_EN_INPUT(5) is set, but MMAX = 2 needs 3 "
                  "restitution coefficient(s), upper triangle by rows (e11 e12 e22)"))
      << messages(p.diag);
}

TEST(ContactTableFromDeck, HertzNeedsItsKeywordsAndWarnsAboutLsdOnes) {
  std::string text = kHertz;
  const std::string ew = "EW_YOUNG = 1.0e9\n";
  text.replace(text.find(ew), ew.size(), "KN = 5.0\n");
  Parsed p;
  parse(p, text);
  ASSERT_FALSE(p.diag.has_errors()) << messages(p.diag);
  (void)contact::ContactTable::from_deck(p.deck, p.diag, "mfix.dat");
  EXPECT_EQ(p.diag.error_count(), 1) << messages(p.diag);
  EXPECT_TRUE(has(p.diag, "mfix.dat:2: EW_YOUNG: DES_COLL_MODEL = 'HERTZIAN' needs EW_YOUNG"))
      << messages(p.diag);
  EXPECT_TRUE(has(p.diag,
                  "mfix.dat:5: warning: KN: KN has no effect with DES_COLL_MODEL = 'HERTZIAN'"))
      << messages(p.diag);
}

TEST(ContactTableFromDeck, PoissonRatioRange) {
  std::string text = kHertz;
  const std::string v = "V_POISSON = 0.3 0.25\n";
  text.replace(text.find(v), v.size(), "V_POISSON = 0.3 0.6\n");
  Parsed p;
  parse(p, text);
  ASSERT_FALSE(p.diag.has_errors()) << messages(p.diag);
  (void)contact::ContactTable::from_deck(p.deck, p.diag, "mfix.dat");
  EXPECT_EQ(p.diag.error_count(), 1) << messages(p.diag);
  EXPECT_TRUE(has(p.diag, "mfix.dat:4: V_POISSON: Poisson's ratio must lie in (-1, 0.5], got 0.6"))
      << messages(p.diag);
}

TEST(ContactTable, PairIndexIsTheUpperTriangleByRows) {
  std::vector<contact::PairContact> pairs(6), walls(3);
  for (std::size_t k = 0; k < pairs.size(); ++k) pairs[k].kn = static_cast<double>(k);
  const contact::ContactTable t(3, pairs, walls);
  EXPECT_EQ(t.pair_index(1, 1), 0);
  EXPECT_EQ(t.pair_index(1, 2), 1);
  EXPECT_EQ(t.pair_index(1, 3), 2);
  EXPECT_EQ(t.pair_index(2, 2), 3);
  EXPECT_EQ(t.pair_index(3, 2), 4);
  EXPECT_EQ(t.pair_index(3, 3), 5);
  EXPECT_DOUBLE_EQ(t.pair(3, 1).kn, 2.0);
}

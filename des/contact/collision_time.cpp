#include "des/contact/collision_time.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <vector>

#include "model/input/deck.h"
#include "model/input/diagnostics.h"

namespace tribofix::des::contact {

namespace {
// Substeps a contact must span at least (DTSOLID_FACTOR's lower bound, model/input keywords).
constexpr double kMinSubstepsPerContact = 10.0;
}  // namespace

HertzCollision hertz_dimensionless_collision(double f) {
  constexpr double h = 1e-3;
  constexpr double s_max = 200.0;
  auto accel = [f](double y, double v) {
    const double yy = y > 0.0 ? y : 0.0;
    const double q = std::sqrt(yy);
    return -yy * q - f * std::sqrt(q) * v;
  };
  double y = 0.0;
  double v = 1.0;
  double s = 0.0;
  while (s < s_max) {
    const double k1y = v, k1v = accel(y, v);
    const double k2y = v + 0.5 * h * k1v, k2v = accel(y + 0.5 * h * k1y, v + 0.5 * h * k1v);
    const double k3y = v + 0.5 * h * k2v, k3v = accel(y + 0.5 * h * k2y, v + 0.5 * h * k2v);
    const double k4y = v + h * k3v, k4v = accel(y + h * k3y, v + h * k3v);
    const double yn = y + h / 6.0 * (k1y + 2.0 * k2y + 2.0 * k3y + k4y);
    const double vn = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    if (yn <= 0.0 && s > 0.0) {
      // Crossing inside the step: cubic Hermite interpolation of y on [s, s+h] (y, v at both
      // ends), root by a few Newton steps from the linear estimate.
      auto cubic = [&](double x) {
        const double x2 = x * x, x3 = x2 * x;
        return (2 * x3 - 3 * x2 + 1) * y + (x3 - 2 * x2 + x) * h * v + (-2 * x3 + 3 * x2) * yn +
               (x3 - x2) * h * vn;
      };
      auto slope = [&](double x) {  // d(cubic)/dx
        const double x2 = x * x;
        return (6 * x2 - 6 * x) * y + (3 * x2 - 4 * x + 1) * h * v + (-6 * x2 + 6 * x) * yn +
               (3 * x2 - 2 * x) * h * vn;
      };
      double x = y / (y - yn);
      for (int it = 0; it < 8; ++it) {
        const double dp = slope(x);
        if (dp == 0.0) break;
        x = std::clamp(x - cubic(x) / dp, 0.0, 1.0);
      }
      return {-slope(x) / h, s + x * h};
    }
    y = yn;
    v = vn;
    s += h;
  }
  return {0.0, std::numeric_limits<double>::infinity()};
}

double hertz_elastic_duration_constant() {
  // 2 (5/4)^{2/5} ∫0^1 (1 - x^{5/2})^{-1/2} dx, the integral = (2/5) B(2/5, 1/2).
  const double integral =
      0.4 * std::tgamma(0.4) * std::sqrt(std::numbers::pi) / std::tgamma(0.9);
  return 2.0 * std::pow(1.25, 0.4) * integral;
}

double lsd_collision_time(const PairContact& p, double m_eff) {
  const double eta = p.damp_n * std::sqrt(m_eff * p.kn);
  const double w2 = p.kn / m_eff - eta * eta / (4.0 * m_eff * m_eff);
  if (w2 <= 0.0) return std::numeric_limits<double>::infinity();
  return std::numbers::pi / std::sqrt(w2);
}

double hertz_elastic_collision_time(const PairContact& p, double m_eff, double r_eff, double v) {
  const double k = p.kn * std::sqrt(r_eff);  // (4/3) E* sqrt(R*)
  return hertz_elastic_duration_constant() * std::pow(m_eff / k, 0.4) * std::pow(v, -0.2);
}

double hertz_duration_ratio(double damping_factor) {
  if (damping_factor <= 0.0) return 1.0;
  return hertz_dimensionless_collision(damping_factor).duration /
         hertz_dimensionless_collision(0.0).duration;
}

double hertz_collision_time(const PairContact& p, double m_eff, double r_eff, double v) {
  return hertz_elastic_collision_time(p, m_eff, r_eff, v) * hertz_duration_ratio(p.damp_n);
}

double collision_time(const PairContact& p, double m_eff, double r_eff, double v) {
  if (p.model == ContactModel::Hertz) return hertz_collision_time(p, m_eff, r_eff, v);
  return lsd_collision_time(p, m_eff);
}

DemTimeStep dem_time_step(const ContactTable& table, std::span<const double> diameters,
                          std::span<const double> densities, std::optional<double> dtsolid,
                          double factor, double v_ref) {
  DemTimeStep out;
  out.collision_time = std::numeric_limits<double>::infinity();
  const int m = table.phases();
  for (int i = 1; i <= m; ++i)
    for (int j = i; j <= m; ++j) {
      const double ri = 0.5 * diameters[static_cast<std::size_t>(i - 1)];
      const double rj = 0.5 * diameters[static_cast<std::size_t>(j - 1)];
      const double mi = densities[static_cast<std::size_t>(i - 1)] * 4.0 / 3.0 *
                        std::numbers::pi * ri * ri * ri;
      const double mj = densities[static_cast<std::size_t>(j - 1)] * 4.0 / 3.0 *
                        std::numbers::pi * rj * rj * rj;
      const double t =
          collision_time(table.pair(i, j), mi * mj / (mi + mj), ri * rj / (ri + rj), v_ref);
      if (t < out.collision_time) {
        out.collision_time = t;
        out.phase_i = i;
        out.phase_j = j;
      }
    }
  if (dtsolid) {
    out.dtsolid = *dtsolid;
    out.from_keyword = true;
  } else {
    out.dtsolid = out.collision_time / factor;
  }
  return out;
}

DemTimeStep dem_time_step_from_deck(const input::Deck& deck, const ContactTable& table,
                                    input::Diagnostics& diag, const std::string& input_file) {
  const int m = table.phases();
  std::vector<double> d(static_cast<std::size_t>(m), 0.0);
  std::vector<double> rho(static_cast<std::size_t>(m), 0.0);
  bool ok = true;
  for (int k = 1; k <= m; ++k) {
    for (const char* name : {"D_P0", "RO_S0"}) {
      const std::optional<double> v = deck.real_if_defined(name, input::Index(k));
      if (!v) {
        diag.error(input::SourceLocation{input_file, 0}, name,
                   std::string(name) + "(" + std::to_string(k) +
                       ") is needed: the DEM time step uses the particle mass and radius of "
                       "every phase up to MMAX = " + std::to_string(m));
        ok = false;
        continue;
      }
      (name[0] == 'D' ? d : rho)[static_cast<std::size_t>(k - 1)] = *v;
    }
  }
  if (!ok) return {};
  const std::optional<double> given = deck.real_if_defined("DTSOLID");
  DemTimeStep out = dem_time_step(table, d, rho, given, deck.real("DTSOLID_FACTOR"));
  if (!std::isfinite(out.collision_time) && !given)
    diag.error(input::SourceLocation{input_file, 0}, "DTSOLID",
               "no finite collision time (restitution 0 makes the LSD contact critically "
               "damped); set DTSOLID");
  // A given DTSOLID obeys the bound DTSOLID_FACTOR >= 10 puts on a computed one: a contact
  // spans at least 10 substeps. Beyond it the contact law is not resolved (restitution and
  // overlaps wrong, and at ~t_c/1.6 the explicit integration goes unstable); the overlap check
  // would only catch it at a hard impact, so refuse it here with the value to use.
  if (given && std::isfinite(out.collision_time) && *given > out.collision_time / kMinSubstepsPerContact) {
    input::SourceLocation where = deck.where("DTSOLID");
    if (where.is_default()) where = input::SourceLocation{input_file, 0};
    char message[400];
    std::snprintf(message, sizeof message,
                  "DTSOLID = %.3E s resolves the shortest contact (phases %d-%d, collision time %.3E s) in %.1f "
                  "substeps, fewer than the %d a contact needs (the bound DTSOLID_FACTOR >= 10 sets); set "
                  "DTSOLID <= %.3E s (recommended: collision time / 50) or leave DTSOLID undefined",
                  *given, out.phase_i, out.phase_j, out.collision_time, out.collision_time / *given,
                  static_cast<int>(kMinSubstepsPerContact), out.collision_time / 50.0);
    diag.error(where, "DTSOLID", message);
  }
  return out;
}

}  // namespace tribofix::des::contact

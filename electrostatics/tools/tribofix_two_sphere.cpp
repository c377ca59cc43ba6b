// tribofix_two_sphere: exact (multipole, physics.md §4), effective-dipole (seed eq. 8) and Coulomb
// forces between two charged dielectric spheres, or a sphere and a grounded conducting wall; and the
// physics.md §2 tables ("Error of the EDM against the exact solution", grounded wall). --help for usage.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <exception>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "electrostatics/effective_dipole.h"
#include "electrostatics/exact/two_sphere.h"

namespace es = tribofix::electrostatics;
namespace exact = tribofix::electrostatics::exact;

namespace {

// The EDM is defined for finite permittivities only (beta ~ k - 1); report NaN for a conductor.
double edm_pair_dimensionless(double q1, double q2, double a1, double a2, double k1, double k2, double h) {
  if (std::isinf(k1) || std::isinf(k2)) return std::nan("");
  return es::effective_dipole_pair_force(q1, q2, a1, a2, k1, k2, h) / es::coulomb_constant;
}

constexpr const char* usage_text =
    "usage: tribofix_two_sphere --a1 R1 --q1 Q1 [--a2 R2] [--q2 Q2] [--k1 K1] [--k2 K2]\n"
    "                           (--gap G | --h H | --sweep-from G0 --sweep-to G1 [--points N])\n"
    "                           [--wall] [--csv] [--dimensionless] [--max-order L] [--tolerance T]\n"
    "       tribofix_two_sphere --table edm-error|wall [--k K] [--max-order L] [--tolerance T]\n"
    "\n"
    "Force on sphere 2 along the line of centres (positive = repulsion): exact multipole solution\n"
    "(physics.md §4), effective dipole model (seed eq. 8) and point-charge Coulomb.\n"
    "  --a1, --a2      radii (SI: m); a2 defaults to a1, a2 = 0 with k2 = 1 is a point charge\n"
    "  --q1, --q2      charges (SI: C); q2 defaults to q1\n"
    "  --k1, --k2      relative permittivities (> 0; 'inf' or 'conductor' for a conductor);\n"
    "                  k1 defaults to 2.25 (PE), k2 to k1\n"
    "  --gap G         surface separation h - a1 - a2 (>= 0)\n"
    "  --h H           centre-to-centre distance (>= a1 + a2)\n"
    "  --sweep-from G0 --sweep-to G1 --points N\n"
    "                  N gaps evenly spaced from G0 to G1 (N >= 2, default 11)\n"
    "  --wall          sphere 1 against a grounded conducting plane at gap G (centre distance\n"
    "                  s = a1 + G): exact = mirror sphere, EDM = F_SR(q,-q,a,a,k,k,2s), Coulomb\n"
    "                  column = point image -K q^2/(2s)^2; --a2/--q2/--k2 are not used\n"
    "  --dimensionless K = 1 and any consistent units (default SI, force in N)\n"
    "  --csv           comma-separated output with a header line\n"
    "  --max-order L   cap on the multipole order (default 640); --tolerance T (default 1e-8)\n"
    "  --table edm-error   the physics.md §2 EDM-error table (K = 1, a1 = 1), markdown\n"
    "  --table wall        the physics.md §2 grounded-wall table, markdown\n"
    "  --k K           permittivity used by --table (default 2.25, PE)\n"
    "exit status: 0 success, 2 bad arguments, 1 the solver failed\n";

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Options {
  std::optional<double> a1, a2, q1, q2, k1, k2, gap, h, sweep_from, sweep_to, table_k;
  std::optional<long> points;
  std::optional<std::string> table;
  bool wall = false;
  bool csv = false;
  bool dimensionless = false;
  bool help = false;
  exact::TruncationOptions truncation;
};

double parse_number(std::string_view option, std::string_view text, bool allow_infinity) {
  if (allow_infinity && (text == "inf" || text == "infinity" || text == "conductor")) return exact::conductor;
  double value = 0.0;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (!text.empty() && *first == '+') ++first;  // from_chars does not take a leading '+'
  const auto [end, error] = std::from_chars(first, last, value);
  if (text.empty() || error != std::errc{} || end != last || !std::isfinite(value)) {
    throw UsageError(std::string(option) + ": expected a finite number" +
                     (allow_infinity ? " or 'inf'/'conductor'" : "") + ", got '" + std::string(text) + "'");
  }
  return value;
}

long parse_integer(std::string_view option, std::string_view text) {
  long value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc{} || end != text.data() + text.size()) {
    throw UsageError(std::string(option) + ": expected an integer, got '" + std::string(text) + "'");
  }
  return value;
}

Options parse_arguments(int argc, char** argv) {
  Options options;
  const std::vector<std::string_view> args(argv + 1, argv + argc);
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view option = args[i];
    auto value = [&]() -> std::string_view {
      if (i + 1 >= args.size()) throw UsageError(std::string(option) + ": expected a value after it");
      return args[++i];
    };
    auto set_number = [&](std::optional<double>& slot, bool allow_infinity = false) {
      if (slot) throw UsageError(std::string(option) + ": given twice");
      slot = parse_number(option, value(), allow_infinity);
    };
    if (option == "--help" || option == "-h") options.help = true;
    else if (option == "--a1") set_number(options.a1);
    else if (option == "--a2") set_number(options.a2);
    else if (option == "--q1") set_number(options.q1);
    else if (option == "--q2") set_number(options.q2);
    else if (option == "--k1") set_number(options.k1, true);
    else if (option == "--k2") set_number(options.k2, true);
    else if (option == "--k") set_number(options.table_k, true);
    else if (option == "--gap") set_number(options.gap);
    else if (option == "--h") set_number(options.h);
    else if (option == "--sweep-from") set_number(options.sweep_from);
    else if (option == "--sweep-to") set_number(options.sweep_to);
    else if (option == "--points") options.points = parse_integer(option, value());
    else if (option == "--max-order") {
      const long order = parse_integer(option, value());
      if (order < 10 || order > 4096) throw UsageError("--max-order: expected an integer in [10, 4096]");
      options.truncation.max_order = static_cast<int>(order);
    } else if (option == "--tolerance") {
      const double tolerance = parse_number(option, value(), false);
      if (!(tolerance > 0.0 && tolerance < 1.0)) throw UsageError("--tolerance: expected a number in (0, 1)");
      options.truncation.relative_tolerance = tolerance;
    } else if (option == "--table") {
      const std::string_view name = value();
      if (name != "edm-error" && name != "wall") {
        throw UsageError("--table: expected 'edm-error' or 'wall', got '" + std::string(name) + "'");
      }
      options.table = std::string(name);
    } else if (option == "--wall") options.wall = true;
    else if (option == "--csv") options.csv = true;
    else if (option == "--dimensionless") options.dimensionless = true;
    else throw UsageError("unknown option '" + std::string(option) + "' (--help lists the options)");
  }
  return options;
}

void check_permittivity(const char* option, double k) {
  if (!(k > 0.0)) throw UsageError(std::string(option) + ": expected a relative permittivity > 0");
}

// One evaluation: exact, EDM, Coulomb (point image for the wall), all in the output units.
struct Row {
  double gap = 0.0, h = 0.0;
  exact::TwoSphereResult exact_result;
  double edm = 0.0, coulomb = 0.0;
};

std::string format_ratio(double numerator, double denominator) {
  if (denominator == 0.0) return "nan";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6f", numerator / denominator);
  return buffer;
}

int run_pair_mode(const Options& o) {
  if (o.table_k) throw UsageError("--k: only used with --table (use --k1/--k2)");
  if (!o.a1) throw UsageError("--a1: required (radius of sphere 1)");
  if (!o.q1) throw UsageError("--q1: required (charge of sphere 1)");
  if (o.wall && (o.a2 || o.q2 || o.k2)) throw UsageError("--wall: --a2, --q2 and --k2 are not used with it");
  const double a1 = *o.a1;
  const double a2 = o.wall ? a1 : o.a2.value_or(a1);
  const double q1 = *o.q1;
  const double q2 = o.wall ? -q1 : o.q2.value_or(q1);
  const double k1 = o.k1.value_or(2.25);
  const double k2 = o.wall ? k1 : o.k2.value_or(k1);
  if (!(a1 > 0.0)) throw UsageError("--a1: expected a radius > 0");
  if (!(a2 >= 0.0)) throw UsageError("--a2: expected a radius >= 0");
  check_permittivity("--k1", k1);
  check_permittivity("--k2", k2);

  const bool sweep = o.sweep_from || o.sweep_to || o.points;
  const int placements = (o.gap ? 1 : 0) + (o.h ? 1 : 0) + (sweep ? 1 : 0);
  if (placements == 0) throw UsageError("--gap, --h or --sweep-from/--sweep-to: one is required");
  if (placements > 1) throw UsageError("--gap, --h and --sweep-*: give only one of them");
  if (o.wall && o.h) throw UsageError("--h: not used with --wall (give the gap to the wall, --gap)");
  std::vector<double> gaps;
  if (o.gap) {
    gaps.push_back(*o.gap);
  } else if (o.h) {
    gaps.push_back(*o.h - a1 - a2);
    if (gaps.back() < 0.0) throw UsageError("--h: expected a centre distance >= a1 + a2 (overlapping spheres)");
  } else {
    if (!o.sweep_from || !o.sweep_to) throw UsageError("--sweep-from and --sweep-to: both are required");
    const long points = o.points.value_or(11);
    if (points < 2 || points > 100000) throw UsageError("--points: expected an integer in [2, 100000]");
    for (long i = 0; i < points; ++i) {
      const double t = static_cast<double>(i) / static_cast<double>(points - 1);
      gaps.push_back(*o.sweep_from + t * (*o.sweep_to - *o.sweep_from));
    }
  }
  for (double gap : gaps) {
    if (!(gap >= 0.0)) {
      throw UsageError(std::string(o.gap ? "--gap" : "--sweep-from/--sweep-to") +
                       ": expected a surface separation >= 0 (overlapping spheres have no solution)");
    }
  }

  for (double gap : gaps) {  // everything downstream scales like K q^2 / h^2
    const double h = o.wall ? 2.0 * (a1 + gap) : a1 + a2 + gap;
    const double q_max = std::max(std::abs(q1), std::abs(q2));
    const double scale = (o.dimensionless ? 1.0 : es::coulomb_constant) * q_max * q_max / (h * h);
    if (!std::isfinite(h) || !std::isfinite(scale) || (q_max > 0.0 && !(scale > 0.0))) {
      throw UsageError("--q1/--q2/--a1/--a2/--gap/--h: the force scale K q^2/h^2 is out of the double range");
    }
  }

  const double k_factor = o.dimensionless ? 1.0 : es::coulomb_constant;
  std::vector<Row> rows;
  for (double gap : gaps) {
    Row row;
    row.gap = gap;
    if (o.wall) {
      const double s = a1 + gap;
      row.h = s;
      row.exact_result = exact::grounded_wall_force_dimensionless(q1, a1, k1, s, o.truncation);
      row.edm = edm_pair_dimensionless(q1, -q1, a1, a1, k1, k1, 2.0 * s);  // = effective_dipole_wall_force / K
      row.coulomb = es::point_image_wall_force(q1, s, es::conductor_permittivity) / es::coulomb_constant;
    } else {
      row.h = a1 + a2 + gap;
      row.exact_result = exact::two_sphere_force_dimensionless({a1, a2, q1, q2, k1, k2, row.h}, o.truncation);
      row.edm = edm_pair_dimensionless(q1, q2, a1, a2, k1, k2, row.h);
      row.coulomb = q1 * q2 / (row.h * row.h);
    }
    row.exact_result.force *= k_factor;
    row.edm *= k_factor;
    row.coulomb *= k_factor;
    rows.push_back(row);
  }

  const char* distance_name = o.wall ? "s" : "h";
  const char* coulomb_name = o.wall ? "point_image" : "coulomb";
  if (o.csv) {
    std::printf("gap,%s,exact,order,converged,edm,%s,exact_over_coulomb,edm_over_coulomb,edm_over_exact\n",
                distance_name, coulomb_name);
    for (const Row& r : rows) {
      std::printf("%.10g,%.10g,%.12g,%d,%d,%.12g,%.12g,%s,%s,%s\n", r.gap, r.h, r.exact_result.force,
                  r.exact_result.order, r.exact_result.converged ? 1 : 0, r.edm, r.coulomb,
                  format_ratio(r.exact_result.force, r.coulomb).c_str(), format_ratio(r.edm, r.coulomb).c_str(),
                  format_ratio(r.edm, r.exact_result.force).c_str());
    }
    return 0;
  }
  if (o.wall) {
    std::printf("sphere at a grounded conducting wall: a = %g, q = %g, k = %g (%s)\n", a1, q1, k1,
                o.dimensionless ? "K = 1" : "SI, force in N");
  } else {
    std::printf("two spheres: a1 = %g, a2 = %g, q1 = %g, q2 = %g, k1 = %g, k2 = %g (%s)\n", a1, a2, q1, q2, k1,
                k2, o.dimensionless ? "K = 1" : "SI, force in N");
  }
  std::printf("force on sphere 2 along the line of centres, > 0 = repulsion%s\n",
              o.wall ? " (< 0 = toward the wall)" : "");
  std::printf("%14s %14s %18s %5s %4s %18s %18s %12s %12s\n", "gap", distance_name, "exact", "L", "conv", "EDM",
              coulomb_name, "exact/coul", "EDM/coul");
  bool all_converged = true;
  for (const Row& r : rows) {
    all_converged = all_converged && r.exact_result.converged;
    std::printf("%14.6g %14.6g %18.10g %5d %4s %18.10g %18.10g %12s %12s\n", r.gap, r.h, r.exact_result.force,
                r.exact_result.order, r.exact_result.converged ? "yes" : "NO", r.edm, r.coulomb,
                format_ratio(r.exact_result.force, r.coulomb).c_str(), format_ratio(r.edm, r.coulomb).c_str());
  }
  if (es::effective_dipole_pole_reachable(k1, k2)) {
    std::printf("note: (k1-1)(k2-1) >= 144: the EDM reaches its pole y = 1/4 near contact (physics.md §3); "
                "its value there is the kernel's clamped surrogate (y <= %g), not a physical force\n",
                es::effective_dipole_y_max);
  }
  if (!all_converged) {
    std::printf("note: the multipole series did not reach |dF/F| < %g by L = %d where conv = NO "
                "(high k near contact converges algebraically, physics.md §4)\n",
                o.truncation.relative_tolerance, o.truncation.max_order);
  }
  return 0;
}

std::string format_fixed4(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4f", value);
  return buffer;
}

int run_table(const Options& o) {
  if (o.a1 || o.a2 || o.q1 || o.q2 || o.k1 || o.k2 || o.gap || o.h || o.sweep_from || o.sweep_to || o.points ||
      o.wall || o.csv || o.dimensionless) {
    throw UsageError("--table: takes only --k, --max-order and --tolerance");
  }
  const double k = o.table_k.value_or(2.25);
  check_permittivity("--k", k);
  bool all_converged = true;
  if (*o.table == "edm-error") {
    // The (a2/a1, q2/q1, gap/a1) cases of physics.md §2; K = 1, a1 = 1, q1 = 1.
    struct Case {
      double size_ratio, charge_ratio, gap;
    };
    const Case cases[] = {{1, 1, 0},     {1, 1, 0.25},   {1, 1, 1.0},     {1, 0.3, 0},   {1, 0.1, 0},
                          {1, 0.1, 0.25}, {1, -1, 0},    {1, -1, 0.25},   {0.5, 1, 0},   {0.5, 1, 0.25},
                          {0.5, 0.1, 0}, {0.5, -1, 0},   {0.5, -1, 0.25}};
    std::printf("Error of the EDM against the exact solution, k = %g. Forces normalised by Coulomb K q1 q2/h^2; "
                "a1 = 1; gap = h - a1 - a2.\n\n",
                k);
    std::printf("| a2/a1 | q2/q1 | gap/a1 | exact/Coul | EDM/Coul |\n|---|---|---|---|---|\n");
    for (const Case& c : cases) {
      const double h = 1.0 + c.size_ratio + c.gap;
      const auto result = exact::two_sphere_force_dimensionless({1.0, c.size_ratio, 1.0, c.charge_ratio, k, k, h},
                                                                o.truncation);
      all_converged = all_converged && result.converged;
      const double coulomb = c.charge_ratio / (h * h);
      const double edm = edm_pair_dimensionless(1.0, c.charge_ratio, 1.0, c.size_ratio, k, k, h);
      std::printf("| %g | %g | %g | %s | %s |\n", c.size_ratio, c.charge_ratio, c.gap,
                  format_fixed4(result.force / coulomb).c_str(), format_fixed4(edm / coulomb).c_str());
    }
  } else {
    const double gaps[] = {0, 0.02, 0.05, 0.1, 0.25, 0.5, 1};
    std::printf("Sphere at a grounded conducting wall, k = %g, F normalised by the point image K q^2/(2s)^2.\n\n", k);
    std::string header = "| gap/a |", rule = "|---|", exact_line = "| exact |", edm_line = "| EDM image |";
    for (double gap : gaps) {
      const double s = 1.0 + gap;
      const double image = 1.0 / (4.0 * s * s);
      const auto result = exact::grounded_wall_force_dimensionless(1.0, 1.0, k, s, o.truncation);
      all_converged = all_converged && result.converged;
      const double edm = std::isinf(k) ? std::nan("") : es::effective_dipole_wall_force(1.0, 1.0, k, s) / es::coulomb_constant;
      char label[32];
      std::snprintf(label, sizeof label, " %g |", gap);
      header += label;
      rule += "---|";
      exact_line += " " + format_fixed4(-result.force / image) + " |";
      edm_line += " " + format_fixed4(-edm / image) + " |";
    }
    std::printf("%s\n%s\n%s\n%s\n", header.c_str(), rule.c_str(), exact_line.c_str(), edm_line.c_str());
  }
  if (!all_converged) std::printf("\nnote: some exact values did not converge by L = %d\n", o.truncation.max_order);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options options = parse_arguments(argc, argv);
    if (options.help || argc == 1) {
      std::fputs(usage_text, options.help ? stdout : stderr);
      return options.help ? 0 : 2;
    }
    return options.table ? run_table(options) : run_pair_mode(options);
  } catch (const UsageError& error) {
    std::fprintf(stderr, "tribofix_two_sphere: %s\n", error.what());
    return 2;
  } catch (const std::invalid_argument& error) {
    std::fprintf(stderr, "tribofix_two_sphere: %s\n", error.what());
    return 2;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "tribofix_two_sphere: error: %s\n", error.what());
    return 1;
  }
}

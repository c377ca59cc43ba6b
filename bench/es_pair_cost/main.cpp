// es_pair_cost: cost per pair evaluation of the electrostatic pair forces (point-charge Coulomb, the
// effective dipole model of seed eq. 8, and the exact multipole solution of physics.md §4 at fixed
// truncation L = 10, 20, 40, 80), next to the error of each against the converged exact force on a
// sample of polyethylene pairs (README.md next to this file). A benchmark: it reports, asserts nothing.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "electrostatics/effective_dipole.h"
#include "electrostatics/exact/two_sphere.h"

#ifndef TRIBOFIX_BENCH_RESULTS_DIR
#define TRIBOFIX_BENCH_RESULTS_DIR "bench/results"
#endif
#ifndef TRIBOFIX_BENCH_FLAGS
#define TRIBOFIX_BENCH_FLAGS "unknown"
#endif

namespace es = tribofix::electrostatics;
namespace ex = tribofix::electrostatics::exact;

namespace {

constexpr double kPolyethylene = 2.25;     // physics.md §2
constexpr double kRadius = 138e-6;         // a1: the 276 um PE particle of the seed's Table 1
constexpr double kCharge = 1e-13;          // q1 [C]
constexpr int kFixedOrders[] = {10, 20, 40, 80};

struct Options {
  std::string output_dir = TRIBOFIX_BENCH_RESULTS_DIR;
  bool write = true;
  bool quick = false;
};

struct Pair {
  double a2_over_a1, q2_over_q1, gap_over_a1;
  double q1, q2, a1, a2, h;  // SI
  double reference = 0.0;    // converged exact force [N]
  int reference_order = 0;
  bool reference_converged = false;
};

// The sample: gaps 0..2 a1, charge ratios -1..1, size ratios 0.5..1 (a full grid).
std::vector<Pair> make_sample() {
  const double size_ratios[] = {0.5, 0.75, 1.0};
  const double charge_ratios[] = {-1.0, -0.5, -0.1, 0.0, 0.1, 0.5, 1.0};
  const double gaps[] = {0.0, 0.02, 0.05, 0.1, 0.25, 0.5, 1.0, 2.0};
  std::vector<Pair> pairs;
  for (double size_ratio : size_ratios) {
    for (double charge_ratio : charge_ratios) {
      for (double gap : gaps) {
        Pair p{size_ratio, charge_ratio, gap, kCharge, charge_ratio * kCharge, kRadius, size_ratio * kRadius,
               kRadius * (1.0 + size_ratio + gap)};
        pairs.push_back(p);
      }
    }
  }
  return pairs;
}

ex::TwoSphereProblem as_problem(const Pair& p) {
  ex::TwoSphereProblem problem;
  problem.a1 = p.a1;
  problem.a2 = p.a2;
  problem.q1 = p.q1;
  problem.q2 = p.q2;
  problem.k1 = kPolyethylene;
  problem.k2 = kPolyethylene;
  problem.h = p.h;
  return problem;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Errors of one method over the sample.
struct ErrorStats {
  double median_relative = 0.0, p90_relative = 0.0, max_relative = 0.0;
  double max_scaled = 0.0;  // max |F - F_exact| / (K q1^2 / h^2), q1 the larger charge: bounded at sign changes
};

ErrorStats error_stats(const std::vector<Pair>& pairs, const std::vector<double>& forces) {
  std::vector<double> relative;
  ErrorStats stats;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const Pair& p = pairs[i];
    const double difference = std::abs(forces[i] - p.reference);
    relative.push_back(difference / std::abs(p.reference));
    stats.max_scaled = std::max(stats.max_scaled, difference / (es::coulomb_constant * p.q1 * p.q1 / (p.h * p.h)));
  }
  std::sort(relative.begin(), relative.end());
  auto quantile = [&](double fraction) {
    const auto index = static_cast<std::size_t>(fraction * static_cast<double>(relative.size() - 1) + 0.5);
    return relative[index];
  };
  stats.median_relative = quantile(0.5);
  stats.p90_relative = quantile(0.9);
  stats.max_relative = relative.back();
  return stats;
}

struct MethodResult {
  std::string name;
  double seconds_per_pair = 0.0;
  ErrorStats errors;
  std::string note;
};

// Streaming loop over the sample (as a DEM pair loop streams its pair list and stores one force per
// pair), repeated until at least min_seconds have passed; the checksum keeps the work observable.
template <typename Kernel>
double time_closed_form(const std::vector<Pair>& pairs, double min_seconds, Kernel kernel, double& checksum) {
  std::vector<double> q1, q2, a1, a2, h;
  for (int copy = 0; copy < 64; ++copy) {  // ~10^4 pairs: the columns stay in L2, like a pair-list block
    for (const Pair& p : pairs) {
      q1.push_back(p.q1);
      q2.push_back(p.q2);
      a1.push_back(p.a1);
      a2.push_back(p.a2);
      h.push_back(p.h * (1.0 + 1e-9 * copy));
    }
  }
  const std::size_t n = q1.size();
  std::vector<double> force(n);
  long sweeps = 0;
  const auto start = std::chrono::steady_clock::now();
  double elapsed = 0.0;
  do {
    for (std::size_t i = 0; i < n; ++i) force[i] = kernel(q1[i], q2[i], a1[i], a2[i], h[i]);
    checksum += force[static_cast<std::size_t>(sweeps) % n];
    ++sweeps;
    elapsed = seconds_since(start);
  } while (elapsed < min_seconds);
  return elapsed / (static_cast<double>(sweeps) * static_cast<double>(n));
}

double time_multipole(const std::vector<Pair>& pairs, int order, double min_seconds, std::vector<double>& forces) {
  long solves = 0;
  const auto start = std::chrono::steady_clock::now();
  double elapsed = 0.0;
  do {
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      forces[i] = es::coulomb_constant * ex::two_sphere_force_dimensionless_at_order(as_problem(pairs[i]), order);
      ++solves;
    }
    elapsed = seconds_since(start);
  } while (elapsed < min_seconds);
  return elapsed / static_cast<double>(solves);
}

std::string format_time(double seconds) {
  char buffer[48];
  if (seconds < 1e-6) std::snprintf(buffer, sizeof buffer, "%.2f ns", seconds * 1e9);
  else if (seconds < 1e-3) std::snprintf(buffer, sizeof buffer, "%.1f us", seconds * 1e6);
  else std::snprintf(buffer, sizeof buffer, "%.2f ms", seconds * 1e3);
  return buffer;
}

std::string format_error(double value) {
  if (value == 0.0) return "< 1e-16";  // bit-identical to the reference
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2e", value);
  return buffer;
}

std::string cpu_name() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(colon + 2);
    }
  }
  return "unknown";
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return buffer;
}

int usage(int status) {
  (status == 0 ? std::cout : std::cerr)
      << "usage: es_pair_cost [--quick] [--no-write] [--output-dir DIR]\n"
         "  Times Coulomb, the EDM (seed eq. 8) and the multipole solution at L = 10, 20, 40, 80 per pair\n"
         "  evaluation and measures each against the converged exact force (physics.md §4, |dF/F| < 1e-12)\n"
         "  on 168 PE pairs. Writes DIR/es_pair_cost.json and DIR/es_pair_cost.md (DIR defaults to\n"
         "  bench/results of the source tree). --quick: shorter timing, nothing else changes.\n";
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "--help" || arg == "-h") return usage(0);
    if (arg == "--quick") options.quick = true;
    else if (arg == "--no-write") options.write = false;
    else if (arg == "--output-dir" && i + 1 < argc) options.output_dir = argv[++i];
    else {
      std::cerr << "es_pair_cost: unknown option or missing value: '" << arg << "'\n";
      return usage(2);
    }
  }
  const double min_seconds = options.quick ? 0.05 : 0.5;

  std::vector<Pair> pairs = make_sample();
  // Reference: L doubled from 160 (twice the largest fixed L timed below, so no timed order is
  // compared against itself) until |dF/F| < 1e-12, cap 640.
  ex::TruncationOptions reference_truncation;
  reference_truncation.initial_order = 160;
  reference_truncation.relative_tolerance = 1e-12;
  int unconverged = 0, max_reference_order = 0;
  const auto reference_start = std::chrono::steady_clock::now();
  for (Pair& p : pairs) {
    const ex::TwoSphereResult r = ex::two_sphere_force(as_problem(p), reference_truncation);
    p.reference = r.force;
    p.reference_order = r.order;
    p.reference_converged = r.converged;
    unconverged += r.converged ? 0 : 1;
    max_reference_order = std::max(max_reference_order, r.order);
  }
  const double reference_seconds = seconds_since(reference_start) / static_cast<double>(pairs.size());

  // The converged multipole at the default tolerance 1e-8 (what tribofix_two_sphere uses).
  std::vector<double> default_forces(pairs.size());
  std::vector<int> default_orders;
  const auto default_start = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const ex::TwoSphereResult r = ex::two_sphere_force(as_problem(pairs[i]));
    default_forces[i] = r.force;
    default_orders.push_back(r.order);
  }
  const double default_seconds = seconds_since(default_start) / static_cast<double>(pairs.size());
  std::sort(default_orders.begin(), default_orders.end());

  double checksum = 0.0;
  std::vector<MethodResult> methods;
  {
    MethodResult m{"Coulomb K q1 q2/h^2", 0.0, {}, "coulomb_pair_force"};
    m.seconds_per_pair = time_closed_form(pairs, min_seconds,
        [](double q1, double q2, double, double, double h) { return es::coulomb_pair_force(q1, q2, h); }, checksum);
    std::vector<double> forces;
    for (const Pair& p : pairs) forces.push_back(es::coulomb_pair_force(p.q1, p.q2, p.h));
    m.errors = error_stats(pairs, forces);
    methods.push_back(m);
  }
  {
    MethodResult m{"EDM, seed eq. 8", 0.0, {}, "effective_dipole_pair_force"};
    m.seconds_per_pair = time_closed_form(pairs, min_seconds,
        [](double q1, double q2, double a1, double a2, double h) {
          return es::effective_dipole_pair_force(q1, q2, a1, a2, kPolyethylene, kPolyethylene, h);
        },
        checksum);
    std::vector<double> forces;
    for (const Pair& p : pairs) {
      forces.push_back(es::effective_dipole_pair_force(p.q1, p.q2, p.a1, p.a2, kPolyethylene, kPolyethylene, p.h));
    }
    m.errors = error_stats(pairs, forces);
    methods.push_back(m);
  }
  for (int order : kFixedOrders) {
    MethodResult m{"multipole, L = " + std::to_string(order), 0.0, {}, "two_sphere_force_dimensionless_at_order"};
    std::vector<double> forces(pairs.size());
    m.seconds_per_pair = time_multipole(pairs, order, min_seconds, forces);
    m.errors = error_stats(pairs, forces);
    methods.push_back(m);
  }
  {
    MethodResult m{"multipole, converged (|dF/F| < 1e-8)", default_seconds, error_stats(pairs, default_forces),
                   "two_sphere_force, L doubled from 10"};
    methods.push_back(m);
  }

  // The same errors restricted to the pairs in contact (gap 0), where the EDM and low L are worst.
  std::vector<Pair> contact_pairs;
  std::vector<std::size_t> contact_index;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (pairs[i].gap_over_a1 == 0.0) {
      contact_pairs.push_back(pairs[i]);
      contact_index.push_back(i);
    }
  }
  auto contact_stats = [&](const std::vector<double>& all) {
    std::vector<double> subset;
    for (std::size_t i : contact_index) subset.push_back(all[i]);
    return error_stats(contact_pairs, subset);
  };
  std::vector<ErrorStats> contact_errors;
  {
    std::vector<double> coulomb, edm;
    for (const Pair& p : pairs) {
      coulomb.push_back(es::coulomb_pair_force(p.q1, p.q2, p.h));
      edm.push_back(es::effective_dipole_pair_force(p.q1, p.q2, p.a1, p.a2, kPolyethylene, kPolyethylene, p.h));
    }
    contact_errors.push_back(contact_stats(coulomb));
    contact_errors.push_back(contact_stats(edm));
    for (int order : kFixedOrders) {
      std::vector<double> forces;
      for (const Pair& p : pairs) {
        forces.push_back(es::coulomb_constant * ex::two_sphere_force_dimensionless_at_order(as_problem(p), order));
      }
      contact_errors.push_back(contact_stats(forces));
    }
    contact_errors.push_back(contact_stats(default_forces));
  }

  const std::string date = utc_now();
  const std::string cpu = cpu_name();
  std::ostringstream md;
  md << "# Electrostatic pair-force cost and error (bench/es_pair_cost)\n\n"
     << "Generated by `es_pair_cost` (`bench/es_pair_cost/run.sh`) on " << date << "; CPU: " << cpu << "; build: "
     << TRIBOFIX_BENCH_FLAGS << ". One core, wall clock; the machine is shared, so times are indicative.\n\n"
     << "Sample: " << pairs.size() << " polyethylene pairs (k = 2.25, a1 = 138 um, q1 = 1e-13 C), a full grid of "
     << "a2/a1 in {0.5, 0.75, 1}, q2/q1 in {-1, -0.5, -0.1, 0, 0.1, 0.5, 1}, gap/a1 in {0, 0.02, 0.05, 0.1, "
     << "0.25, 0.5, 1, 2}. Reference: the multipole solution (physics.md §4) converged to |dF/F| < 1e-12 "
     << "(L doubled from 160, up to " << max_reference_order << ", " << unconverged << " not converged; "
     << format_time(reference_seconds) << " per pair). Relative error |F - F_exact|/|F_exact| (unbounded "
     << "where the exact force passes through zero, e.g. q2/q1 = 0.1 near contact, and 1 for Coulomb at q2 = 0); "
     << "scaled error |F - F_exact|/(K q1^2/h^2) with q1 the larger charge (bounded).\n\n"
     << "| method | time / pair | median rel. error | 90th pct rel. error | max rel. error | max scaled error | "
        "max rel. error at contact |\n|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < methods.size(); ++i) {
    const MethodResult& m = methods[i];
    md << "| " << m.name << " | " << format_time(m.seconds_per_pair) << " | " << format_error(m.errors.median_relative)
       << " | " << format_error(m.errors.p90_relative) << " | " << format_error(m.errors.max_relative) << " | "
       << format_error(m.errors.max_scaled) << " | " << format_error(contact_errors[i].max_relative) << " |\n";
  }
  md << "\nConverged multipole at the default tolerance: L used median " << default_orders[default_orders.size() / 2]
     << ", max " << default_orders.back() << ". The closed forms are timed in a streaming loop over "
     << "~10^4 pairs storing one force per pair (as in a DEM pair loop); the multipole per solve (it allocates and "
     << "factorises a dense 2L x 2L matrix, O(L^3)).\n";

  std::ostringstream json;
  json << "{\n  \"benchmark\": \"es_pair_cost\",\n  \"date\": \"" << date << "\",\n  \"machine\": {\"cpu\": \"" << cpu
       << "\"},\n  \"build\": {\"flags\": \"" << TRIBOFIX_BENCH_FLAGS << "\"},\n"
       << "  \"sample\": {\"pairs\": " << pairs.size()
       << ", \"k\": 2.25, \"a1_m\": 1.38e-4, \"q1_C\": 1e-13, \"a2_over_a1\": [0.5, 0.75, 1], "
          "\"q2_over_q1\": [-1, -0.5, -0.1, 0, 0.1, 0.5, 1], \"gap_over_a1\": [0, 0.02, 0.05, 0.1, 0.25, 0.5, 1, 2]},\n"
       << "  \"reference\": {\"relative_tolerance\": 1e-12, \"max_order\": " << max_reference_order
       << ", \"unconverged\": " << unconverged << ", \"seconds_per_pair\": " << reference_seconds << "},\n"
       << "  \"methods\": [\n";
  for (std::size_t i = 0; i < methods.size(); ++i) {
    const MethodResult& m = methods[i];
    json << "    {\"name\": \"" << m.name << "\", \"function\": \"" << m.note
         << "\", \"seconds_per_pair\": " << m.seconds_per_pair << ", \"median_relative_error\": "
         << m.errors.median_relative << ", \"p90_relative_error\": " << m.errors.p90_relative
         << ", \"max_relative_error\": " << m.errors.max_relative << ", \"max_scaled_error\": " << m.errors.max_scaled
         << ", \"max_relative_error_at_contact\": " << contact_errors[i].max_relative << "}"
         << (i + 1 < methods.size() ? "," : "") << "\n";
  }
  json << "  ],\n  \"checksum\": " << checksum << "\n}\n";

  std::cout << md.str();
  if (options.write) {
    const std::string md_path = options.output_dir + "/es_pair_cost.md";
    const std::string json_path = options.output_dir + "/es_pair_cost.json";
    std::ofstream md_file(md_path), json_file(json_path);
    if (!md_file || !json_file) {
      std::cerr << "es_pair_cost: cannot write " << md_path << " / " << json_path << "\n";
      return 1;
    }
    md_file << md.str();
    json_file << json.str();
    std::cout << "\nwrote " << md_path << " and " << json_path << "\n";
  }
  return 0;
}

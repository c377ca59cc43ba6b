// dem_throughput: particle-steps per second per core of the DEM step on the performance.md §8
// packings (README.md next to this file: what is measured, how to run it, how to read it).
// A benchmark, not a test: it reports, it asserts nothing about speed.
#include <algorithm>
#include <array>
#include <type_traits>
#include <sys/wait.h>
#include <unistd.h>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstdint>
#include <cstring>
#include <ctime>
#include <fstream>
#include <time.h>
#include <iostream>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "dem_loop.h"
#ifndef TRIBOFIX_BENCH_NO_SOLVER  // (private experiment builds without the core library)
#include "des/dem_solver.h"
#endif
#include "packing.h"

#ifndef TRIBOFIX_BENCH_RESULTS_DIR
#define TRIBOFIX_BENCH_RESULTS_DIR "bench/results"
#endif
#ifndef TRIBOFIX_BENCH_FLAGS
#define TRIBOFIX_BENCH_FLAGS "unknown"
#endif

namespace tb = tribofix::bench;
namespace des = tribofix::des;

namespace {

struct CaseRequest {
  tb::Bed bed = tb::Bed::Dense;
  bool shuffled = false;
  bool solver = false;  // time des::DemSolver (the product's substep loop) instead of the bench loop
  std::size_t target = 140000;
};

struct Options {
  std::vector<CaseRequest> cases;
  long steps = 1000;
  long warmup = 200;
  int repeats = 5;        // for N <= 200k
  int repeats_large = 2;  // for larger N
  long sort_interval = 20;        // the bench loop's; DemSolver keeps its own default unless given
  bool sort_interval_given = false;
  tb::LoopShape loop = tb::LoopShape::Blocked;
  std::string output_dir = TRIBOFIX_BENCH_RESULTS_DIR;
  std::string tag = "dem_throughput";
  bool write = true;
  bool fork_runs = true;  // each repeat in a fresh child process (same allocation history)
};

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Run {
  double seconds = 0.0;      // wall clock of the timed steps
  double cpu_seconds = 0.0;  // CPU time of this thread over the same steps (robust to a busy machine)
  tb::StepTimes times;
  tb::StepCounts counts;
  long sorts = 0;
  std::size_t pairs = 0;
  std::size_t wall_candidates = 0;
  std::size_t list_bytes = 0, loop_bytes = 0, store_bytes = 0;
  double ke_start = 0.0, ke_end = 0.0;
  std::uint64_t state_hash = 0;  // of x, v, w at the end: equal for equal trajectories
  bool finite = true;
  // Where the fixed real columns start within their 4 KiB page, and how many distinct L1 sets
  // (address bits 6-11) the same element of all of them maps to: 1 means every column aliases.
  std::array<unsigned, static_cast<std::size_t>(des::Real::Count)> column_offsets{};
  unsigned distinct_l1_sets = 0;
};
static_assert(std::is_trivially_copyable_v<Run>, "a Run travels from the child process as bytes");

struct CaseResult {
  std::string name;
  CaseRequest request;
  tb::PackingSpec spec;
  std::vector<Run> runs;
  double build_ms = 0.0;  // one list build from scratch (with sort) on the final state
};

std::string case_name(const CaseRequest& c, std::size_t n) {
  std::string size = n >= 1000000 ? std::to_string((n + 500000) / 1000000) + "M" : std::to_string((n + 500) / 1000) + "k";
  return std::string(tb::bed_name(c.bed)) + (c.shuffled ? "-shuffled" : "") + "-" + size + (c.solver ? "-demsolver" : "");
}

CaseRequest parse_case(const std::string& text) {
  CaseRequest c;
  const auto colon = text.find(':');
  std::string bed = text.substr(0, colon);
  const std::string suffix = "+solver";
  if (bed.size() > suffix.size() && bed.compare(bed.size() - suffix.size(), suffix.size(), suffix) == 0) {
    c.solver = true;
    bed.resize(bed.size() - suffix.size());
  }
  if (colon != std::string::npos) c.target = static_cast<std::size_t>(std::stod(text.substr(colon + 1)));
  if (bed == "dense-shuffled") {
    c.bed = tb::Bed::Dense;
    c.shuffled = true;
  } else if (bed == "dense") {
    c.bed = tb::Bed::Dense;
  } else if (bed == "loose") {
    c.bed = tb::Bed::Loose;
  } else if (bed == "contact") {
    c.bed = tb::Bed::Contact;
  } else {
    throw std::invalid_argument("unknown bed '" + bed + "' (dense, dense-shuffled, loose, contact)");
  }
  return c;
}

void usage() {
  std::cout <<
      "usage: dem_throughput [--cases BED:N,...] [--steps N] [--warmup N] [--repeats N] [--repeats-large N]\n"
      "                      [--sort-interval N] [--loop blocked|rowwise|separate] [--output-dir DIR] [--tag NAME] [--no-write] [--no-fork] [--quick]\n"
      "  BED is dense, dense-shuffled (random storage order, never re-sorted), loose or contact;\n"
      "  BED+solver times des::DemSolver::advance on that bed instead of the bench's own loop.\n"
      "  N the approximate particle count. Default: dense:1e4,dense:1.4e5,dense:1e6,loose:1.4e5,\n"
      "  contact:1.4e5,dense-shuffled:1.4e5,dense+solver:1e4,dense+solver:1.4e5,dense+solver:1e6;\n"
      "  200 warm-up + 1000 timed steps;\n"
      "  5 repeats (2 above 200k).\n"
      "  Writes DIR/NAME.json and DIR/NAME.md (DIR defaults to bench/results of the source tree).\n"
      "  Each repeat runs in a fresh child process, so that no case inherits the heap of another\n"
      "  (the placement of large buffers, and so cache-set conflicts, depends on it); --no-fork\n"
      "  runs them all in this process.\n";
}

Options parse(int argc, char** argv) {
  Options o;
  std::string cases =
      "dense:1e4,dense:1.4e5,dense:1e6,loose:1.4e5,contact:1.4e5,dense-shuffled:1.4e5,dense+solver:1e4,"
      "dense+solver:1.4e5,dense+solver:1e6";
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    auto value = [&]() -> std::string {
      if (k + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++k];
    };
    if (a == "--cases") cases = value();
    else if (a == "--steps") o.steps = std::stol(value());
    else if (a == "--warmup") o.warmup = std::stol(value());
    else if (a == "--repeats") o.repeats = std::stoi(value());
    else if (a == "--repeats-large") o.repeats_large = std::stoi(value());
    else if (a == "--sort-interval") {
      o.sort_interval = std::stol(value());
      o.sort_interval_given = true;
    }
    else if (a == "--loop") {
      const std::string v = value();
      if (v == "blocked") o.loop = tb::LoopShape::Blocked;
      else if (v == "rowwise") o.loop = tb::LoopShape::Rowwise;
      else if (v == "separate") o.loop = tb::LoopShape::Separate;
      else throw std::invalid_argument("--loop is blocked, rowwise or separate");
    }
    else if (a == "--output-dir") o.output_dir = value();
    else if (a == "--tag") o.tag = value();
    else if (a == "--no-write") o.write = false;
    else if (a == "--no-fork") o.fork_runs = false;
    else if (a == "--quick") {
      o.steps = 100;
      o.warmup = 20;
      o.repeats = 1;
      o.repeats_large = 1;
    } else if (a == "-h" || a == "--help") {
      usage();
      std::exit(0);
    } else {
      throw std::invalid_argument("unknown option " + a);
    }
  }
  std::stringstream ss(cases);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) o.cases.push_back(parse_case(item));
  return o;
}

void record_column_layout(const des::ParticleStore& store, Run& run) {
  std::vector<bool> seen(64, false);
  for (std::size_t c = 0; c < static_cast<std::size_t>(des::Real::Count); ++c) {
    const auto address = reinterpret_cast<std::uintptr_t>(store.real(static_cast<des::Real>(c)));
    run.column_offsets[c] = static_cast<unsigned>(address % 4096);
    if (!seen[(address >> 6) & 63]) ++run.distinct_l1_sets;
    seen[(address >> 6) & 63] = true;
  }
}

Run run_once(const tb::PackingSpec& spec, const Options& o, double* build_ms) {
  des::ParticleStore store = tb::make_packing(spec);
  const double skin = 0.1 * 276e-6;
  const des::NeighborList::Settings settings{skin, 0, spec.shuffle ? 0 : o.sort_interval};
  // performance.md §8: E = 1e8 Pa, nu = 0.3, restitution 0.9, friction 0.5; the walls of the same
  // material. Tangential restitution 0.9 (MFIX's Hertz needs DES_ET_INPUT).
  const des::contact::PairContact contact = des::contact::make_hertz(1e8, 0.3, 1e8, 0.3, 0.9, 0.9, 0.5, 0.0);
  tb::BenchDem dem(store, spec.box(), settings, contact, contact, 4e-7, {0.0, 0.0, -9.81});
  Run run;
  dem.set_loop(o.loop);
  dem.prepare();
  run.ke_start = dem.kinetic_energy();
  record_column_layout(store, run);
  long substep = 0;
  for (long s = 0; s < o.warmup; ++s) dem.step(++substep);
  dem.reset_times();
  const double c0 = thread_cpu_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  for (long s = 0; s < o.steps; ++s) dem.step(++substep);
  const auto t1 = std::chrono::steady_clock::now();
  run.cpu_seconds = thread_cpu_seconds() - c0;
  run.seconds = std::chrono::duration<double>(t1 - t0).count();
  run.times = dem.times();
  run.counts = dem.counts();
  run.sorts = dem.list().stats().sorts;
  run.pairs = dem.list().pair_count();
  run.wall_candidates = dem.wall_candidates();
  run.list_bytes = dem.list().bytes();
  run.loop_bytes = dem.bytes();
  run.store_bytes = store.bytes_per_particle() * store.size();
  run.ke_end = dem.kinetic_energy();
  run.state_hash = dem.state_hash();
  const double* z = store.real(des::Real::Z);
  for (std::size_t i = 0; i < store.size(); ++i) run.finite = run.finite && std::isfinite(z[i]);
  if (build_ms) {
    des::NeighborList fresh(settings);
    fresh.add_pair_payload(3);
    const auto b0 = std::chrono::steady_clock::now();
    fresh.build(store, spec.box());
    const auto b1 = std::chrono::steady_clock::now();
    *build_ms = 1e3 * std::chrono::duration<double>(b1 - b0).count();
  }
  return run;
}

#ifndef TRIBOFIX_BENCH_NO_SOLVER
// The product's DEM loop (des/dem_solver.h) on the same bed: Euler, the six box faces as walls
// (the top one is far above the bed), no hooks (idle: the solver fuses its integration into the
// force sweep), no contact events. Timed as one advance() of
// `steps` substeps, so the split between neighbours and forces is not available; the store it
// holds includes its wall-history columns.
struct NoHooks final : des::DesHooks {
  bool call(des::DesCallPoint, double, double) override { return true; }
  bool wants_contact_events() const override { return false; }
  bool contact_events(std::span<const tfx_contact_event>) override { return true; }
  bool acts_at(des::DesCallPoint) const override { return false; }
};

Run run_solver(const tb::PackingSpec& spec, const Options& o) {
  const double skin = 0.1 * 276e-6, dt = 4e-7;
  const des::contact::PairContact contact = des::contact::make_hertz(1e8, 0.3, 1e8, 0.3, 0.9, 0.9, 0.5, 0.0);
  des::DemSettings settings;
  settings.integrator = des::Integrator::Euler;
  settings.dtsolid = dt;
  settings.collision_time = 2e-5;
  settings.skin = skin;
  if (o.sort_interval_given) settings.sort_interval = o.sort_interval;
  des::contact::ContactTable table(1, {contact}, {contact});
  const des::SearchBox box = spec.box();
  des::DemSolver solver(tb::make_packing(spec), des::Domain::box(box.lo, box.hi, true), std::move(table), settings);
  NoHooks hooks;
  Run run;
  solver.prepare(false);
  record_column_layout(solver.particles(), run);
  run.ke_start = solver.kinetic_energy();
  const std::array<double, 3> gravity{0.0, 0.0, -9.81};
  double t = 0.0;
  if (o.warmup > 0 && !solver.advance(t, static_cast<double>(o.warmup) * dt, gravity, hooks))
    throw std::runtime_error("DemSolver stopped: " + solver.failure());
  t += static_cast<double>(o.warmup) * dt;
  const long builds_before = solver.neighbors().stats().builds;
  const double c0 = thread_cpu_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  if (!solver.advance(t, static_cast<double>(o.steps) * dt, gravity, hooks))
    throw std::runtime_error("DemSolver stopped: " + solver.failure());
  const auto t1 = std::chrono::steady_clock::now();
  run.cpu_seconds = thread_cpu_seconds() - c0;
  run.seconds = std::chrono::duration<double>(t1 - t0).count();
  run.times.sweep = run.seconds;  // not split
  run.times.rebuilds = solver.neighbors().stats().builds - builds_before;
  run.sorts = solver.neighbors().stats().sorts;
  run.pairs = solver.neighbors().pair_count();
  run.counts.pair_contacts = solver.stats().contacts;  // pair + wall contacts of the last substep
  run.list_bytes = solver.neighbors().bytes();
  const des::ParticleStore& store = solver.particles();
  run.store_bytes = store.bytes_per_particle() * store.size();
  run.ke_end = solver.kinetic_energy();
  run.state_hash = tb::state_hash(store);
  const double* z = store.real(des::Real::Z);
  for (std::size_t i = 0; i < store.size(); ++i) run.finite = run.finite && std::isfinite(z[i]);
  return run;
}
#else
Run run_solver(const tb::PackingSpec&, const Options&) { throw std::runtime_error("built without des::DemSolver"); }
#endif

// Runs `measure` in a child process and brings its Run (and build time) back through a pipe.
template <class Measure>
Run isolated(bool fork_runs, double* build_ms, Measure&& measure) {
  if (!fork_runs) return measure(build_ms);
  struct Message {
    Run run;
    double build_ms;
    bool ok;
    char error[240];
  };
  int fd[2];
  if (pipe(fd) != 0) throw std::runtime_error("pipe failed");
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    close(fd[0]);
    Message m{};
    try {
      m.run = measure(build_ms ? &m.build_ms : nullptr);
      m.ok = true;
    } catch (const std::exception& e) {
      std::snprintf(m.error, sizeof m.error, "%s", e.what());
    }
    const char* p = reinterpret_cast<const char*>(&m);
    for (std::size_t left = sizeof m; left > 0;) {
      const ssize_t k = ::write(fd[1], p, left);
      if (k <= 0) _exit(1);
      p += k;
      left -= static_cast<std::size_t>(k);
    }
    _exit(0);
  }
  close(fd[1]);
  Message m{};
  char* p = reinterpret_cast<char*>(&m);
  std::size_t got = 0;
  while (got < sizeof m) {
    const ssize_t k = ::read(fd[0], p + got, sizeof m - got);
    if (k <= 0) break;
    got += static_cast<std::size_t>(k);
  }
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (got != sizeof m) throw std::runtime_error("the measuring child process died");
  if (!m.ok) throw std::runtime_error(m.error);
  if (build_ms) *build_ms = m.build_ms;
  return m.run;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t k = v.size();
  return k % 2 ? v[k / 2] : 0.5 * (v[k / 2 - 1] + v[k / 2]);
}

std::string read_first_line_with(const char* path, const char* prefix) {
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(prefix, 0) == 0) {
      const auto colon = line.find(':');
      std::string v = colon == std::string::npos ? line : line.substr(colon + 1);
      v.erase(0, v.find_first_not_of(" \t"));
      return v;
    }
  return "unknown";
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

std::string now_utc() {
  const std::time_t t = std::time(nullptr);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buffer;
}

std::string json_escape(const std::string& s) {
  std::string out;
  for (char ch : s) {
    if (ch == '"' || ch == '\\') out += '\\';
    out += ch;
  }
  return out;
}

struct Summary {
  double median_rate = 0, min_rate = 0, max_rate = 0, ns = 0;
  double share_check = 0, share_rebuild = 0, share_sweep = 0;
  double rebuilds_per_1000 = 0, pairs_pp = 0, coordination = 0, wall_pp = 0;
  double bytes_store = 0, bytes_list = 0, bytes_loop = 0;
};

Summary summarise(const CaseResult& c, long steps) {
  Summary s;
  const double n = static_cast<double>(c.spec.particles());
  std::vector<double> rates;
  double check = 0, rebuild = 0, sweep = 0, total = 0, rebuilds = 0;
  for (const Run& r : c.runs) {
    rates.push_back(n * static_cast<double>(steps) / r.seconds);
    check += r.times.check;
    rebuild += r.times.rebuild;
    sweep += r.times.sweep;
    total += r.seconds;
    rebuilds += static_cast<double>(r.times.rebuilds);
  }
  s.median_rate = median(rates);
  s.min_rate = *std::min_element(rates.begin(), rates.end());
  s.max_rate = *std::max_element(rates.begin(), rates.end());
  s.ns = 1e9 / s.max_rate;  // of the best repeat: on a shared machine, contention only slows a run down
  s.share_check = check / total;
  s.share_rebuild = rebuild / total;
  s.share_sweep = sweep / total;
  s.rebuilds_per_1000 = 1000.0 * rebuilds / static_cast<double>(c.runs.size()) / static_cast<double>(steps);
  const Run& last = c.runs.back();
  s.pairs_pp = static_cast<double>(last.pairs) / n;
  s.coordination = 2.0 * static_cast<double>(last.counts.pair_contacts) / n;
  s.wall_pp = static_cast<double>(last.counts.wall_contacts) / n;
  s.bytes_store = static_cast<double>(last.store_bytes) / n;
  s.bytes_list = static_cast<double>(last.list_bytes) / n;
  s.bytes_loop = static_cast<double>(last.loop_bytes) / n;
  return s;
}

void write_outputs(const Options& o, const std::vector<CaseResult>& results, const std::string& started,
                   const std::string& load_before) {
  const std::string cpu = read_first_line_with("/proc/cpuinfo", "model name");
  std::ostringstream js;
  js.precision(6);
  js << "{\n  \"benchmark\": \"dem_throughput\",\n  \"date\": \"" << started << "\",\n";
  js << "  \"machine\": {\"cpu\": \"" << json_escape(cpu) << "\", \"load_average_before\": \"" << load_before
     << "\", \"load_average_after\": \"" << load_average() << "\"},\n";
  js << "  \"build\": {\"compiler\": \"" << json_escape(__VERSION__) << "\", \"flags\": \"" << json_escape(TRIBOFIX_BENCH_FLAGS)
     << "\"},\n";
  js << "  \"settings\": {\"dtsolid\": 4e-7, \"skin\": 2.76e-5, \"warmup_steps\": " << o.warmup
     << ", \"timed_steps\": " << o.steps << ", \"sort_interval_rebuilds\": " << o.sort_interval
     << ", \"contact\": \"des/contact/contact_force.h Hertz, E 1e8 Pa, nu 0.3, e_n = e_t = 0.9, mu 0.5, no rolling\""
     << ", \"integrator\": \"semi-implicit Euler fused into the force sweep\", \"walls\": \"z = 0 and the four side faces\"},\n";
  js << "  \"cases\": [\n";
  for (std::size_t k = 0; k < results.size(); ++k) {
    const CaseResult& c = results[k];
    const Summary s = summarise(c, o.steps);
    const char* loop_name = o.loop == tb::LoopShape::Blocked ? "bench loop, blocked" : o.loop == tb::LoopShape::Rowwise ? "bench loop, row-wise" : "bench loop, separate integration";
    js << "    {\"name\": \"" << c.name << "\", \"stepper\": \"" << (c.request.solver ? "des::DemSolver" : loop_name)
       << "\", \"bed\": \"" << tb::bed_name(c.request.bed) << "\", \"shuffled\": "
       << (c.request.shuffled ? "true" : "false") << ", \"particles\": " << c.spec.particles()
       << ", \"lattice\": [" << c.spec.n_side << ", " << c.spec.n_side << ", " << c.spec.n_z << "]"
       << ", \"spacing_over_d\": " << c.spec.spacing / c.spec.diameter << ",\n     \"particle_steps_per_s\": [";
    for (std::size_t r = 0; r < c.runs.size(); ++r)
      js << (r ? ", " : "") << static_cast<double>(c.spec.particles()) * static_cast<double>(o.steps) / c.runs[r].seconds;
    js << "], \"best_particle_steps_per_s\": " << s.max_rate << ", \"median_particle_steps_per_s\": " << s.median_rate
       << ", \"ns_per_particle_step_best\": " << s.ns;
    js << ",\n     \"cpu_particle_steps_per_s\": [";
    for (std::size_t r = 0; r < c.runs.size(); ++r)
      js << (r ? ", " : "") << static_cast<double>(c.spec.particles()) * static_cast<double>(o.steps) / c.runs[r].cpu_seconds;
    js << "]"
       << ",\n     \"time_share\": {\"force_and_integrate\": " << s.share_sweep << ", \"neighbor_check\": " << s.share_check
       << ", \"neighbor_rebuild\": " << s.share_rebuild << "}, \"rebuilds_per_1000_steps\": " << s.rebuilds_per_1000
       << ", \"sorts\": " << c.runs.back().sorts << ", \"build_ms\": " << c.build_ms
       << ",\n     \"pairs_per_particle\": " << s.pairs_pp << ", \"coordination\": " << s.coordination
       << ", \"wall_contacts_per_particle\": " << s.wall_pp
       << ",\n     \"bytes_per_particle\": {\"store\": " << s.bytes_store << ", \"neighbor_list\": " << s.bytes_list
       << ", \"wall_lists\": " << s.bytes_loop << ", \"total\": " << s.bytes_store + s.bytes_list + s.bytes_loop
       << "},\n     \"kinetic_energy_J\": {\"start\": " << c.runs.back().ke_start << ", \"end\": " << c.runs.back().ke_end
       << "}, \"max_overlap_over_d\": " << c.runs.back().counts.max_overlap / c.spec.diameter
       << ", \"finite\": " << (c.runs.back().finite ? "true" : "false")
       << ",\n     \"column_page_offsets_last_repeat\": [";
    for (std::size_t q = 0; q < c.runs.back().column_offsets.size(); ++q)
      js << (q ? ", " : "") << c.runs.back().column_offsets[q];
    js << "], \"distinct_l1_sets_of_columns\": [";
    for (std::size_t r = 0; r < c.runs.size(); ++r) js << (r ? ", " : "") << c.runs[r].distinct_l1_sets;
    js << "]}" << (k + 1 < results.size() ? "," : "")
       << "\n";
  }
  js << "  ]";
  // Growth of the per-particle cost with N (dense beds), for the bench loop and for DemSolver.
  std::string growth_md;
  for (const bool solver : {false, true}) {
    const CaseResult* smallest = nullptr;
    const CaseResult* largest = nullptr;
    for (const CaseResult& c : results) {
      if (c.request.bed != tb::Bed::Dense || c.request.shuffled || c.request.solver != solver) continue;
      if (!smallest || c.spec.particles() < smallest->spec.particles()) smallest = &c;
      if (!largest || c.spec.particles() > largest->spec.particles()) largest = &c;
    }
    if (!smallest || !largest || smallest == largest) continue;
    const double a = summarise(*smallest, o.steps).ns, b = summarise(*largest, o.steps).ns;
    js << ",\n  \"" << (solver ? "growth_demsolver" : "growth") << "\": {\"from\": \"" << smallest->name
       << "\", \"to\": \"" << largest->name << "\", \"ns_per_particle_step\": [" << a << ", " << b
       << "], \"ratio\": " << b / a << "}";
    char line[256];
    std::snprintf(line, sizeof line, "Per-particle cost from %s to %s: %.1f -> %.1f ns per particle-step (x%.2f).\n",
                  smallest->name.c_str(), largest->name.c_str(), a, b, b / a);
    growth_md += line;
  }
  js << "\n}\n";

  std::ostringstream md;
  md << "# DEM throughput (bench/dem_throughput)\n\n";
  md << "Generated by `bench/dem_throughput/run.sh` on " << started << "; CPU: " << cpu << "; load average before/after: "
     << load_before << " / " << load_average() << ".\n";
  md << "Build: " << __VERSION__ << ", flags `" << TRIBOFIX_BENCH_FLAGS << "`. " << o.warmup << " warm-up + " << o.steps
     << " timed steps of DTSOLID = 4e-7 s, skin 0.1 d, one core (wall clock). The machine is shared: a busy "
        "neighbour only slows a run down, so the best repeat is the headline; median and worst in brackets. "
        "Shares are of the wall time of all repeats.\n\n";
  md << "| case | N | M particle-steps/s, best (median, worst) | ns / particle-step (best) | neighbour check | "
        "neighbour rebuilds | rebuilds / 1000 steps | pairs / particle | coordination | B / particle (store + list + loop) |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const CaseResult& c : results) {
    const Summary s = summarise(c, o.steps);
    char row[512], shares[96], coordination[32];
    if (c.request.solver) {
      std::snprintf(shares, sizeof shares, "n/a | n/a");
      std::snprintf(coordination, sizeof coordination, "n/a");
    } else {
      std::snprintf(shares, sizeof shares, "%.1f%% | %.1f%%", 100 * s.share_check, 100 * s.share_rebuild);
      std::snprintf(coordination, sizeof coordination, "%.2f", s.coordination);
    }
    std::snprintf(row, sizeof row, "| %s | %zu | %.1f (%.1f, %.1f) | %.1f | %s | %.1f | %.2f | %s | %.0f + %.0f + %.0f = %.0f |\n",
                  c.name.c_str(), c.spec.particles(), s.max_rate / 1e6, s.median_rate / 1e6, s.min_rate / 1e6, s.ns, shares,
                  s.rebuilds_per_1000, s.pairs_pp, coordination, s.bytes_store, s.bytes_list, s.bytes_loop,
                  s.bytes_store + s.bytes_list + s.bytes_loop);
    md << row;
  }
  md << "\n" << growth_md;
  md << "\nPeers on this machine (performance.md §2.1, 140k spheres, 1 core): LAMMPS `pair granular` Hertz/Mindlin "
        "11.9-13.8 M (dense), 21.8-23.1 M (loose), 7.4-8.6 M (contact); lean reference kernel (LSD + history) "
        "34.4 M, 49.9 M, 15.7 M.\n";

  std::cout << "\n" << md.str();
  if (!o.write) return;
  const std::string json_path = o.output_dir + "/" + o.tag + ".json";
  const std::string md_path = o.output_dir + "/" + o.tag + ".md";
  std::ofstream(json_path) << js.str();
  std::ofstream(md_path) << md.str();
  std::cout << "\nwrote " << json_path << " and " << md_path << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  try {
    o = parse(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "dem_throughput: " << e.what() << "\n";
    usage();
    return 2;
  }
  const std::string started = now_utc();
  const std::string load_before = load_average();
  std::vector<CaseResult> results;
  for (const CaseRequest& req : o.cases) {
    CaseResult c;
    c.request = req;
    c.spec = tb::packing_spec(req.bed, req.target);
    c.spec.shuffle = req.shuffled;
    c.name = case_name(req, c.spec.particles());
    const int repeats = c.spec.particles() <= 200000 ? o.repeats : o.repeats_large;
    for (int r = 0; r < repeats; ++r) {
      double* build = r + 1 == repeats ? &c.build_ms : nullptr;
      try {
        c.runs.push_back(isolated(o.fork_runs, build, [&](double* b) {
          return req.solver ? run_solver(c.spec, o) : run_once(c.spec, o, b);
        }));
      } catch (const std::exception& e) {
        std::cerr << "dem_throughput: " << c.name << ": " << e.what() << "\n";
        return 1;
      }
      const Run& run = c.runs.back();
      std::printf("%-22s N=%8zu  %6.2f M p-steps/s wall, %6.2f M cpu  (%.3f s; sweep %.3f, check %.3f, rebuild %.3f s in %ld; "
                  "state %016llx)%s\n",
                  c.name.c_str(), c.spec.particles(),
                  static_cast<double>(c.spec.particles()) * static_cast<double>(o.steps) / run.seconds / 1e6,
                  static_cast<double>(c.spec.particles()) * static_cast<double>(o.steps) / run.cpu_seconds / 1e6, run.seconds,
                  run.times.sweep, run.times.check, run.times.rebuild, run.times.rebuilds,
                  static_cast<unsigned long long>(run.state_hash),
                  run.finite ? "" : "  NON-FINITE");
      std::fflush(stdout);
    }
    results.push_back(std::move(c));
  }
  write_outputs(o, results, started, load_before);
  return 0;
}

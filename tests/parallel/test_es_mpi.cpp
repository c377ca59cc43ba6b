// The charged DEM on N ranks through the real executable (docs/parallel.md "Electrostatics on N
// ranks"): tests/parallel/cases/charged_bed (two materials charging at every contact, with
// initial charges of both signs) run serially and under `mpirun -np N tribofix` for each force
// model (COULOMB, DIPOLE, DIPOLE_LR) and on several decompositions must give the same particles:
// count, ids and total mass exactly; the total charge of particles + walls equal to the serial
// run's and to the initial charge to round-off; positions, velocities and charges within stated
// tolerances. A restart written at 2 ranks continues on 1 (and on 4) ranks to the uninterrupted
// 2-rank end state, and neutral particles of one material stay exactly neutral at 2 ranks.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <numeric>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "run_support.h"

namespace {

namespace fs = std::filesystem;
namespace runs = tribofix::testing::runs;
using runs::quote;
using runs::read_dataset;
using runs::run_case;
using runs::RunResult;
using runs::slurp;

const fs::path kCase = fs::path(TRIBOFIX_SOURCE_DIR) / "tests/parallel/cases/charged_bed/mfix.dat";
// Largest differences accepted against the serial run: positions (m), velocities (m/s), charges
// and the wall charge (relative to the largest |q| and to the serial wall charge). The parallel
// run sums each particle's forces and charge transfers, and the far field's cell charges, in
// another order, so the results differ at round-off, which the bed then amplifies. COULOMB and
// DIPOLE (short range) end within 3e-14 m, 2e-11 m/s, 3e-11 relative (np2/np4/METIS); the
// DIPOLE_LR far field couples every particle to all others and amplifies faster: a 1-ulp change
// of Z_MAX in the serial run moves its end state by 3e-12 m, 5e-9 m/s, 1.2e-8 relative charge,
// and the parallel runs end within 4e-10 m, 7e-7 m/s, 1.6e-6 relative (METIS; slabs 7e-12 m).
// The tolerances are 20x above what was seen and far below any physical difference (a missing
// charge refresh gives 1e-6 m and more).
struct Tolerance {
  double position, velocity, charge;
};
constexpr Tolerance kShortRange{1e-9, 1e-6, 1e-9};
constexpr Tolerance kFarField{1e-8, 1e-5, 3e-5};
// Total charge (particles + walls) against the serial run's and the initial charge, relative
// to sum |q|: conservation to round-off (each transfer is subtracted and added exactly once).
constexpr double kTotalChargeTolerance = 1e-12;
// DES_CHARGE_INIT(1), DES_CHARGE_INIT(2) of the case file, C.
constexpr std::array<double, 2> kChargeInit{3.0e-11, -3.0e-11};

fs::path fresh_dir(const std::string& name) { return runs::fresh_dir("es_mpi", name, kCase); }

// The particles of the final snapshot (sorted by id) and the last monitor row's charges.
struct State : runs::SnapshotParticles {
  std::vector<double> charge;
  double particle_charge = 0.0, wall_charge = 0.0;  // monitor: charge_particles_total, charge_wall_total
  double initial_charge = 0.0;                      // sum of DES_CHARGE_INIT over the particles
  double time = 0.0;
};

// The first (t = 0) or the last data row of the monitor, by column name.
std::map<std::string, double> monitor_row(const fs::path& csv, bool first) {
  std::istringstream in(slurp(csv));
  std::string line, header, last;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (line[0] == '#') continue;
    if (header.empty()) header = line;
    else if (!first || last.empty()) last = line;
  }
  std::map<std::string, double> row;
  std::istringstream h(header), v(last);
  std::string name, value;
  while (std::getline(h, name, ',') && std::getline(v, value, ','))
    row[name] = value.empty() ? std::nan("") : std::stod(value);
  return row;
}

State read_state(const fs::path& dir, std::array<double, 2> initial_charge = kChargeInit) {
  State p;
  // t = 0.02 s; no ids when the file, its charge or its phase is missing.
  static_cast<runs::SnapshotParticles&>(p) =
      runs::read_snapshot_by_id(dir / "BED_particles_000002.h5", {"charge", "phase"});
  if (p.id.empty()) return p;
  p.charge = p.extra.at("charge");
  const std::map<std::string, double> row = monitor_row(dir / "BED_monitor.csv", false);
  p.particle_charge = row.count("charge_particles_total") ? row.at("charge_particles_total") : std::nan("");
  p.wall_charge = row.count("charge_wall_total") ? row.at("charge_wall_total") : std::nan("");
  // The initial charge from DES_CHARGE_INIT(phase) of the case file, summed in id order.
  for (const double phase : p.extra.at("phase")) p.initial_charge += phase == 1.0 ? initial_charge[0] : initial_charge[1];
  return p;
}

double sum_abs(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += std::abs(x);
  return s;
}

void expect_same(const State& a, const State& b, const std::string& what, const Tolerance& tolerance) {
  runs::expect_same_particles(a, b, what);
  if (::testing::Test::HasFatalFailure()) return;
  double dx = 0.0, dv = 0.0, dq = 0.0, q_max = 0.0;
  for (std::size_t i = 0; i < a.position.size(); ++i) {
    dx = std::max(dx, std::abs(a.position[i] - b.position[i]));
    dv = std::max(dv, std::abs(a.velocity[i] - b.velocity[i]));
  }
  for (std::size_t i = 0; i < a.charge.size(); ++i) {
    dq = std::max(dq, std::abs(a.charge[i] - b.charge[i]));
    q_max = std::max(q_max, std::abs(a.charge[i]));
  }
  const double scale = sum_abs(a.charge) + std::abs(a.wall_charge);
  const double total_a = a.particle_charge + a.wall_charge, total_b = b.particle_charge + b.wall_charge;
  std::cout << "[ compare  ] " << what << ": " << a.id.size() << " particles, max |dx| = " << dx
            << " m, max |dv| = " << dv << " m/s, max |dq| = " << dq << " C (max |q| " << q_max
            << " C), total charge " << total_a << " vs " << total_b << " C (walls " << a.wall_charge << " vs "
            << b.wall_charge << ")"
            << (a.position == b.position && a.velocity == b.velocity && a.charge == b.charge ? " (bit-identical)" : "")
            << "\n";
  EXPECT_LE(dx, tolerance.position) << what;
  EXPECT_LE(dv, tolerance.velocity) << what;
  EXPECT_LE(dq, tolerance.charge * q_max) << what;
  EXPECT_GT(std::abs(a.wall_charge), 0.0) << what << ": the walls took charge";
  EXPECT_LE(std::abs(total_a - total_b), kTotalChargeTolerance * scale) << what << ": total charge";
  EXPECT_LE(std::abs(a.wall_charge - b.wall_charge), tolerance.charge * std::abs(a.wall_charge)) << what << ": wall charge";
  // Conservation: particles + walls at the end = the particles' initial charge (of both runs).
  EXPECT_LE(std::abs(total_b - b.initial_charge), kTotalChargeTolerance * scale) << what << ": conservation";
  EXPECT_EQ(a.initial_charge, b.initial_charge) << what;
}

struct Case {
  const char* name;
  const char* model;
  int ranks;  // 0: the plain executable
  std::vector<std::string> overrides;
};

std::vector<std::string> with_model(const char* model, std::vector<std::string> overrides) {
  overrides.push_back(std::string("DES_ES_MODEL=") + model);
  return overrides;
}

// The serial reference of each model, once per process.
const State& serial_reference(const std::string& model) {
  static std::map<std::string, State> cache;
  const auto found = cache.find(model);
  if (found != cache.end()) return found->second;
  const fs::path dir = fresh_dir("serial_" + model);
  const RunResult r = run_case(dir, 0, with_model(model.c_str(), {}));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  State s = read_state(dir);
  fs::remove_all(dir);
  return cache.emplace(model, std::move(s)).first->second;
}

class EsMpi : public ::testing::TestWithParam<Case> {};

TEST_P(EsMpi, SameChargedParticlesAsTheSerialRun) {
  const Case& c = GetParam();
  const State& reference = serial_reference(c.model);
  const fs::path dir = fresh_dir(c.name);
  const RunResult r = run_case(dir, c.ranks, with_model(c.model, c.overrides));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  if (c.ranks > 1) {
    EXPECT_NE(r.output.find("parallel DEM: " + std::to_string(c.ranks) + " ranks"), std::string::npos) << r.output;
  }
  expect_same(reference, read_state(dir), c.name,
              std::string(c.model) == "DIPOLE_LR" ? kFarField : kShortRange);
  fs::remove_all(dir);
}

// np2_slabs: NODESJ = 2 on JMAX = 8 puts the rank boundary at y = 8 mm, inside the falling bed
// (the grid is the physics' too: wall-charge cells and the DIPOLE_LR cells, so it stays JMAX = 8).
INSTANTIATE_TEST_SUITE_P(
    Models, EsMpi,
    ::testing::Values(Case{"coulomb_np1", "COULOMB", 1, {}}, Case{"coulomb_np2_slabs", "COULOMB", 2, {}},
                      Case{"coulomb_np4_blocks", "COULOMB", 4, {"NODESI=2", "NODESJ=2"}},
                      Case{"coulomb_np2_metis", "COULOMB", 2, {"DOMAIN_DECOMPOSITION=METIS"}},
                      Case{"dipole_np2_slabs", "DIPOLE", 2, {}},
                      Case{"dipole_np4_blocks", "DIPOLE", 4, {"NODESI=2", "NODESJ=2"}},
                      Case{"dipole_np2_metis", "DIPOLE", 2, {"DOMAIN_DECOMPOSITION=METIS"}},
                      Case{"dipole_lr_np1", "DIPOLE_LR", 1, {}}, Case{"dipole_lr_np2_slabs", "DIPOLE_LR", 2, {}},
                      Case{"dipole_lr_np4_blocks", "DIPOLE_LR", 4, {"NODESI=2", "NODESJ=2"}},
                      Case{"dipole_lr_np2_metis", "DIPOLE_LR", 2, {"DOMAIN_DECOMPOSITION=METIS"}},
                      // Both ranks compute a cross-rank pair (no reverse message).
                      Case{"dipole_lr_np2_metis_twice", "DIPOLE_LR", 2,
                           {"DOMAIN_DECOMPOSITION=METIS", "DES_CROSS_RANK_PAIRS=TWICE"}}),
    [](const ::testing::TestParamInfo<Case>& param) { return std::string(param.param.name); });

// The uninterrupted 2-rank DIPOLE_LR run both restart tests end against, once per process.
const fs::path& whole_two_rank_run() {
  struct Reference {
    fs::path dir = fresh_dir("restart_whole");
    Reference() {
      const RunResult r = run_case(dir, 2, with_model("DIPOLE_LR", {}));
      EXPECT_EQ(r.exit_code, 0) << r.output;
    }
    ~Reference() { fs::remove_all(dir); }
  };
  static const Reference reference;
  return reference.dir;
}

// A restart written collectively by 2 ranks at 10 ms, continued on `ranks` (0: serially) with
// `overrides`, ends where the uninterrupted 2-rank run ends.
void expect_restart_continues(const std::string& name, int ranks, std::vector<std::string> overrides) {
  const fs::path& whole = whole_two_rank_run();
  const fs::path split = fresh_dir(name);
  const RunResult first = run_case(split, 2, with_model("DIPOLE_LR", {"TSTOP=0.01"}));
  ASSERT_EQ(first.exit_code, 0) << first.output;
  EXPECT_EQ(runs::collective_restart_problems(split, "BED", 2), "");  // every rank wrote its particles
  ASSERT_TRUE(fs::exists(split / "BED_RES.h5"));
  overrides.insert(overrides.begin(), "RUN_TYPE=RESTART_1");
  const RunResult second = run_case(split, ranks, with_model("DIPOLE_LR", overrides));
  ASSERT_EQ(second.exit_code, 0) << second.output;
  expect_same(read_state(whole), read_state(split), "restart 2 -> " + std::to_string(std::max(ranks, 1)) + " ranks",
              kFarField);
  // The final restart of a continuation on several ranks is collective too.
  if (ranks > 1) {
    EXPECT_EQ(runs::collective_restart_problems(split, "BED", ranks), "");
  }
  fs::remove_all(split);
}

// A restart written by 2 ranks (particles and contact history collectively by every rank; wall
// charge and the modules' state, the DIPOLE_LR cell field and refresh clocks, by rank 0),
// continued on 1 rank, ends where the uninterrupted 2-rank run ends.
TEST(EsMpiRestart, TwoRanksContinueOnOne) { expect_restart_continues("restart_split", 0, {}); }

// The same 2-rank restart file continued on 4 ranks (every rank reads the wall charge and the
// modules' state; the merged field and the reductions must stay consistent there too).
TEST(EsMpiRestart, TwoRanksContinueOnFour) { expect_restart_continues("restart4_split", 4, {"NODESI=2", "NODESJ=2"}); }

// One material, walls of the same work function, no initial charge: nothing drives a transfer,
// so every particle and wall cell stays exactly neutral at 2 ranks (a transfer counted on one
// side of a rank boundary only would show here as non-zero charge).
TEST(EsMpiNeutral, NeutralParticlesStayNeutral) {
  const fs::path dir = fresh_dir("neutral");
  const RunResult r = run_case(dir, 2, {"DES_ES_MODEL=DIPOLE_LR", "DES_TC_WORK_FUNCTION(1)=4.8", "DES_TC_WORK_FUNCTION(2)=4.8",
                                        "DES_CHARGE_INIT(1)=0.0", "DES_CHARGE_INIT(2)=0.0"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const State s = read_state(dir, {0.0, 0.0});
  ASSERT_FALSE(s.id.empty());
  EXPECT_EQ(sum_abs(s.charge), 0.0);
  EXPECT_EQ(s.particle_charge, 0.0);
  EXPECT_EQ(s.wall_charge, 0.0);
  fs::remove_all(dir);
}

// What the electrostatics cannot do on several ranks yet stops before work at 2 ranks, exit 1 on
// every rank (a hang would be the 240 s timeout, 124) and a message naming it.
TEST(EsMpiUnsupported, PoissonAndAllPairsStopCleanly) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"DES_ES_MODEL=DIPOLE_POISSON"}, "DIPOLE_POISSON' is not parallel yet"},
      {{"DES_ES_MODEL=COULOMB", "DES_ES_PAIRS=ALL"}, "DES_ES_PAIRS = 'ALL' is not parallel"}};
  for (const auto& [overrides, message] : cases) {
    const fs::path dir = fresh_dir("refuse");
    const RunResult r = run_case(dir, 2, overrides);
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "BED_particles_000001.h5"));
    fs::remove_all(dir);
  }
}

}  // namespace

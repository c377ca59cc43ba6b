// CFD-DEM on several ranks through the real executable (docs/parallel.md "CFD-DEM on N ranks"):
// the fluidized bed of tests/parallel/cases/fluid_bed run serially and under `mpirun -np N
// tribofix` on several decompositions. The gas is replicated: each rank deposits its owned
// particles, the deposits are summed in rank order, every rank solves the same gas step (the run
// itself stops if the fields' fingerprints differ between the ranks after a step, so a run that
// ends with exit 0 had the same gas on every rank). Checked against the serial run: the same
// particles (count, ids, total mass exactly), positions, velocities, the gas pressure and the
// bed pressure drop monitor within tolerances measured on this case (the deposit sums are added
// in another order, and the round-off grows in the dense bed: see kPositionTolerance); the gas
// files written once (rank 0); restarts 2 -> 1 and 1 -> 2 ranks; an overpacked
// cell stops every rank with one message; a pure-CFD case runs on 2 and 4 ranks.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numeric>
#include <sstream>
#include <string>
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

const fs::path kCase = fs::path(TRIBOFIX_SOURCE_DIR) / "tests/parallel/cases/fluid_bed/mfix.dat";
// Measured at TSTOP = 6 ms (2 ranks, slabs): max |dx| 1.1e-12 m, max |dv| 1.0e-8 m/s, P_G 5e-10
// Pa, bed pressure drop 8e-12 relative; at 4 ms 2e-15 m and 7e-12 m/s; at 10 ms already 5e-6 m
// and 1.4e-2 m/s (the round-off grows about 1000-fold per ms). The tolerances leave about 1000x
// room over the 6 ms values and are far below what a wrong deposit gives (ghosts deposited too:
// see docs/parallel.md).
constexpr double kPositionTolerance = 1e-9;   // m (276 um beads)
constexpr double kVelocityTolerance = 1e-5;   // m/s (mean |v| about 8e-3 m/s)
constexpr double kPressureTolerance = 1e-6;   // Pa, P_G of every cell
constexpr double kPressureDropTolerance = 1e-8;  // relative, every row of the gas monitor


fs::path fresh_dir(const std::string& name) { return runs::fresh_dir("cfd_dem_mpi", name, kCase); }


// The final snapshot: particles sorted by id, and the gas group's P_G.
struct State : runs::SnapshotParticles {
  std::vector<double> pressure;  // /gas/P_G
};

State read_state(const fs::path& file) {
  State s;
  static_cast<runs::SnapshotParticles&>(s) = runs::read_snapshot_by_id(file);
  const hid_t h5 = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (h5 < 0) return s;
  s.pressure = read_dataset<double>(h5, "/gas/P_G", H5T_NATIVE_DOUBLE);
  H5Fclose(h5);
  return s;
}

// The third snapshot: t = 6 ms (t = 4 ms in the interpolation-scheme runs).
fs::path final_snapshot(const fs::path& dir) { return dir / "BED_particles_000002.h5"; }

// The rows of a CSV monitor (numbers only; the header skipped), and the index of a column.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::size_t column(const std::string& name) const {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  }
};

Csv read_csv(const fs::path& file) {
  Csv csv;
  std::istringstream in(slurp(file));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::istringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) cells.push_back(cell);
    if (!std::isdigit(static_cast<unsigned char>(line[0])) && line[0] != '-') {
      csv.header = cells;
      continue;
    }
    std::vector<double> row;
    for (const std::string& c : cells) row.push_back(std::stod(c));
    csv.rows.push_back(row);
  }
  return csv;
}

std::size_t count_files(const fs::path& dir, const std::string& prefix, const std::string& suffix) {
  std::size_t n = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.starts_with(prefix) && name.ends_with(suffix)) ++n;
  }
  return n;
}

// Exact count, ids, mass and time; positions, velocities and the gas pressure within the
// tolerances (exactly equal when `exact`). Prints what it got.
void expect_same(const State& a, const State& b, const std::string& what, bool exact = false) {
  runs::expect_same_particles(a, b, what);
  if (::testing::Test::HasFatalFailure()) return;
  double dx = 0.0, dv = 0.0, dp = 0.0;
  for (std::size_t i = 0; i < a.position.size(); ++i) {
    dx = std::max(dx, std::abs(a.position[i] - b.position[i]));
    dv = std::max(dv, std::abs(a.velocity[i] - b.velocity[i]));
  }
  ASSERT_FALSE(a.pressure.empty()) << what << ": no /gas/P_G in the snapshot";
  ASSERT_EQ(a.pressure.size(), b.pressure.size()) << what;
  for (std::size_t c = 0; c < a.pressure.size(); ++c) dp = std::max(dp, std::abs(a.pressure[c] - b.pressure[c]));
  const bool identical = a.position == b.position && a.velocity == b.velocity && a.pressure == b.pressure;
  std::cout << "[ compare  ] " << what << ": " << a.id.size() << " particles, max |dx| = " << dx
            << " m, max |dv| = " << dv << " m/s, max |dP_G| = " << dp << " Pa" << (identical ? " (bit-identical)" : "")
            << "\n";
  if (exact) {
    EXPECT_TRUE(identical) << what << ": expected bit-identical";
    return;
  }
  EXPECT_LE(dx, kPositionTolerance) << what;
  EXPECT_LE(dv, kVelocityTolerance) << what;
  EXPECT_LE(dp, kPressureTolerance) << what;
}

// The gas monitor (rank 0's): the same rows, the bed pressure drop within the tolerance.
void expect_same_pressure_drop(const fs::path& reference, const fs::path& run, const std::string& what) {
  const Csv a = read_csv(reference / "BED_gas_monitor.csv"), b = read_csv(run / "BED_gas_monitor.csv");
  ASSERT_EQ(a.rows.size(), b.rows.size()) << what << ": gas monitor rows (written once, by rank 0)";
  ASSERT_GE(a.rows.size(), 21u) << what;
  const std::size_t column = a.column("pressure_drop_faces_pa");
  ASSERT_LT(column, a.header.size());
  ASSERT_EQ(a.header, b.header);
  double worst = 0.0;
  for (std::size_t r = 0; r < a.rows.size(); ++r) {
    EXPECT_EQ(a.rows[r][0], b.rows[r][0]) << what << ": time of row " << r;
    const double x = a.rows[r][column], y = b.rows[r][column];
    worst = std::max(worst, std::abs(x - y) / std::max(std::abs(x), 1e-300));
  }
  std::cout << "[ compare  ] " << what << ": bed pressure drop " << a.rows.back()[column] << " Pa at the end, max "
            << "relative difference " << worst << " over " << a.rows.size() << " rows\n";
  EXPECT_LE(worst, kPressureDropTolerance) << what;
}

// The serial reference, once per process; its folder (read for the monitors) goes at exit.
const fs::path& serial_reference() {
  struct Reference {
    fs::path dir = fresh_dir("serial");
    Reference() {
      const RunResult r = run_case(dir, 0, {});
      EXPECT_EQ(r.exit_code, 0) << r.output;
    }
    ~Reference() { fs::remove_all(dir); }
  };
  static const Reference reference;
  return reference.dir;
}

struct Layout {
  const char* name;
  int ranks;
  std::vector<std::string> overrides;
  bool replicated_gas = false;  // GAS_DECOMPOSITION = 'REPLICATED'
};

class CfdDemMpiBed : public ::testing::TestWithParam<Layout> {};

TEST_P(CfdDemMpiBed, SameBedAsTheSerialRun) {
  const Layout& layout = GetParam();
  const fs::path& reference = serial_reference();
  const fs::path dir = fresh_dir(layout.name);
  const RunResult r = run_case(dir, layout.ranks, layout.overrides);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  if (layout.ranks > 1) {
    const std::string n = std::to_string(layout.ranks);
    EXPECT_NE(r.output.find("parallel DEM: " + n + " ranks"), std::string::npos) << r.output;
    const std::string gas = layout.replicated_gas ? "gas: replicated on " + n + " ranks"
                                                  : "gas: solved in slabs of K on " + n + " ranks";
    EXPECT_NE(r.output.find(gas), std::string::npos) << r.output;
  }
  // mpirun -np 1 is the serial path: the same bits.
  expect_same(read_state(final_snapshot(reference)), read_state(final_snapshot(dir)), layout.name, layout.ranks == 1);
  expect_same_pressure_drop(reference, dir, layout.name);
  // The gas files, once each (rank 0): the gas monitor above, the timing rows, the .vtu frames.
  EXPECT_EQ(read_csv(dir / "BED_timing.csv").rows.size(), read_csv(reference / "BED_timing.csv").rows.size());
  EXPECT_EQ(count_files(dir, "GAS_", ".vtu"), 3u);
  EXPECT_EQ(count_files(dir, "BED_gas_", ".h5"), count_files(reference, "BED_gas_", ".h5"));
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(
    Layouts, CfdDemMpiBed,
    // np2_slabs: NODESJ = 2 (the default) cuts at y = 3 mm, inside the bed; np4_blocks: four
    // vertical columns, each through the whole bed; np2_metis: particle-weighted METIS parts.
    // The gas is solved in slabs of k (4 cell layers: one per rank at 4 ranks) except in
    // np2_replicated (every rank solves the whole gas).
    ::testing::Values(Layout{"np1", 1, {}}, Layout{"np2_slabs", 2, {}},
                      Layout{"np2_metis", 2, {"DOMAIN_DECOMPOSITION=METIS"}},
                      Layout{"np2_replicated", 2, {"GAS_DECOMPOSITION=REPLICATED"}, true},
                      Layout{"np4_blocks", 4, {"NODESI=2", "NODESJ=1", "NODESK=2"}}),
    [](const ::testing::TestParamInfo<Layout>& param) { return std::string(param.param.name); });

// The interpolation schemes deposit through their stencils, across the rank boundary too: 2
// ranks (slabs) against the serial run with the same scheme, 4 ms (final snapshot at 4 ms).
// Measured: GARG_2012 3e-15 m, 5e-11 m/s; SQUARE_DPVM 2e-15 m, 9e-11 m/s (at 6 ms SQUARE_DPVM
// is already at 4e-9 m and 2e-5 m/s, hence the shorter run); DES_EXPLICITLY_COUPLED 1e-15 m,
// 2e-11 m/s.
struct Scheme {
  const char* name;
  std::vector<std::string> overrides;
};

class CfdDemMpiScheme : public ::testing::TestWithParam<Scheme> {};

TEST_P(CfdDemMpiScheme, TwoRanksAsTheSerialRun) {
  std::vector<std::string> overrides = GetParam().overrides;
  for (const char* o : {"TSTOP=0.004", "PART_SNAPSHOT_DT=0.002", "VTK_DT(1)=0.002", "RES_DT=0.002"})
    overrides.emplace_back(o);
  const std::string name = GetParam().name;
  const fs::path serial = fresh_dir(name + "_serial"), parallel = fresh_dir(name + "_np2");
  const RunResult a = run_case(serial, 0, overrides);
  ASSERT_EQ(a.exit_code, 0) << a.output;
  const RunResult b = run_case(parallel, 2, overrides);
  ASSERT_EQ(b.exit_code, 0) << b.output;
  EXPECT_NE(b.output.find("gas: solved in slabs of K on 2 ranks"), std::string::npos) << b.output;
  expect_same(read_state(final_snapshot(serial)), read_state(final_snapshot(parallel)), name);
  expect_same_pressure_drop(serial, parallel, name);
  fs::remove_all(serial);
  fs::remove_all(parallel);
}

INSTANTIATE_TEST_SUITE_P(
    Schemes, CfdDemMpiScheme,
    // garg_2012_nfactor: with NFACTOR's settling substeps first (their ghost updates on N ranks).
    ::testing::Values(Scheme{"garg_2012_nfactor", {"DES_INTERP_SCHEME=GARG_2012", "DES_INTERP_ON=.T.", "NFACTOR=300"}},
                      Scheme{"square_dpvm", {"DES_INTERP_SCHEME=SQUARE_DPVM", "DES_INTERP_ON=.T.",
                                             "DES_INTERP_MEAN_FIELDS=.T.", "DES_INTERP_WIDTH=0.0008"}},
                      // Explicit coupling: no re-binning sum in the substeps, the weights re-made locally.
                      Scheme{"explicit", {"DES_EXPLICITLY_COUPLED=.T."}}),
    [](const ::testing::TestParamInfo<Scheme>& param) { return std::string(param.param.name); });

// A restart written by 2 ranks at 3 ms (gas written by rank 0, the particles by every rank),
// continued on 1 rank to 6 ms, ends where the serial run ends (the first 3 ms summed on 2 ranks).
TEST(CfdDemMpi, RestartFromTwoRanksContinuesOnOne) {
  const fs::path& reference = serial_reference();
  const fs::path dir = fresh_dir("restart");
  const RunResult first = run_case(dir, 2, {"TSTOP=0.003"});
  ASSERT_EQ(first.exit_code, 0) << first.output;
  ASSERT_TRUE(fs::exists(dir / "BED_RES.h5"));
  EXPECT_EQ(runs::collective_restart_problems(dir, "BED", 2), "");  // every rank wrote its particles
  const RunResult second = run_case(dir, 0, {"RUN_TYPE=RESTART_1"});
  ASSERT_EQ(second.exit_code, 0) << second.output;
  expect_same(read_state(final_snapshot(reference)), read_state(final_snapshot(dir)), "restart 2 -> 1 ranks");
  expect_same_pressure_drop(reference, dir, "restart 2 -> 1 ranks");
  fs::remove_all(dir);
}

// And the other way: a serial restart at 3 ms continued on 2 ranks.
TEST(CfdDemMpi, RestartFromOneRankContinuesOnTwo) {
  const fs::path& reference = serial_reference();
  const fs::path dir = fresh_dir("restart_1_2");
  const RunResult first = run_case(dir, 0, {"TSTOP=0.003"});
  ASSERT_EQ(first.exit_code, 0) << first.output;
  EXPECT_EQ(runs::read_restart_particles(dir / "BED_RES.h5").history_layout, "list");  // the serial format
  const RunResult second = run_case(dir, 2, {"RUN_TYPE=RESTART_1"});
  ASSERT_EQ(second.exit_code, 0) << second.output;
  expect_same(read_state(final_snapshot(reference)), read_state(final_snapshot(dir)), "restart 1 -> 2 ranks");
  EXPECT_EQ(runs::collective_restart_problems(dir, "BED", 2), "");  // the final restart, by 2 ranks
  expect_same_pressure_drop(reference, dir, "restart 1 -> 2 ranks");
  fs::remove_all(dir);
}

// An overpacked cell (cells of 0.25 mm hold about one 276 um bead) stops every rank at the first
// gas step, with the message once (rank 0's log); a hang would show as the 240 s timeout (124).
TEST(CfdDemMpi, OverpackedCellStopsEveryRankWithOneMessage) {
  const fs::path dir = fresh_dir("overpacked");
  const RunResult r = run_case(dir, 2, {"IMAX=16", "JMAX=24", "KMAX=16"});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const std::string text = "overpacked cells at t = ";
  const std::size_t first = r.output.find(text);
  ASSERT_NE(first, std::string::npos) << r.output;
  EXPECT_EQ(r.output.find(text, first + 1), std::string::npos) << "the message came out more than once:\n" << r.output;
  EXPECT_NE(r.output.find("MFIX Error 1100"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

// A gas without particles (pure CFD) runs on N ranks with the gas solved in slabs: a jet from a
// mass inlet in the floor through a 6 x 24 x 6 column to a pressure outlet, converged tightly
// (TOL_RESID 1e-8, LEQ_TOL 1e-10: at MFIX's default tolerances this case amplifies round-off to
// 1e-4 within three outer iterations, serially too). At 2 and 4 ranks (K layers 3 + 3 and
// 1 + 2 + 1 + 2) the final gas snapshot is the serial one within 1e-12 relative (measured 6e-16
// at 2 ranks); the gas files are written once; a restart written at 2 ranks continues on 1.
std::string pure_cfd_deck() {
  return "RUN_NAME = 'CFD'\nRUN_TYPE = 'NEW'\nTIME = 0.0  TSTOP = 0.02  DT = 1.0E-3\n"
         "X_MIN = 0.0  X_MAX = 0.01  Y_MIN = 0.0  Y_MAX = 0.04  Z_MIN = 0.0  Z_MAX = 0.01\n"
         "IMAX = 6  JMAX = 24  KMAX = 6\nRO_G0 = 1.2  MU_G0 = 1.8E-5  MMAX = 0\n"
         "IC_X_W(1) = 0.0  IC_X_E(1) = 0.01  IC_Y_S(1) = 0.0  IC_Y_N(1) = 0.04\n"
         "IC_Z_B(1) = 0.0  IC_Z_T(1) = 0.01  IC_EP_G(1) = 1.0\n"
         "IC_U_G(1) = 0.0  IC_V_G(1) = 0.0  IC_W_G(1) = 0.0\n"
         "BC_TYPE(1) = 'MI'  BC_X_W(1) = 0.003  BC_X_E(1) = 0.007  BC_Y_S(1) = 0.0  BC_Y_N(1) = 0.0\n"
         "BC_Z_B(1) = 0.003  BC_Z_T(1) = 0.007  BC_EP_G(1) = 1.0  BC_U_G(1) = 0.0  BC_V_G(1) = 0.5  BC_W_G(1) = 0.0\n"
         "BC_P_G(1) = 0.0\n"
         "BC_TYPE(2) = 'PO'  BC_X_W(2) = 0.0  BC_X_E(2) = 0.01  BC_Y_S(2) = 0.04  BC_Y_N(2) = 0.04\n"
         "BC_Z_B(2) = 0.0  BC_Z_T(2) = 0.01  BC_P_G(2) = 0.0\n"
         "RES_DT = 0.01  SPX_DT(1) = 0.01  DT_FAC = 1.0\n"
         "TOL_RESID = 1.0E-8  MAX_NIT = 1000\n"
         "LEQ_TOL(1) = 1.0E-10  LEQ_TOL(3) = 1.0E-10  LEQ_TOL(4) = 1.0E-10  LEQ_TOL(5) = 1.0E-10\n"
         "LEQ_IT(1) = 200  LEQ_IT(3) = 100  LEQ_IT(4) = 100  LEQ_IT(5) = 100\n";
}

fs::path pure_cfd_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("tribofix_cfd_dem_mpi_cfd_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "mfix.dat") << pure_cfd_deck();
  return dir;
}

// The newest gas snapshot of a run folder (RUN_NAME_gas_NNNNN.h5, the highest NNNNN).
fs::path last_gas_snapshot(const fs::path& dir) {
  fs::path newest;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.starts_with("CFD_gas_") && name.ends_with(".h5") && (newest.empty() || name > newest.filename().string()))
      newest = entry.path();
  }
  return newest;
}

// Largest |a - b| over the largest |a| of P_G, U_G, V_G, W_G of a gas snapshot.
double gas_difference(const fs::path& a, const fs::path& b) {
  double worst = 0.0;
  const hid_t fa = H5Fopen(a.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), fb = H5Fopen(b.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (fa < 0 || fb < 0) {
    ADD_FAILURE() << "cannot open " << a << " or " << b;
    if (fa >= 0) H5Fclose(fa);
    if (fb >= 0) H5Fclose(fb);
    return 1.0;
  }
  for (const char* name : {"P_G", "U_G", "V_G", "W_G"}) {
    const std::vector<double> x = read_dataset<double>(fa, name, H5T_NATIVE_DOUBLE);
    const std::vector<double> y = read_dataset<double>(fb, name, H5T_NATIVE_DOUBLE);
    EXPECT_EQ(x.size(), y.size()) << name;
    EXPECT_FALSE(x.empty()) << name;
    double scale = 1e-300, difference = 0.0;
    for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i) {
      scale = std::max(scale, std::abs(x[i]));
      difference = std::max(difference, std::abs(x[i] - y[i]));
    }
    worst = std::max(worst, difference / scale);
  }
  H5Fclose(fa);
  H5Fclose(fb);
  return worst;
}

// Fewer K layers than ranks: the gas is solved whole on every rank (a log line says so), and
// the run is the serial one (a closed box, gravity: the hydrostatic state from rest).
TEST(CfdDemMpi, PureCfdWithFewerLayersThanRanksIsReplicated) {
  const fs::path serial = pure_cfd_dir("few_serial"), dir = pure_cfd_dir("few_np4");
  for (const fs::path& d : {serial, dir})
    std::ofstream(d / "mfix.dat") << "RUN_NAME = 'CFD'\nRUN_TYPE = 'NEW'\nTIME = 0.0  TSTOP = 0.002  DT = 1.0E-4\n"
                                     "X_MIN = 0.0  X_MAX = 0.01  Y_MIN = 0.0  Y_MAX = 0.01  Z_MIN = 0.0  Z_MAX = 0.01\n"
                                     "IMAX = 4  JMAX = 4  KMAX = 2\nRO_G0 = 1.2  MU_G0 = 1.8E-5\nMMAX = 0\n"
                                     "IC_X_W(1) = 0.0  IC_X_E(1) = 0.01  IC_Y_S(1) = 0.0  IC_Y_N(1) = 0.01\n"
                                     "IC_Z_B(1) = 0.0  IC_Z_T(1) = 0.01  IC_EP_G(1) = 1.0  IC_P_G(1) = 0.0\n"
                                     "IC_U_G(1) = 0.0  IC_V_G(1) = 0.0  IC_W_G(1) = 0.0\nSPX_DT(1) = 0.001  DT_FAC = 1.0\n";
  ASSERT_EQ(run_case(serial, 0, {}).exit_code, 0);
  const RunResult r = run_case(dir, 4, {});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("2 cell layers along K for 4 ranks"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("gas: replicated on 4 ranks"), std::string::npos) << r.output;
  EXPECT_EQ(last_gas_snapshot(dir).filename(), last_gas_snapshot(serial).filename());
  EXPECT_LT(gas_difference(last_gas_snapshot(serial), last_gas_snapshot(dir)), 1e-12);
  fs::remove_all(serial);
  fs::remove_all(dir);
}

TEST(CfdDemMpi, PureCfdRunsInSlabsAsTheSerialRun) {
  const fs::path serial = pure_cfd_dir("serial");
  const RunResult s = run_case(serial, 0, {});
  ASSERT_EQ(s.exit_code, 0) << s.output;
  for (const int ranks : {4, 2}) {  // 2 last: its restart check continues the serial run too
    const fs::path dir = pure_cfd_dir("np" + std::to_string(ranks));
    const RunResult r = run_case(dir, ranks, {});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("gas: solved in slabs of K on " + std::to_string(ranks) + " ranks"), std::string::npos)
        << r.output;
    EXPECT_EQ(last_gas_snapshot(dir).filename(), last_gas_snapshot(serial).filename());
    const double difference = gas_difference(last_gas_snapshot(serial), last_gas_snapshot(dir));
    std::cout << "[ compare  ] pure CFD, " << ranks << " ranks: max relative difference of P_G, U_G, V_G, W_G "
              << difference << "\n";
    EXPECT_LT(difference, 1e-12);
    EXPECT_EQ(read_csv(dir / "CFD_gas_monitor.csv").rows.size(), read_csv(serial / "CFD_gas_monitor.csv").rows.size());
    EXPECT_EQ(count_files(dir, "CFD_gas_", ".h5"), count_files(serial, "CFD_gas_", ".h5"));
    if (ranks == 2) {
      // The restart at 0.02 s (written by 2 ranks), continued on 1 rank to 0.03 s, against the
      // serial run continued from its own restart.
      const RunResult a = run_case(serial, 0, {"RUN_TYPE=RESTART_1", "TSTOP=0.03"});
      ASSERT_EQ(a.exit_code, 0) << a.output;
      const RunResult b = run_case(dir, 0, {"RUN_TYPE=RESTART_1", "TSTOP=0.03"});
      ASSERT_EQ(b.exit_code, 0) << b.output;
      EXPECT_EQ(last_gas_snapshot(dir).filename(), "CFD_gas_00003.h5");
      const double continued = gas_difference(last_gas_snapshot(serial), last_gas_snapshot(dir));
      // The jet still develops between the two snapshots (0.44 measured), so agreement at 0.03 s
      // says the continuation is right.
      const double developed = gas_difference(dir / "CFD_gas_00002.h5", dir / "CFD_gas_00003.h5");
      std::cout << "[ compare  ] pure CFD, restart 2 -> 1 ranks: " << continued << " (change over the continuation "
                << developed << ")\n";
      EXPECT_LT(continued, 1e-12);
      EXPECT_GT(developed, 1e-3);
    }
    fs::remove_all(dir);
  }
  fs::remove_all(serial);
}

}  // namespace

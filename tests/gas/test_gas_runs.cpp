// Gas-only runs through the real executable: the flagship geometry (a 10 x 10 mm column with a
// centred 6 x 6 mm inlet at 1.50 m/s, here 20 mm tall), outputs, adaptive DT, the DT_MIN stop and
// bit-identical continuation from the restart file.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "cli/cli_support.h"
#include "support/restart_arrays.h"

namespace {

namespace fs = std::filesystem;
using tribofix::testing::read_file;
using tribofix::testing::run_tribofix;
using tribofix::testing::TempDir;

const std::string kJet =
    "RUN_NAME = 'JET'  RUN_TYPE = 'NEW'  TIME = 0.0  TSTOP = 0.02  DT = 1.0E-3\n"
    "X_MIN = 0.0  X_MAX = 0.01  Y_MIN = 0.0  Y_MAX = 0.02  Z_MIN = 0.0  Z_MAX = 0.01\n"
    "IMAX = 10  JMAX = 20  KMAX = 10\n"
    "RO_G0 = 1.2  MU_G0 = 1.8E-5  ENERGY_EQ = .F.\n"
    "SPX_DT(1) = 0.005  RES_DT = 0.01\n"
    "IC_X_W(1) = 0.0  IC_X_E(1) = 0.01  IC_Y_S(1) = 0.0  IC_Y_N(1) = 0.02  IC_Z_B(1) = 0.0  IC_Z_T(1) = 0.01\n"
    "IC_EP_G(1) = 1.0  IC_U_G(1) = 0.0  IC_V_G(1) = 0.0  IC_W_G(1) = 0.0\n"
    "BC_TYPE(1) = 'MI'  BC_X_W(1) = 0.002  BC_X_E(1) = 0.008  BC_Y_S(1) = 0.0  BC_Y_N(1) = 0.0\n"
    "BC_Z_B(1) = 0.002  BC_Z_T(1) = 0.008  BC_EP_G(1) = 1.0  BC_V_G(1) = 1.5\n"
    "BC_TYPE(2) = 'PO'  BC_X_W(2) = 0.0  BC_X_E(2) = 0.01  BC_Y_S(2) = 0.02  BC_Y_N(2) = 0.02\n"
    "BC_Z_B(2) = 0.0  BC_Z_T(2) = 0.01  BC_P_G(2) = 0.0\n";

std::vector<double> last_row(const fs::path& csv) {
  std::istringstream text(read_file(csv));
  std::string line, last;
  while (std::getline(text, line))
    if (!line.empty()) last = line;
  std::vector<double> values;
  std::istringstream fields(last);
  std::string field;
  while (std::getline(fields, field, ',')) values.push_back(std::stod(field));
  return values;
}

TEST(GasRun, FlagshipInletWritesSnapshotsMonitorAndRestart) {
  const TempDir dir("gas_run_outputs");
  dir.write("mfix.dat", kJet);
  const auto r = run_tribofix(dir.path(), {});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* name : {"JET_RES.h5", "JET_gas.xmf", "JET_gas_00000.h5", "JET_gas_00003.h5", "JET_gas_monitor.csv"})
    EXPECT_TRUE(fs::exists(dir.path() / name)) << name;
  const std::string xmf = read_file(dir.path() / "JET_gas.xmf");
  EXPECT_NE(xmf.find("3DRectMesh"), std::string::npos);
  EXPECT_NE(xmf.find("JET_gas_00003.h5:/V_G"), std::string::npos);
  // time, dt, outer_iterations, resid_mass, resid_u, resid_v, resid_w, inflow, outflow, dp (layer
  // centres), dp (end faces)
  const std::vector<double> row = last_row(dir.path() / "JET_gas_monitor.csv");
  ASSERT_EQ(row.size(), 11u);
  const double inflow = 1.2 * 1.5 * 0.006 * 0.006;  // the 6 x 6 mm inlet
  EXPECT_NEAR(row[7], inflow, 1e-12 * inflow);
  EXPECT_NEAR(row[8], inflow, 0.01 * inflow);  // still filling the column's momentum: within 1 %
  EXPECT_NE(read_file(dir.path() / "JET.LOG").find("gas t = "), std::string::npos);
}

TEST(GasRun, RestartContinuesBitIdentically) {
  const TempDir straight("gas_restart_straight"), split("gas_restart_split");
  straight.write("mfix.dat", kJet);
  split.write("mfix.dat", kJet);
  const auto a = run_tribofix(straight.path(), {"-l", "ERROR"});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const auto first = run_tribofix(split.path(), {"MAX_STEPS=7", "-l", "ERROR"});
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const auto more = run_tribofix(split.path(), {"RUN_TYPE=RESTART_1", "-l", "ERROR"});
  ASSERT_EQ(more.exit_code, 0) << more.err;
  const auto gas_a = tribofix::testing::particle_arrays(straight.path() / "JET_RES.h5", "gas");
  const auto gas_b = tribofix::testing::particle_arrays(split.path() / "JET_RES.h5", "gas");
  ASSERT_FALSE(gas_a.empty());
  ASSERT_EQ(gas_a.size(), gas_b.size());
  for (std::size_t i = 0; i < gas_a.size(); ++i) {
    EXPECT_EQ(gas_a[i].first, gas_b[i].first);
    EXPECT_TRUE(gas_a[i].second == gas_b[i].second) << gas_a[i].first << " differs";
  }
  EXPECT_EQ(read_file(straight.path() / "JET_gas.xmf"), read_file(split.path() / "JET_gas.xmf"));
}

TEST(GasRun, TooLargeDtIsReducedAndTheRunContinues) {
  const TempDir dir("gas_run_dt_reduced");
  dir.write("mfix.dat", kJet);
  const auto r = run_tribofix(dir.path(), {"DT=0.02", "MAX_NIT=20", "TSTOP=0.04"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("DT reduced to"), std::string::npos) << r.err;
  EXPECT_NE(read_file(dir.path() / "JET.LOG").find("reached TSTOP"), std::string::npos);
}

TEST(GasRun, BelowDtMinStopsWithAClearMessageAndKeepsOutputs) {
  const TempDir dir("gas_run_dt_min");
  dir.write("mfix.dat", kJet);
  const auto r = run_tribofix(dir.path(), {"MAX_NIT=1", "TOL_RESID=1.0E-12", "DT_MIN=5.0E-4"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("would be below DT_MIN = 5.0000E-04 s: the run stops"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(dir.path() / "JET_gas_00000.h5"));  // the outputs written before are kept
}

TEST(GasRun, TwoDimensionalCaseRuns) {
  const TempDir dir("gas_run_2d");
  std::string deck = kJet;
  deck.replace(deck.find("KMAX = 10"), 9, "NO_K = .T.");
  deck.replace(deck.find("BC_Z_B(1) = 0.002  BC_Z_T(1) = 0.008  "), 38, "");
  deck.replace(deck.find("BC_Z_B(2) = 0.0  BC_Z_T(2) = 0.01  "), 34, "");
  dir.write("mfix.dat", deck);
  const auto r = run_tribofix(dir.path(), {"TSTOP=0.005"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<double> row = last_row(dir.path() / "JET_gas_monitor.csv");
  EXPECT_NEAR(row[7], 1.2 * 1.5 * 0.006 * 0.01, 1e-9);
}

}  // namespace

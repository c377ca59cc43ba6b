// Issue 8 item 4 for the gas outputs: a gas run killed inside its second restart write continues
// from the first; the gas snapshots and gas monitor rows the killed run wrote after that restart
// are kept in JET_superseded/ (the continued run writes those numbers again), and the end equals
// the uninterrupted run's.
#include <gtest/gtest.h>

#include <hdf5.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <string>

#include "crash/crash_support.h"
#include "model/run/restart_file.h"
#include "support/restart_arrays.h"

namespace fs = std::filesystem;
using namespace tribofix::testing;

namespace {

// tests/gas/test_gas_runs.cpp's jet: gas snapshots every 0.005 s, restarts every 0.01 s.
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

}  // namespace

// The time attribute of a gas snapshot.
double snapshot_time(const fs::path& file) {
  double t = -1.0;
  const hid_t h5 = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (h5 < 0) return t;
  const hid_t attribute = H5Aopen(h5, "time", H5P_DEFAULT);
  if (attribute >= 0) {
    H5Aread(attribute, H5T_NATIVE_DOUBLE, &t);
    H5Aclose(attribute);
  }
  H5Fclose(h5);
  return t;
}

std::map<std::string, std::string> gas_snapshots(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("JET_gas_", 0) == 0 && name.size() == 16 && name.compare(13, 3, ".h5") == 0)
      out[name] = read_file(entry.path());
  }
  return out;
}

TEST(CrashGas, KilledInTheSecondRestartWriteKeepsLaterGasOutputsAndEndsAsTheUninterruptedRun) {
  const TempDir straight("crash_gas_straight"), run("crash_gas_killed");
  straight.write("mfix.dat", kJet);
  run.write("mfix.dat", kJet);
  std::string err;
  ASSERT_TRUE(exited_with(run_to_end(straight.path(), {"-l", "ERROR"}, "", &err), 0)) << err;
  ASSERT_TRUE(killed_by(run_to_end(run.path(), {"-l", "ERROR"}, "kill-during-restart-write:2", &err), SIGKILL)) << err;
  const double t_restart = tribofix::run::read_restart(run.path() / "JET_RES.h5").time;
  EXPECT_GE(t_restart, 0.01 - 1e-12);  // the first RES_DT (adaptive DT: the step that reached it)
  const double limit = t_restart * (1.0 + 1e-9);
  const auto killed = gas_snapshots(run.path());
  std::map<std::string, double> times;
  for (const auto& [name, bytes] : killed) times[name] = snapshot_time(run.path() / name);
  ASSERT_TRUE(std::any_of(times.begin(), times.end(), [&](const auto& t) { return t.second > limit; }))
      << "no gas snapshot after the restart: the test would prove nothing";
  const std::vector<std::string> killed_rows = whole_lines(read_file(run.path() / "JET_gas_monitor.csv"));

  ASSERT_TRUE(exited_with(run_to_end(run.path(), {"RUN_TYPE=RESTART_1", "-l", "ERROR"}, "", &err), 0)) << err;
  const fs::path aside = run.path() / "JET_superseded";
  const auto now = gas_snapshots(run.path());
  for (const auto& [name, t] : times) {
    if (t <= limit) {
      EXPECT_TRUE(now.count(name) && now.at(name) == killed.at(name)) << name << " (t = " << t << ") was rewritten";
    } else {
      EXPECT_TRUE(read_file(aside / name) == killed.at(name)) << name << " (t = " << t << ") was not kept";
    }
  }
  const std::string aside_rows = read_file(aside / "JET_gas_monitor.csv");
  for (std::size_t r = 1; r < killed_rows.size(); ++r) {
    if (row_time(killed_rows[r]) > limit) {
      EXPECT_NE(aside_rows.find(killed_rows[r] + "\n"), std::string::npos) << killed_rows[r] << " lost";
    }
  }

  EXPECT_EQ(read_file(run.path() / "JET_gas.xmf"), read_file(straight.path() / "JET_gas.xmf"));
  EXPECT_EQ(read_file(run.path() / "JET_gas_monitor.csv"), read_file(straight.path() / "JET_gas_monitor.csv"));
  const auto a = particle_arrays(straight.path() / "JET_RES.h5", "gas");
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(a == particle_arrays(run.path() / "JET_RES.h5", "gas"));
  for (const auto& [name, bytes] : gas_snapshots(straight.path())) {
    ASSERT_TRUE(now.count(name)) << name << " missing";
    EXPECT_TRUE(particle_arrays(straight.path() / name, "/") == particle_arrays(run.path() / name, "/")) << name;
  }
}

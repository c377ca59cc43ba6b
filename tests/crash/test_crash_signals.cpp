// Issue 8 item 4: SIGINT and SIGTERM end a run cleanly: the step in progress finishes, a final
// restart is written at that step's time, the exit code is 0, and RUN_TYPE = 'RESTART_1' continues
// from it. (tests/cli/test_batch.cpp checks that tribofix batch forwards SIGTERM to its runs.)
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <string>

#include "crash/crash_case.h"
#include "crash/crash_support.h"
#include "model/run/restart_file.h"

namespace fs = std::filesystem;
using namespace tribofix::testing;

namespace {

void stops_cleanly_and_continues(int signal_number, const char* name, int count = 1) {
  const TempDir run(std::string("crash_signal_") + name + std::to_string(count));
  run.write("mfix.dat", crash_case(100.0, 100.0));  // would run for hours; no periodic restart
  const Child child = spawn_tribofix(run.path(), {"-l", "WARNING"});
  const fs::path monitor = run.path() / "BED_monitor.csv";
  // Stop it once it is stepping (a few monitor rows written).
  ASSERT_TRUE(wait_until([&] { return whole_lines(read_file(monitor)).size() > 6; }, std::chrono::seconds(60)));
  EXPECT_FALSE(fs::exists(run.path() / "BED_RES.h5")) << "no restart before the signal (RES_DT = 100)";
  for (int k = 0; k < count; ++k) ::kill(child.pid, signal_number);
  const int status = wait_status(child);
  const std::string err = read_file(child.err);
  fs::remove(child.err);
  ASSERT_TRUE(exited_with(status, 0)) << "status " << status << "\n" << err;

  const std::string log = read_file(run.path() / "BED.LOG");
  EXPECT_NE(log.find(std::string("signal ") + name + " received"), std::string::npos) << log;
  const double t = tribofix::run::read_restart(run.path() / "BED_RES.h5").time;
  const std::vector<std::string> rows = whole_lines(read_file(monitor));
  EXPECT_EQ(read_file(monitor).back(), '\n') << "a row was cut";
  EXPECT_NEAR(row_time(rows.back()), t, 1e-12) << "the restart is not at the last step done";
  EXPECT_GT(t, 0.0);
  for (const auto& entry : fs::directory_iterator(run.path()))
    EXPECT_EQ(entry.path().filename().string().find(".tmp."), std::string::npos) << entry.path();

  // RESTART_1 goes on from there, to a TSTOP a few steps later.
  const double tstop = t + 0.01;
  std::string resumed_err;
  const int resumed = run_to_end(run.path(), {"RUN_TYPE=RESTART_1", "TSTOP=" + std::to_string(tstop), "-l", "WARNING"},
                                 "", &resumed_err);
  ASSERT_TRUE(exited_with(resumed, 0)) << resumed_err;
  EXPECT_NEAR(tribofix::run::read_restart(run.path() / "BED_RES.h5").time, tstop, 1e-6);
  const std::vector<std::string> after = whole_lines(read_file(monitor));
  ASSERT_GT(after.size(), rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r) EXPECT_EQ(after[r], rows[r]) << "row " << r << " changed";
  EXPECT_GT(row_time(after[rows.size()]), t);
}

}  // namespace

TEST(CrashSignals, SigintWritesAFinalRestartExitsZeroAndRestart1Continues) { stops_cleanly_and_continues(SIGINT, "SIGINT"); }

TEST(CrashSignals, SigtermWritesAFinalRestartExitsZeroAndRestart1Continues) {
  stops_cleanly_and_continues(SIGTERM, "SIGTERM");
}

// Ctrl-C on `tribofix batch` reaches a run twice (from the terminal and forwarded): still a clean
// stop with a restart, not an abort.
TEST(CrashSignals, ARepeatedSigintStillStopsCleanly) { stops_cleanly_and_continues(SIGINT, "SIGINT", 2); }

// A malformed hook is refused before any work (a typo must not silently run without it).
TEST(CrashSignals, MalformedFaultInjectionIsRefused) {
  const TempDir run("crash_bad_hook");
  run.write("mfix.dat", crash_case(0.004));
  std::string err;
  EXPECT_TRUE(exited_with(run_to_end(run.path(), {}, "kill-during-restart-write", &err), 1));
  EXPECT_NE(err.find("TRIBOFIX_FAULT_INJECT"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(run.path() / "BED_RES.h5"));
}

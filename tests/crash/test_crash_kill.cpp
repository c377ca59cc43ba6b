// Issue 8 item 4: a run killed (SIGKILL) in the middle of writing an output loses nothing. The
// fault-injection hook TRIBOFIX_FAULT_INJECT (des/io/atomic_file.h) kills the real executable at
// an exact moment of its output; the previous restart must be intact (it opens, with the time it
// had), RUN_TYPE = 'RESTART_1' must continue from it to the end, every output of the killed run up
// to the restart time must be untouched, the ones after it kept in BED_superseded/, and the
// continued run must end exactly where an uninterrupted run ends (bit-identical restarts).
// Every output commit in turn and kills at random moments: long/test_crash_kill_long.cpp.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>

#include "crash/crash_checks.h"

namespace fs = std::filesystem;
using namespace tribofix::testing;

TEST(CrashKill, DuringTheSecondRestartWriteKeepsTheFirstAndResumesFromIt) {
  const TempDir run("crash_restart_write");
  run.write("mfix.dat", crash_case(kStop));
  std::string err;
  const int status = run_to_end(run.path(), {"-l", "WARNING"}, "kill-during-restart-write:2", &err);
  ASSERT_TRUE(killed_by(status, SIGKILL)) << "status " << status << "\n" << err;

  // The kill hit the second restart's temporary file; the first restart is whole.
  const auto killed = files_of(run.path());
  EXPECT_TRUE(std::any_of(killed.begin(), killed.end(), [](const auto& f) { return f.first.rfind("BED_RES.h5.tmp.", 0) == 0; }))
      << "the hook did not stop the run inside the restart write";
  ASSERT_TRUE(killed.count("BED_RES.h5"));
  const double t_restart = restart_time(run.path() / "BED_RES.h5");
  EXPECT_NEAR(t_restart, 0.01, 1e-12);
  const double limit = t_restart * (1.0 + 1e-9);

  // What the killed run wrote: snapshots and frames on both sides of the restart time.
  std::map<std::string, double> snapshot_time;
  for (const auto& [name, bytes] : killed)
    if (is_snapshot(name)) snapshot_time[name] = tribofix::des::io::read_snapshot_record(run.path() / name).time;
  ASSERT_TRUE(std::any_of(snapshot_time.begin(), snapshot_time.end(), [&](const auto& s) { return s.second > limit; }))
      << "no snapshot after the restart: the test would prove nothing";
  const std::vector<std::string> killed_rows = whole_lines(killed.at("BED_monitor.csv"));
  ASSERT_GT(row_time(killed_rows.back()), limit);

  const int resumed = run_to_end(run.path(), {"RUN_TYPE=RESTART_1", "-l", "WARNING"}, "", &err);
  ASSERT_TRUE(exited_with(resumed, 0)) << err;
  EXPECT_NE(err.find("kept in BED_superseded/"), std::string::npos) << err;
  const std::string log = read_file(run.path() / "BED.LOG");
  EXPECT_NE(log.find("RESTART_1 from t = 1.0000E-02 s"), std::string::npos) << log;
  EXPECT_NEAR(restart_time(run.path() / "BED_RES.h5"), kStop, 1e-12);

  // Up to the restart time: the killed run's snapshots untouched (same bytes), its monitor rows
  // the first rows of the continued monitor. After it: kept, unchanged, in BED_superseded/.
  const auto now = files_of(run.path());
  const auto aside = files_of(run.path() / "BED_superseded");
  for (const auto& [name, t] : snapshot_time) {
    if (t <= limit) {
      EXPECT_EQ(now.at(name), killed.at(name)) << name << " (t = " << t << ") was rewritten";
    } else {
      ASSERT_TRUE(aside.count(name)) << name << " (t = " << t << ") was not kept";
      EXPECT_EQ(aside.at(name), killed.at(name)) << name;
    }
  }
  for (const auto& [name, bytes] : killed)
    if (is_frame(name) && !now.count(name)) ADD_FAILURE() << name << " vanished";
  EXPECT_TRUE(aside.count("BED_VTK.pvd")) << "the superseded frames have no .pvd";
  const std::vector<std::string> rows = whole_lines(now.at("BED_monitor.csv"));
  const std::vector<std::string> later = whole_lines(aside.at("BED_monitor.csv"));
  std::size_t kept = 0;
  for (std::size_t r = 1; r < killed_rows.size(); ++r) {
    if (row_time(killed_rows[r]) <= limit) {
      ASSERT_LT(r, rows.size());
      EXPECT_EQ(rows[r], killed_rows[r]);
      ++kept;
    } else {
      EXPECT_NE(std::find(later.begin(), later.end(), killed_rows[r]), later.end()) << killed_rows[r] << " lost";
    }
  }
  EXPECT_GE(kept, 5u);
  expect_same_as_reference(run.path());

  // The kept outputs count as outputs of the run: a NEW run refuses even when only they are left.
  for (const auto& [name, bytes] : files_of(run.path()))
    if (name != "mfix.dat") fs::remove(run.path() / name);
  const int fresh = run_to_end(run.path(), {"-l", "WARNING"}, "", &err);
  EXPECT_TRUE(exited_with(fresh, 1));
  EXPECT_NE(err.find("BED_superseded"), std::string::npos) << err;
}

TEST(CrashKill, DuringAMonitorRowCutsTheHalfRowAndResumes) {
  const TempDir run("crash_monitor_row");
  run.write("mfix.dat", crash_case(kStop));
  // Row 1 is t = 0, row k + 1 the end of step k: row 9 is t = 0.016, after the restart at 0.01.
  std::string err;
  ASSERT_TRUE(killed_by(run_to_end(run.path(), {"-l", "WARNING"}, "kill-during-monitor-row:9", &err), SIGKILL)) << err;
  const std::string cut = read_file(run.path() / "BED_monitor.csv");
  ASSERT_FALSE(cut.empty());
  EXPECT_NE(cut.back(), '\n') << "the hook should leave half a row";
  EXPECT_EQ(whole_lines(cut).size(), 9u);  // header + 8 whole rows
  ASSERT_TRUE(exited_with(run_to_end(run.path(), {"RUN_TYPE=RESTART_1", "-l", "WARNING"}, "", &err), 0)) << err;
  const std::string aside = read_file(run.path() / "BED_superseded" / "BED_monitor.csv");
  const std::string fragment = cut.substr(cut.rfind('\n') + 1);
  EXPECT_NE(aside.find(fragment + "\n"), std::string::npos) << "the cut row was not kept:\n" << aside;
  // The log of the killed run ends mid-line only if it was killed while writing one; either way
  // the continued run's lines are whole.
  EXPECT_NE(read_file(run.path() / "BED.LOG").find("\nTriboFIX "), std::string::npos);
  expect_same_as_reference(run.path());
}

// Output commits in turn: the N-th temporary file (monitor header, snapshot, .xmf, .vtp, .pvd,
// restart) is cut to half its size and the run killed before the rename. Commit 14 is the first
// restart; the others before it, then one of each kind after it.

// One kill per kind of moment: while the particle index is rewritten before the first restart
// (commit 3: nothing to continue from, and RESTART_1 says so), while a .vtp frame after the first
// restart is written (commit 17) and inside the second restart's rename (commit 23); both continue
// from the first restart.
TEST(CrashKill, AtOutputWritesBeforeAndAfterTheFirstRestartNothingIsLost) {
  EXPECT_EQ(kill_at_output_write(3), std::make_pair(std::string("BED_particles.xmf"), false));
  EXPECT_EQ(kill_at_output_write(17), std::make_pair(std::string("vtp"), true));
  EXPECT_EQ(kill_at_output_write(23), std::make_pair(std::string("BED_RES.h5"), true));
}

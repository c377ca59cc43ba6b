// Issue 8 item 4, the long crash tests (label "long"): a kill at every output commit of the crash
// case in turn, and kills at random moments (SIGKILL from the parent) while the case writes a
// restart every step. Each continued run must end as the uninterrupted run.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <random>
#include <set>
#include <string>
#include <thread>

#include "crash/crash_checks.h"

namespace fs = std::filesystem;
using namespace tribofix::testing;

// Every output commit of the crash case up to its second restart (23) in turn.
TEST(CrashKillLong, AtEveryOutputWriteNothingIsLost) {
  std::set<std::string> hit;
  int resumed_runs = 0;
  for (int n = 1; n <= 23; ++n) {
    SCOPED_TRACE("kill-during-output-write:" + std::to_string(n));
    const auto [kind, resumed] = kill_at_output_write(n);
    hit.insert(kind);
    resumed_runs += resumed ? 1 : 0;
  }
  for (const char* kind : {"BED_monitor.csv", "snapshot", "BED_particles.xmf", "vtp", "BED_VTK.pvd", "BED_RES.h5"})
    EXPECT_TRUE(hit.count(kind)) << "no kill while writing " << kind;
  EXPECT_GE(resumed_runs, 9);
}

// Kills at random moments (the parent sends SIGKILL after a random delay) while the case writes
// a restart every step; each time RESTART_1 continues, until the run ends. The seed is printed so
// that a failure can be replayed.
TEST(CrashKillLong, AtRandomMomentsTheRunStillEndsAsTheUninterruptedOne) {
  std::random_device device;
  const unsigned seed = device();
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937 random(seed);
  const TempDir run("crash_random");
  run.write("mfix.dat", crash_case(kStop, 0.002));
  int kills = 0;
  for (int attempt = 0; attempt < 8; ++attempt) {
    const bool restart = fs::exists(run.path() / "BED_RES.h5");
    std::vector<std::string> args{"-l", "WARNING"};
    if (restart) args.push_back("RUN_TYPE=RESTART_1");
    else if (fs::exists(run.path() / "BED.LOG")) {
      // Killed before its first restart: start over (the NEW run refuses the old outputs).
      for (const auto& [name, bytes] : files_of(run.path()))
        if (name != "mfix.dat") fs::remove(run.path() / name);
      fs::remove_all(run.path() / "BED_superseded");
    }
    // The kill comes at a random moment after the run wrote its first log line (past start-up),
    // up to about the time the whole run takes.
    const fs::path log = run.path() / "BED.LOG";
    const std::size_t log_size = fs::exists(log) ? fs::file_size(log) : 0;
    const Child child = spawn_tribofix(run.path(), args);
    wait_until([&] { return fs::exists(log) && fs::file_size(log) > log_size; }, std::chrono::seconds(30));
    std::this_thread::sleep_for(std::chrono::microseconds(std::uniform_int_distribution<int>(0, 400000)(random)));
    ::kill(child.pid, SIGKILL);
    const int status = wait_status(child);
    const std::string err = read_file(child.err);
    fs::remove(child.err);
    if (killed_by(status, SIGKILL)) {
      ++kills;
      if (fs::exists(run.path() / "BED_RES.h5")) {
        EXPECT_NO_THROW(std::cout << "killed; restart at t = " << restart_time(run.path() / "BED_RES.h5") << "\n");
      }
      continue;
    }
    ASSERT_TRUE(exited_with(status, 0)) << err;  // finished before the kill came
    if (restart_time(run.path() / "BED_RES.h5") >= kStop - 1e-12) break;
  }
  std::string err;
  if (!fs::exists(run.path() / "BED_RES.h5")) {
    // Every kill came before the first restart: the last attempt starts over and runs through.
    for (const auto& [name, bytes] : files_of(run.path()))
      if (name != "mfix.dat") fs::remove(run.path() / name);
    fs::remove_all(run.path() / "BED_superseded");
    ASSERT_TRUE(exited_with(run_to_end(run.path(), {"-l", "WARNING"}, "", &err), 0)) << err;
  } else if (restart_time(run.path() / "BED_RES.h5") < kStop - 1e-12) {
    ASSERT_TRUE(exited_with(run_to_end(run.path(), {"RUN_TYPE=RESTART_1", "-l", "WARNING"}, "", &err), 0)) << err;
  }
  std::cout << kills << " kills (seed " << seed << ")\n";
  EXPECT_GE(kills, 1);
  expect_same_as_reference(run.path(), 0.002);
}

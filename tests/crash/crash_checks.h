// What the crash tests check after a kill: the files a run left, the uninterrupted reference run
// of the crash case, and that a continued run ended exactly as the reference did.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <string>

#include "crash/crash_case.h"
#include "crash/crash_support.h"
#include "des/io/snapshot_writer.h"
#include "model/run/restart_file.h"
#include "support/restart_arrays.h"

namespace tribofix::testing {

namespace fs = std::filesystem;

inline constexpr double kStop = 0.04;

// Every regular file of a folder (not recursive), by name, with its bytes.
inline std::map<std::string, std::string> files_of(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.is_regular_file()) out[entry.path().filename().string()] = read_file(entry.path());
  return out;
}

inline double restart_time(const fs::path& file) { return tribofix::run::read_restart(file).time; }

inline bool is_snapshot(const std::string& name) {
  return name.rfind("BED_particles_", 0) == 0 && name.size() > 3 && name.compare(name.size() - 3, 3, ".h5") == 0;
}
inline bool is_frame(const std::string& name) { return name.rfind("BED_VTK_", 0) == 0; }

// The uninterrupted run 0 -> kStop with a restart every res_dt, once per test program. (The
// neighbour list is rebuilt before every restart write, as a continued run rebuilds it, so runs
// with different RES_DT differ by round-off: each test compares with its own RES_DT.)
inline const fs::path& reference_run(double res_dt = 0.01) {
  static std::map<double, std::unique_ptr<TempDir>> runs;
  auto& dir = runs[res_dt];
  if (!dir) {
    dir = std::make_unique<TempDir>("crash_reference_" + std::to_string(runs.size()));
    dir->write("mfix.dat", crash_case(kStop, res_dt));
    std::string err;
    const int status = run_to_end(dir->path(), {"-l", "WARNING"}, "", &err);
    EXPECT_TRUE(exited_with(status, 0)) << err;
  }
  return dir->path();
}

// The continued run ended where the uninterrupted one did: same particles, bit for bit, the same
// monitor rows, snapshots, VTK frames and indexes.
inline void expect_same_as_reference(const fs::path& dir, double res_dt = 0.01) {
  const fs::path& ref = reference_run(res_dt);
  EXPECT_EQ(read_file(dir / "BED_monitor.csv"), read_file(ref / "BED_monitor.csv"));
  const auto a = particle_arrays(ref / "BED_RES.h5");
  const auto b = particle_arrays(dir / "BED_RES.h5");
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(a == b) << "the continued run's particles differ from the uninterrupted run's";
  const auto ours = files_of(dir);
  for (const auto& [name, bytes] : files_of(ref)) {
    if (is_snapshot(name)) {
      ASSERT_TRUE(ours.count(name)) << name << " missing";
      // HDF5 stamps object times, so the files differ in bytes: their datasets may not.
      EXPECT_TRUE(particle_arrays(ref / name, "/") == particle_arrays(dir / name, "/")) << name;
      // The index lists it (the order of a snapshot's attributes may differ: a continued run
      // creates its runtime columns in another order).
      EXPECT_NE(ours.at("BED_particles.xmf").find(name + ":/position"), std::string::npos) << name << " not indexed";
    } else if (is_frame(name) || name == "BED_VTK.pvd") {
      ASSERT_TRUE(ours.count(name)) << name << " missing";
      EXPECT_TRUE(ours.at(name) == bytes) << name << " differs";
    }
  }
  for (const auto& [name, bytes] : ours) EXPECT_EQ(name.find(".tmp."), std::string::npos) << name << " left behind";
}


// Kills the crash case at the n-th output commit (kill-during-output-write:n), checks that every
// file under its real name is whole, then continues with RESTART_1: to the reference's end, or,
// when the kill came before the first restart, to the refusal that says so. Returns what was
// being written (the cut temporary's file: "snapshot", "vtp" or its name) and whether it resumed.
inline std::pair<std::string, bool> kill_at_output_write(int n) {
  const TempDir run("crash_output_" + std::to_string(n));
  run.write("mfix.dat", crash_case(kStop));
  std::string err;
  const int status = run_to_end(run.path(), {"-l", "WARNING"}, "kill-during-output-write:" + std::to_string(n), &err);
  EXPECT_TRUE(killed_by(status, SIGKILL)) << err;
  std::string cut;
  for (const auto& [name, bytes] : files_of(run.path())) {
    if (name.find(".tmp.") != std::string::npos) {
      cut = name.substr(0, name.find(".tmp."));
      continue;
    }
    const bool vtk = name.size() > 4 && (name.compare(name.size() - 4, 4, ".vtp") == 0 ||
                                         name.compare(name.size() - 4, 4, ".pvd") == 0);
    if (is_snapshot(name)) {
      EXPECT_NO_THROW(tribofix::des::io::read_snapshot_record(run.path() / name)) << name;
    } else if (name == "BED_RES.h5") {
      EXPECT_NO_THROW(restart_time(run.path() / name));
    } else if (vtk) {
      EXPECT_NE(bytes.find("</VTKFile>\n"), std::string::npos) << name << " is cut";
    } else if (name == "BED_particles.xmf") {
      EXPECT_NE(bytes.find("</Xdmf>\n"), std::string::npos);
    }
  }
  EXPECT_FALSE(cut.empty()) << "no temporary left: the hook did not fire in a write";
  const std::string kind = is_snapshot(cut) ? "snapshot" : is_frame(cut) ? "vtp" : cut;
  const bool has_restart = fs::exists(run.path() / "BED_RES.h5");
  const int resumed = run_to_end(run.path(), {"RUN_TYPE=RESTART_1", "-l", "WARNING"}, "", &err);
  if (!has_restart) {
    EXPECT_TRUE(exited_with(resumed, 1));
    EXPECT_NE(err.find("needs the restart file"), std::string::npos) << err;
    return {kind, false};
  }
  EXPECT_TRUE(exited_with(resumed, 0)) << err;
  expect_same_as_reference(run.path());
  return {kind, true};
}

}  // namespace tribofix::testing

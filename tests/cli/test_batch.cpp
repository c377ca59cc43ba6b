// tribofix batch (issue 6 items 3-4): scenario folders, validation before anything runs, parallel
// child runs, resuming (finished not rerun, interrupted continued from the restart, changed
// case refused), failures reported while the others finish, SIGTERM forwarded, summary CSV and
// plots. The case is the small charging bed of tests/electrostatics/test_es_runs.cpp.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_support.h"
#include "model/run/batch.h"
#include "support/charging_bed.h"

namespace fs = std::filesystem;
using tribofix::testing::read_file;
using tribofix::testing::run_tribofix;
using tribofix::testing::TempDir;

namespace {

const std::string kBed = tribofix::testing::charging_bed("0.006");

// 286 particles on the floor, charging from the first step; 5 steps.
const std::string kCase = kBed + "TSTOP = 0.01\n";

std::vector<std::string> split(const std::string& line, char sep = ',') {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, sep)) cells.push_back(cell);
  if (!line.empty() && line.back() == sep) cells.emplace_back();
  return cells;
}

// summary.csv as rows of column -> value (no quoted fields in these cases).
std::vector<std::map<std::string, std::string>> read_csv(const fs::path& file) {
  std::istringstream in(read_file(file));
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = split(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const std::vector<std::string> cells = split(line);
    EXPECT_EQ(cells.size(), header.size()) << line;
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < header.size() && k < cells.size(); ++k) row[header[k]] = cells[k];
    rows.push_back(row);
  }
  return rows;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

bool have_matplotlib() { return std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") == 0; }

const std::vector<std::string> kFour = {"batch", "-f", "mfix.dat", "--vary", "DES_ES_MODEL=COULOMB,DIPOLE",
                                        "--vary", "DES_TC_ACCELERATION=50.0,200.0", "--jobs", "2",
                                        "--out", "cmp", "-l", "WARNING"};
const std::vector<std::string> kFolders = {
    "DES_ES_MODEL=COULOMB__DES_TC_ACCELERATION=50.0", "DES_ES_MODEL=COULOMB__DES_TC_ACCELERATION=200.0",
    "DES_ES_MODEL=DIPOLE__DES_TC_ACCELERATION=50.0", "DES_ES_MODEL=DIPOLE__DES_TC_ACCELERATION=200.0"};

}  // namespace

TEST(BatchParts, SplitValuesKeepsQuotedAndParenthesisedCommas) {
  using tribofix::run::batch::split_values;
  EXPECT_EQ(split_values("COULOMB, DIPOLE ,DIPOLE_LR"), (std::vector<std::string>{"COULOMB", "DIPOLE", "DIPOLE_LR"}));
  EXPECT_EQ(split_values("1.0,@(2*MAX(1,2)),'a,b'"), (std::vector<std::string>{"1.0", "@(2*MAX(1,2))", "'a,b'"}));
  EXPECT_EQ(split_values("1,,2"), (std::vector<std::string>{"1", "", "2"}));
  EXPECT_EQ(tribofix::run::batch::sanitize("USR_C(2)='a b/c'"), "USR_C_2=a_b_c");
  EXPECT_EQ(tribofix::run::batch::sanitize("../x"), "_.._x");
}

TEST(BatchParts, MonitorStatsFinalValueAndSecondHalfTimeAverage) {
  TempDir dir("batch_stats");
  // v = t on [0, 4]: the mean over [2, 4] is 3; w is missing early and constant 5; name is text.
  dir.write("m.csv", "time,v,w,name\n0,0,,a\n1,1,,a\n2,2,5,a\n3,3,5,a\n4,4,5,a\n");
  const auto stats = tribofix::run::batch::monitor_stats(dir.path() / "m.csv");
  ASSERT_EQ(stats.size(), 2u);
  EXPECT_EQ(stats[0].name, "v");
  EXPECT_DOUBLE_EQ(*stats[0].final_value, 4.0);
  EXPECT_DOUBLE_EQ(*stats[0].second_half_mean, 3.0);
  EXPECT_EQ(stats[1].name, "w");
  EXPECT_DOUBLE_EQ(*stats[1].second_half_mean, 5.0);
  // Uneven steps: trapezoids weighted by time, not a mean of rows.
  dir.write("u.csv", "time,v\n0,0\n2,0\n2.5,10\n3,0\n4,0\n");
  const auto uneven = tribofix::run::batch::monitor_stats(dir.path() / "u.csv");
  ASSERT_EQ(uneven.size(), 1u);
  EXPECT_DOUBLE_EQ(*uneven[0].second_half_mean, 2.5);  // area 5 over [2, 4]
  EXPECT_TRUE(tribofix::run::batch::monitor_stats(dir.path() / "none.csv").empty());
}

TEST(Batch, HelpIsListedAndDocumented) {
  TempDir dir("batch_help");
  const auto top = run_tribofix(dir.path(), {"-h"});
  EXPECT_NE(top.out.find("tribofix batch"), std::string::npos) << top.out;
  const auto help = run_tribofix(dir.path(), {"batch", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--vary KEY=v1,v2"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("--jobs N"), std::string::npos);
  const auto none = run_tribofix(dir.path(), {"batch"});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("nothing to vary"), std::string::npos) << none.err;
}

TEST(Batch, FourScenariosInParallelThenRerunSkipsThemAndAChangedCaseIsRefused) {
  TempDir dir("batch_four");
  dir.write("mfix.dat", kCase);
  const auto r = run_tribofix(dir.path(), kFour);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const fs::path out = dir.path() / "cmp";
  std::map<std::string, std::string> logs;
  for (const std::string& name : kFolders) {
    const fs::path s = out / name;
    ASSERT_TRUE(fs::is_directory(s)) << s;
    for (const char* f : {"mfix.dat", "batch_scenario.txt", "batch_done.txt", "batch.log", "BED.LOG", "BED_RES.h5",
                          "BED_monitor.csv"})
      EXPECT_TRUE(fs::exists(s / f)) << s / f;
    EXPECT_EQ(read_file(s / "mfix.dat"), kCase);  // a copy; the values come as overrides
    logs[name] = read_file(s / "BED.LOG");
    EXPECT_NE(logs[name].find("reached TSTOP"), std::string::npos) << logs[name];
    EXPECT_EQ(count(read_file(s / "batch_attempts.csv"), "\n"), 2u);  // header + one run
  }
  // The summary: one finished row per scenario, every number finite, the values reached the runs.
  const auto rows = read_csv(out / "comparison" / "summary.csv");
  ASSERT_EQ(rows.size(), 4u);
  std::map<std::string, double> charge;
  for (const auto& row : rows) {
    EXPECT_EQ(row.at("status"), "finished") << row.at("scenario");
    EXPECT_NEAR(std::stod(row.at("final_time_s")), 0.01, 1e-12);
    EXPECT_GT(std::stod(row.at("wall_time_s")), 0.0);
    for (const auto& [column, value] : row) {
      if (column.ends_with("_final") || column.ends_with("_mean_2nd_half")) {
        ASSERT_FALSE(value.empty()) << row.at("scenario") << " " << column;
        EXPECT_TRUE(std::isfinite(std::stod(value))) << column << " = " << value;
      }
    }
    EXPECT_GT(std::stod(row.at("kinetic_energy_mean_2nd_half")), 0.0);
    charge[row.at("DES_ES_MODEL") + "/" + row.at("DES_TC_ACCELERATION")] = std::stod(row.at("charge_particles_total_final"));
  }
  EXPECT_LT(charge["COULOMB/200.0"], charge["COULOMB/50.0"]);  // faster charging: more negative
  EXPECT_LT(charge["COULOMB/50.0"], 0.0);
  EXPECT_NE(charge["COULOMB/200.0"], charge["DIPOLE/200.0"]);  // the force model acted
  // One plot per monitor column.
  const std::vector<std::string> header = split(read_file(out / kFolders[0] / "BED_monitor.csv").substr(
      0, read_file(out / kFolders[0] / "BED_monitor.csv").find('\n')));
  if (have_matplotlib()) {
    for (std::size_t k = 1; k < header.size(); ++k) {
      const fs::path png = out / "comparison" / (header[k] + ".png");
      ASSERT_TRUE(fs::exists(png)) << png << "\n" << r.err;
      EXPECT_GT(fs::file_size(png), 2000u);
      EXPECT_EQ(read_file(png).substr(1, 3), "PNG");
    }
  } else {
    EXPECT_NE(r.err.find("the plots were not drawn"), std::string::npos) << r.err;
  }

  // Again: nothing is rerun.
  std::vector<std::string> no_plots = kFour;
  no_plots.push_back("--no-plots");
  const auto again = run_tribofix(dir.path(), no_plots);
  ASSERT_EQ(again.exit_code, 0) << again.out << again.err;
  EXPECT_EQ(count(again.out, "finished earlier: not rerun"), 4u) << again.out;
  for (const std::string& name : kFolders) {
    EXPECT_EQ(read_file(out / name / "BED.LOG"), logs[name]) << name;
    EXPECT_EQ(count(read_file(out / name / "batch_attempts.csv"), "\n"), 2u) << name;
  }
  EXPECT_EQ(read_csv(out / "comparison" / "summary.csv").size(), 4u);

  // A changed mfix.dat is refused: nothing runs, nothing is touched.
  dir.write("mfix.dat", kCase + "DES_EN_INPUT(1) = 0.6\n");
  const auto changed = run_tribofix(dir.path(), no_plots);
  EXPECT_EQ(changed.exit_code, 1);
  EXPECT_NE(changed.err.find("was made from another case"), std::string::npos) << changed.err;
  EXPECT_NE(changed.err.find("was: file mfix.dat fnv1a64:"), std::string::npos) << changed.err;
  EXPECT_NE(changed.err.find("no scenario was run"), std::string::npos) << changed.err;
  for (const std::string& name : kFolders) EXPECT_EQ(read_file(out / name / "BED.LOG"), logs[name]);
  // So is the same case with other common overrides.
  dir.write("mfix.dat", kCase);
  std::vector<std::string> other = no_plots;
  other.push_back("MEW=0.2");
  const auto override_changed = run_tribofix(dir.path(), other);
  EXPECT_EQ(override_changed.exit_code, 1);
  EXPECT_NE(override_changed.err.find("now: override MEW=0.2"), std::string::npos) << override_changed.err;
}

TEST(Batch, BadVaryValueIsReportedWithScenarioAndKeywordBeforeAnythingRuns) {
  TempDir dir("batch_bad");
  dir.write("mfix.dat", kCase);
  const auto r = run_tribofix(dir.path(), {"batch", "--vary", "DES_ES_MODEL=COULOMB,DIPOL", "--vary",
                                           "DES_TC_ACCELERATION=50.0,fast", "--out", "cmp"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("scenarios DES_ES_MODEL=DIPOL__DES_TC_ACCELERATION=50.0, "
                       "DES_ES_MODEL=DIPOL__DES_TC_ACCELERATION=fast: <command line>:3: DES_ES_MODEL:"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("<command line>:5: DES_TC_ACCELERATION: expected a real number"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no scenario was run"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir.path() / "cmp" / "DES_ES_MODEL=COULOMB__DES_TC_ACCELERATION=50.0"));
  // An unknown keyword is named once for all scenarios.
  const auto unknown = run_tribofix(dir.path(), {"batch", "--vary", "DES_ES_MODLE=COULOMB,DIPOLE", "--out", "cmp"});
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_EQ(count(unknown.err, "DES_ES_MODLE: unknown keyword"), 1u) << unknown.err;
  EXPECT_NE(unknown.err.find("all scenarios: <command line>:3: DES_ES_MODLE"), std::string::npos) << unknown.err;
  // Command-line mistakes of batch itself.
  const auto twice = run_tribofix(dir.path(), {"batch", "--vary", "MEW=0.1,0.1"});
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_NE(twice.err.find("MEW value 0.1 is given twice"), std::string::npos) << twice.err;
  const auto run_type = run_tribofix(dir.path(), {"batch", "--vary", "MEW=0.1,0.2", "RUN_TYPE=RESTART_1"});
  EXPECT_EQ(run_type.exit_code, 2);
  EXPECT_FALSE(fs::exists(dir.path() / "batch"));
}

TEST(Batch, InterruptedScenarioContinuesFromItsRestart) {
  TempDir dir("batch_resume");
  // A restart every 2 steps, so that the uninterrupted run and the interrupted one rebuild their
  // neighbour lists at the same times (the condition for bit-identical restarts).
  dir.write("mfix.dat", kCase + "RES_DT = 0.004\n");
  const std::vector<std::string> args = {"batch", "--vary", "DES_ES_MODEL=COULOMB,DIPOLE", "--jobs", "2",
                                         "-l", "WARNING", "--no-plots"};
  const auto first = run_tribofix(dir.path(), args);
  ASSERT_EQ(first.exit_code, 0) << first.out << first.err;
  const fs::path out = dir.path() / "batch";  // the default: batch/ next to mfix.dat
  const fs::path dipole = out / "DES_ES_MODEL=DIPOLE";
  const std::string reference = read_file(dipole / "BED_monitor.csv");
  const std::string coulomb_log = read_file(out / "DES_ES_MODEL=COULOMB" / "BED.LOG");

  // The state an interruption leaves: the run's outputs up to a restart, no marker.
  for (const char* f : {"batch_done.txt", "BED.LOG", "BED_RES.h5", "BED_monitor.csv"}) fs::remove(dipole / f);
  const auto partial = run_tribofix(dipole, {"-f", "mfix.dat", "DES_ES_MODEL=DIPOLE", "MAX_STEPS=2", "-l", "ERROR"});
  ASSERT_EQ(partial.exit_code, 0) << partial.err;

  const auto resumed = run_tribofix(dir.path(), args);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.out << resumed.err;
  EXPECT_NE(resumed.out.find("DES_ES_MODEL=DIPOLE  continues from its restart file"), std::string::npos) << resumed.out;
  const std::string log = read_file(dipole / "BED.LOG");
  EXPECT_NE(log.find("RESTART_1 from t = 4.0000E-03 s, step 2"), std::string::npos) << log;
  EXPECT_NE(log.find("reached TSTOP"), std::string::npos) << log;
  EXPECT_TRUE(fs::exists(dipole / "batch_done.txt"));
  EXPECT_EQ(read_file(dipole / "BED_monitor.csv"), reference);  // as if never interrupted
  EXPECT_EQ(read_file(out / "DES_ES_MODEL=COULOMB" / "BED.LOG"), coulomb_log);  // not rerun
  const auto rows = read_csv(out / "comparison" / "summary.csv");
  ASSERT_EQ(rows.size(), 2u);
  for (const auto& row : rows) EXPECT_EQ(row.at("status"), "finished");
}

TEST(Batch, SigtermIsForwardedAndTheNextBatchContinues) {
  TempDir dir("batch_signal");
  dir.write("mfix.dat", kBed + "TSTOP = 0.1\n");  // 50 steps: long enough to be interrupted
  const std::vector<std::string> args = {"batch", "--vary", "DES_ES_MODEL=COULOMB,DIPOLE", "--jobs", "2",
                                         "--out", "cmp", "-l", "WARNING", "--no-plots"};
  const fs::path out = dir.path() / "cmp";
  const fs::path captured = dir.path() / "batch.out";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    if (::chdir(dir.path().c_str()) != 0) ::_exit(126);
    std::FILE* f = std::freopen(captured.c_str(), "w", stdout);
    if (!f || !std::freopen((captured.string() + ".err").c_str(), "w", stderr)) ::_exit(126);
    std::vector<std::string> argv_s = {TRIBOFIX_EXE};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv_c;
    for (auto& a : argv_s) argv_c.push_back(a.data());
    argv_c.push_back(nullptr);
    ::execv(TRIBOFIX_EXE, argv_c.data());
    ::_exit(127);
  }
  // Wait until both runs are stepping (a few monitor rows), then stop the batch.
  const auto rows_of = [&](const char* name) {
    return count(read_file(out / name / "BED_monitor.csv"), "\n");
  };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while ((rows_of("DES_ES_MODEL=COULOMB") < 3 || rows_of("DES_ES_MODEL=DIPOLE") < 3) &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ::kill(pid, SIGTERM);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM) << read_file(captured) << read_file(captured.string() + ".err");
  for (const char* name : {"DES_ES_MODEL=COULOMB", "DES_ES_MODEL=DIPOLE"}) {
    EXPECT_FALSE(fs::exists(out / name / "batch_done.txt")) << name;
    EXPECT_TRUE(fs::exists(out / name / "BED_RES.h5")) << name;
    EXPECT_NE(read_file(out / name / "BED.LOG").find("signal SIGTERM received"), std::string::npos) << name;
  }
  const auto stopped = read_csv(out / "comparison" / "summary.csv");
  ASSERT_EQ(stopped.size(), 2u);
  for (const auto& row : stopped) EXPECT_EQ(row.at("status"), "interrupted");

  // The same command again continues both from their restart files to TSTOP.
  const auto resumed = run_tribofix(dir.path(), args);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.out << resumed.err;
  for (const char* name : {"DES_ES_MODEL=COULOMB", "DES_ES_MODEL=DIPOLE"}) {
    const std::string log = read_file(out / name / "BED.LOG");
    EXPECT_NE(log.find("RESTART_1 from t = "), std::string::npos) << log;
    EXPECT_NE(log.find("reached TSTOP"), std::string::npos) << log;
  }
}

TEST(Batch, FailingScenarioIsReportedWhileTheOthersFinish) {
  TempDir dir("batch_fail");
  // A case hook (copied into every scenario folder) that fails the run when USR_C(1) > 0.5.
  dir.write("usr_fail.cpp", R"(#include "usr/tribofix_usr.h"
extern "C" void tfx_usr1(tfx_context* ctx) {
  double c = 0.0;
  if (tfx_usr_c(ctx, 1, &c) == TFX_OK && c > 0.5 && tfx_time(ctx) > 0.005) tfx_fail(ctx, "usr_fail: asked to fail");
}
)");
  dir.write("mfix.dat", kCase + "CALL_USR = .T.\n");
  const auto r = run_tribofix(dir.path(), {"batch", "--vary", "USR_C(1)=0.0,1.0,0.2", "--jobs", "2", "--out", "cmp",
                                           "-l", "WARNING", "--no-plots"});
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  const fs::path failed = dir.path() / "cmp" / "USR_C_1=1.0";
  EXPECT_TRUE(fs::exists(failed / "usr_fail.cpp"));
  EXPECT_NE(r.out.find("USR_C_1=1.0: failed (exit 1): see " + (failed / "batch.log").string()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("failed: USR_C_1=1.0"), std::string::npos) << r.out;
  EXPECT_NE(read_file(failed / "batch.log").find("usr_fail: asked to fail"), std::string::npos);
  EXPECT_FALSE(fs::exists(failed / "batch_done.txt"));
  const auto rows = read_csv(dir.path() / "cmp" / "comparison" / "summary.csv");
  ASSERT_EQ(rows.size(), 3u);
  std::map<std::string, std::string> status;
  for (const auto& row : rows) status[row.at("USR_C(1)")] = row.at("status");
  EXPECT_EQ(status["0.0"], "finished");
  EXPECT_EQ(status["1.0"], "failed");
  EXPECT_EQ(status["0.2"], "finished");  // started after the failure
  EXPECT_TRUE(fs::exists(dir.path() / "cmp" / "USR_C_1=0.2" / "batch_done.txt"));
}

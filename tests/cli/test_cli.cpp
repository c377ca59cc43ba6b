// The tribofix executable: --check, overrides, exit codes, run control, registry docs.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "cli_support.h"

namespace fs = std::filesystem;
using tribofix::testing::read_file;
using tribofix::testing::run_tribofix;
using tribofix::testing::TempDir;

namespace {
const std::string kCase =
    "RUN_NAME = 'cli'   ! upper-cased, as MFIX does\n"
    "RUN_TYPE = 'NEW'\n"
    "TSTOP = 0.05  DT = 1.0d-2\n"
    "USR_C(1:2) = 2.5 @(2*PI)\n";
}

TEST(Cli, CheckPrintsTheResolvedKeywordsWithSourcesAndDefaults) {
  TempDir dir("check");
  dir.write("mfix.dat", kCase);
  const auto r = run_tribofix(dir.path(), {"--check"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("RUN_NAME = 'CLI'"), std::string::npos) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(TSTOP = 0\.05 +! mfix\.dat:3)"))) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(USR_C\(2\) = 6\.28318530\d* +! mfix\.dat:4)"))) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(DT_FAC = 0\.9 +! default)"))) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(GRAVITY = 9\.80665 +! default)"))) << r.out;
  // --check does no work: no outputs.
  EXPECT_FALSE(fs::exists(dir.path() / "CLI.LOG"));
}

TEST(Cli, OverridesApplyAfterTheFile) {
  TempDir dir("override");
  dir.write("mfix.dat", kCase);
  const auto r = run_tribofix(dir.path(), {"--check", "DT=2.5E-3", "RUN_NAME=other", "USR_C(2)=1"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(DT = 0\.0025 +! <command line>:2)"))) << r.out;
  EXPECT_NE(r.out.find("RUN_NAME = 'OTHER'"), std::string::npos) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(USR_C\(2\) = 1\.0 +! <command line>:4)"))) << r.out;
}

TEST(Cli, BadOverrideIsReportedWithItsArgumentNumber) {
  TempDir dir("bad_override");
  dir.write("mfix.dat", kCase);
  const auto r = run_tribofix(dir.path(), {"--check", "DT=fast"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("<command line>:2: DT: expected a real number"), std::string::npos) << r.err;
}

TEST(Cli, DefaultInputIsMfixDatThenTheOnlyMfx) {
  TempDir dir("default_input");
  dir.write("case.mfx", "#!MFIX-GUI gui_version = 25.2.1\n" + kCase);
  const auto r = run_tribofix(dir.path(), {"--check"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("! case.mfx:"), std::string::npos) << r.out;
}

TEST(Cli, MissingInputFile) {
  TempDir dir("missing");
  const auto r = run_tribofix(dir.path(), {"-f", "nothere.dat", "--check"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("nothere.dat: cannot open the input file"), std::string::npos) << r.err;
  const auto none = run_tribofix(dir.path(), {"--check"});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("mfix.dat not found"), std::string::npos) << none.err;
}

TEST(Cli, UnknownOptionIsAUsageError) {
  TempDir dir("usage");
  const auto r = run_tribofix(dir.path(), {"--frobnicate"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown argument '--frobnicate'"), std::string::npos);
  EXPECT_NE(r.err.find("usage: tribofix"), std::string::npos);
}

TEST(Cli, VersionAndHelp) {
  TempDir dir("version");
  const auto v = run_tribofix(dir.path(), {"--version"});
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_EQ(v.out.rfind("tribofix ", 0), 0u);
  const auto h = run_tribofix(dir.path(), {"-h"});
  EXPECT_EQ(h.exit_code, 0);
  EXPECT_NE(h.out.find("KEY=VALUE"), std::string::npos);
}

TEST(Cli, RunWritesLogAndRestartAndRefusesToOverwrite) {
  TempDir dir("run");
  dir.write("mfix.dat", kCase);
  const auto first = run_tribofix(dir.path(), {"-l", "ERROR"});
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const std::string log = read_file(dir.path() / "CLI.LOG");
  EXPECT_NE(log.find("ended at t = 5.0000E-02 s after 5 steps: reached TSTOP"), std::string::npos) << log;
  EXPECT_TRUE(fs::exists(dir.path() / "CLI_RES.h5"));

  const auto second = run_tribofix(dir.path(), {});
  EXPECT_EQ(second.exit_code, 1);
  EXPECT_NE(second.err.find("Nothing was overwritten"), std::string::npos) << second.err;
  EXPECT_EQ(read_file(dir.path() / "CLI.LOG"), log);

  // RESTART_1 continues the same run to a later TSTOP and appends to its log.
  const auto more = run_tribofix(dir.path(), {"RUN_TYPE=RESTART_1", "TSTOP=0.1", "-l", "ERROR"});
  ASSERT_EQ(more.exit_code, 0) << more.err;
  const std::string appended = read_file(dir.path() / "CLI.LOG");
  EXPECT_EQ(appended.rfind(log, 0), 0u);  // the first run's log is kept in front
  EXPECT_NE(appended.find("after 10 steps"), std::string::npos) << appended;
}

TEST(Cli, ProgressLineOnStderr) {
  TempDir dir("progress");
  dir.write("mfix.dat", kCase + "PROGRESS_INTERVAL = 1.0E-9\n");
  const auto r = run_tribofix(dir.path(), {});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::regex_search(r.err, std::regex(R"(t = \S+ s  dt = \S+ s  \S+ steps/s  elapsed \d\d:\d\d:\d\d  ETA)")))
      << r.err;
}

TEST(Cli, CgsUnitsAreRefusedWithConversionAdvice) {
  TempDir dir("cgs");
  dir.write("mfix.dat", kCase + "UNITS = 'CGS'\n");
  const auto r = run_tribofix(dir.path(), {"--check"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("mfix.dat:5: UNITS: CGS units are not supported"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("9.80665"), std::string::npos);
}

TEST(Cli, KeywordsListsTheRegistry) {
  TempDir dir("keywords");
  const auto r = run_tribofix(dir.path(), {"--keywords"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("RUN_NAME"), std::string::npos);
  EXPECT_NE(r.out.find("DES_EN_INPUT"), std::string::npos);
}

TEST(Cli, RegistryDocsAreNotStale) {
  TempDir dir("docs");
  const auto r = run_tribofix(dir.path(), {"--keywords", "--format", "markdown"});
  ASSERT_EQ(r.exit_code, 0);
  const std::string committed = read_file(fs::path(TRIBOFIX_SOURCE_DIR) / "docs" / "keywords.md");
  EXPECT_TRUE(r.out == committed)
      << "docs/keywords.md is stale: run `cmake --build build --target docs` and commit the result";
}

TEST(Cli, EveryTutorialPassesCheck) {
  int checked = 0;
  for (const auto& entry : fs::recursive_directory_iterator(fs::path(TRIBOFIX_SOURCE_DIR) / "tutorials")) {
    if (entry.path().filename() != "mfix.dat") continue;
    const auto r = run_tribofix(entry.path().parent_path(), {"--check"});
    EXPECT_EQ(r.exit_code, 0) << entry.path() << "\n" << r.err;
    ++checked;
  }
  EXPECT_GE(checked, 1);
}

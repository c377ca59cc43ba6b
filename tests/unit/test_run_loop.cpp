// The run loop's call points, stop conditions and restart files, driven in-process.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "model/input/mfix_parser.h"
#include "model/run/module_table.h"
#include "model/run/restart_file.h"
#include "model/run/run_loop.h"
#include "model/run/run_validation.h"

namespace fs = std::filesystem;
using namespace tribofix;

namespace {

struct Calls {
  int usr0 = 0, usr1 = 0, usr2 = 0, usr3 = 0;
  std::vector<int> iterations_seen;
  double last_time = -1.0;
};

class CountingModule final : public usr::Module {
 public:
  explicit CountingModule(Calls& calls) : calls_(calls) {}
  void usr0(tfx_context*) override { ++calls_.usr0; }
  void usr1(tfx_context* ctx) override {
    ++calls_.usr1;
    calls_.last_time = tfx_time(ctx);
  }
  void usr2(tfx_context* ctx) override {
    ++calls_.usr2;
    calls_.iterations_seen.push_back(tfx_outer_iteration(ctx));
  }
  void usr3(tfx_context*) override { ++calls_.usr3; }

 private:
  Calls& calls_;
};

// Converges on its third outer iteration of every step.
class ThreeIterationStage final : public run::StepStage {
 public:
  const char* name() const override { return "test stage"; }
  bool iterates() const override { return true; }
  run::IterationResult iterate(tfx_context* ctx) override {
    return tfx_outer_iteration(ctx) == 3 ? run::IterationResult::Converged : run::IterationResult::NotConverged;
  }
};

class RunLoop : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("tribofix_runloop_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  int run(const std::string& text, Calls& calls, std::vector<std::unique_ptr<run::StepStage>> stages = {}) {
    registry_ = run::build_registry();
    input::Deck deck(registry_);
    input::Diagnostics diagnostics;
    input::parse_mfix_text(text, "mfix.dat", deck, diagnostics);
    EXPECT_FALSE(diagnostics.has_errors());
    run::RunOptions options;
    options.input_file = dir_ / "mfix.dat";
    options.run_dir = dir_;
    options.console_level = run::LogLevel::Error;
    std::vector<std::unique_ptr<usr::Module>> modules;
    modules.push_back(std::make_unique<CountingModule>(calls));
    return run::run_simulation(deck, options, std::move(stages), std::move(modules));
  }

  fs::path dir_;
  input::KeywordRegistry registry_;
};

const std::string kCase = "RUN_NAME = 'LOOP'\nRUN_TYPE = 'NEW'\nTIME = 0.0\nTSTOP = 1.0\nDT = 0.1\n";

}  // namespace

TEST_F(RunLoop, CallsUsrHooksAtMfixCallPoints) {
  Calls calls;
  EXPECT_EQ(run(kCase, calls), 0);
  EXPECT_EQ(calls.usr0, 1);
  EXPECT_EQ(calls.usr1, 10);  // once per step: TSTOP / DT
  EXPECT_EQ(calls.usr2, 0);   // no iterating stage, no outer iterations
  EXPECT_EQ(calls.usr3, 1);
  EXPECT_NEAR(calls.last_time, 0.9, 1e-12);  // usr1 runs at the start of the last step
  const run::RunState state = run::read_restart(dir_ / "LOOP_RES.h5");
  EXPECT_EQ(state.nstep, 10);
  EXPECT_NEAR(state.time, 1.0, 1e-12);
  EXPECT_TRUE(fs::exists(dir_ / "LOOP.LOG"));
}

TEST_F(RunLoop, Usr2IsCalledBeforeEveryOuterIteration) {
  Calls calls;
  std::vector<std::unique_ptr<run::StepStage>> stages;
  stages.push_back(std::make_unique<ThreeIterationStage>());
  EXPECT_EQ(run(kCase, calls, std::move(stages)), 0);
  EXPECT_EQ(calls.usr2, 30);
  ASSERT_GE(calls.iterations_seen.size(), 3u);
  EXPECT_EQ(calls.iterations_seen[0], 1);
  EXPECT_EQ(calls.iterations_seen[2], 3);
}

TEST_F(RunLoop, LastStepLandsOnTstop) {
  Calls calls;
  EXPECT_EQ(run("RUN_NAME = 'LOOP'\nRUN_TYPE = 'NEW'\nTSTOP = 1.0\nDT = 0.3\n", calls), 0);
  EXPECT_EQ(calls.usr1, 4);  // 0.3 0.3 0.3 0.1
  EXPECT_DOUBLE_EQ(run::read_restart(dir_ / "LOOP_RES.h5").time, 1.0);
  EXPECT_DOUBLE_EQ(run::read_restart(dir_ / "LOOP_RES.h5").dt, 0.3);  // the nominal DT is kept
}

TEST_F(RunLoop, StopFileEndsTheRunAfterTheCurrentStep) {
  std::ofstream(dir_ / run::kStopFileName).put('\n');
  Calls calls;
  EXPECT_EQ(run(kCase, calls), 0);
  EXPECT_EQ(calls.usr1, 1);
  EXPECT_EQ(calls.usr3, 1);
  EXPECT_FALSE(fs::exists(dir_ / run::kStopFileName));
  EXPECT_EQ(run::read_restart(dir_ / "LOOP_RES.h5").nstep, 1);
}

TEST_F(RunLoop, MaxStepsStopsCleanly) {
  Calls calls;
  EXPECT_EQ(run(kCase + "MAX_STEPS = 3\n", calls), 0);
  EXPECT_EQ(calls.usr1, 3);
  EXPECT_EQ(run::read_restart(dir_ / "LOOP_RES.h5").nstep, 3);
}

TEST_F(RunLoop, WallClockLimitStopsCleanly) {
  Calls calls;
  // A budget of one microsecond: the run stops after its first step, with a restart.
  EXPECT_EQ(run(kCase + "CHK_BATCHQ_END = .T.\nBATCH_WALLCLOCK = 1.0E-6\nTERM_BUFFER = 0.0\n", calls), 0);
  EXPECT_LT(calls.usr1, 10);
  EXPECT_TRUE(fs::exists(dir_ / "LOOP_RES.h5"));
}

TEST_F(RunLoop, NewRunRefusesToOverwriteAPreviousRun) {
  Calls first;
  ASSERT_EQ(run(kCase, first), 0);
  const auto log_size = fs::file_size(dir_ / "LOOP.LOG");
  Calls second;
  EXPECT_EQ(run(kCase, second), 1);
  EXPECT_EQ(second.usr0, 0);
  EXPECT_EQ(fs::file_size(dir_ / "LOOP.LOG"), log_size);
}

TEST_F(RunLoop, Restart1ContinuesWhereTheRunStopped) {
  Calls first;
  ASSERT_EQ(run("RUN_NAME = 'LOOP'\nRUN_TYPE = 'NEW'\nTSTOP = 0.5\nDT = 0.1\n", first), 0);
  Calls second;
  ASSERT_EQ(run("RUN_NAME = 'LOOP'\nRUN_TYPE = 'RESTART_1'\nTSTOP = 1.0\nDT = 0.1\n", second), 0);
  EXPECT_EQ(second.usr1, 5);
  EXPECT_NEAR(second.last_time, 0.9, 1e-12);
  EXPECT_EQ(run::read_restart(dir_ / "LOOP_RES.h5").nstep, 10);
}

TEST_F(RunLoop, Restart1WithoutARestartFileStops) {
  Calls calls;
  EXPECT_EQ(run("RUN_NAME = 'LOOP'\nRUN_TYPE = 'RESTART_1'\nTSTOP = 1.0\nDT = 0.1\n", calls), 1);
  EXPECT_EQ(calls.usr0, 0);
}

TEST_F(RunLoop, PeriodicRestartsAreWrittenAtomically) {
  Calls calls;
  EXPECT_EQ(run(kCase + "RES_DT = 0.25\n", calls), 0);
  for (const auto& entry : fs::directory_iterator(dir_))
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();
}

TEST(RestartFile, RoundTripAndRejectsGarbage) {
  const fs::path dir = fs::temp_directory_path() / ("tribofix_restart_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "R_RES.h5";
  run::write_restart(file, {1.25, 1e-3, 1250}, "R");
  const run::RunState state = run::read_restart(file);
  EXPECT_DOUBLE_EQ(state.time, 1.25);
  EXPECT_DOUBLE_EQ(state.dt, 1e-3);
  EXPECT_EQ(state.nstep, 1250);
  std::ofstream(dir / "bad_RES.h5") << "not hdf5";
  EXPECT_THROW(run::read_restart(dir / "bad_RES.h5"), run::RestartError);
  EXPECT_THROW(run::read_restart(dir / "missing_RES.h5"), run::RestartError);
  fs::remove_all(dir);
}

TEST(Gravity, EachComponentResolvedAsMfixDoes) {
  const input::KeywordRegistry registry = run::build_registry();
  const auto gravity = [&](const std::string& text) {
    input::Deck deck(registry);
    input::Diagnostics diagnostics;
    input::parse_mfix_text(text, "mfix.dat", deck, diagnostics);
    return run::gravity_vector(deck);
  };
  EXPECT_EQ(gravity(""), (std::array<double, 3>{0.0, -9.80665, 0.0}));
  EXPECT_EQ(gravity("GRAVITY = 9.81\n"), (std::array<double, 3>{0.0, -9.81, 0.0}));
  EXPECT_EQ(gravity("GRAVITY_Y = 0.0 GRAVITY_X = -1.0\n"), (std::array<double, 3>{-1.0, 0.0, 0.0}));
  EXPECT_EQ(gravity("GRAVITY_Z = -2.0\n"), (std::array<double, 3>{0.0, -9.80665, -2.0}));  // MFIX's rule
}

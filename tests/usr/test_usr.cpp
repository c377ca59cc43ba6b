// The usr door end to end: case plugins in C++ and Fortran built by the plugin builder and run by
// the real executable, plus the builder's and loader's refusals.
//
// Every test works in a fresh temporary folder whose name contains a space, because users' case
// paths do and the builder must never go through a shell. Folders of failed tests are kept (the
// path is printed) so that usr_build.log can be read.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "model/run/plugin_builder.h"
#include "model/run/plugin_loader.h"
#include "tribofix/build_config.h"
#include "usr/tribofix_usr.h"

namespace fs = std::filesystem;
using tribofix::run::build_case_plugin;
using tribofix::run::find_usr_sources;
using tribofix::run::Plugin;
using tribofix::run::PluginError;

namespace {

const fs::path kSourceDir = TRIBOFIX_SOURCE_DIR;
const fs::path kExe = TRIBOFIX_EXE;
constexpr bool kFortran = tribofix::build_config::kHaveFortran;

// ---- helpers ----

class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "tribofix usr test XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    if (::testing::Test::HasFailure()) {
      std::fprintf(stderr, "kept test folder: %s\n", path_.c_str());
      return;
    }
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

struct Ran {
  int status = -1;  // exit code, or 128 + signal
  std::string output;
};

// Runs argv in cwd without a shell, stdout and stderr captured together.
Ran run(const std::vector<std::string>& argv, const fs::path& cwd) {
  std::array<int, 2> pipe_fds{};
  if (::pipe(pipe_fds.data()) != 0) return {};
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(pipe_fds[1], 1);
    ::dup2(pipe_fds[1], 2);
    ::close(pipe_fds[0]);
    ::close(pipe_fds[1]);
    if (::chdir(cwd.c_str()) != 0) ::_exit(126);
    std::vector<std::string> args = argv;
    std::vector<char*> cargs;
    for (std::string& a : args) cargs.push_back(a.data());
    cargs.push_back(nullptr);
    ::execv(cargs[0], cargs.data());
    ::_exit(127);
  }
  ::close(pipe_fds[1]);
  Ran ran;
  std::array<char, 4096> buf{};
  for (;;) {
    const ssize_t n = ::read(pipe_fds[0], buf.data(), buf.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    ran.output.append(buf.data(), static_cast<std::size_t>(n));
  }
  ::close(pipe_fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  ran.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return ran;
}

Ran run_tribofix(const fs::path& dir) { return run({kExe.string(), "-f", "mfix.dat"}, dir); }

void copy_files(const fs::path& from, const fs::path& to) {
  for (const fs::directory_entry& e : fs::directory_iterator(from)) {
    if (e.is_regular_file()) fs::copy_file(e.path(), to / e.path().filename());
  }
}

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::trunc);
  out << text;
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::vector<std::string>> read_tokens(const fs::path& file) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    std::istringstream ls(line);
    std::vector<std::string> tokens;
    for (std::string t; ls >> t;) tokens.push_back(t);
    rows.push_back(tokens);
  }
  return rows;
}

double num(const std::string& s) { return std::strtod(s.c_str(), nullptr); }
long inum(const std::string& s) { return std::strtol(s.c_str(), nullptr, 10); }

void set_run_name(const fs::path& mfix_dat, const std::string& name) {
  std::string text = read_text(mfix_dat);
  const std::string from = "RUN_NAME = 'PROBE'";
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, from.size(), "RUN_NAME = '" + name + "'");
  write_text(mfix_dat, text);
}

// What tests/usr/{cpp,fortran}_plugin/usr_probe.* write for their mfix.dat (USR_C(1) = 2.5,
// TSTOP = 1.0, DT = 0.1): usr0's values, then one line per usr1 call, then usr3's totals.
void expect_probe(const fs::path& probe, const std::string& run_name) {
  constexpr double kUsrC1 = 2.5, kDt = 0.1, kTstop = 1.0;
  constexpr long kSteps = 10;  // TSTOP / DT
  const auto rows = read_tokens(probe);
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(5 + kSteps + 1)) << read_text(probe);

  // usr0: USR_C(1) by tfx_usr_c and by tfx_keyword_real, their statuses, USR_C(2), USR_C(501).
  ASSERT_EQ(rows[0].size(), 7U);
  EXPECT_EQ(rows[0][0], "usr0");
  EXPECT_EQ(num(rows[0][1]), kUsrC1);
  EXPECT_EQ(num(rows[0][2]), kUsrC1);
  EXPECT_EQ(inum(rows[0][3]), TFX_OK);
  EXPECT_EQ(inum(rows[0][4]), TFX_OK);
  EXPECT_EQ(inum(rows[0][5]), TFX_UNDEFINED);
  EXPECT_EQ(inum(rows[0][6]), TFX_UNKNOWN);
  EXPECT_EQ(rows[1], (std::vector<std::string>{"abi", std::to_string(TFX_ABI_VERSION)}));
  EXPECT_EQ(rows[2], (std::vector<std::string>{"run", run_name}));
  EXPECT_EQ(rows[3], (std::vector<std::string>{"name", "amplitude", "0"}));
  // CALL_USR (logical), NLOG (integer, default 25) and their statuses.
  EXPECT_EQ(rows[4], (std::vector<std::string>{"keys", "1", "25", "0", "0"}));

  // usr1 at the start of every step: call count, steps taken so far, time, dt.
  for (long i = 1; i <= kSteps; ++i) {
    const auto& r = rows[static_cast<std::size_t>(4 + i)];
    ASSERT_EQ(r.size(), 5U);
    EXPECT_EQ(r[0], "usr1");
    EXPECT_EQ(inum(r[1]), i);
    EXPECT_EQ(inum(r[2]), i - 1) << "tfx_nstep in usr1 of step " << i;
    EXPECT_NEAR(num(r[3]), static_cast<double>(i - 1) * kDt, 1e-12) << "tfx_time in usr1 of step " << i;
    EXPECT_NEAR(num(r[4]), kDt, 1e-15);
  }
  // usr3 once after the loop: total usr1 calls, steps, final time.
  const auto& last = rows.back();
  ASSERT_EQ(last.size(), 4U);
  EXPECT_EQ(last[0], "usr3");
  EXPECT_EQ(inum(last[1]), kSteps);
  EXPECT_EQ(inum(last[2]), kSteps);
  EXPECT_NEAR(num(last[3]), kTstop, 1e-9);
}

fs::file_time_type mtime(const fs::path& p) { return fs::last_write_time(p); }

// Runs the probe plugin of `plugin_folder` twice in one case folder: the first run builds the
// library, the second (new RUN_NAME: RUN_TYPE = 'NEW' keeps the first run's outputs) reuses it.
void run_probe_case(const std::string& plugin_folder) {
  TempDir dir;
  copy_files(kSourceDir / "tests" / "usr" / plugin_folder, dir.path());

  const Ran first = run_tribofix(dir.path());
  ASSERT_EQ(first.status, 0) << first.output << read_text(dir.path() / "usr_build.log");
  const fs::path library = dir.path() / "libtribofix_usr.so";
  ASSERT_TRUE(fs::exists(library));
  EXPECT_TRUE(fs::exists(dir.path() / "usr_build.log"));
  expect_probe(dir.path() / "probe.txt", "PROBE");

  const auto built_at = mtime(library);
  const auto logged_at = mtime(dir.path() / "usr_build.log");
  fs::remove(dir.path() / "probe.txt");
  set_run_name(dir.path() / "mfix.dat", "PROBE2");
  const auto t0 = std::chrono::steady_clock::now();
  const Ran second = run_tribofix(dir.path());
  const auto seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(second.status, 0) << second.output;
  EXPECT_EQ(mtime(library), built_at) << "the second run rebuilt the library";
  EXPECT_EQ(mtime(dir.path() / "usr_build.log"), logged_at) << "the second run ran a compiler";
  expect_probe(dir.path() / "probe.txt", "PROBE2");
  std::printf("second run (no rebuild) took %.2f s\n", seconds);
}

// A shared object compiled by hand (not by the plugin builder), for the loader's refusals.
fs::path hand_built_library(const fs::path& dir, const std::string& name, const std::string& code) {
  const fs::path source = dir / (name + ".cpp");
  const fs::path library = dir / ("lib" + name + ".so");
  write_text(source, code);
  const Ran r = run({tribofix::build_config::kCxxCompiler, "-std=c++20", "-shared", "-fPIC", "-I",
                     kSourceDir.string(), "-o", library.string(), source.string()},
                    dir);
  EXPECT_EQ(r.status, 0) << r.output;
  return library;
}

std::string load_error(const fs::path& library) {
  try {
    Plugin::load(library);
  } catch (const PluginError& e) {
    return e.what();
  }
  return "";
}

// An edit after the build. The pause makes the new mtime strictly later than the library's even
// on file systems whose timestamps advance in clock ticks.
void append_later(const fs::path& file, const std::string& text) {
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  std::ofstream(file, std::ios::app) << text;
}

const char* const kBrokenCpp =
    "#include \"usr/tribofix_usr.h\"\n"
    "extern \"C\" void tfx_usr1(tfx_context* ctx) {\n"
    "  double t = tfx_time(ctx)\n"  // missing semicolon
    "  (void)t;\n"
    "}\n";

const char* const kBrokenF90 =
    "subroutine broken(ctx) bind(C, name=\"tfx_usr1\")\n"
    "  use tribofix_usr\n"
    "  type(c_ptr), value :: ctx\n"
    "  real(c_double) :: t\n"
    "  t = tfx_time(ctx) +\n"
    "end subroutine broken\n";

}  // namespace

// ---- the real executable ----

TEST(UsrRun, CppPluginHooksSeeTheRunAndSecondRunRebuildsNothing) { run_probe_case("cpp_plugin"); }

TEST(UsrRun, FortranPluginHooksSeeTheRunAndSecondRunRebuildsNothing) {
  if (!kFortran) GTEST_SKIP() << "TriboFIX was configured without a Fortran compiler";
  run_probe_case("fortran_plugin");
}

// A case plugin's tfx_usr_contact_des sees each bounce as BEGIN, ONGOING..., END on the floor
// (wall 3, y-: MFIX's default gravity is along -y), with max_overlap growing as the overlap does.
void run_contact_case(const std::string& plugin_folder) {
  TempDir dir;
  copy_files(kSourceDir / "tests" / "usr" / plugin_folder, dir.path());
  const Ran ran = run_tribofix(dir.path());
  ASSERT_EQ(ran.status, 0) << ran.output << read_text(dir.path() / "usr_build.log");
  std::istringstream in(read_text(dir.path() / "contacts.txt"));
  int kind = 0, wall = 0;
  long long i_id = 0, j_id = 0;
  double overlap = 0, max_overlap = 0, previous = 0;
  int bounces = 0, state = TFX_CONTACT_END;
  double running_max = 0.0;
  while (in >> kind >> wall >> i_id >> j_id >> overlap >> max_overlap >> previous) {
    EXPECT_EQ(wall, 3);
    EXPECT_EQ(i_id, 1);
    EXPECT_EQ(j_id, -3);
    if (kind == TFX_CONTACT_BEGIN) {
      EXPECT_EQ(state, TFX_CONTACT_END) << "a contact began twice";
      EXPECT_EQ(previous, 0.0);
      running_max = 0.0;
    } else {
      EXPECT_NE(state, TFX_CONTACT_END) << "an event outside a contact";
      EXPECT_EQ(previous, running_max);
    }
    if (kind == TFX_CONTACT_END) {
      ++bounces;
      EXPECT_EQ(max_overlap, running_max);
    } else {
      EXPECT_GT(overlap, 0.0);
      running_max = std::max(running_max, overlap);
      EXPECT_EQ(max_overlap, running_max);
    }
    state = kind;
  }
  EXPECT_GE(bounces, 3) << read_text(dir.path() / "contacts.txt");
}

TEST(UsrRun, CppPluginReceivesContactEvents) { run_contact_case("contact_plugin"); }

TEST(UsrRun, FortranPluginReceivesContactEvents) {
  if (!kFortran) GTEST_SKIP() << "TriboFIX was configured without a Fortran compiler";
  run_contact_case("contact_plugin_fortran");
}

TEST(UsrRun, CompileErrorStopsTheRunAndNamesTheSource) {
  TempDir dir;
  fs::copy_file(kSourceDir / "tests" / "usr" / "cpp_plugin" / "mfix.dat", dir.path() / "mfix.dat");
  write_text(dir.path() / "usr_broken.cpp", kBrokenCpp);
  const Ran r = run_tribofix(dir.path());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("usr_broken.cpp"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir.path() / "libtribofix_usr.so"));
  EXPECT_FALSE(fs::exists(dir.path() / "probe.txt"));
}

TEST(UsrRun, FortranCompileErrorStopsTheRunAndNamesTheSource) {
  if (!kFortran) GTEST_SKIP() << "TriboFIX was configured without a Fortran compiler";
  TempDir dir;
  fs::copy_file(kSourceDir / "tests" / "usr" / "fortran_plugin" / "mfix.dat", dir.path() / "mfix.dat");
  write_text(dir.path() / "usr_broken.f90", kBrokenF90);
  const Ran r = run_tribofix(dir.path());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("usr_broken.f90"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir.path() / "libtribofix_usr.so"));
}

// The tutorial is a test too: its README promises what it prints.
void run_tutorial(const fs::path& folder, const std::string& run_name) {
  TempDir dir;
  copy_files(folder, dir.path());
  const Ran r = run_tribofix(dir.path());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(read_text(dir.path() / (run_name + ".LOG")).find("analytic"), std::string::npos);
  // usr_trace.csv: header, t = 0, then one row per step (TSTOP / DT = 100).
  std::ifstream csv(dir.path() / "usr_trace.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "time,x");
  std::vector<std::array<double, 2>> rows;
  for (std::string line; std::getline(csv, line);) {
    const auto comma = line.find(',');
    ASSERT_NE(comma, std::string::npos) << line;
    rows.push_back({num(line.substr(0, comma)), num(line.substr(comma + 1))});
  }
  ASSERT_EQ(rows.size(), 101U);
  EXPECT_EQ(rows.front()[0], 0.0);
  EXPECT_EQ(rows.front()[1], 0.0);
  for (const auto& row : rows) EXPECT_NEAR(row[1], 2.5 * std::sin(row[0]), 1e-9) << "t = " << row[0];
  EXPECT_NEAR(rows.back()[0], 1.0, 1e-9);
}

TEST(UsrRun, TutorialCpp) { run_tutorial(kSourceDir / "tutorials" / "usr_hooks", "USR_HOOKS"); }

TEST(UsrRun, TutorialFortran) {
  if (!kFortran) GTEST_SKIP() << "TriboFIX was configured without a Fortran compiler";
  run_tutorial(kSourceDir / "tutorials" / "usr_hooks" / "fortran", "USR_HOOKS_F");
}

// ---- the builder ----

TEST(PluginBuilder, FindsOnlyUsrSourcesOfTheFolderItself) {
  TempDir dir;
  for (const char* f : {"usr_b.c", "usr_a.cpp", "usr_c.f90", "usr_d.F90", "other.cpp", "usr_e.txt",
                        "usr_f.cpp~", "usr.cpp"}) {
    write_text(dir.path() / f, "");
  }
  fs::create_directory(dir.path() / "sub");
  write_text(dir.path() / "sub" / "usr_g.cpp", "");
  const std::vector<fs::path> expected = {dir.path() / "usr_a.cpp", dir.path() / "usr_b.c",
                                          dir.path() / "usr_c.f90", dir.path() / "usr_d.F90"};
  EXPECT_EQ(find_usr_sources(dir.path()), expected);
}

TEST(PluginBuilder, NoSourcesIsAnErrorThatSaysWhere) {
  TempDir dir;
  write_text(dir.path() / "mfix.dat", "");
  try {
    build_case_plugin(dir.path(), dir.path());
    FAIL() << "no exception";
  } catch (const PluginError& e) {
    EXPECT_EQ(std::string(e.what()),
              "CALL_USR = .T. but no usr_*.cpp, usr_*.c or usr_*.f90 in " + dir.path().string());
  }
}

TEST(PluginBuilder, RebuildsOnlyWhenSomethingChanged) {
  TempDir dir;
  const fs::path run_dir = dir.path() / "run folder";
  fs::copy_file(kSourceDir / "tests" / "usr" / "cpp_plugin" / "usr_probe.cpp", dir.path() / "usr_probe.cpp");

  const auto first = build_case_plugin(dir.path(), run_dir);  // creates the run folder
  EXPECT_TRUE(first.rebuilt);
  EXPECT_EQ(first.library, run_dir / "libtribofix_usr.so");
  EXPECT_EQ(first.sources, std::vector<fs::path>{dir.path() / "usr_probe.cpp"});
  ASSERT_TRUE(fs::exists(first.library));
  const auto t1 = mtime(first.library);

  const auto second = build_case_plugin(dir.path(), run_dir);
  EXPECT_FALSE(second.rebuilt);
  EXPECT_EQ(mtime(first.library), t1);

  append_later(dir.path() / "usr_probe.cpp", "// edited\n");
  EXPECT_TRUE(build_case_plugin(dir.path(), run_dir).rebuilt);
  EXPECT_FALSE(build_case_plugin(dir.path(), run_dir).rebuilt);

  write_text(dir.path() / "usr_extra.c", "int usr_extra_value(void) { return 1; }\n");  // new source
  const auto with_extra = build_case_plugin(dir.path(), run_dir);
  EXPECT_TRUE(with_extra.rebuilt);
  EXPECT_EQ(with_extra.sources.size(), 2U);

  // A removed source leaves every mtime older than the library: the manifest catches it.
  fs::remove(dir.path() / "usr_extra.c");
  EXPECT_TRUE(build_case_plugin(dir.path(), run_dir).rebuilt);

  append_later(dir.path() / "usr_params.h", "#define X 1\n");  // a case header is a dependency
  EXPECT_TRUE(build_case_plugin(dir.path(), run_dir).rebuilt);
  EXPECT_FALSE(build_case_plugin(dir.path(), run_dir).rebuilt);

  EXPECT_TRUE(build_case_plugin(dir.path(), run_dir, /*force=*/true).rebuilt);

  // Nothing but the library, the log, the lock and the manifest is left in the run folder.
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(run_dir)) left.push_back(e.path().filename().string());
  std::sort(left.begin(), left.end());
  EXPECT_EQ(left, (std::vector<std::string>{".usr_build.lock", ".usr_build.manifest",
                                            "libtribofix_usr.so", "usr_build.log"}));

  const Plugin plugin = Plugin::load(first.library);
  EXPECT_EQ(plugin.hook_names(), (std::vector<std::string>{"usr0", "usr1", "usr3"}));
  EXPECT_NE(plugin.hooks().usr1, nullptr);
  EXPECT_EQ(plugin.hooks().usr2, nullptr);
  EXPECT_EQ(plugin.path(), first.library);
}

TEST(PluginBuilder, CompileErrorMessageNamesTheFileAndQuotesTheCompiler) {
  TempDir dir;
  write_text(dir.path() / "usr_broken.cpp", kBrokenCpp);
  try {
    build_case_plugin(dir.path(), dir.path());
    FAIL() << "no exception";
  } catch (const PluginError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find((dir.path() / "usr_broken.cpp").string()), std::string::npos) << what;
    EXPECT_NE(what.find("error"), std::string::npos) << what;
    EXPECT_NE(what.find("usr_build.log"), std::string::npos) << what;
  }
  EXPECT_FALSE(fs::exists(dir.path() / "libtribofix_usr.so"));
  EXPECT_NE(read_text(dir.path() / "usr_build.log").find("usr_broken.cpp"), std::string::npos);
}

TEST(PluginBuilder, FortranWithoutFortranCompilerIsAClearError) {
  if (kFortran) GTEST_SKIP() << "this build has Fortran; the refusal applies to builds without it";
  TempDir dir;
  write_text(dir.path() / "usr_hooks.f90", "");
  try {
    build_case_plugin(dir.path(), dir.path());
    FAIL() << "no exception";
  } catch (const PluginError& e) {
    EXPECT_NE(std::string(e.what()).find("without a Fortran compiler"), std::string::npos) << e.what();
  }
}

TEST(PluginBuilder, ConcurrentBuildersShareOneBuild) {
  TempDir dir;
  fs::copy_file(kSourceDir / "tests" / "usr" / "cpp_plugin" / "usr_probe.cpp", dir.path() / "usr_probe.cpp");
  constexpr int kProcesses = 4;
  std::vector<pid_t> children;
  for (int i = 0; i < kProcesses; ++i) {
    const pid_t pid = ::fork();
    if (pid == 0) {
      // 0 = built it, 1 = found it built, 2 = failed; _exit skips gtest's atexit machinery.
      try {
        ::_exit(build_case_plugin(dir.path(), dir.path()).rebuilt ? 0 : 1);
      } catch (...) {
        ::_exit(2);
      }
    }
    children.push_back(pid);
  }
  int built = 0, reused = 0;
  for (const pid_t pid : children) {
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status));
    ASSERT_NE(WEXITSTATUS(status), 2);
    (WEXITSTATUS(status) == 0 ? built : reused) += 1;
  }
  EXPECT_EQ(built, 1);
  EXPECT_EQ(reused, kProcesses - 1);
  EXPECT_EQ(Plugin::load(dir.path() / "libtribofix_usr.so").hook_names().size(), 3U);
}

// ---- the loader ----

TEST(PluginLoader, RefusesALibraryWithoutTheAbiStamp) {
  TempDir dir;
  const fs::path lib = hand_built_library(dir.path(), "nostamp",
                                          "#include \"usr/tribofix_usr.h\"\n"
                                          "extern \"C\" void tfx_usr1(tfx_context*) {}\n");
  const std::string what = load_error(lib);
  EXPECT_NE(what.find("no ABI stamp"), std::string::npos) << what;
  EXPECT_NE(what.find("tfx_plugin_abi_version"), std::string::npos) << what;
}

TEST(PluginLoader, RefusesAnotherAbiVersion) {
  TempDir dir;
  const fs::path lib = hand_built_library(dir.path(), "oldabi",
                                          "#include \"usr/tribofix_usr.h\"\n"
                                          "extern \"C\" int tfx_plugin_abi_version(void) { return TFX_ABI_VERSION + 1; }\n"
                                          "extern \"C\" void tfx_usr1(tfx_context*) {}\n");
  const std::string what = load_error(lib);
  EXPECT_NE(what.find("ABI version " + std::to_string(TFX_ABI_VERSION + 1)), std::string::npos) << what;
}

TEST(PluginLoader, NamesAMisspelledAccessor) {
  TempDir dir;
  write_text(dir.path() / "usr_typo.cpp",
             "#include \"usr/tribofix_usr.h\"\n"
             "extern \"C\" double tfx_tiem(const tfx_context*);\n"
             "extern \"C\" void tfx_usr1(tfx_context* ctx) { (void)tfx_tiem(ctx); }\n");
  const auto build = build_case_plugin(dir.path(), dir.path());  // links: accessors resolve late
  const std::string what = load_error(build.library);
  EXPECT_NE(what.find("undefined symbol: tfx_tiem"), std::string::npos) << what;
}

TEST(PluginLoader, RefusesALibraryWithoutHooks) {
  TempDir dir;
  write_text(dir.path() / "usr_mangled.cpp",
             "#include \"usr/tribofix_usr.h\"\n"
             "void tfx_usr1(tfx_context*) {}  // no extern \"C\": a mangled name\n");
  const auto build = build_case_plugin(dir.path(), dir.path());
  const std::string what = load_error(build.library);
  EXPECT_NE(what.find("extern \"C\""), std::string::npos) << what;
}

TEST(PluginLoader, MissingFileIsAPluginError) {
  EXPECT_NE(load_error("/nonexistent/libtribofix_usr.so").find("does not exist"), std::string::npos);
}

TEST(PluginLoader, PluginIsMovable) {
  TempDir dir;
  fs::copy_file(kSourceDir / "tests" / "usr" / "cpp_plugin" / "usr_probe.cpp", dir.path() / "usr_probe.cpp");
  Plugin a = Plugin::load(build_case_plugin(dir.path(), dir.path()).library);
  Plugin b = std::move(a);
  EXPECT_EQ(b.hook_names().size(), 3U);
  EXPECT_EQ(b.path(), dir.path() / "libtribofix_usr.so");
}

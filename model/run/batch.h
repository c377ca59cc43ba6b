// `tribofix batch`: one command for scenario comparisons (issue 6 items 3 and 4).
//
//   tribofix batch [-f FILE] --vary KEY=v1,v2[,...] [--vary KEY2=...] [--jobs N] [--out DIR]
//                  [--check] [-l LEVEL] [KEY=VALUE ...]
//
// The cross product of the --vary lists gives the scenarios. Every scenario's deck (the file,
// then the common KEY=VALUE overrides, then the scenario's values) is validated before anything
// runs. Each scenario runs in its own folder DIR/<name>/ (a copy of the case files plus a
// manifest of what it was made from) as a child process of this tribofix, up to N at a time.
// Finished scenarios (marker batch_done.txt) are not rerun, interrupted ones continue from their
// restart file with RUN_TYPE = 'RESTART_1', and a folder made from another mfix.dat or other
// values is refused. SIGINT / SIGTERM are forwarded to the runs (they write their restart and
// stop). At the end DIR/comparison/summary.csv is written and scripts/compare_scenarios.py draws
// one PNG per monitor column.
//
// batch.cpp: command line, plan, validation, folders and manifests, summary;
// batch_exec.cpp: child processes (fork/exec, logs, signals, locks).
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tribofix::run {

// argv[1] is "batch". Exit codes: 0 every scenario finished, 1 bad input or a scenario failed or
// did not reach TSTOP, 2 bad command line, 128 + signal number when interrupted.
int batch_main(int argc, char** argv);

namespace batch {

// Splits the value list of one --vary at top-level commas (not inside quotes or parentheses):
// "1.0,@(2*PI),'a,b'" -> {"1.0", "@(2*PI)", "'a,b'"}. Values are trimmed; an empty value is kept
// (empty string) so that the caller can report it.
std::vector<std::string> split_values(std::string_view list);

// A folder-name-safe form of KEY=VALUE: letters, digits and . _ - = + kept, quotes dropped,
// anything else becomes '_' ("USR_C(2)='a b'" -> "USR_C_2=a_b").
std::string sanitize(std::string_view text);

// 64-bit FNV-1a of a file's bytes, as 16 hex digits; nullopt when it cannot be read.
std::optional<std::string> file_hash(const std::filesystem::path& file);
std::string text_hash(std::string_view text);

// One numeric monitor column of a run: its final value and its time average over the second
// half of the run (trapezoidal, between the middle and the last time of the monitor).
struct ColumnStats {
  std::string name;
  std::optional<double> final_value;
  std::optional<double> second_half_mean;
};
// Reads RUN_NAME_monitor.csv (first column time). Columns with a non-numeric entry are left out;
// empty fields are missing values. Empty when the file does not exist or has no rows.
std::vector<ColumnStats> monitor_stats(const std::filesystem::path& monitor_csv);

// ---- child processes (batch_exec.cpp) ----

// What one child run needs: folder, argv (argv[0] is the executable), the log it appends to, and
// the lock it holds while it runs (an flock'ed fd the child inherits, so an orphaned run keeps
// its scenario locked).
struct ChildSpec {
  std::filesystem::path dir;
  std::vector<std::string> argv;
  std::filesystem::path log;
  int lock_fd = -1;
};

struct ChildResult {
  bool exited = false;   // false: killed by a signal
  int code = -1;         // exit code, or the signal number when !exited
  double wall_seconds = 0.0;
};

// An flock'ed lock file (released when destroyed). try_lock returns nullopt when another
// process holds it.
class FileLock {
 public:
  static std::optional<FileLock> try_lock(const std::filesystem::path& file, std::string& error);
  FileLock(FileLock&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }
  FileLock& operator=(FileLock&& other) noexcept;
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;
  ~FileLock();
  int fd() const { return fd_; }

 private:
  explicit FileLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

// Runs the children, at most `jobs` at a time, in the order given; on_done is called in this
// process as each one ends (index into specs). SIGINT / SIGTERM received meanwhile are forwarded
// to the running children, no further child is started, and the signal number is returned after
// every running child has ended (0 when no signal came). Children never started are reported
// with started == false.
struct ChildOutcome {
  bool started = false;
  ChildResult result;
};
int run_children(const std::vector<ChildSpec>& specs, int jobs,
                 const std::function<void(std::size_t, const ChildOutcome&)>& on_done);

// True once SIGINT or SIGTERM reached run_children (while it runs).
bool interrupted();

// Runs one helper program (the plot script) to completion with its output into log; returns its
// exit code, or -1 when it could not be started or was killed.
int run_helper(const std::vector<std::string>& argv, const std::filesystem::path& log);

// The executable of this process (/proc/self/exe, resolved).
std::filesystem::path self_executable();

}  // namespace batch
}  // namespace tribofix::run

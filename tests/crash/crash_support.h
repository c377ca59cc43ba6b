// Running tribofix as a child process that a test can kill, signal or give a fault-injection hook
// (TRIBOFIX_FAULT_INJECT, des/io/atomic_file.h), and reading what a run left behind.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "cli/cli_support.h"

namespace tribofix::testing {

// A started tribofix: its pid, and where its stdout/stderr go (files in its folder's parent).
struct Child {
  pid_t pid = -1;
  std::filesystem::path err;
};

// Starts tribofix in dir with args; fault = the value of TRIBOFIX_FAULT_INJECT ("" = unset).
inline Child spawn_tribofix(const std::filesystem::path& dir, const std::vector<std::string>& args,
                            const std::string& fault = "") {
  static int calls = 0;
  Child child;
  child.err = dir.parent_path() / (dir.filename().string() + "_stderr_" + std::to_string(++calls) + ".txt");
  std::vector<std::string> argv_text{TRIBOFIX_EXE};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (::chdir(dir.c_str()) != 0) ::_exit(127);
    if (fault.empty()) ::unsetenv("TRIBOFIX_FAULT_INJECT");
    else ::setenv("TRIBOFIX_FAULT_INJECT", fault.c_str(), 1);
    const int null_fd = ::open("/dev/null", O_RDWR);
    const int err_fd = ::open(child.err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(null_fd, 0);
    ::dup2(null_fd, 1);
    ::dup2(err_fd, 2);
    std::vector<char*> argv;
    for (std::string& a : argv_text) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  child.pid = pid;
  return child;
}

// The wait status of a child (blocks).
inline int wait_status(const Child& child) {
  int status = 0;
  while (::waitpid(child.pid, &status, 0) < 0) {
  }
  return status;
}

// Runs to the end; returns the wait status and, in err, what the run printed on stderr.
inline int run_to_end(const std::filesystem::path& dir, const std::vector<std::string>& args,
                      const std::string& fault = "", std::string* err = nullptr) {
  const Child child = spawn_tribofix(dir, args, fault);
  const int status = wait_status(child);
  if (err) *err = read_file(child.err);
  std::filesystem::remove(child.err);
  return status;
}

inline bool killed_by(int status, int signal_number) { return WIFSIGNALED(status) && WTERMSIG(status) == signal_number; }
inline bool exited_with(int status, int code) { return WIFEXITED(status) && WEXITSTATUS(status) == code; }

// Waits (up to timeout) until predicate() holds; false on timeout.
template <class Predicate>
bool wait_until(Predicate predicate, std::chrono::duration<double> timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (predicate()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return predicate();
}

// Lines of a text file that end with a line break (the last, cut-short one is not a line).
inline std::vector<std::string> whole_lines(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (std::size_t end; (end = text.find('\n', start)) != std::string::npos; start = end + 1)
    out.push_back(text.substr(start, end - start));
  return out;
}

// The time (first field) of a monitor row.
inline double row_time(const std::string& row) { return std::strtod(row.c_str(), nullptr); }

}  // namespace tribofix::testing

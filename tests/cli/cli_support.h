// Running the real tribofix executable from tests.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace tribofix::testing {

struct Result {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline std::string shell_quote(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) {
    if (c == '\'') quoted += "'\\''";
    else quoted += c;
  }
  return quoted + "'";
}

// Runs tribofix with args in dir; stdout and stderr are captured separately.
// timeout_seconds > 0: the run is killed after that long (timeout(1); exit code 124 then), so
// that a hang fails the test instead of blocking ctest.
inline Result run_tribofix(const std::filesystem::path& dir, const std::vector<std::string>& args,
                           int timeout_seconds = 0) {
  // Captures go to the temp folder, unique per process and call: tests run in parallel and
  // some run inside the source tree, which must stay untouched.
  static int calls = 0;
  const std::string stem = "tribofix_capture_" + std::to_string(::getpid()) + "_" + std::to_string(++calls);
  const std::filesystem::path out = std::filesystem::temp_directory_path() / (stem + ".out");
  const std::filesystem::path err = std::filesystem::temp_directory_path() / (stem + ".err");
  std::string command = "cd " + shell_quote(dir.string()) + " && ";
  if (timeout_seconds > 0) command += "timeout -k 5 " + std::to_string(timeout_seconds) + " ";
  command += shell_quote(TRIBOFIX_EXE);
  for (const std::string& a : args) command += " " + shell_quote(a);
  command += " >" + shell_quote(out.string()) + " 2>" + shell_quote(err.string()) + " </dev/null";
  const int status = std::system(command.c_str());
  Result r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_file(out);
  r.err = read_file(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

// A fresh, empty folder for one test.
class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() / ("tribofix_" + name + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  void write(const std::string& name, const std::string& text) const { std::ofstream(path_ / name) << text; }

 private:
  std::filesystem::path path_;
};

}  // namespace tribofix::testing

// The run's messages: console (stderr, filtered by -l LEVEL) and RUN_NAME.LOG (everything).
#pragma once

#include <filesystem>
#include <fstream>
#include <string_view>

namespace tribofix::run {

// MFIX's -l levels.
enum class LogLevel { Error = 0, Warning = 1, Status = 2, Info = 3 };

bool parse_log_level(std::string_view text, LogLevel& level);  // ERROR|WARNING|STATUS|INFO

class RunLog {
 public:
  explicit RunLog(LogLevel console_level = LogLevel::Status) : console_level_(console_level) {}

  // Opens RUN_NAME.LOG; append for restarts. Throws std::runtime_error when it cannot.
  void open_file(const std::filesystem::path& path, bool append);

  void write(LogLevel level, std::string_view message);
  // Console only, not the log file (the progress line).
  void progress(std::string_view line);
  bool console_shows(LogLevel level) const { return !quiet_ && level <= console_level_; }
  // Ranks other than 0 of a parallel run: nothing on the console (and no file is opened).
  void quiet() { quiet_ = true; }

 private:
  LogLevel console_level_;
  bool quiet_ = false;
  std::ofstream file_;
};

}  // namespace tribofix::run

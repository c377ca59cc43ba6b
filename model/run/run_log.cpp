#include "model/run/run_log.h"

#include <iostream>

#include "model/input/value.h"
#include <stdexcept>
#include <string>

namespace tribofix::run {

bool parse_log_level(std::string_view text, LogLevel& level) {
  const std::string upper = input::to_upper(text);
  if (upper == "ERROR") level = LogLevel::Error;
  else if (upper == "WARNING") level = LogLevel::Warning;
  else if (upper == "STATUS") level = LogLevel::Status;
  else if (upper == "INFO") level = LogLevel::Info;
  else return false;
  return true;
}

void RunLog::open_file(const std::filesystem::path& path, bool append) {
  // Append-only (O_APPEND): a crash can lose at most the line being written, never earlier ones.
  // A NEW run truncates, but only a file that does not exist (it refuses existing outputs).
  bool cut_short = false;
  if (append) {
    std::ifstream previous(path, std::ios::binary | std::ios::ate);
    if (previous && previous.tellg() > 0) {
      previous.seekg(-1, std::ios::end);
      cut_short = previous.get() != '\n';
    }
  }
  file_.open(path, append ? std::ios::app : std::ios::trunc);
  if (!file_) throw std::runtime_error("cannot open the log file " + path.string());
  // The previous run died in the middle of a line: end it, so that this run's lines stay whole.
  if (cut_short) file_ << " [cut short: the run writing this line was killed]\n" << std::flush;
}

void RunLog::write(LogLevel level, std::string_view message) {
  const char* prefix = level == LogLevel::Error ? "error: " : level == LogLevel::Warning ? "warning: " : "";
  if (file_.is_open()) file_ << prefix << message << '\n' << std::flush;
  if (console_shows(level)) std::cerr << prefix << message << '\n';
}

void RunLog::progress(std::string_view line) {
  if (console_shows(LogLevel::Status)) std::cerr << line << '\n';
}

}  // namespace tribofix::run

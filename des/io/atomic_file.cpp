#include "des/io/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>

namespace tribofix::des::io {
namespace {

// The fault-injection hook: which point, at which pass. Set once by configure_fault_injection.
struct FaultPlan {
  std::optional<FaultPoint> point;
  long pass = 0;
};
FaultPlan g_fault_plan;
std::atomic<long> g_fault_passes[3] = {0, 0, 0};

constexpr struct {
  const char* name;
  FaultPoint point;
} kFaultPoints[] = {
    {"kill-during-restart-write", FaultPoint::RestartWrite},
    {"kill-during-output-write", FaultPoint::OutputWrite},
    {"kill-during-monitor-row", FaultPoint::MonitorRow},
};

// "name" of a free slot in folder: name, name.1, name.2, ...
std::filesystem::path free_name(const std::filesystem::path& folder, const std::string& name) {
  std::filesystem::path candidate = folder / name;
  std::error_code ec;
  for (int n = 1; std::filesystem::exists(candidate, ec); ++n) candidate = folder / (name + "." + std::to_string(n));
  return candidate;
}

void make_folder(const std::filesystem::path& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw std::runtime_error("cannot create the folder " + folder.string() + ": " + ec.message());
}

}  // namespace

std::filesystem::path temporary_path(const std::filesystem::path& target) {
  return target.string() + ".tmp." + std::to_string(::getpid());
}

void sync_path(const std::filesystem::path& path) {
  const int flags = std::filesystem::is_directory(path) ? (O_RDONLY | O_DIRECTORY) : O_RDONLY;
  const int fd = ::open(path.c_str(), flags);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

void commit_file(const std::filesystem::path& temporary, const std::filesystem::path& target) {
  if (fault_due(FaultPoint::OutputWrite)) {
    // A crash while the temporary is being written: half of it on disk, the target untouched.
    std::error_code ec;
    const auto size = std::filesystem::file_size(temporary, ec);
    if (!ec) std::filesystem::resize_file(temporary, size / 2, ec);
    kill_now();
  }
  sync_path(temporary);
  std::error_code ec;
  std::filesystem::rename(temporary, target, ec);
  if (ec) {
    std::filesystem::remove(temporary, ec);
    throw std::runtime_error("cannot rename " + temporary.string() + " to " + target.string() + ": " +
                             ec.message());
  }
  const std::filesystem::path folder = target.parent_path();
  sync_path(folder.empty() ? std::filesystem::path(".") : folder);
}

void write_text_atomically(const std::filesystem::path& target, std::string_view text) {
  const std::filesystem::path temporary = temporary_path(target);
  {
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> out(std::fopen(temporary.c_str(), "wb"), &std::fclose);
    if (!out) throw std::runtime_error("cannot create " + temporary.string());
    bool written = std::fwrite(text.data(), 1, text.size(), out.get()) == text.size() &&
                   std::fflush(out.get()) == 0;
    // fclose reports the errors a delayed write-back found (NFS, quota): checked, not dropped.
    written = std::fclose(out.release()) == 0 && written;
    if (!written) {
      std::error_code ec;
      std::filesystem::remove(temporary, ec);
      throw std::runtime_error("cannot write " + temporary.string() + " (disk full?)");
    }
  }
  commit_file(temporary, target);
}

int remove_stale_temporaries(const std::filesystem::path& folder, std::string_view prefix) {
  int removed = 0;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(folder.empty() ? "." : folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    // Only our own names, "<name>.tmp.<pid>": a user's "notes.tmp.txt" stays.
    const std::size_t tag = name.rfind(".tmp.");
    if (tag == std::string::npos || tag + 5 == name.size() ||
        name.find_first_not_of("0123456789", tag + 5) != std::string::npos)
      continue;
    std::error_code remove_ec;
    if (std::filesystem::remove(entry.path(), remove_ec)) ++removed;
  }
  return removed;
}

std::filesystem::path superseded_folder(const std::filesystem::path& run_dir, const std::string& run_name) {
  return run_dir / (run_name + "_superseded");
}

std::filesystem::path set_aside(const std::filesystem::path& file, const std::filesystem::path& folder) {
  make_folder(folder);
  const std::filesystem::path target = free_name(folder, file.filename().string());
  std::error_code ec;
  std::filesystem::rename(file, target, ec);
  if (ec)
    throw std::runtime_error("cannot move " + file.string() + " to " + target.string() +
                             " (kept there so that the continued run does not overwrite it): " + ec.message());
  sync_path(folder);
  const std::filesystem::path from = file.parent_path();
  sync_path(from.empty() ? std::filesystem::path(".") : from);
  return target;
}

std::filesystem::path write_aside(const std::filesystem::path& folder, const std::string& name, std::string_view text) {
  make_folder(folder);
  const std::filesystem::path target = free_name(folder, name);
  write_text_atomically(target, text);
  return target;
}

bool configure_fault_injection(std::string& error) {
  g_fault_plan = FaultPlan{};
  for (auto& passes : g_fault_passes) passes = 0;
  const char* value = std::getenv("TRIBOFIX_FAULT_INJECT");
  if (!value || !*value) return true;
  const std::string text = value;
  const std::size_t colon = text.rfind(':');
  const std::string name = text.substr(0, colon);
  long pass = 0;
  if (colon != std::string::npos) {
    char* end = nullptr;
    pass = std::strtol(text.c_str() + colon + 1, &end, 10);
    if (*end != '\0') pass = 0;
  }
  for (const auto& known : kFaultPoints) {
    if (name != known.name || pass < 1) continue;
    g_fault_plan.point = known.point;
    g_fault_plan.pass = pass;
    return true;
  }
  error = "TRIBOFIX_FAULT_INJECT = '" + text +
          "' is not a fault-injection hook; expected kill-during-restart-write:N, kill-during-output-write:N or "
          "kill-during-monitor-row:N with N >= 1 (a test hook: unset it for real runs)";
  return false;
}

bool fault_due(FaultPoint point) {
  if (!g_fault_plan.point || *g_fault_plan.point != point) return false;
  return ++g_fault_passes[static_cast<int>(point)] == g_fault_plan.pass;
}

void kill_now() {
  ::kill(::getpid(), SIGKILL);
  std::abort();  // not reached: SIGKILL cannot be caught
}

}  // namespace tribofix::des::io

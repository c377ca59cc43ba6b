#include "des/io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <system_error>

namespace tribofix::des::io {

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
    const bool written = std::fwrite(text.data(), 1, text.size(), out.get()) == text.size() &&
                         std::fflush(out.get()) == 0;
    if (!written) {
      out.reset();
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
    if (name.find(".tmp.") == std::string::npos) continue;
    std::error_code remove_ec;
    if (std::filesystem::remove(entry.path(), remove_ec)) ++removed;
  }
  return removed;
}

}  // namespace tribofix::des::io

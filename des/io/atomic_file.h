// Files that are never seen half-written: write to a temporary name next to the target, sync,
// rename over the target, sync the folder (as model/run/restart_file.cpp does for the restart).
#pragma once

#include <filesystem>
#include <string_view>

namespace tribofix::des::io {

// "<target>.tmp.<pid>": next to the target, so that the rename stays on one file system.
std::filesystem::path temporary_path(const std::filesystem::path& target);

// fsync of a file or folder; failures are ignored (a missing fsync only weakens crash safety).
void sync_path(const std::filesystem::path& path);

// Renames a finished temporary file over the target and syncs the folder. On failure removes the
// temporary and throws std::runtime_error naming both paths.
void commit_file(const std::filesystem::path& temporary, const std::filesystem::path& target);

// Writes text to target atomically (temporary + fsync + rename). Throws std::runtime_error.
void write_text_atomically(const std::filesystem::path& target, std::string_view text);

// Removes leftovers "<name>.tmp.<pid>" of files whose name starts with prefix in folder (a run
// that was killed mid-write); returns how many were removed.
int remove_stale_temporaries(const std::filesystem::path& folder, std::string_view prefix);

}  // namespace tribofix::des::io

// Files that are never seen half-written: write to a temporary name next to the target, sync,
// rename over the target, sync the folder (as model/run/restart_file.cpp does for the restart).
// Also where a continued run keeps outputs it would otherwise overwrite, and the fault-injection
// test hook of the crash tests (docs/robustness.md §3).
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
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

// Removes leftovers "<name>.tmp.<pid>" (pid: digits) of files whose name starts with prefix in
// folder (a run that was killed mid-write); returns how many were removed.
int remove_stale_temporaries(const std::filesystem::path& folder, std::string_view prefix);

// RUN_DIR/RUN_NAME_superseded: where RUN_TYPE = 'RESTART_1' moves the outputs a run wrote after
// the restart it continues from (snapshots, VTK frames, monitor rows past the restart time), which
// the continued run writes again. Its name starts with RUN_NAME_, so a NEW run refuses it too.
std::filesystem::path superseded_folder(const std::filesystem::path& run_dir, const std::string& run_name);

// Moves file into folder (created when missing) under its own name, or name.1, name.2, ... when
// that is taken (an earlier restart set aside a file of the same name); syncs both folders and
// returns the new path. Throws std::runtime_error naming the file.
std::filesystem::path set_aside(const std::filesystem::path& file, const std::filesystem::path& folder);

// Writes text as a new file in folder (created when missing), named like set_aside names; returns
// its path. Throws std::runtime_error.
std::filesystem::path write_aside(const std::filesystem::path& folder, const std::string& name, std::string_view text);

// ---- fault injection (test hook) ----
// TRIBOFIX_FAULT_INJECT=<point>:<n> makes the process SIGKILL itself at the n-th pass (1-based)
// of one point, so that a crash test can stop a run at an exact moment of its output:
//   kill-during-restart-write  after the restart's temporary file holds /run and the first
//                              section (flushed), the rest not yet written
//   kill-during-output-write   in commit_file, with the temporary truncated to half its size
//                              (every snapshot, .vtp, .pvd, .xmf, rewritten monitor file)
//   kill-during-monitor-row    after half of a monitor row is appended and flushed
// The variable is read once, by configure_fault_injection() (the run loop calls it at start);
// without that call, or without the variable, fault_point() does nothing.
enum class FaultPoint { RestartWrite, OutputWrite, MonitorRow };

// Reads TRIBOFIX_FAULT_INJECT. Returns false with a message when it is set but malformed.
bool configure_fault_injection(std::string& error);
// Counts a pass of point; true when this is the pass the hook names (the caller then prepares the
// partial state and calls kill_now()).
bool fault_due(FaultPoint point);
// SIGKILL to this process (never returns).
[[noreturn]] void kill_now();

}  // namespace tribofix::des::io

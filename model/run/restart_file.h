// The run's restart file RUN_NAME_RES.h5 (HDF5). Group /run holds the run state; the layers add
// their own groups through io::RestartSection (model/io/restart_section.h). Written to a
// temporary name, synced and renamed, so a crash never leaves a half-written restart (the
// previous one stays intact).
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <hdf5.h>

#include "model/io/restart_section.h"

namespace tribofix::run {

struct RunState {
  double time = 0.0;
  double dt = 0.0;
  long nstep = 0;
};

using io::RestartError;
using io::RestartSection;

inline constexpr int kRestartFormatVersion = 1;

std::filesystem::path restart_path(const std::filesystem::path& run_dir, const std::string& run_name);

// The file's contents (/run, then each section's group) in a new HDF5 file at temporary (serial
// HDF5, truncated), flushed and closed; no rename. Throws RestartError; the caller removes the
// temporary on failure. write_restart and the collective writer (collective_restart.h) use it.
void write_restart_contents(const std::filesystem::path& temporary, const RunState& state, const std::string& run_name,
                            const std::vector<const RestartSection*>& sections);
void write_restart(const std::filesystem::path& file, const RunState& state, const std::string& run_name,
                   const std::vector<const RestartSection*>& sections = {});
RunState read_restart(const std::filesystem::path& file, const std::vector<RestartSection*>& sections = {});

}  // namespace tribofix::run

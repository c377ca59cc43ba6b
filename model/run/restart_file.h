// The run's restart file RUN_NAME_RES.h5 (HDF5). Group /run holds the run state; later layers
// add their own groups through RestartSection. Written to a temporary name, synced and renamed,
// so a crash never leaves a half-written restart (the previous one stays intact).
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <hdf5.h>

namespace tribofix::run {

struct RunState {
  double time = 0.0;
  double dt = 0.0;
  long nstep = 0;
};

class RestartError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A part of the solver that saves and restores its own state in an HDF5 group of its name.
class RestartSection {
 public:
  virtual ~RestartSection() = default;
  virtual const char* name() const = 0;
  virtual void write(hid_t group) const = 0;
  virtual void read(hid_t group) = 0;
};

inline constexpr int kRestartFormatVersion = 1;

std::filesystem::path restart_path(const std::filesystem::path& run_dir, const std::string& run_name);

void write_restart(const std::filesystem::path& file, const RunState& state, const std::string& run_name,
                   const std::vector<const RestartSection*>& sections = {});
RunState read_restart(const std::filesystem::path& file, const std::vector<RestartSection*>& sections = {});

}  // namespace tribofix::run

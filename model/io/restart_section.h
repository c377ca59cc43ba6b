// What a layer saves in the run's restart file: its own HDF5 group (model/run/restart_file.h
// writes the file). Here, below the run layer, so that des/ and later layers can implement it.
#pragma once

#include <stdexcept>

#include <hdf5.h>

namespace tribofix::io {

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

}  // namespace tribofix::io

#include "model/run/restart_file.h"

#include <cstdio>

#include "des/io/atomic_file.h"

namespace tribofix::run {
namespace {

// Closes an HDF5 handle on scope exit.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }
  hid_t release() {
    const hid_t id = id_;
    id_ = -1;
    return id;
  }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

void write_attribute(hid_t where, const char* name, hid_t type, const void* value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attr(H5Acreate2(where, name, type, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!attr.ok() || H5Awrite(attr.get(), type, value) < 0)
    throw RestartError(std::string("cannot write restart attribute ") + name);
}

void read_attribute(hid_t where, const char* name, hid_t type, void* value, const std::string& file) {
  if (H5Aexists(where, name) <= 0) throw RestartError(file + ": restart attribute /run/" + name + " missing");
  Handle attr(H5Aopen(where, name, H5P_DEFAULT), H5Aclose);
  if (!attr.ok() || H5Aread(attr.get(), type, value) < 0)
    throw RestartError(file + ": cannot read restart attribute " + name);
}

void write_string_attribute(hid_t where, const char* name, const std::string& text) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), text.size() + 1);
  write_attribute(where, name, type.get(), text.c_str());
}

}  // namespace

std::filesystem::path restart_path(const std::filesystem::path& run_dir, const std::string& run_name) {
  return run_dir / (run_name + "_RES.h5");
}

void write_restart_contents(const std::filesystem::path& temporary, const RunState& state, const std::string& run_name,
                            const std::vector<const RestartSection*>& sections) {
  {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are reported by us, not printed by HDF5
    Handle h5(H5Fcreate(temporary.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    if (!h5.ok()) throw RestartError("cannot create the restart file " + temporary.string());
    {
      Handle run(H5Gcreate2(h5.get(), "run", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
      if (!run.ok()) throw RestartError("cannot create the restart group /run in " + temporary.string());
      const int version = kRestartFormatVersion;
      write_attribute(run.get(), "format_version", H5T_NATIVE_INT, &version);
      write_attribute(run.get(), "time", H5T_NATIVE_DOUBLE, &state.time);
      write_attribute(run.get(), "dt", H5T_NATIVE_DOUBLE, &state.dt);
      write_attribute(run.get(), "nstep", H5T_NATIVE_LONG, &state.nstep);
      write_string_attribute(run.get(), "run_name", run_name);
    }
    bool first = true;
    for (const RestartSection* section : sections) {
      {
        Handle group(H5Gcreate2(h5.get(), section->name(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
        if (!group.ok()) throw RestartError(std::string("cannot create restart group ") + section->name());
        section->write(group.get());
      }
      if (first && des::io::fault_due(des::io::FaultPoint::RestartWrite)) {
        // The crash-test hook: part of the temporary on disk, the rest never written.
        H5Fflush(h5.get(), H5F_SCOPE_GLOBAL);
        des::io::kill_now();
      }
      first = false;
    }
    if (H5Fflush(h5.get(), H5F_SCOPE_GLOBAL) < 0) throw RestartError("cannot flush " + temporary.string());
    // The close writes the last metadata: its failure means a broken file, which must not replace
    // the previous restart.
    if (H5Fclose(h5.release()) < 0) throw RestartError("cannot close " + temporary.string() + " (disk full?)");
  }
}

void write_restart(const std::filesystem::path& file, const RunState& state, const std::string& run_name,
                   const std::vector<const RestartSection*>& sections) {
  const std::filesystem::path temporary = des::io::temporary_path(file);
  try {
    write_restart_contents(temporary, state, run_name, sections);
  } catch (...) {
    // The previous restart stays as it was; the half-written one goes.
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw;
  }
  try {
    des::io::commit_file(temporary, file);  // fsync, rename over the previous restart, fsync the folder
  } catch (const std::runtime_error& e) {
    throw RestartError(e.what());
  }
}

RunState read_restart(const std::filesystem::path& file, const std::vector<RestartSection*>& sections) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  if (!std::filesystem::exists(file)) throw RestartError(file.string() + " does not exist");
  Handle h5(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!h5.ok()) throw RestartError(file.string() + " is not a readable HDF5 restart file");
  if (H5Lexists(h5.get(), "run", H5P_DEFAULT) <= 0) throw RestartError(file.string() + ": no /run group");
  Handle run(H5Gopen2(h5.get(), "run", H5P_DEFAULT), H5Gclose);
  int version = 0;
  read_attribute(run.get(), "format_version", H5T_NATIVE_INT, &version, file.string());
  if (version != kRestartFormatVersion)
    throw RestartError(file.string() + ": restart format " + std::to_string(version) + ", this tribofix reads " +
                       std::to_string(kRestartFormatVersion));
  RunState state;
  read_attribute(run.get(), "time", H5T_NATIVE_DOUBLE, &state.time, file.string());
  read_attribute(run.get(), "dt", H5T_NATIVE_DOUBLE, &state.dt, file.string());
  read_attribute(run.get(), "nstep", H5T_NATIVE_LONG, &state.nstep, file.string());
  for (RestartSection* section : sections) {
    if (H5Lexists(h5.get(), section->name(), H5P_DEFAULT) <= 0)
      throw RestartError(file.string() + ": restart has no group /" + section->name());
    Handle group(H5Gopen2(h5.get(), section->name(), H5P_DEFAULT), H5Gclose);
    section->read(group.get());
  }
  return state;
}

}  // namespace tribofix::run

// Helpers of the MPI tests that run the real executable (test_dem_mpi, test_es_mpi,
// test_cfd_dem_mpi): a case folder per run, the run itself (plain or under mpirun) and reading
// its text and HDF5 outputs. The including target defines TRIBOFIX_EXE and TRIBOFIX_MPIEXEC.
#pragma once

#include <hdf5.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

namespace tribofix::testing::runs {

inline std::string quote(const std::string& text) {
  std::string q = "'";
  for (char c : text) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct RunResult {
  int exit_code = -1;
  std::string output;  // stdout + stderr
};

// ranks = 0: the plain executable; else mpirun -np ranks. A 240 s timeout turns a hang into 124.
inline RunResult run_case(const std::filesystem::path& dir, int ranks, const std::vector<std::string>& args) {
  std::string command = "cd " + quote(dir.string()) + " && timeout 240 ";
  if (ranks > 0)
    command += quote(TRIBOFIX_MPIEXEC) + " --allow-run-as-root --oversubscribe -np " + std::to_string(ranks) + " ";
  command += quote(TRIBOFIX_EXE) + " -f mfix.dat";
  for (const std::string& a : args) command += " " + quote(a);
  command += " > run_output.txt 2>&1 < /dev/null";
  const int status = std::system(command.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.output = slurp(dir / "run_output.txt");
  return r;
}

// An empty folder <tmp>/tribofix_<program>_<name>_<pid> holding deck as mfix.dat.
inline std::filesystem::path fresh_dir(const std::string& program, const std::string& name,
                                       const std::filesystem::path& deck) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("tribofix_" + program + "_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(deck, dir / "mfix.dat");
  return dir;
}

// A whole dataset (any shape, flattened); empty when it does not exist.
template <class T>
std::vector<T> read_dataset(hid_t file, const char* name, hid_t type) {
  if (H5Lexists(file, name, H5P_DEFAULT) <= 0) return {};
  const hid_t set = H5Dopen2(file, name, H5P_DEFAULT);
  if (set < 0) return {};
  const hid_t space = H5Dget_space(set);
  const auto count = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space));
  std::vector<T> values(count);
  H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  H5Sclose(space);
  H5Dclose(set);
  return values;
}

// The particles of a snapshot in id order (the file holds them in rank order): position and
// velocity 3 values per particle, mass 1, and each requested scalar dataset of `extra` (read as
// double, e.g. "charge", "phase") 1; an empty id list when the file or a dataset is missing.
struct SnapshotParticles {
  std::vector<long long> id;
  std::vector<double> position, velocity, mass;
  std::map<std::string, std::vector<double>> extra;
  double time = 0.0;
};

inline SnapshotParticles read_snapshot_by_id(const std::filesystem::path& file,
                                             const std::vector<std::string>& extra = {}) {
  SnapshotParticles p;
  const hid_t h5 = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (h5 < 0) return p;
  const auto id = read_dataset<long long>(h5, "id", H5T_NATIVE_LLONG);
  const auto x = read_dataset<double>(h5, "position", H5T_NATIVE_DOUBLE);
  const auto v = read_dataset<double>(h5, "velocity", H5T_NATIVE_DOUBLE);
  const auto m = read_dataset<double>(h5, "mass", H5T_NATIVE_DOUBLE);
  std::map<std::string, std::vector<double>> columns;
  for (const std::string& name : extra) columns[name] = read_dataset<double>(h5, name.c_str(), H5T_NATIVE_DOUBLE);
  const hid_t attr = H5Aopen(h5, "time", H5P_DEFAULT);
  if (attr >= 0) {
    H5Aread(attr, H5T_NATIVE_DOUBLE, &p.time);
    H5Aclose(attr);
  }
  H5Fclose(h5);
  for (const auto& [name, values] : columns)
    if (values.size() != id.size()) return p;
  std::vector<std::size_t> order(id.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return id[a] < id[b]; });
  for (std::size_t k : order) {
    p.id.push_back(id[k]);
    for (int c = 0; c < 3; ++c) {
      p.position.push_back(x[3 * k + c]);
      p.velocity.push_back(v[3 * k + c]);
    }
    p.mass.push_back(m[k]);
    for (const auto& [name, values] : columns) p.extra[name].push_back(values[k]);
  }
  return p;
}

}  // namespace tribofix::testing::runs

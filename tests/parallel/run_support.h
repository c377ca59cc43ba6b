// Helpers of the MPI tests that run the real executable (test_dem_mpi, test_es_mpi,
// test_cfd_dem_mpi): a case folder per run, the run itself (plain or under mpirun) and reading
// its text and HDF5 outputs. The including target defines TRIBOFIX_EXE and TRIBOFIX_MPIEXEC.
#pragma once

#include <gtest/gtest.h>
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
#include <utility>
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

// The exact part of every comparison with the serial run: the same particles (count, ids in
// order, the total mass summed in id order) at the same time. After it, the caller returns on
// ::testing::Test::HasFatalFailure() (an empty snapshot or another count) before it indexes.
inline void expect_same_particles(const SnapshotParticles& a, const SnapshotParticles& b, const std::string& what) {
  ASSERT_FALSE(a.id.empty()) << what;
  ASSERT_EQ(a.id.size(), b.id.size()) << what << ": particle count";
  EXPECT_EQ(a.id, b.id) << what << ": ids";
  EXPECT_DOUBLE_EQ(a.time, b.time) << what;
  double mass_a = 0.0, mass_b = 0.0;
  for (std::size_t i = 0; i < a.mass.size(); ++i) {
    mass_a += a.mass[i];
    mass_b += b.mass[i];
  }
  EXPECT_EQ(mass_a, mass_b) << what << ": total mass (summed in id order)";
}

// A restart file's particle section as the restart tests check it (docs/parallel.md "The DEM on N
// ranks", Restart). A restart of N > 1 ranks is written collectively: every rank its owned rows
// and its pairs' contact history in the id-keyed layout (attribute layout = "pair_ids", one row
// per pair); a serial restart (and the old rank-0 gather) holds the list-order layout (attribute
// pairs, one slot per pair of the rebuilt list). Empty fields when the file cannot be read.
struct RestartParticles {
  std::vector<long long> id;          // /particles/int/id, file order
  long long count = -1;               // attribute /particles count
  std::string history_layout;         // "pair_ids", "list" (attribute pairs) or "" (neither)
  long long history_entries = -1;     // pair_ids: attribute entries
  std::vector<long long> history_ids; // pair_ids: (lo, hi) per row
};

inline RestartParticles read_restart_particles(const std::filesystem::path& file) {
  RestartParticles r;
  const hid_t h5 = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (h5 < 0) return r;
  r.id = read_dataset<long long>(h5, "particles/int/id", H5T_NATIVE_LLONG);
  const auto integer_attribute = [](hid_t where, const char* name) {
    long long value = -1;
    if (H5Aexists(where, name) <= 0) return value;
    const hid_t a = H5Aopen(where, name, H5P_DEFAULT);
    H5Aread(a, H5T_NATIVE_LLONG, &value);
    H5Aclose(a);
    return value;
  };
  if (H5Lexists(h5, "particles", H5P_DEFAULT) > 0) {
    const hid_t particles = H5Gopen2(h5, "particles", H5P_DEFAULT);
    r.count = integer_attribute(particles, "count");
    if (H5Lexists(particles, "contact_history", H5P_DEFAULT) > 0) {
      const hid_t history = H5Gopen2(particles, "contact_history", H5P_DEFAULT);
      if (H5Aexists(history, "layout") > 0) {
        const hid_t a = H5Aopen(history, "layout", H5P_DEFAULT);
        const hid_t type = H5Aget_type(a);
        std::string text(H5Tget_size(type), '\0');
        H5Aread(a, type, text.data());
        r.history_layout = text.c_str();
        H5Tclose(type);
        H5Aclose(a);
        r.history_entries = integer_attribute(history, "entries");
        r.history_ids = read_dataset<long long>(history, "ids", H5T_NATIVE_LLONG);
      } else if (H5Aexists(history, "pairs") > 0) {
        r.history_layout = "list";
      }
      H5Gclose(history);
    }
    H5Gclose(particles);
  }
  H5Fclose(h5);
  return r;
}

// What is wrong with dir/<run>_RES.h5 as a restart written collectively by `ranks` ranks (empty:
// nothing): rank 0's log says so, the contact history is id-keyed with each pair once (a lower
// and a higher id of particles in the file), the particles' ids are unique and as many as count.
// The rank-0 gather that wrote the serial list-order layout fails it.
inline std::string collective_restart_problems(const std::filesystem::path& dir, const std::string& run, int ranks) {
  std::string problems;
  const std::string line = "restart written collectively by " + std::to_string(ranks) + " ranks";
  if (slurp(dir / (run + ".LOG")).find(line) == std::string::npos) problems += "no log line '" + line + "'; ";
  const RestartParticles r = read_restart_particles(dir / (run + "_RES.h5"));
  if (r.id.empty() || r.count != static_cast<long long>(r.id.size()))
    problems += "count " + std::to_string(r.count) + " for " + std::to_string(r.id.size()) + " ids; ";
  std::vector<long long> sorted = r.id;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) problems += "a particle id twice; ";
  if (r.history_layout != "pair_ids") problems += "contact history layout '" + r.history_layout + "', not pair_ids; ";
  if (r.history_entries < 0 || r.history_ids.size() != 2 * static_cast<std::size_t>(r.history_entries))
    problems += "history entries " + std::to_string(r.history_entries) + " for " +
                std::to_string(r.history_ids.size()) + " ids; ";
  std::vector<std::pair<long long, long long>> pairs;
  for (std::size_t e = 0; e + 1 < r.history_ids.size(); e += 2) {
    const long long lo = r.history_ids[e], hi = r.history_ids[e + 1];
    if (!(lo < hi) || !std::binary_search(sorted.begin(), sorted.end(), lo) ||
        !std::binary_search(sorted.begin(), sorted.end(), hi))
      problems += "history pair (" + std::to_string(lo) + ", " + std::to_string(hi) + ") not two particles, lower first; ";
    pairs.emplace_back(lo, hi);
  }
  std::sort(pairs.begin(), pairs.end());
  if (std::adjacent_find(pairs.begin(), pairs.end()) != pairs.end()) problems += "a history pair twice; ";
  return problems;
}

}  // namespace tribofix::testing::runs

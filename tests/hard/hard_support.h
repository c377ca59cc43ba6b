// The hard-case suite's helpers (issue 8 item 3): running the real executable under a time
// limit (a hang is a failure, never a stuck ctest), reading monitor CSVs and restart columns,
// and checking that nothing the run wrote holds a NaN.
#pragma once

#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli_support.h"

namespace tribofix::testing::hard {

// Exit code of `timeout` when the limit was reached.
inline constexpr int kTimedOut = 124;

// Runs tribofix with args in dir, killed after `seconds` (exit code kTimedOut then).
inline Result run_limited(const std::filesystem::path& dir, const std::vector<std::string>& args, int seconds = 60) {
  return run_tribofix(dir, args, seconds);
}

// A monitor CSV by column: name -> the values of every row.
using Columns = std::map<std::string, std::vector<double>>;

inline Columns read_monitor(const std::filesystem::path& path) {
  Columns columns;
  std::istringstream in(read_file(path));
  std::string header, line, cell;
  std::getline(in, header);
  std::vector<std::string> names;
  for (std::istringstream h(header); std::getline(h, cell, ',');) names.push_back(cell);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::size_t k = 0;
    for (std::istringstream v(line); std::getline(v, cell, ',') && k < names.size(); ++k)
      columns[names[k]].push_back(std::strtod(cell.c_str(), nullptr));  // "nan" parses as NaN
  }
  return columns;
}

// Every value of every column is finite.
inline ::testing::AssertionResult all_finite(const Columns& columns) {
  for (const auto& [name, values] : columns)
    for (std::size_t r = 0; r < values.size(); ++r)
      if (!std::isfinite(values[r]))
        return ::testing::AssertionFailure() << "monitor column " << name << " row " << r + 1 << " = " << values[r];
  return ::testing::AssertionSuccess();
}

// One double dataset of an HDF5 file (e.g. "/particles/real/x" of a restart); empty when absent.
inline std::vector<double> read_doubles(const std::filesystem::path& file, const std::string& dataset) {
  std::vector<double> values;
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return values;
  if (H5Lexists(f, dataset.c_str(), H5P_DEFAULT) > 0) {
    const hid_t set = H5Dopen2(f, dataset.c_str(), H5P_DEFAULT);
    const hid_t space = H5Dget_space(set);
    values.resize(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
    if (!values.empty()) H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
    H5Sclose(space);
    H5Dclose(set);
  }
  H5Fclose(f);
  return values;
}

// The number right after the first `key` in text (NaN when absent), e.g. "DTSOLID <= " of a message.
inline double number_after(const std::string& text, const std::string& key) {
  const std::size_t at = text.find(key);
  if (at == std::string::npos) return std::nan("");
  return std::strtod(text.c_str() + at + key.size(), nullptr);
}

inline bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace tribofix::testing::hard

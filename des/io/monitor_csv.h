// RUN_NAME_monitor.csv: one row per output of run-wide numbers (issue 3 item 6; design.md §5).
//
// The first column is time; the others are registered by name before start(), each with a
// provider called at every row or given per row with set() (modules append their own columns,
// e.g. the charging module's mean charge). Values are written with 17 significant digits; an
// unset value is an empty field (NaN in pandas).
//
// A NEW run creates the file and never overwrites one. RESTART_1 keeps every row up to the
// restart time in place (rows after it were written by a run that stopped after that restart, and
// are written again as the continued run reaches them: they are moved, with the old header and a
// last row a crash cut short, to a file of the same name in the superseded folder), then appends;
// when the continued run has more columns, the kept rows get empty fields for them. A restart that
// would drop a column is refused, so nothing a run wrote is lost.
//
// Crash safety: rows are appended (O_APPEND) and flushed one at a time, so a crash loses at most
// the row being written, never an earlier one; the file is only ever replaced whole, by rename
// (a new file's header, the restart's rewrite). A last row without its line end (the crash cut
// it) is not taken as a row by a restart.
#pragma once

#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "des/io/atomic_file.h"  // superseded_folder, for the constructor

namespace tribofix::des::io {

class MonitorCsv {
 public:
  using Provider = std::function<double()>;

  // superseded: the folder for the rows a restart moves out (superseded_folder(RUN_DIR,
  // RUN_NAME)); empty = FILE_STEM_superseded next to the file.
  explicit MonitorCsv(std::filesystem::path file, std::filesystem::path superseded = {});
  static std::filesystem::path path_for(const std::filesystem::path& run_dir, const std::string& run_name);

  // Before start(). Names are unique and contain no ',', '"' or line break (std::invalid_argument).
  void add_column(std::string name, Provider provider = {});
  // The DEM's columns, set per row: particles, kinetic_energy (J, translational + rotational),
  // max_overlap_over_diameter, contacts, escapes.
  void add_dem_columns();
  bool has_column(std::string_view name) const;
  std::vector<std::string> header() const;  // "time" and the columns, in order

  // Opens the file (see above). Returns how many rows after restart_time a restart dropped.
  // Throws std::runtime_error with the file name.
  std::size_t start(bool restart, double restart_time = 0.0);
  // A value for the next row only (overrides the provider). Unknown names: std::invalid_argument.
  void set(std::string_view name, double value);
  // Appends one row (time, then every column) and flushes it to the file.
  void write_row(double time);

  const std::filesystem::path& file() const { return file_; }

 private:
  struct Column {
    std::string name;
    Provider provider;
    std::optional<double> value;
  };
  std::filesystem::path file_;
  std::filesystem::path superseded_;
  std::vector<Column> columns_;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> out_{nullptr, &std::fclose};
};

}  // namespace tribofix::des::io

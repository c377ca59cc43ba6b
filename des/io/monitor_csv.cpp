#include "des/io/monitor_csv.h"

#include <cmath>
#include <map>
#include <stdexcept>

#include "des/io/atomic_file.h"
#include "des/io/xml_text.h"

namespace tribofix::des::io {
namespace {

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    out.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

std::string join_fields(const std::vector<std::string>& fields) {
  std::string out;
  for (std::size_t i = 0; i < fields.size(); ++i) out += (i ? "," : "") + fields[i];
  return out;
}

std::string read_all(const std::filesystem::path& file) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> in(std::fopen(file.c_str(), "rb"), &std::fclose);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  std::string text;
  char buffer[8192];
  std::size_t got = 0;
  while ((got = std::fread(buffer, 1, sizeof buffer, in.get())) > 0) text.append(buffer, got);
  return text;
}

}  // namespace

MonitorCsv::MonitorCsv(std::filesystem::path file, std::filesystem::path superseded)
    : file_(std::move(file)), superseded_(std::move(superseded)) {
  if (superseded_.empty()) superseded_ = file_.parent_path() / (file_.stem().string() + "_superseded");
}

std::filesystem::path MonitorCsv::path_for(const std::filesystem::path& run_dir, const std::string& run_name) {
  return run_dir / (run_name + "_monitor.csv");
}

void MonitorCsv::add_column(std::string name, Provider provider) {
  if (out_) throw std::logic_error("monitor column '" + name + "' added after the monitor file was opened");
  if (name.empty() || name.find_first_of(",\"\r\n") != std::string::npos)
    throw std::invalid_argument("monitor column name '" + name + "' is empty or has ',', '\"' or a line break");
  if (name == "time" || has_column(name)) throw std::invalid_argument("monitor column '" + name + "' added twice");
  columns_.push_back(Column{std::move(name), std::move(provider), std::nullopt});
}

void MonitorCsv::add_dem_columns() {
  for (const char* name : {"particles", "kinetic_energy", "max_overlap_over_diameter", "contacts", "escapes"})
    add_column(name);
}

bool MonitorCsv::has_column(std::string_view name) const {
  for (const Column& c : columns_)
    if (c.name == name) return true;
  return false;
}

std::vector<std::string> MonitorCsv::header() const {
  std::vector<std::string> names{"time"};
  for (const Column& c : columns_) names.push_back(c.name);
  return names;
}

std::size_t MonitorCsv::start(bool restart, double restart_time) {
  const std::vector<std::string> names = header();
  std::size_t dropped = 0;
  std::error_code ec;
  const bool exists = std::filesystem::exists(file_, ec);
  if (!restart && exists)
    throw std::runtime_error(file_.string() + " exists; a NEW run does not overwrite it: move it away or "
                             "continue with RUN_TYPE = 'RESTART_1'");
  if (!exists) {
    write_text_atomically(file_, join_fields(names) + "\n");
  } else {
    remove_stale_temporaries(file_.parent_path(), file_.filename().string());
    const std::string text = read_all(file_);
    std::vector<std::string> lines;
    std::size_t start = 0;
    std::string cut_short;
    while (start < text.size()) {
      const std::size_t end = text.find('\n', start);
      if (end == std::string::npos) {
        cut_short = text.substr(start);  // a row cut short by a crash: not a row, but kept aside
        break;
      }
      lines.push_back(text.substr(start, end - start));
      start = end + 1;
    }
    const std::vector<std::string> old_names = lines.empty() ? names : split_fields(lines.front());
    if (old_names.empty() || old_names.front() != "time")
      throw std::runtime_error(file_.string() + " does not start with a 'time' column; it is not a monitor "
                               "file of this run");
    std::map<std::string, std::size_t> new_position;
    for (std::size_t i = 0; i < names.size(); ++i) new_position[names[i]] = i;
    for (const std::string& old : old_names)
      if (!new_position.count(old))
        throw std::runtime_error(file_.string() + " has the column '" + old + "', which this run does not "
                                 "write; continuing would lose it: select the module that writes it, as in "
                                 "the run that wrote the file");
    const double limit = restart_time + 1e-12 * std::abs(restart_time);
    std::string rebuilt = join_fields(names) + "\n";
    std::string later = lines.empty() ? std::string() : lines.front() + "\n";  // the old header
    for (std::size_t r = 1; r < lines.size(); ++r) {
      const std::vector<std::string> fields = split_fields(lines[r]);
      char* end = nullptr;
      const double t = std::strtod(fields.front().c_str(), &end);
      if (end == fields.front().c_str() || t > limit) {
        ++dropped;
        later += lines[r] + "\n";
        continue;
      }
      std::vector<std::string> row(names.size());
      for (std::size_t i = 0; i < old_names.size() && i < fields.size(); ++i) row[new_position[old_names[i]]] = fields[i];
      rebuilt += join_fields(row) + "\n";
    }
    // The rows past the restart time go aside before the file is cut back: a crash in between
    // leaves them in both places, never in neither.
    if (dropped > 0 || !cut_short.empty())
      write_aside(superseded_, file_.filename().string(), later + cut_short + (cut_short.empty() ? "" : "\n"));
    if (rebuilt != text) write_text_atomically(file_, rebuilt);
  }
  out_.reset(std::fopen(file_.c_str(), "ab"));
  if (!out_) throw std::runtime_error("cannot open " + file_.string() + " to append monitor rows");
  return dropped;
}

void MonitorCsv::set(std::string_view name, double value) {
  for (Column& c : columns_) {
    if (c.name == name) {
      c.value = value;
      return;
    }
  }
  throw std::invalid_argument("no monitor column '" + std::string(name) + "'");
}

void MonitorCsv::write_row(double time) {
  if (!out_) throw std::logic_error("monitor row written before MonitorCsv::start");
  std::string line = format_real(time);
  for (Column& c : columns_) {
    line += ',';
    std::optional<double> v = c.value;
    if (!v && c.provider) v = c.provider();
    if (v) line += format_real(*v);
    c.value.reset();
  }
  line += '\n';
  if (fault_due(FaultPoint::MonitorRow)) {
    // The crash-test hook: half a row on disk, then the crash.
    std::fwrite(line.data(), 1, line.size() / 2, out_.get());
    std::fflush(out_.get());
    kill_now();
  }
  if (std::fwrite(line.data(), 1, line.size(), out_.get()) != line.size() || std::fflush(out_.get()) != 0)
    throw std::runtime_error("cannot append to " + file_.string() + " (disk full?)");
}

}  // namespace tribofix::des::io

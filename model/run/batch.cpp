// tribofix batch: command line, scenario plan, validation, folders and manifests, summary CSV
// and the plot script (model/run/batch.h). The child processes are in batch_exec.cpp.
#include "model/run/batch.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>

#include "des/io/atomic_file.h"
#include "model/input/mfix_parser.h"
#include "model/input/validation.h"
#include "model/run/module_table.h"
#include "model/run/restart_file.h"
#include "model/run/run_log.h"
#include "model/run/run_loop.h"
#include "tribofix/build_config.h"

namespace tribofix::run {
namespace {

namespace fs = std::filesystem;

constexpr const char* kBatchUsage =
    "usage: tribofix batch [-f FILE] --vary KEY=v1,v2[,...] [--vary KEY2=...] [--jobs N] [--out DIR]\n"
    "                      [--check] [--no-plots] [-l LEVEL] [KEY=VALUE ...]\n"
    "\n"
    "Runs every combination of the --vary values (the cross product) as its own scenario, each in its\n"
    "own folder, and compares them.\n"
    "\n"
    "  -f, --file FILE     the case (default: mfix.dat, or the one *.mfx in this folder)\n"
    "  --vary KEY=v1,v2    values of one keyword, comma separated, in mfix.dat syntax (quotes\n"
    "                      optional for strings; commas inside quotes or @( ) do not split).\n"
    "                      KEY may have indices: --vary 'DES_EN_INPUT(1)=0.7,0.9'. Repeatable.\n"
    "  KEY=VALUE           overrides for every scenario (applied before the scenario's values)\n"
    "  --jobs N            run up to N scenarios at a time (default 1)\n"
    "  --out DIR           batch folder (default: batch/ next to the input file)\n"
    "  --check             validate every scenario, print the plan, run nothing\n"
    "  --no-plots          write summary.csv only (no call of scripts/compare_scenarios.py)\n"
    "  -l, --log LEVEL     console level of the runs (in their logs): ERROR, WARNING, STATUS, INFO\n"
    "  -h, --help          print this help\n"
    "\n"
    "Every scenario's deck (file, overrides, its values) is validated before anything runs.\n"
    "DIR/<KEY=VALUE[__KEY2=VALUE2]>/ holds a copy of the case files (input file, particle_input.*,\n"
    "usr_* sources), batch_scenario.txt (what the folder was made from, with hashes), the run's\n"
    "outputs, batch.log (the run's console) and batch_attempts.csv; batch_done.txt marks a run\n"
    "that reached TSTOP.\n"
    "Running the same command again skips finished scenarios, continues interrupted ones from their\n"
    "restart file (RUN_TYPE = 'RESTART_1'), and refuses folders made from another input file, other\n"
    "case files or other values. SIGINT / SIGTERM stop the runs after their current step with a\n"
    "restart written. A failing scenario does not stop the others.\n"
    "DIR/comparison/summary.csv: one row per scenario (values, status, final time, wall time, and\n"
    "for every numeric monitor column its final value and its time average over the second half of\n"
    "the run); DIR/comparison/<column>.png: one line per scenario against time, drawn by\n"
    "scripts/compare_scenarios.py DIR (runnable by hand; needs python3-matplotlib).\n"
    "Exit: 0 all finished, 1 bad input or a scenario failed or stopped early, 2 bad command line,\n"
    "128+N interrupted by signal N.\n";

constexpr const char* kManifestName = "batch_scenario.txt";
constexpr const char* kDoneName = "batch_done.txt";
constexpr const char* kAttemptsName = "batch_attempts.csv";
constexpr const char* kChildLogName = "batch.log";
constexpr const char* kLockName = ".batch.lock";

int usage_error(const std::string& message) {
  std::cerr << "tribofix batch: " << message << "\n" << kBatchUsage;
  return 2;
}

std::string upper(std::string_view text) {
  std::string out;
  for (char c : text)
    if (c != ' ') out += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

std::string unquoted(const std::string& value) {
  if (value.size() >= 2 && (value.front() == '\'' || value.front() == '"') && value.back() == value.front())
    return value.substr(1, value.size() - 2);
  return value;
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string number(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

std::string short_number(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.4E", value);
  return buffer;
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

// Local time, ISO 8601 to the second; `seconds_ago` back from now (an attempt's start from its end).
std::string now_text(double seconds_ago = 0.0) {
  const std::time_t t = std::time(nullptr) - static_cast<std::time_t>(std::llround(seconds_ago));
  std::tm tm{};
  ::localtime_r(&t, &tm);
  char buffer[64];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%S", &tm);
  return buffer;
}

void write_atomically(const fs::path& target, const std::string& text) {
  const fs::path temporary = des::io::temporary_path(target);
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + temporary.string());
  }
  des::io::sync_path(temporary);
  des::io::commit_file(temporary, target);
}

fs::path default_input_file(std::string& error) {
  if (fs::exists("mfix.dat")) return "mfix.dat";
  std::vector<fs::path> projects;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(".", ec))
    if (entry.path().extension() == ".mfx") projects.push_back(entry.path().filename());
  if (projects.size() == 1) return projects.front();
  error = projects.empty() ? "no input file: mfix.dat not found in " + fs::current_path().string() + " (give -f FILE)"
                           : "no mfix.dat and several .mfx files here; choose one with -f FILE";
  return {};
}

// The case files a run reads from its folder: the input file, the particle file(s) and the usr
// hooks (sources and the headers they include).
std::vector<fs::path> case_files(const fs::path& case_dir, const fs::path& input_file) {
  std::vector<fs::path> files{input_file};
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(case_dir, ec)) {
    std::error_code fec;
    if (!e.is_regular_file(fec)) continue;
    const std::string name = e.path().filename().string();
    const std::string ext = e.path().extension().string();
    const bool particles = name == "particle_input.csv" || name == "particle_input.dat";
    static const std::set<std::string> usr_ext{".cpp", ".cc", ".cxx", ".c", ".h", ".hpp", ".inc", ".f90", ".F90", ".f", ".fi"};
    const bool usr = name.rfind("usr_", 0) == 0 && usr_ext.count(ext) != 0;
    if ((particles || usr) && e.path().filename() != input_file.filename()) files.push_back(e.path());
  }
  std::sort(files.begin() + 1, files.end());
  return files;
}

struct Vary {
  std::string key;                  // as typed before '=' (the override's left side)
  std::string label;                // upper case, no spaces: the summary column and folder part
  std::vector<std::string> values;  // as typed
  int argno = 0;
};

enum class Start { New, Resume, Finished };

struct Scenario {
  std::string name;
  std::vector<std::string> values;   // one per --vary, as typed
  std::vector<std::string> overrides;
  std::vector<int> positions;
  fs::path dir;
  std::string run_name;
  double tstop = 0.0;
  std::string manifest;
  Start start = Start::New;
  bool exists = false;
  std::optional<batch::FileLock> lock;
  // after the run
  std::string status = "not run";
  bool ran = false;
};

std::string scenario_manifest(const Scenario& s, const std::vector<Vary>& varies, const fs::path& input_file,
                              const std::vector<std::pair<std::string, std::string>>& hashes,
                              const std::vector<std::string>& common) {
  std::ostringstream m;
  m << "# tribofix batch: what this scenario folder was made from. A batch refuses to reuse the folder\n"
       "# when any of it changes; run the changed case with another --out instead.\n"
    << "format 1\n"
    << "scenario " << s.name << "\n"
    << "input " << input_file.filename().string() << "\n";
  for (const auto& [name, hash] : hashes) m << "file " << name << " fnv1a64:" << hash << "\n";
  for (const std::string& o : common) m << "override " << o << "\n";
  for (std::size_t k = 0; k < varies.size(); ++k) m << "vary " << varies[k].key << "=" << s.values[k] << "\n";
  return m.str();
}

std::vector<std::string> manifest_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line.front() != '#') lines.push_back(line);
  return lines;
}

// Moves the outputs of an earlier attempt that left no restart file out of the way (a NEW run
// refuses to start over them), into attempt-N/ of the scenario folder: nothing is deleted.
void move_aside(const fs::path& dir, const std::string& run_name) {
  const std::vector<fs::path> previous = previous_outputs(dir, run_name);
  if (previous.empty()) return;
  int n = 1;
  while (fs::exists(dir / ("attempt-" + std::to_string(n)))) ++n;
  const fs::path aside = dir / ("attempt-" + std::to_string(n));
  fs::create_directory(aside);
  for (const fs::path& p : previous) fs::rename(p, aside / p.filename());
}

double attempts_wall_time(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  double total = 0.0;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    const std::size_t comma = line.rfind(',');
    if (comma == std::string::npos) continue;
    char* end = nullptr;
    const double v = std::strtod(line.c_str() + comma + 1, &end);
    if (end != line.c_str() + comma + 1 && std::isfinite(v)) total += v;
  }
  return total;
}

std::optional<double> restart_time(const fs::path& dir, const std::string& run_name) {
  const fs::path file = restart_path(dir, run_name);
  std::error_code ec;
  if (!fs::exists(file, ec)) return std::nullopt;
  try {
    return read_restart(file).time;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

struct Options {
  fs::path input_file;
  std::vector<Vary> varies;
  std::vector<std::string> overrides;
  std::vector<int> positions;
  int jobs = 1;
  fs::path out;
  bool check = false;
  bool plots = true;
  std::string level = "STATUS";
};

// Errors and warnings of every scenario, each printed once with the scenarios it concerns.
struct ScenarioDiagnostics {
  std::vector<std::string> order;
  std::map<std::string, std::vector<std::string>> scenarios;
  std::map<std::string, bool> is_error;
  void add(const input::Diagnostic& d, const std::string& scenario) {
    const std::string text = d.format();
    if (!scenarios.count(text)) order.push_back(text);
    std::vector<std::string>& list = scenarios[text];
    if (list.empty() || list.back() != scenario) list.push_back(scenario);
    is_error[text] = d.severity == input::Severity::Error;
  }
  void print(std::size_t scenario_count, std::ostream& out) const {
    for (const std::string& text : order) {
      const std::vector<std::string>& list = scenarios.at(text);
      std::string who;
      if (list.size() == scenario_count && scenario_count > 1) {
        who = "all scenarios";
      } else {
        who = list.size() == 1 ? "scenario " : "scenarios ";
        for (std::size_t k = 0; k < list.size(); ++k) who += (k ? ", " : "") + list[k];
      }
      out << "tribofix batch: " << who << ": " << text << "\n";
    }
  }
};

int parse_command_line(int argc, char** argv, Options& o) {
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto value_of = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    if (arg == "-h" || arg == "--help") {
      std::cout << kBatchUsage;
      return 0;
    } else if (arg == "-f" || arg == "--file") {
      const char* v = value_of();
      if (!v) return usage_error(arg + " needs a file name");
      o.input_file = v;
    } else if (arg == "--vary" || arg.rfind("--vary=", 0) == 0) {
      const char* v = arg == "--vary" ? value_of() : argv[i] + 7;
      if (!v) return usage_error("--vary needs KEY=v1,v2,...");
      const std::string text = v;
      const std::size_t equals = text.find('=');
      if (equals == std::string::npos || equals == 0)
        return usage_error("--vary " + text + ": expected KEY=v1,v2,... (e.g. --vary DES_ES_MODEL=COULOMB,DIPOLE)");
      Vary vary;
      vary.key = text.substr(0, equals);
      vary.key.erase(std::remove(vary.key.begin(), vary.key.end(), ' '), vary.key.end());
      vary.label = upper(vary.key);
      vary.values = batch::split_values(std::string_view(text).substr(equals + 1));
      vary.argno = i;
      for (std::size_t k = 0; k < vary.values.size(); ++k) {
        if (vary.values[k].empty())
          return usage_error("--vary " + text + ": value " + std::to_string(k + 1) + " of " + vary.label + " is empty");
        for (std::size_t j = 0; j < k; ++j)
          if (vary.values[j] == vary.values[k])
            return usage_error("--vary " + text + ": " + vary.label + " value " + vary.values[k] + " is given twice");
      }
      const std::string name = vary.label.substr(0, vary.label.find('('));
      if (name == "RUN_TYPE")
        return usage_error("--vary RUN_TYPE: batch sets RUN_TYPE itself (NEW, then RESTART_1 to continue)");
      for (const Vary& other : o.varies)
        if (other.label == vary.label) return usage_error("--vary " + vary.label + " is given twice; list all its values in one --vary");
      o.varies.push_back(std::move(vary));
    } else if (arg == "--jobs" || arg == "-j") {
      const char* v = value_of();
      char* end = nullptr;
      const long n = v ? std::strtol(v, &end, 10) : 0;
      if (!v || *end != '\0' || n < 1 || n > 1024) return usage_error(arg + " needs a whole number of jobs from 1 to 1024");
      o.jobs = static_cast<int>(n);
    } else if (arg == "--out" || arg == "-o") {
      const char* v = value_of();
      if (!v || !*v) return usage_error(arg + " needs a folder");
      o.out = v;
    } else if (arg == "--check") {
      o.check = true;
    } else if (arg == "--no-plots") {
      o.plots = false;
    } else if (arg == "-l" || arg == "--log") {
      const char* v = value_of();
      LogLevel level{};
      if (!v || !parse_log_level(v, level)) return usage_error(arg + " needs ERROR, WARNING, STATUS or INFO");
      o.level = upper(v);
    } else if (arg.find('=') != std::string::npos && arg.front() != '-') {
      const std::string name = upper(arg.substr(0, arg.find('=')));
      if (name.substr(0, name.find('(')) == "RUN_TYPE")
        return usage_error("RUN_TYPE: batch sets RUN_TYPE itself (NEW, then RESTART_1 to continue)");
      o.overrides.push_back(arg);
      o.positions.push_back(i);
    } else {
      return usage_error("unknown argument '" + arg + "'");
    }
  }
  if (o.varies.empty()) return usage_error("nothing to vary: give at least one --vary KEY=v1,v2,...");
  for (const std::string& ov : o.overrides) {
    const std::string name = upper(ov.substr(0, ov.find('=')));
    for (const Vary& v : o.varies)
      if (v.label == name) return usage_error(name + " is both varied (--vary) and overridden (" + ov + ")");
  }
  return -1;  // go on
}

std::string plan_word(const Scenario& s) {
  switch (s.start) {
    case Start::Finished: return "finished earlier: not rerun";
    case Start::Resume: return "continues from its restart file";
    case Start::New: return s.exists ? "starts again (no restart file)" : "new";
  }
  return "";
}

void write_summary(const fs::path& dir, const std::vector<Scenario>& scenarios, const std::vector<Vary>& varies) {
  std::vector<std::vector<batch::ColumnStats>> stats;
  std::vector<std::string> columns;  // union, in first-seen order
  for (const Scenario& s : scenarios) {
    stats.push_back(batch::monitor_stats(s.dir / (s.run_name + "_monitor.csv")));
    for (const batch::ColumnStats& c : stats.back())
      if (std::find(columns.begin(), columns.end(), c.name) == columns.end()) columns.push_back(c.name);
  }
  std::ostringstream csv;
  csv << "scenario";
  for (const Vary& v : varies) csv << "," << csv_field(v.label);
  csv << ",status,final_time_s,wall_time_s,log,monitor";
  for (const std::string& c : columns) csv << "," << csv_field(c + "_final") << "," << csv_field(c + "_mean_2nd_half");
  csv << "\n";
  for (std::size_t n = 0; n < scenarios.size(); ++n) {
    const Scenario& s = scenarios[n];
    csv << csv_field(s.name);
    for (const std::string& v : s.values) csv << "," << csv_field(unquoted(v));
    csv << "," << s.status;
    const std::optional<double> t = restart_time(s.dir, s.run_name);
    csv << "," << (t ? number(*t) : "");
    csv << "," << number(attempts_wall_time(s.dir / kAttemptsName));
    csv << "," << csv_field((fs::path(s.name) / kChildLogName).string());
    const fs::path monitor = fs::path(s.name) / (s.run_name + "_monitor.csv");
    csv << "," << (fs::exists(dir / monitor) ? csv_field(monitor.string()) : "");
    for (const std::string& c : columns) {
      const auto it = std::find_if(stats[n].begin(), stats[n].end(), [&](const auto& x) { return x.name == c; });
      const bool have = it != stats[n].end();
      csv << "," << (have && it->final_value ? number(*it->final_value) : "");
      csv << "," << (have && it->second_half_mean ? number(*it->second_half_mean) : "");
    }
    csv << "\n";
  }
  fs::create_directories(dir / "comparison");
  write_atomically(dir / "comparison" / "summary.csv", csv.str());
}

void draw_plots(const fs::path& dir) {
  const fs::path script = fs::path(build_config::kSourceRoot) / "scripts" / "compare_scenarios.py";
  const fs::path python = "/usr/bin/python3";
  const fs::path log = dir / "comparison" / "plots.log";
  std::error_code ec;
  fs::remove(log, ec);
  if (!fs::exists(python) || !fs::exists(script)) {
    std::cerr << "tribofix batch: warning: no plots: " << (fs::exists(python) ? script : python).string()
              << " not found; summary.csv is complete\n";
    return;
  }
  const int code = batch::run_helper({python.string(), script.string(), fs::absolute(dir).string()}, log);
  if (code != 0) {
    std::string last;
    std::istringstream in(read_text(log));
    for (std::string line; std::getline(in, line);)
      if (!line.empty()) last = line;
    std::cerr << "tribofix batch: warning: the plots were not drawn (" << last << "; see " << log.string()
              << "); summary.csv is complete\n";
  }
}

}  // namespace

namespace batch {

std::vector<std::string> split_values(std::string_view list) {
  std::vector<std::string> values;
  std::string current;
  char quote = 0;
  int depth = 0;
  const auto push = [&] {
    std::size_t b = current.find_first_not_of(" \t");
    std::size_t e = current.find_last_not_of(" \t");
    values.push_back(b == std::string::npos ? std::string() : current.substr(b, e - b + 1));
    current.clear();
  };
  for (char c : list) {
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '\'' || c == '"') {
      quote = c;
    } else if (c == '(') {
      ++depth;
    } else if (c == ')') {
      if (depth > 0) --depth;
    } else if (c == ',' && depth == 0) {
      push();
      continue;
    }
    current += c;
  }
  push();
  return values;
}

std::string sanitize(std::string_view text) {
  std::string out;
  for (char c : text) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (c == '\'' || c == '"' || c == ')') continue;
    if (std::isalnum(u) || c == '.' || c == '_' || c == '-' || c == '=' || c == '+') out += c;
    else if (out.empty() || out.back() != '_') out += '_';
  }
  if (out.empty() || out.front() == '.' || out.front() == '-') out.insert(out.begin(), '_');
  return out;
}

namespace {
constexpr std::uint64_t kFnvOffset = 14695981039346656037ull;
void fnv_add(std::uint64_t& h, const char* data, std::size_t size) {
  for (std::size_t k = 0; k < size; ++k) {
    h ^= static_cast<unsigned char>(data[k]);
    h *= 1099511628211ull;
  }
}
std::string hex(std::uint64_t h) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}
}  // namespace

std::optional<std::string> file_hash(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  std::uint64_t h = kFnvOffset;
  std::vector<char> buffer(65536);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    fnv_add(h, buffer.data(), static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) return std::nullopt;
  return hex(h);
}

std::string text_hash(std::string_view text) {
  std::uint64_t h = kFnvOffset;
  fnv_add(h, text.data(), text.size());
  return hex(h);
}

std::vector<ColumnStats> monitor_stats(const fs::path& monitor_csv) {
  std::ifstream in(monitor_csv);
  std::string header;
  if (!in || !std::getline(in, header)) return {};
  const auto split = [](const std::string& line) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream s(line);
    while (std::getline(s, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    return cells;
  };
  const std::vector<std::string> names = split(header);
  if (names.size() < 2) return {};
  std::vector<std::vector<std::optional<double>>> rows;
  std::vector<bool> numeric(names.size(), true);
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    const std::vector<std::string> cells = split(line);
    std::vector<std::optional<double>> row(names.size());
    for (std::size_t k = 0; k < names.size() && k < cells.size(); ++k) {
      if (cells[k].empty()) continue;
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(cells[k].c_str(), &end);
      if (end == cells[k].c_str() || *end != '\0') numeric[k] = false;
      else row[k] = v;
    }
    if (!row[0]) continue;  // a row without time
    rows.push_back(std::move(row));
  }
  if (rows.empty()) return {};
  const double t_first = *rows.front()[0];
  const double t_last = *rows.back()[0];
  const double t_mid = 0.5 * (t_first + t_last);
  std::vector<ColumnStats> out;
  for (std::size_t k = 1; k < names.size(); ++k) {
    if (!numeric[k]) continue;
    ColumnStats c;
    c.name = names[k];
    std::vector<std::pair<double, double>> points;
    for (const auto& row : rows)
      if (row[k]) points.emplace_back(*row[0], *row[k]);
    if (rows.back()[k]) c.final_value = *rows.back()[k];
    if (!points.empty()) {
      const double a = std::max(t_mid, points.front().first);
      const double b = points.back().first;
      if (b > a) {
        double integral = 0.0;
        for (std::size_t p = 1; p < points.size(); ++p) {
          const auto [t0, v0] = points[p - 1];
          const auto [t1, v1] = points[p];
          const double lo = std::max(t0, a), hi = std::min(t1, b);
          if (!(hi > lo) || !(t1 > t0)) continue;
          const double vlo = v0 + (v1 - v0) * (lo - t0) / (t1 - t0);
          const double vhi = v0 + (v1 - v0) * (hi - t0) / (t1 - t0);
          integral += 0.5 * (vlo + vhi) * (hi - lo);
        }
        c.second_half_mean = integral / (b - a);
      } else {
        double sum = 0.0;
        int count = 0;
        for (const auto& [t, v] : points)
          if (t >= a) {
            sum += v;
            ++count;
          }
        if (count > 0) c.second_half_mean = sum / count;
      }
    }
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace batch

int batch_main(int argc, char** argv) {
  Options o;
  if (const int code = parse_command_line(argc, argv, o); code >= 0) return code;

  if (o.input_file.empty()) {
    std::string error;
    o.input_file = default_input_file(error);
    if (o.input_file.empty()) return usage_error(error);
  }
  std::error_code ec;
  if (!fs::is_regular_file(o.input_file, ec)) {
    std::cerr << "tribofix batch: " << o.input_file.string() << ": cannot open the input file\n";
    return 1;
  }
  const fs::path case_dir = fs::absolute(o.input_file).parent_path().lexically_normal();
  const fs::path out = o.out.empty() ? case_dir / "batch" : fs::absolute(o.out).lexically_normal();

  // The scenarios: the cross product, the first --vary slowest.
  std::vector<Scenario> scenarios;
  std::size_t total = 1;
  for (const Vary& v : o.varies) total *= v.values.size();
  if (total > 10000) {
    std::cerr << "tribofix batch: " << total << " scenarios is more than the 10000 a batch takes\n";
    return 2;
  }
  for (std::size_t n = 0; n < total; ++n) {
    Scenario s;
    std::size_t rest = n;
    std::vector<std::size_t> pick(o.varies.size());
    for (std::size_t k = o.varies.size(); k-- > 0;) {
      pick[k] = rest % o.varies[k].values.size();
      rest /= o.varies[k].values.size();
    }
    s.overrides = o.overrides;
    s.positions = o.positions;
    for (std::size_t k = 0; k < o.varies.size(); ++k) {
      const std::string& value = o.varies[k].values[pick[k]];
      s.values.push_back(value);
      if (!s.name.empty()) s.name += "__";
      s.name += batch::sanitize(o.varies[k].label + "=" + value);
      s.overrides.push_back(o.varies[k].key + "=" + value);
      s.positions.push_back(o.varies[k].argno);
    }
    if (s.name.size() > 180) s.name = s.name.substr(0, 160) + "_" + batch::text_hash(s.name);
    s.dir = out / s.name;
    scenarios.push_back(std::move(s));
  }
  {
    std::set<std::string> names;
    for (const Scenario& s : scenarios)
      if (!names.insert(s.name).second) {
        std::cerr << "tribofix batch: two scenarios would share the folder " << s.name
                  << " (values that differ only in characters a folder name cannot hold); write them differently\n";
        return 2;
      }
  }

  // Validate every scenario's deck before anything runs.
  const input::KeywordRegistry registry = build_registry();
  ScenarioDiagnostics problems;
  int errors = 0;
  for (Scenario& s : scenarios) {
    input::Deck deck(registry);
    input::Diagnostics diagnostics;
    input::parse_mfix_file(o.input_file, deck, diagnostics);
    for (std::size_t n = 0; n < s.overrides.size(); ++n)
      input::parse_override(s.overrides[n], s.positions[n], deck, diagnostics);
    input::parse_override("RUN_TYPE=NEW", 0, deck, diagnostics);
    validate_input(deck, o.input_file.string(), diagnostics);
    for (const input::Diagnostic& d : diagnostics.all()) problems.add(d, s.name);
    if (diagnostics.has_errors()) {
      errors += diagnostics.error_count();
      continue;
    }
    try {
      s.run_name = deck.string("RUN_NAME");
      s.tstop = deck.real_if_defined("TSTOP").value_or(0.0);
    } catch (const std::exception& e) {
      std::cerr << "tribofix batch: scenario " << s.name << ": " << e.what() << "\n";
      ++errors;
    }
  }
  problems.print(scenarios.size(), std::cerr);
  if (errors > 0) {
    std::cerr << "tribofix batch: errors in " << o.input_file.string() << " or the command line (above); no scenario was run.\n";
    return 1;
  }

  // The case files and their hashes (the scenario folders' identity).
  const std::vector<fs::path> files = case_files(case_dir, fs::absolute(o.input_file).lexically_normal());
  std::vector<std::pair<std::string, std::string>> hashes;
  for (const fs::path& f : files) {
    const std::optional<std::string> h = batch::file_hash(f);
    if (!h) {
      std::cerr << "tribofix batch: cannot read " << f.string() << "\n";
      return 1;
    }
    hashes.emplace_back(f.filename().string(), *h);
  }
  for (Scenario& s : scenarios) s.manifest = scenario_manifest(s, o.varies, o.input_file, hashes, o.overrides);

  // Existing folders: made from the same inputs, not in use; finished, to continue, or to start.
  std::optional<batch::FileLock> batch_lock;
  if (!o.check) {
    try {
      fs::create_directories(out);
    } catch (const std::exception& e) {
      std::cerr << "tribofix batch: cannot create " << out.string() << ": " << e.what() << "\n";
      return 1;
    }
    std::string error;
    batch_lock = batch::FileLock::try_lock(out / kLockName, error);
    if (!batch_lock) {
      std::cerr << "tribofix batch: " << error << "\n";
      return 1;
    }
  }
  int refused = 0;
  for (Scenario& s : scenarios) {
    if (!fs::exists(s.dir, ec)) continue;
    s.exists = true;
    const fs::path manifest = s.dir / kManifestName;
    if (!fs::is_regular_file(manifest, ec)) {
      std::cerr << "tribofix batch: scenario " << s.name << ": " << s.dir.string() << " exists but was not made by tribofix batch (no "
                << kManifestName << "); move it away or choose another --out\n";
      ++refused;
      continue;
    }
    const std::vector<std::string> was = manifest_lines(read_text(manifest));
    const std::vector<std::string> now = manifest_lines(s.manifest);
    if (was != now) {
      std::cerr << "tribofix batch: scenario " << s.name << ": " << s.dir.string()
                << " was made from another case; refusing to mix its results with this one's. Differences:\n";
      for (const std::string& line : was)
        if (std::find(now.begin(), now.end(), line) == now.end()) std::cerr << "    was: " << line << "\n";
      for (const std::string& line : now)
        if (std::find(was.begin(), was.end(), line) == was.end()) std::cerr << "    now: " << line << "\n";
      std::cerr << "  Run the changed case with another --out (or move " << out.string() << " away).\n";
      ++refused;
      continue;
    }
    if (fs::exists(s.dir / kDoneName, ec)) s.start = Start::Finished;
    else if (fs::exists(restart_path(s.dir, s.run_name), ec)) s.start = Start::Resume;
    if (!o.check && s.start != Start::Finished) {
      std::string error;
      s.lock = batch::FileLock::try_lock(s.dir / kLockName, error);
      if (!s.lock) {
        std::cerr << "tribofix batch: scenario " << s.name << ": " << error << "\n";
        ++refused;
      }
    }
  }
  if (refused > 0) {
    std::cerr << "tribofix batch: " << refused << " scenario folder" << (refused == 1 ? "" : "s")
              << " refused (above); no scenario was run.\n";
    return 1;
  }

  std::cout << "tribofix batch: " << scenarios.size() << " scenario" << (scenarios.size() == 1 ? "" : "s") << " of "
            << o.input_file.string() << " in " << out.string() << " (" << o.jobs << " at a time)\n";
  for (const Scenario& s : scenarios) std::cout << "  " << s.name << "  " << plan_word(s) << "\n";
  std::cout.flush();
  if (o.check) return 0;

  // New folders: filled under a temporary name, then renamed, so a folder with its manifest is
  // always complete.
  for (Scenario& s : scenarios) {
    if (s.exists) continue;
    const fs::path partial = out / ("." + s.name + ".partial");
    try {
      fs::remove_all(partial);  // our own leftover of an interrupted batch
      fs::create_directory(partial);
      for (const fs::path& f : files) fs::copy_file(f, partial / f.filename());
      write_atomically(partial / kManifestName, s.manifest);
      std::ofstream(partial / kAttemptsName) << "started,run_type,exit,wall_time_s\n";
      fs::rename(partial, s.dir);
      des::io::sync_path(out);
    } catch (const std::exception& e) {
      std::cerr << "tribofix batch: cannot make the scenario folder " << s.dir.string() << ": " << e.what() << "\n";
      return 1;
    }
    std::string error;
    s.lock = batch::FileLock::try_lock(s.dir / kLockName, error);
    if (!s.lock) {
      std::cerr << "tribofix batch: scenario " << s.name << ": " << error << "\n";
      return 1;
    }
  }

  // The runs.
  const std::string exe = batch::self_executable().string();
  std::vector<batch::ChildSpec> specs;
  std::vector<std::size_t> spec_scenario;
  std::vector<std::string> spec_run_type;
  for (std::size_t n = 0; n < scenarios.size(); ++n) {
    Scenario& s = scenarios[n];
    if (s.start == Start::Finished) {
      s.status = "finished";
      continue;
    }
    if (s.start == Start::New && s.exists) {
      try {
        move_aside(s.dir, s.run_name);
      } catch (const std::exception& e) {
        std::cerr << "tribofix batch: scenario " << s.name << ": cannot move the earlier outputs aside: " << e.what() << "\n";
        s.status = "failed";
        continue;
      }
    }
    batch::ChildSpec spec;
    spec.dir = s.dir;
    spec.log = s.dir / kChildLogName;
    spec.lock_fd = s.lock ? s.lock->fd() : -1;
    const std::string run_type = s.start == Start::Resume ? "RESTART_1" : "NEW";
    spec.argv = {exe, "-f", o.input_file.filename().string(), "-l", o.level};
    for (const std::string& ov : s.overrides) spec.argv.push_back(ov);
    spec.argv.push_back("RUN_TYPE=" + run_type);
    specs.push_back(std::move(spec));
    spec_scenario.push_back(n);
    spec_run_type.push_back(run_type);
  }

  std::size_t done = 0;
  int signal_number = 0;
  const auto on_done = [&](std::size_t k, const batch::ChildOutcome& outcome) {
    Scenario& s = scenarios[spec_scenario[k]];
    if (!outcome.started) return;  // interrupted before it started: "not run"
    s.ran = true;
    const batch::ChildResult& r = outcome.result;
    {
      std::ofstream attempts(s.dir / kAttemptsName, std::ios::app);
      attempts << now_text(r.wall_seconds) << "," << spec_run_type[k] << ","
               << (r.exited ? std::to_string(r.code) : "signal " + std::to_string(r.code)) << "," << number(r.wall_seconds)
               << "\n";
    }
    const std::optional<double> t = restart_time(s.dir, s.run_name);
    const std::string where = (s.dir / kChildLogName).string();
    std::string line;
    if (r.exited && r.code == 0 && t && *t >= s.tstop * (1.0 - 1e-9)) {
      try {
        write_atomically(s.dir / kDoneName, "finished at t = " + number(*t) + " s, " + now_text() + "\n");
        s.status = "finished";
        line = "finished at t = " + short_number(*t) + " s";
      } catch (const std::exception& e) {
        s.status = "failed";
        line = std::string("ran to TSTOP but the marker could not be written: ") + e.what();
      }
    } else if (r.exited && r.code == 0) {
      s.status = batch::interrupted() ? "interrupted" : "stopped";
      line = "stopped at t = " + (t ? short_number(*t) : std::string("?")) + " s before TSTOP (" + where +
             "); the next batch continues it from its restart file";
    } else {
      s.status = "failed";
      line = (r.exited ? "failed (exit " + std::to_string(r.code) + ")" : "killed by signal " + std::to_string(r.code)) +
             ": see " + where;
    }
    ++done;
    std::cout << "  [" << done << "/" << specs.size() << "] " << s.name << ": " << line << " (" << short_number(r.wall_seconds)
              << " s)\n";
    std::cout.flush();
  };
  signal_number = batch::run_children(specs, o.jobs, on_done);

  try {
    write_summary(out, scenarios, o.varies);
  } catch (const std::exception& e) {
    std::cerr << "tribofix batch: cannot write the summary: " << e.what() << "\n";
    return 1;
  }
  if (signal_number == 0 && o.plots) draw_plots(out);

  int finished = 0;
  std::vector<const Scenario*> not_finished;
  for (const Scenario& s : scenarios) {
    if (s.status == "finished") ++finished;
    else not_finished.push_back(&s);
  }
  std::cout << "tribofix batch: " << finished << " of " << scenarios.size() << " scenarios finished; summary "
            << (out / "comparison" / "summary.csv").string() << "\n";
  for (const Scenario* s : not_finished)
    std::cout << "  " << s->status << ": " << s->name << " (log " << (s->dir / kChildLogName).string() << ")\n";
  if (signal_number != 0) {
    std::cerr << "tribofix batch: interrupted by signal " << signal_number
              << "; the runs wrote their restart files; run the same command again to continue\n";
    return 128 + signal_number;
  }
  return not_finished.empty() ? 0 : 1;
}

}  // namespace tribofix::run

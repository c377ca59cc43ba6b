#include "des/particle_input.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string_view>
#include <system_error>

namespace tribofix::des {

namespace fs = std::filesystem;

const char* format_name(ParticleFileFormat format) {
  switch (format) {
    case ParticleFileFormat::Csv: return "particle_input.csv";
    case ParticleFileFormat::DatVersion1: return "particle_input.dat Version 1.0";
    case ParticleFileFormat::DatVersion2: return "particle_input.dat Version 2.0";
  }
  return "?";
}

std::string usr_var_column(int i) { return "des_usr_var(" + std::to_string(i) + ")"; }

std::optional<fs::path> find_particle_file(const fs::path& case_dir) {
  std::error_code ec;
  for (const char* name : {"particle_input.csv", "particle_input.dat"}) {
    const fs::path candidate = case_dir / name;
    if (fs::is_regular_file(candidate, ec)) return candidate;
  }
  return std::nullopt;
}

namespace {

std::string lower(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string_view trim(std::string_view text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front()))) text.remove_prefix(1);
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.remove_suffix(1);
  return text;
}

// A Fortran list-directed real: [sign] digits [. digits] [E|D [sign] digits], at least one digit
// in the mantissa. nullopt when the token is not such a number; non-finite results (1E999) are
// reported by the caller through the `finite` flag.
struct Number {
  bool ok = false;
  bool finite = true;
  double value = 0.0;
};

Number parse_number(std::string_view token) {
  Number result;
  char buffer[80];
  if (token.empty() || token.size() >= sizeof buffer) return result;
  std::size_t n = 0;
  std::size_t i = 0;
  if (token[i] == '+' || token[i] == '-') {
    if (token[i] == '-') buffer[n++] = '-';
    ++i;
  }
  std::size_t digits = 0;
  while (i < token.size() && std::isdigit(static_cast<unsigned char>(token[i]))) buffer[n++] = token[i++], ++digits;
  if (i < token.size() && token[i] == '.') {
    buffer[n++] = token[i++];
    while (i < token.size() && std::isdigit(static_cast<unsigned char>(token[i]))) buffer[n++] = token[i++], ++digits;
  }
  if (digits == 0) return result;
  if (i < token.size() && (token[i] == 'e' || token[i] == 'E' || token[i] == 'd' || token[i] == 'D')) {
    buffer[n++] = 'e';
    ++i;
    if (i < token.size() && (token[i] == '+' || token[i] == '-')) buffer[n++] = token[i++];
    std::size_t exponent_digits = 0;
    while (i < token.size() && std::isdigit(static_cast<unsigned char>(token[i])))
      buffer[n++] = token[i++], ++exponent_digits;
    if (exponent_digits == 0) return result;
  }
  if (i != token.size()) return result;
  const auto [ptr, ec] = std::from_chars(buffer, buffer + n, result.value);
  if (ec == std::errc::result_out_of_range) {
    result.ok = true;
    result.finite = false;
    return result;
  }
  if (ec != std::errc() || ptr != buffer + n) return result;
  result.ok = true;
  result.finite = std::isfinite(result.value);
  return result;
}

bool looks_non_finite(std::string_view token) {
  const std::string t = lower(trim(token));
  const std::string_view s =
      (!t.empty() && (t[0] == '+' || t[0] == '-')) ? std::string_view(t).substr(1) : std::string_view(t);
  return s == "nan" || s == "inf" || s == "infinity" || s.rfind("nan(", 0) == 0;
}

// Whitespace and commas separate list-directed values.
void split_list(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (std::isspace(static_cast<unsigned char>(line[i])) || line[i] == ',')) ++i;
    const std::size_t start = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i])) && line[i] != ',') ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
}

std::vector<std::string_view> split_list(std::string_view line) {
  std::vector<std::string_view> tokens;
  split_list(line, tokens);
  return tokens;
}

void split_csv(std::string_view line, std::vector<std::string_view>& fields) {
  fields.clear();
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(
        trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
}

std::vector<std::string_view> split_csv(std::string_view line) {
  std::vector<std::string_view> fields;
  split_csv(line, fields);
  return fields;
}

bool blank(std::string_view line) { return trim(line).empty(); }

// The file's lines, without line ends, a UTF-8 byte-order mark or a trailing '\r'.
struct TextFile {
  std::string text;
  std::vector<std::string_view> lines;  // lines[k] is line k+1
};

bool read_text(const fs::path& path, TextFile& file) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return false;
  const std::streamoff size = in.tellg();
  if (size < 0) return false;
  file.text.resize(static_cast<std::size_t>(size));
  in.seekg(0);
  if (size > 0 && !in.read(file.text.data(), size)) return false;
  std::string_view all(file.text);
  if (all.size() >= 3 && all.substr(0, 3) == "\xEF\xBB\xBF") all.remove_prefix(3);
  std::size_t start = 0;
  while (start < all.size()) {
    std::size_t end = all.find('\n', start);
    if (end == std::string_view::npos) end = all.size();
    std::string_view line = all.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    file.lines.push_back(line);
    start = end + 1;
  }
  return true;
}

// One particle as read, before it goes to the store.
struct Row {
  int line = 0;
  std::array<double, 3> x{0.0, 0.0, 0.0};
  std::array<double, 3> v{0.0, 0.0, 0.0};
  double radius = 0.0;
  double density = 0.0;
  long phase = 1;
  std::vector<double> usr;
};

// Collects the problems of one file; after kMaxShown row errors the rest are only counted.
class Problems {
 public:
  Problems(input::Diagnostics& diagnostics, std::string label) : diagnostics_(diagnostics), label_(std::move(label)) {}
  void error(int line, const std::string& message, const std::string& keyword = "") {
    ++count_;
    if (count_ <= kMaxShown) diagnostics_.error({label_, line}, keyword, message);
  }
  void error_at(const input::SourceLocation& where, const std::string& keyword, const std::string& message) {
    ++count_;
    diagnostics_.error(where, keyword, message);
  }
  void warning(int line, const std::string& message) { diagnostics_.warning({label_, line}, "", message); }
  bool any() const { return count_ > 0; }
  void finish() {
    if (count_ > kMaxShown)
      diagnostics_.error({label_, 0}, "",
                         std::to_string(count_ - kMaxShown) + " more problems in this file are not shown (" +
                             std::to_string(count_) + " in all); fix the ones above and read it again");
  }
  const std::string& label() const { return label_; }

 private:
  static constexpr int kMaxShown = 25;
  input::Diagnostics& diagnostics_;
  std::string label_;
  int count_ = 0;
};

const char* axis_name(std::size_t a) { return a == 0 ? "x" : a == 1 ? "y" : "z"; }

// A value of a row: a finite number, or an error naming the column.
bool value_of(std::string_view token, std::string_view column, int line, Problems& problems, double& out) {
  if (token.empty()) {
    problems.error(line, "the " + std::string(column) + " value is empty");
    return false;
  }
  const Number n = parse_number(token);
  if ((n.ok && !n.finite) || (!n.ok && looks_non_finite(token))) {
    problems.error(line, std::string(column) + " = " + std::string(token) + " is not a finite number");
    return false;
  }
  if (!n.ok) {
    problems.error(
        line, std::string(column) + " = '" + std::string(token) + "' is not a number; expected a real like 1.5E-03");
    return false;
  }
  out = n.value;
  return true;
}

// A phase id given as a real (MFIX reads every column as a real and truncates): it must be a
// whole number in 1..MMAX.
bool phase_of(double value, int line, const ParticleFileSetup& setup, Problems& problems, long& phase) {
  if (std::abs(value - std::round(value)) > 1e-9 * std::max(1.0, std::abs(value))) {
    problems.error(line, "phase_id " + input::message_number(value) + " is not a whole number");
    return false;
  }
  phase = std::lround(value);
  if (phase < 1 || phase > setup.phase_count) {
    problems.error(line, "unknown phase id " + std::to_string(phase) + ": MMAX = " + std::to_string(setup.phase_count) +
                             ", so phases are 1.." + std::to_string(setup.phase_count));
    return false;
  }
  return true;
}

// Checks shared by all formats: positive size and density, centre inside the domain box.
bool check_row(const Row& row, bool radius_given, const ParticleFileSetup& setup, Problems& problems) {
  bool ok = true;
  if (!(row.radius > 0.0)) {
    problems.error(row.line, radius_given ? "radius " + input::message_number(row.radius) + " must be positive"
                                          : "diameter " + input::message_number(2.0 * row.radius) + " must be positive");
    ok = false;
  }
  if (!(row.density > 0.0)) {
    problems.error(row.line, "density " + input::message_number(row.density) + " must be positive");
    ok = false;
  }
  if (setup.domain) {
    for (std::size_t a = 0; a < static_cast<std::size_t>(setup.dimension); ++a) {
      if (row.x[a] < setup.domain->lo[a] || row.x[a] > setup.domain->hi[a]) {
        problems.error(row.line, std::string("particle centre ") + axis_name(a) + " = " + input::message_number(row.x[a]) +
                                     " is outside the domain (" + input::message_number(setup.domain->lo[a]) + " to " +
                                     input::message_number(setup.domain->hi[a]) + " m in " + axis_name(a) + ")");
        ok = false;
        break;
      }
    }
  }
  return ok;
}

std::optional<double> phase_value(const std::vector<std::optional<double>>& values, long phase) {
  const auto i = static_cast<std::size_t>(phase - 1);
  return i < values.size() ? values[i] : std::nullopt;
}

// The data rows to read: the first `wanted` non-blank lines from `first_line` (1-based), or an
// error when there are fewer.
struct DataLines {
  std::vector<int> lines;  // 1-based line numbers of non-blank lines
};

DataLines data_lines(const TextFile& file, int first_line) {
  DataLines d;
  for (std::size_t k = static_cast<std::size_t>(first_line - 1); k < file.lines.size(); ++k)
    if (!blank(file.lines[k])) d.lines.push_back(static_cast<int>(k + 1));
  return d;
}

// How many rows to read: PARTICLES, else `all`. False (with an error) when the file has fewer.
bool rows_to_read(const ParticleFileSetup& setup, std::size_t available, std::size_t all, const std::string& what,
                  Problems& problems, std::size_t& count) {
  if (setup.particles) {
    count = static_cast<std::size_t>(*setup.particles);
    if (count > available) {
      problems.error_at(
          setup.particles_where.is_default() ? input::SourceLocation{problems.label(), 0} : setup.particles_where,
          "PARTICLES",
          "PARTICLES = " + std::to_string(*setup.particles) + " but " + problems.label() + " has only " +
              std::to_string(available) + " " + what + "; lower PARTICLES or leave it undefined to read every row");
      return false;
    }
    return true;
  }
  count = std::min(all, available);
  return true;
}

// ---- particle_input.csv ----

enum class Role { X, Y, Z, Phase, Diameter, Density, U, V, W, Temperature, Species, UsrVar, Unknown };

Role role_of(const std::string& name) {
  if (name == "x") return Role::X;
  if (name == "y") return Role::Y;
  if (name == "z") return Role::Z;
  if (name == "u") return Role::U;
  if (name == "v") return Role::V;
  if (name == "w") return Role::W;
  if (name.find("phase_id") != std::string::npos) return Role::Phase;
  if (name.find("diameter") != std::string::npos) return Role::Diameter;
  if (name.find("density") != std::string::npos) return Role::Density;
  if (name.find("t_s") != std::string::npos || name.find("temperature") != std::string::npos) return Role::Temperature;
  if (name.find("species") != std::string::npos) return Role::Species;
  if (name.find("usr_var") != std::string::npos) return Role::UsrVar;
  return Role::Unknown;
}

// The index a user-variable column names: "usr_var3" -> 3, "des_usr_var(2)" -> 2; 0 if none.
int usr_var_index(const std::string& name) {
  std::size_t end = name.size();
  if (end > 0 && name[end - 1] == ')') --end;
  std::size_t start = end;
  while (start > 0 && std::isdigit(static_cast<unsigned char>(name[start - 1]))) --start;
  if (start == end) return 0;
  int value = 0;
  std::from_chars(name.data() + start, name.data() + end, value);
  return value;
}

bool read_csv(const TextFile& file, const ParticleFileSetup& setup, Problems& problems, std::vector<Row>& rows) {
  if (file.lines.empty() || blank(file.lines[0])) {
    problems.error(1,
                   "the first line must be the header row naming the columns, e.g. "
                   "X,Y,Z,phase_id,diameter,density,U,V,W");
    return false;
  }
  const std::vector<std::string_view> header = split_csv(file.lines[0]);
  const std::size_t columns = header.size();
  std::map<Role, std::size_t> at;                        // column of each single role
  std::vector<std::pair<int, std::size_t>> usr_columns;  // (named index, column)
  std::vector<std::string> dropped;
  bool header_ok = true;
  for (std::size_t c = 0; c < columns; ++c) {
    const std::string name = lower(header[c]);
    const Role role = role_of(name);
    switch (role) {
      case Role::Unknown:
        problems.error(1, "unknown column '" + std::string(header[c]) +
                              "' in the header; known columns: x, y, z, "
                              "phase_id, diameter, density, u, v, w, t_s (temperature), species<n>, usr_var<n>");
        header_ok = false;
        break;
      case Role::Temperature:
      case Role::Species: dropped.emplace_back(header[c]); break;
      case Role::UsrVar: usr_columns.emplace_back(usr_var_index(name), c); break;
      default:
        if (at.count(role)) {
          problems.error(1, "column '" + std::string(header[c]) + "' appears twice in the header (columns " +
                                std::to_string(at[role] + 1) + " and " + std::to_string(c + 1) + ")");
          header_ok = false;
        } else {
          at[role] = c;
        }
    }
  }
  const bool three_d = setup.dimension == 3;
  for (Role r : {Role::X, Role::Y, Role::Z}) {
    if (r == Role::Z && !three_d) {
      if (at.count(Role::Z)) {
        problems.error(1,
                       "the header has a z column but the case is 2-D (NO_K = .T.): a 2-D file has X,Y and U,V only");
        header_ok = false;
      }
      continue;
    }
    if (!at.count(r)) {
      problems.error(1, std::string("the header has no '") +
                            (r == Role::X   ? "x"
                             : r == Role::Y ? "y"
                                            : "z") +
                            "' column; particle coordinates X,Y" + (three_d ? ",Z" : "") + " are required");
      header_ok = false;
    }
  }
  const bool has_velocity = at.count(Role::U) || at.count(Role::V) || at.count(Role::W);
  if (has_velocity) {
    if (!three_d && at.count(Role::W)) {
      problems.error(1, "the header has a w column but the case is 2-D (NO_K = .T.)");
      header_ok = false;
    }
    if (!at.count(Role::U) || !at.count(Role::V) || (three_d && !at.count(Role::W))) {
      problems.error(1, std::string("velocity columns must come together: U,V") + (three_d ? ",W" : "") +
                            " (a missing velocity is 0 for every particle)");
      header_ok = false;
    }
  }
  if (!at.count(Role::Phase) && setup.phase_count > 1) {
    problems.error(1, "the header has no phase_id column but MMAX = " + std::to_string(setup.phase_count) +
                          "; with several solids phases each particle needs its phase_id");
    header_ok = false;
  }
  if (!dropped.empty()) {
    std::string list;
    for (const std::string& d : dropped) list += (list.empty() ? "'" : ", '") + d + "'";
    problems.warning(1, "column(s) " + list + " not used: TriboFIX is isothermal and has no solids species");
  }
  std::vector<std::size_t> usr_at;  // column of user variable i at [i-1]
  if (!usr_columns.empty()) {
    if (setup.usr_var_count == 0) {
      problems.warning(1, std::to_string(usr_columns.size()) +
                              " usr_var column(s) not used: DES_USR_VAR_SIZE = 0 (set it to keep them)");
    } else if (static_cast<int>(usr_columns.size()) != setup.usr_var_count) {
      problems.error(1,
                     "the header has " + std::to_string(usr_columns.size()) +
                         " usr_var column(s) but "
                         "DES_USR_VAR_SIZE = " +
                         std::to_string(setup.usr_var_count) + "; expected usr_var1.." + "usr_var" +
                         std::to_string(setup.usr_var_count) + " or none (then all are 1.0)",
                     "DES_USR_VAR_SIZE");
      header_ok = false;
    } else {
      // By the index in their names when these are 1..n each once, else in column order.
      std::set<int> named;
      for (const auto& [index, column] : usr_columns)
        if (index >= 1 && index <= setup.usr_var_count) named.insert(index);
      usr_at.resize(usr_columns.size());
      const bool by_name = static_cast<int>(named.size()) == setup.usr_var_count;
      for (std::size_t k = 0; k < usr_columns.size(); ++k)
        usr_at[by_name ? static_cast<std::size_t>(usr_columns[k].first - 1) : k] = usr_columns[k].second;
    }
  }
  if (!header_ok) return false;

  const DataLines data = data_lines(file, 2);
  std::size_t count = 0;
  if (!rows_to_read(setup, data.lines.size(), data.lines.size(), "particle rows after the header", problems, count))
    return false;

  std::set<long> reported_diameter, reported_density;
  std::vector<std::string> usr_names;
  for (std::size_t i = 0; i < usr_at.size(); ++i) usr_names.push_back("usr_var" + std::to_string(i + 1));
  std::vector<std::string_view> fields;
  rows.reserve(count);
  for (std::size_t p = 0; p < count; ++p) {
    const int line = data.lines[p];
    split_csv(file.lines[static_cast<std::size_t>(line - 1)], fields);
    if (fields.size() != columns) {
      problems.error(line, "expected " + std::to_string(columns) +
                               " comma-separated values (one per header column), found " +
                               std::to_string(fields.size()));
      continue;
    }
    Row row;
    row.line = line;
    bool ok = true;
    const auto get = [&](Role r, std::string_view name, double& out) {
      return value_of(fields[at.at(r)], name, line, problems, out);
    };
    ok = get(Role::X, "x", row.x[0]) && ok;
    ok = get(Role::Y, "y", row.x[1]) && ok;
    if (three_d)
      ok = get(Role::Z, "z", row.x[2]) && ok;
    else
      row.x[2] = setup.z_2d;
    if (at.count(Role::Phase)) {
      double phase = 0.0;
      ok = get(Role::Phase, "phase_id", phase) && ok && phase_of(phase, line, setup, problems, row.phase);
    }
    if (at.count(Role::Diameter)) {
      double d = 0.0;
      ok = get(Role::Diameter, "diameter", d) && ok;
      row.radius = 0.5 * d;
    } else if (ok) {
      if (const auto d = phase_value(setup.diameter, row.phase)) {
        row.radius = 0.5 * *d;
      } else {
        if (reported_diameter.insert(row.phase).second)
          problems.error(line, "there is no diameter column and D_P0(" + std::to_string(row.phase) +
                                   ") is undefined; give D_P0(" + std::to_string(row.phase) + ") or a diameter column");
        ok = false;
      }
    }
    if (at.count(Role::Density)) {
      ok = get(Role::Density, "density", row.density) && ok;
    } else if (ok) {
      if (const auto rho = phase_value(setup.density, row.phase)) {
        row.density = *rho;
      } else {
        if (reported_density.insert(row.phase).second)
          problems.error(line, "there is no density column and RO_S0(" + std::to_string(row.phase) +
                                   ") is undefined; give RO_S0(" + std::to_string(row.phase) + ") or a density column");
        ok = false;
      }
    }
    if (has_velocity) {
      ok = get(Role::U, "u", row.v[0]) && ok;
      ok = get(Role::V, "v", row.v[1]) && ok;
      if (three_d) ok = get(Role::W, "w", row.v[2]) && ok;
    }
    row.usr.assign(static_cast<std::size_t>(setup.usr_var_count), 1.0);  // MFIX: 1.0 without columns
    for (std::size_t i = 0; i < usr_at.size(); ++i)
      ok = value_of(fields[usr_at[i]], usr_names[i], line, problems, row.usr[i]) && ok;
    if (ok && check_row(row, false, setup, problems)) rows.push_back(std::move(row));
  }
  return !problems.any();
}

// ---- particle_input.dat Version 1.0 ----

// MFIX's phase matching: diameter and density equal to D_P0(m) and RO_S0(m), first within
// 1e-15 absolute, then within 1e-4 relative.
long match_phase(double radius, double density, const ParticleFileSetup& setup) {
  const double d = 2.0 * radius;
  for (int pass = 0; pass < 2; ++pass) {
    for (int m = 1; m <= setup.phase_count; ++m) {
      const auto dp = phase_value(setup.diameter, m);
      const auto rho = phase_value(setup.density, m);
      if (!dp || !rho) continue;
      const bool match = pass == 0 ? std::abs(d - *dp) < 1e-15 && std::abs(density - *rho) < 1e-15
                                   : std::abs(d - *dp) < 1e-4 * *dp && std::abs(density - *rho) < 1e-4 * *rho;
      if (match) return m;
    }
  }
  return 0;
}

std::string phase_table(const ParticleFileSetup& setup) {
  std::string table;
  for (int m = 1; m <= setup.phase_count; ++m) {
    const auto dp = phase_value(setup.diameter, m);
    const auto rho = phase_value(setup.density, m);
    table += (m > 1 ? "; " : "") + std::string("phase ") + std::to_string(m) +
             ": D_P0 = " + (dp ? input::message_number(*dp) : std::string("undefined")) +
             ", RO_S0 = " + (rho ? input::message_number(*rho) : std::string("undefined"));
  }
  return table;
}

bool read_dat_v1(const TextFile& file, const ParticleFileSetup& setup, Problems& problems, std::vector<Row>& rows) {
  const bool three_d = setup.dimension == 3;
  const std::size_t n_values = three_d ? 8 : 6;
  const DataLines data = data_lines(file, 1);
  std::size_t count = 0;
  if (!rows_to_read(setup, data.lines.size(), data.lines.size(), "particle lines", problems, count)) return false;
  const char* const names_3d[] = {"x", "y", "z", "radius", "density", "u", "v", "w"};
  const char* const names_2d[] = {"x", "y", "radius", "density", "u", "v"};
  const char* const* names = three_d ? names_3d : names_2d;
  rows.reserve(count);
  bool reported_match = false;
  std::vector<std::string_view> tokens;
  for (std::size_t p = 0; p < count; ++p) {
    const int line = data.lines[p];
    split_list(file.lines[static_cast<std::size_t>(line - 1)], tokens);
    if (tokens.size() != n_values) {
      std::string hint;
      if (three_d && tokens.size() == 6)
        hint = "; this looks like a 2-D file (x y radius density u v) but the case is 3-D";
      if (!three_d && tokens.size() == 8) hint = "; this looks like a 3-D file but the case is 2-D (NO_K = .T.)";
      problems.error(line, "expected " + std::to_string(n_values) + " values (" +
                               (three_d ? "x y z radius density u v w" : "x y radius density u v") +
                               ", Version 1.0 format), found " + std::to_string(tokens.size()) + hint);
      continue;
    }
    double v[8] = {};
    bool ok = true;
    for (std::size_t k = 0; k < n_values; ++k) ok = value_of(tokens[k], names[k], line, problems, v[k]) && ok;
    if (!ok) continue;
    Row row;
    row.line = line;
    const std::size_t dim = three_d ? 3 : 2;
    for (std::size_t a = 0; a < dim; ++a) {
      row.x[a] = v[a];
      row.v[a] = v[dim + 2 + a];
    }
    if (!three_d) row.x[2] = setup.z_2d;
    row.radius = v[dim];
    row.density = v[dim + 1];
    row.usr.assign(static_cast<std::size_t>(setup.usr_var_count), 0.0);
    if (!check_row(row, true, setup, problems)) continue;
    row.phase = match_phase(row.radius, row.density, setup);
    if (row.phase == 0) {
      problems.error(line, "diameter " + input::message_number(2.0 * row.radius) + " (radius " + input::message_number(row.radius) + ") and density " +
                               input::message_number(row.density) +
                               " match no solids phase; a Version 1.0 file has no phase column, so "
                               "each particle must have the D_P0 and RO_S0 of its phase (within 0.01 %)" +
                               (reported_match ? std::string() : ": " + phase_table(setup)));
      reported_match = true;
      continue;
    }
    rows.push_back(std::move(row));
  }
  return !problems.any();
}

// ---- particle_input.dat Version 2.0 ----

struct Variable {
  Variable(const char* label_, int line_, std::size_t size_, bool used_)
      : label(label_), line(line_), size(size_), used(used_) {}
  const char* label;  // as in the header, without ':'
  int line;           // 1-based line of its option
  std::size_t size;   // values per particle
  bool used;          // MFIX reads the option only when the variable exists in the run
  bool read = false;  // T: columns in the data
  std::size_t column = 0;
  std::vector<double> defaults;
};

std::string label_of(std::string_view token) {
  std::string t = lower(token);
  while (!t.empty() && t.back() == ':') t.pop_back();
  return t;
}

bool header_label(const TextFile& file, int line, const char* expected, Problems& problems,
                  std::vector<std::string_view>& tokens) {
  tokens = line <= static_cast<int>(file.lines.size()) ? split_list(file.lines[static_cast<std::size_t>(line - 1)])
                                                       : std::vector<std::string_view>{};
  if (tokens.empty() || label_of(tokens[0]) != lower(expected)) {
    problems.error(line, std::string("expected the '") + expected + ":' line of the Version 2.0 header here (line " +
                             std::to_string(line) + "), found '" +
                             (line <= static_cast<int>(file.lines.size())
                                  ? std::string(trim(file.lines[static_cast<std::size_t>(line - 1)]))
                                  : std::string("end of file")) +
                             "'; the header has fixed line numbers (MFIX reads it by position)");
    return false;
  }
  return true;
}

bool read_dat_v2(const TextFile& file, const ParticleFileSetup& setup, Problems& problems, std::vector<Row>& rows) {
  constexpr int kDimensionLine = 19, kParticlesLine = 20, kFirstOption = 24, kFirstData = 35;
  if (static_cast<int>(file.lines.size()) < kFirstData - 1) {
    problems.error(static_cast<int>(file.lines.size()),
                   "a Version 2.0 file has a 34-line header and data from line 35, but this file ends at line " +
                       std::to_string(file.lines.size()));
    return false;
  }
  std::vector<std::string_view> tokens;
  bool ok = true;
  long header_particles = -1;
  if (header_label(file, kDimensionLine, "Dimension", problems, tokens)) {
    const Number n = tokens.size() > 1 ? parse_number(tokens[1]) : Number{};
    if (!n.ok || (n.value != 2.0 && n.value != 3.0)) {
      problems.error(kDimensionLine, "Dimension must be 2 or 3");
      ok = false;
    } else if (static_cast<int>(n.value) != setup.dimension) {
      problems.error(kDimensionLine, "Dimension: " + std::to_string(static_cast<int>(n.value)) +
                                         " does not match the case, which is " + std::to_string(setup.dimension) +
                                         "-D" + (setup.dimension == 2 ? " (NO_K = .T.)" : " (NO_K = .F.)"));
      ok = false;
    }
  } else {
    ok = false;
  }
  if (header_label(file, kParticlesLine, "Particles", problems, tokens)) {
    const Number n = tokens.size() > 1 ? parse_number(tokens[1]) : Number{};
    if (!n.ok || n.value < 0.0 || n.value != std::floor(n.value)) {
      problems.error(kParticlesLine, "Particles must be a whole number >= 0");
      ok = false;
    } else {
      header_particles = static_cast<long>(n.value);
    }
  } else {
    ok = false;
  }

  const std::size_t dim = static_cast<std::size_t>(setup.dimension);
  Variable vars[] = {
      {"Coordinates", kFirstOption + 0, dim, true},
      {"Phase_ID", kFirstOption + 1, 1, true},
      {"Diameter", kFirstOption + 2, 1, true},
      {"Density", kFirstOption + 3, 1, true},
      {"Velocity", kFirstOption + 4, dim, true},
      {"Temperature", kFirstOption + 5, 1, setup.energy_eq},
      {"Species", kFirstOption + 6, static_cast<std::size_t>(setup.species_count), setup.species_count > 0},
      {"User_Scalar", kFirstOption + 7, static_cast<std::size_t>(setup.usr_var_count), setup.usr_var_count > 0},
  };
  std::size_t columns = 0;
  std::string unread;  // variables that say T but have no columns in this run
  for (Variable& var : vars) {
    if (!header_label(file, var.line, var.label, problems, tokens)) {
      ok = false;
      continue;
    }
    const std::string option = tokens.size() > 1 ? lower(tokens[1]) : "";
    const bool says_t = option == "t" || option == ".t." || option == "true" || option == ".true.";
    if (!var.used) {
      if (says_t) unread += (unread.empty() ? "" : ", ") + std::string(var.label);
      continue;
    }
    if (says_t) {
      var.read = true;
    } else if (option == "f" || option == ".f." || option == "false" || option == ".false.") {
      var.read = false;
    } else {
      problems.error(var.line, std::string(var.label) +
                                   ": expected T (read from the file) or F (a default for all "
                                   "particles), found '" +
                                   (tokens.size() > 1 ? std::string(tokens[1]) : std::string()) + "'");
      ok = false;
      continue;
    }
    if (std::string_view(var.label) == "Coordinates" && !var.read) {
      problems.error(var.line, "Coordinates must be T: positions are always read from the file");
      ok = false;
      continue;
    }
    if (var.read) {
      var.column = columns;
      columns += var.size;
      continue;
    }
    bool defaults_ok = tokens.size() >= 2 + var.size;
    for (std::size_t k = 0; defaults_ok && k < var.size; ++k) {
      const Number n = parse_number(tokens[2 + k]);
      defaults_ok = n.ok && n.finite;
      var.defaults.push_back(n.value);
    }
    if (!defaults_ok) {
      problems.error(var.line, std::string(var.label) + ": F needs " + std::to_string(var.size) +
                                   " default value(s) after it, e.g. '" + var.label + ":  F  " +
                                   (var.size == 1   ? "1.0"
                                    : var.size == 2 ? "0.0 0.0"
                                                    : "0.0 0.0 0.0") +
                                   "'");
      ok = false;
    }
  }
  if (!ok) return false;
  Variable& coordinates = vars[0];
  Variable& phase = vars[1];
  Variable& diameter = vars[2];
  Variable& density = vars[3];
  Variable& velocity = vars[4];
  Variable& usr = vars[7];

  const DataLines data = data_lines(file, kFirstData);
  std::size_t count = 0;
  if (!setup.particles && data.lines.size() < static_cast<std::size_t>(header_particles)) {
    problems.error(kParticlesLine, "Particles: " + std::to_string(header_particles) + " but the file has only " +
                                       std::to_string(data.lines.size()) + " data lines after line 34");
    return false;
  }
  if (!rows_to_read(setup, data.lines.size(), static_cast<std::size_t>(header_particles), "data lines after the header",
                    problems, count))
    return false;
  if (!setup.particles && data.lines.size() > static_cast<std::size_t>(header_particles))
    problems.warning(kParticlesLine,
                     "the file has " + std::to_string(data.lines.size()) +
                         " data lines but its header says Particles: " + std::to_string(header_particles) +
                         "; reading the first " + std::to_string(header_particles) + " (MFIX's rule)");

  std::string column_names;
  for (const Variable& var : vars)
    if (var.used && var.read)
      column_names += (column_names.empty() ? "" : ", ") + lower(var.label) +
                      (var.size > 1 ? " (" + std::to_string(var.size) + ")" : "");
  std::vector<std::string> names(columns);  // of each column, for messages
  for (std::size_t k = 0; k < columns; ++k)
    for (const Variable& var : vars)
      if (var.used && var.read && k >= var.column && k < var.column + var.size)
        names[k] = lower(var.label) + (var.size > 1 ? "(" + std::to_string(k - var.column + 1) + ")" : "");
  std::vector<double> v(columns);
  rows.reserve(count);
  for (std::size_t p = 0; p < count; ++p) {
    const int line = data.lines[p];
    split_list(file.lines[static_cast<std::size_t>(line - 1)], tokens);
    if (tokens.size() != columns) {
      std::string hint;
      if (tokens.size() > columns && !unread.empty())
        hint = "; " + unread +
               " say T but have no columns here: TriboFIX is isothermal without species (it reads "
               "the file as MFIX does with ENERGY_EQ = .F. and SPECIES_EQ = .F.) and reads user scalars only with "
               "DES_USR_VAR_SIZE > 0";
      problems.error(line, "expected " + std::to_string(columns) + " values (" + column_names +
                               ", as the header's T lines say), found " + std::to_string(tokens.size()) + hint);
      continue;
    }
    bool row_ok = true;
    for (std::size_t k = 0; k < columns; ++k) row_ok = value_of(tokens[k], names[k], line, problems, v[k]) && row_ok;
    if (!row_ok) continue;
    const auto value = [&](const Variable& var, std::size_t k) {
      return var.read ? v[var.column + k] : var.defaults[k];
    };
    Row row;
    row.line = line;
    for (std::size_t a = 0; a < dim; ++a) {
      row.x[a] = value(coordinates, a);
      row.v[a] = value(velocity, a);
    }
    if (dim == 2) row.x[2] = setup.z_2d;
    if (!phase_of(value(phase, 0), line, setup, problems, row.phase)) continue;
    row.radius = 0.5 * value(diameter, 0);
    row.density = value(density, 0);
    row.usr.assign(static_cast<std::size_t>(setup.usr_var_count), 0.0);
    if (usr.used)
      for (std::size_t i = 0; i < usr.size; ++i) row.usr[i] = value(usr, i);
    if (check_row(row, false, setup, problems)) rows.push_back(std::move(row));
  }
  return !problems.any();
}

}  // namespace

std::size_t read_particle_file(const fs::path& path, const std::string& label, const ParticleFileSetup& setup,
                               ParticleStore& store, input::Diagnostics& diagnostics) {
  Problems problems(diagnostics, label);
  TextFile file;
  if (!read_text(path, file)) {
    problems.error(0, "cannot read the particle file");
    return 0;
  }
  std::vector<std::size_t> usr_columns;
  for (int i = 1; i <= setup.usr_var_count; ++i) {
    const auto column = store.find_column(usr_var_column(i));
    if (!column) throw std::logic_error("read_particle_file: the store lacks column " + usr_var_column(i));
    usr_columns.push_back(*column);
  }

  std::vector<Row> rows;
  const std::string extension = lower(path.extension().string());
  if (extension == ".csv") {
    read_csv(file, setup, problems, rows);
  } else {
    const std::string first = file.lines.empty() ? std::string() : std::string(trim(file.lines[0]));
    if (first.rfind("Version 2.0", 0) == 0) {
      read_dat_v2(file, setup, problems, rows);
    } else if (lower(first).rfind("version", 0) == 0) {
      problems.error(1,
                     "'" + first +
                         "' is not a particle_input.dat version TriboFIX reads: Version 2.0 (MFIX 20.3 "
                         "and later) or the headerless Version 1.0; Version 3.0 is MFIX's superquadric (SQP) format, "
                         "which TriboFIX does not support");
    } else {
      read_dat_v1(file, setup, problems, rows);
    }
  }
  problems.finish();
  if (problems.any()) return 0;

  store.reserve(store.size() + rows.size());
  for (const Row& row : rows) {
    const std::size_t i = store.add(row.x[0], row.x[1], row.x[2], row.radius, row.density, static_cast<int>(row.phase));
    store.real(Real::VX)[i] = row.v[0];
    store.real(Real::VY)[i] = row.v[1];
    store.real(Real::VZ)[i] = row.v[2];
    for (std::size_t k = 0; k < usr_columns.size(); ++k) store.column(usr_columns[k])[i] = row.usr[k];
  }
  return rows.size();
}

// ---- writers ----

namespace {

double density_of(const ParticleStore& store, std::size_t i) {
  const double r = store.real(Real::Radius)[i];
  return store.real(Real::Mass)[i] / (4.0 / 3.0 * std::numbers::pi * r * r * r);
}

std::string full(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17G", value);
  return buffer;
}

std::vector<std::size_t> usr_columns_of(const ParticleStore& store, int usr_var_count) {
  std::vector<std::size_t> columns;
  for (int i = 1; i <= usr_var_count; ++i) {
    const auto c = store.find_column(usr_var_column(i));
    if (!c) throw std::runtime_error("the particle store has no column " + usr_var_column(i));
    columns.push_back(*c);
  }
  return columns;
}

std::ofstream open_for_writing(const fs::path& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  return out;
}

}  // namespace

void write_particle_csv(const fs::path& path, const ParticleStore& store, int dimension, int usr_var_count) {
  const std::vector<std::size_t> usr = usr_columns_of(store, usr_var_count);
  std::ofstream out = open_for_writing(path);
  const bool three_d = dimension == 3;
  out << (three_d ? "X,Y,Z,phase_id,diameter,density,U,V,W" : "X,Y,phase_id,diameter,density,U,V");
  for (int i = 1; i <= usr_var_count; ++i) out << ",usr_var" << i;
  out << '\n';
  for (std::size_t p = 0; p < store.size(); ++p) {
    out << full(store.real(Real::X)[p]) << ',' << full(store.real(Real::Y)[p]);
    if (three_d) out << ',' << full(store.real(Real::Z)[p]);
    out << ',' << store.integer(Int::Phase)[p] << ',' << full(2.0 * store.real(Real::Radius)[p]) << ','
        << full(density_of(store, p)) << ',' << full(store.real(Real::VX)[p]) << ',' << full(store.real(Real::VY)[p]);
    if (three_d) out << ',' << full(store.real(Real::VZ)[p]);
    for (std::size_t c : usr) out << ',' << full(store.column(c)[p]);
    out << '\n';
  }
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

void write_particle_dat(const fs::path& path, const ParticleStore& store, int dimension, int usr_var_count) {
  const std::vector<std::size_t> usr = usr_columns_of(store, usr_var_count);
  std::ofstream out = open_for_writing(path);
  const bool three_d = dimension == 3;
  const char* const rule = "========================================================================";
  // Lines 1-18: version and instructions (MFIX reads the header by line number).
  out << "Version 2.0\n"
      << rule << '\n'
      << "Particle input file written by TriboFIX.\n"
      << "Dimension (line 19): 2 for a 2-D case (NO_K = .T.), 3 otherwise.\n"
      << "Particles (line 20): number of particle lines that follow line 34.\n"
      << "Lines 24-31: for each variable, T = one or more columns of the data,\n"
      << "F = not in the data; then the value every particle gets follows the F.\n"
      << "Coordinates are always T (x y in 2-D, x y z in 3-D).\n"
      << "Phase_ID, Diameter, Density and Temperature take one column each.\n"
      << "Velocity takes u v in 2-D and u v w in 3-D.\n"
      << "Temperature is used only when the energy equation is solved.\n"
      << "Species are used only when solids species equations are solved.\n"
      << "User_Scalar takes DES_USR_VAR_SIZE columns.\n"
      << "Columns come in the order of lines 24-31.\n"
      << "Values are separated by blanks.\n"
      << "Data start at line 35, one particle per line.\n"
      << "(lines 2-18 are free text)\n"
      << rule << '\n';
  out << "Dimension:    " << dimension << '\n' << "Particles:    " << store.size() << '\n';
  out << rule << '\n' << "Variable      Read(T/F)     Default value (when Read=F)\n" << rule << '\n';
  out << "Coordinates:     T\n"
      << "Phase_ID:        T\n"
      << "Diameter:        T\n"
      << "Density:         T\n"
      << "Velocity:        T\n"
      << "Temperature:     F          293.15\n"
      << "Species:         F\n"
      << "User_Scalar:     " << (usr_var_count > 0 ? "T" : "F") << '\n';
  out << rule << '\n' << (three_d ? "x y z phase_id diameter density u v w" : "x y phase_id diameter density u v");
  for (int i = 1; i <= usr_var_count; ++i) out << " usr" << i;
  out << '\n' << rule << '\n';
  for (std::size_t p = 0; p < store.size(); ++p) {
    out << full(store.real(Real::X)[p]) << ' ' << full(store.real(Real::Y)[p]);
    if (three_d) out << ' ' << full(store.real(Real::Z)[p]);
    out << ' ' << store.integer(Int::Phase)[p] << ' ' << full(2.0 * store.real(Real::Radius)[p]) << ' '
        << full(density_of(store, p)) << ' ' << full(store.real(Real::VX)[p]) << ' ' << full(store.real(Real::VY)[p]);
    if (three_d) out << ' ' << full(store.real(Real::VZ)[p]);
    for (std::size_t c : usr) out << ' ' << full(store.column(c)[p]);
    out << '\n';
  }
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace tribofix::des

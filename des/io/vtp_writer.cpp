#include "des/io/vtp_writer.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <stdexcept>

#include "des/io/atomic_file.h"
#include "des/io/xml_text.h"

namespace tribofix::des::io {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

const char* byte_order() { return std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian"; }

std::size_t real_column(const ParticleStore& store, const std::string& name, const std::string& field) {
  const auto c = store.find_column(name);
  if (!c)
    throw std::runtime_error("VTP field " + field + " needs the particle column '" + name +
                             "', which this run does not have");
  return *c;
}

std::size_t int_column(const ParticleStore& store, const std::string& name, const std::string& field) {
  for (std::size_t c = 0; c < store.int_column_count(); ++c)
    if (store.int_column_name(c) == name) return c;
  throw std::runtime_error("VTP field " + field + " needs the integer particle column '" + name +
                           "', which this run does not have");
}

VtpField real_field(std::string vtk_name, std::string column) {
  return VtpField{std::move(vtk_name), VtpField::Kind::Real, {std::move(column)}};
}

VtpField vector_field(std::string vtk_name, Real first) {
  const auto f = static_cast<std::size_t>(first);
  return VtpField{std::move(vtk_name), VtpField::Kind::Vector,
                  {column_name(static_cast<Real>(f)), column_name(static_cast<Real>(f + 1)),
                   column_name(static_cast<Real>(f + 2))}};
}

// One array of the file: its header line and how to produce its bytes.
struct Array {
  std::string name;
  const char* type;  // "Float64" / "Int64"
  int components;
  std::vector<double> reals;
  std::vector<std::int64_t> ints;
  std::uint64_t bytes() const {
    return reals.empty() ? ints.size() * sizeof(std::int64_t) : reals.size() * sizeof(double);
  }
  const void* data() const { return reals.empty() ? static_cast<const void*>(ints.data()) : reals.data(); }
};

std::string header_line(const Array& a, std::uint64_t offset) {
  return "<DataArray type=\"" + std::string(a.type) + "\" Name=\"" + xml_escape(a.name) +
         "\" NumberOfComponents=\"" + std::to_string(a.components) + "\" format=\"appended\" offset=\"" +
         std::to_string(offset) + "\"/>";
}

Array gather(const ParticleStore& store, std::span<const std::uint32_t> selected, const VtpField& field) {
  Array a{field.vtk_name, "Float64", 1, {}, {}};
  const std::size_t n = selected.size();
  const double* radius = store.real(Real::Radius);
  const double* mass = store.real(Real::Mass);
  switch (field.kind) {
    case VtpField::Kind::Real: {
      const double* c = store.column(real_column(store, field.columns.at(0), field.vtk_name));
      a.reals.resize(n);
      for (std::size_t k = 0; k < n; ++k) a.reals[k] = c[selected[k]];
      break;
    }
    case VtpField::Kind::Vector: {
      a.components = 3;
      a.reals.resize(3 * n);
      for (std::size_t d = 0; d < 3; ++d) {
        const double* c = store.column(real_column(store, field.columns.at(d), field.vtk_name));
        for (std::size_t k = 0; k < n; ++k) a.reals[3 * k + d] = c[selected[k]];
      }
      break;
    }
    case VtpField::Kind::Integer: {
      a.type = "Int64";
      const std::int64_t* c = store.integer(static_cast<Int>(int_column(store, field.columns.at(0), field.vtk_name)));
      a.ints.resize(n);
      for (std::size_t k = 0; k < n; ++k) a.ints[k] = c[selected[k]];
      break;
    }
    case VtpField::Kind::Diameter:
      a.reals.resize(n);
      for (std::size_t k = 0; k < n; ++k) a.reals[k] = 2.0 * radius[selected[k]];
      break;
    case VtpField::Kind::Volume:
    case VtpField::Kind::Density:
      a.reals.resize(n);
      for (std::size_t k = 0; k < n; ++k) {
        const double r = radius[selected[k]];
        const double volume = 4.0 / 3.0 * std::numbers::pi * r * r * r;
        a.reals[k] = field.kind == VtpField::Kind::Volume ? volume : mass[selected[k]] / volume;
      }
      break;
  }
  return a;
}

// "BASE_0012.vtp" -> 12.
std::optional<int> frame_of(const std::string& file) {
  const std::size_t dot = file.rfind(".vtp");
  const std::size_t underscore = file.rfind('_');
  if (dot == std::string::npos || underscore == std::string::npos || underscore + 1 >= dot) return {};
  const std::string digits = file.substr(underscore + 1, dot - underscore - 1);
  if (digits.size() > 9 || !std::all_of(digits.begin(), digits.end(), [](char ch) { return ch >= '0' && ch <= '9'; }))
    return {};
  return std::stoi(digits);
}

// Value of attribute name="..." inside one element's text.
std::optional<std::string> attribute_of(const std::string& element, const std::string& name) {
  const std::string key = name + "=\"";
  std::size_t at = 0;
  while ((at = element.find(key, at)) != std::string::npos) {
    if (at == 0 || element[at - 1] == ' ' || element[at - 1] == '\t' || element[at - 1] == '\n') {
      const std::size_t start = at + key.size();
      const std::size_t end = element.find('"', start);
      if (end == std::string::npos) return {};
      return element.substr(start, end - start);
    }
    at += key.size();
  }
  return {};
}

std::string read_text(const std::filesystem::path& file) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> in(std::fopen(file.c_str(), "rb"), &std::fclose);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  std::string text;
  char buffer[4096];
  std::size_t got = 0;
  while ((got = std::fread(buffer, 1, sizeof buffer, in.get())) > 0) text.append(buffer, got);
  return text;
}

// A .pvd collection of entries.
std::string pvd_text(const std::vector<PvdEntry>& entries) {
  std::string text = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"" +
                     std::string(byte_order()) + "\">\n  <Collection>\n";
  for (const PvdEntry& e : entries)
    text += "    <DataSet timestep=\"" + format_real(e.time) + "\" group=\"\" part=\"0\" file=\"" +
            xml_escape(e.file) + "\"/>\n";
  return text + "  </Collection>\n</VTKFile>\n";
}

}  // namespace

std::string des_usr_var_column(int i) { return "des_usr_var(" + std::to_string(i) + ")"; }

std::vector<VtpSeriesSettings> vtp_series_from_deck(const input::Deck& deck, const std::string& run_name) {
  std::vector<VtpSeriesSettings> out;
  if (deck.logical("WRITE_VTK_FILES")) {
    const bool time_dependent = deck.logical("TIME_DEPENDENT_FILENAME");
    const std::string vtu_dir = deck.defined("VTU_DIR") ? deck.string("VTU_DIR") : "";
    const input::Keyword* usr_var = deck.registry().find("VTK_PART_USR_VAR");
    const int usr_max = usr_var && usr_var->dims.size() == 2 ? usr_var->dims[1].upper : 0;
    const input::Keyword* phase = deck.registry().find("VTK_PART_PHASE");
    const int phase_max = phase && phase->dims.size() == 2 ? phase->dims[1].upper : 0;
    for (int l = 0; l <= 100; ++l) {
      if (deck.find("VTK_DATA", l) == nullptr || deck.string("VTK_DATA", l) != "P") continue;
      VtpSeriesSettings s;
      s.region = l;
      s.filebase = deck.defined("VTK_FILEBASE", l) ? deck.string("VTK_FILEBASE", l) : "";
      s.interval = deck.real_if_defined("VTK_DT", l).value_or(0.0);
      s.t_start = deck.real_if_defined("VTK_T_START", l);
      s.t_end = deck.real_if_defined("VTK_T_END", l);
      const char* faces[6] = {"VTK_X_W", "VTK_X_E", "VTK_Y_S", "VTK_Y_N", "VTK_Z_B", "VTK_Z_T"};
      for (int f = 0; f < 6; ++f) s.bounds[static_cast<std::size_t>(f)] = deck.real_if_defined(faces[f], l).value_or(f % 2 ? kInf : -kInf);
      const std::string mode = deck.string("VTK_SELECT_MODE", l);
      s.select_mode = mode.empty() ? 'C' : mode[0];
      for (int m = 1; m <= phase_max; ++m) s.phases.push_back(deck.logical("VTK_PART_PHASE", input::Index(l, m)));
      if (std::all_of(s.phases.begin(), s.phases.end(), [](bool b) { return b; })) s.phases.clear();
      if (deck.logical("VTK_PART_DIAMETER", l)) s.fields.push_back({"Diameter", VtpField::Kind::Diameter, {}});
      if (deck.logical("VTK_PART_VEL", l)) s.fields.push_back(vector_field("Velocity", Real::VX));
      if (deck.logical("VTK_PART_ANGULAR_VEL", l)) s.fields.push_back(vector_field("Angular_velocity", Real::WX));
      for (int i = 1; i <= usr_max; ++i)
        if (deck.logical("VTK_PART_USR_VAR", input::Index(l, i)))
          s.fields.push_back(real_field("User Defined Var " + std::to_string(i), des_usr_var_column(i)));
      if (deck.logical("VTK_PART_DENSITY", l)) s.fields.push_back({"Density", VtpField::Kind::Density, {}});
      if (deck.logical("VTK_PART_MASS", l)) s.fields.push_back(real_field("Mass", column_name(Real::Mass)));
      if (deck.logical("VTK_PART_VOLUME", l)) s.fields.push_back({"Volume", VtpField::Kind::Volume, {}});
      if (deck.logical("VTK_PART_PHASE_ID", l)) s.fields.push_back({"Particle_Phase_ID", VtpField::Kind::Integer, {"phase"}});
      if (deck.logical("VTK_PART_ID", l)) s.fields.push_back({"Particle_ID", VtpField::Kind::Integer, {"id"}});
      s.first_frame = static_cast<int>(deck.integer("FRAME", l)) + 1;
      s.frame_digits = 4;
      s.time_dependent_filename = time_dependent;
      s.folder = vtu_dir == "." ? "" : vtu_dir;
      s.run_name = run_name;
      out.push_back(std::move(s));
    }
  }
  if (deck.logical("PRINT_DES_DATA") && deck.string("DES_OUTPUT_TYPE") == "PARAVIEW") {
    VtpSeriesSettings s;
    s.region = 0;
    s.filebase = run_name + "_DES";
    s.interval = deck.real_if_defined("SPX_DT", 1).value_or(0.0);
    s.fields = {{"Diameter", VtpField::Kind::Diameter, {}},
                vector_field("Velocity", Real::VX),
                vector_field("Angular_velocity", Real::WX),
                {"Particle_ID", VtpField::Kind::Integer, {"id"}},
                {"Particle_Phase_ID", VtpField::Kind::Integer, {"phase"}}};
    s.all_runtime_columns = true;
    s.first_frame = 0;
    s.frame_digits = 5;
    const std::string vtp_dir = deck.string("VTP_DIR");
    s.folder = vtp_dir == "." ? "" : vtp_dir;
    s.run_name = run_name;
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<std::uint32_t> select_particles(const ParticleStore& store, const VtpSeriesSettings& series) {
  std::vector<std::uint32_t> out;
  const std::size_t n = store.size();
  out.reserve(n);
  const double* x[3] = {store.real(Real::X), store.real(Real::Y), store.real(Real::Z)};
  const double* radius = store.real(Real::Radius);
  const std::int64_t* phase = store.integer(Int::Phase);
  const auto& b = series.bounds;
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t m = phase[i];
    if (m >= 1 && static_cast<std::size_t>(m) <= series.phases.size() && !series.phases[static_cast<std::size_t>(m - 1)])
      continue;
    bool inside = true;
    for (std::size_t d = 0; d < 3 && inside; ++d) {
      const double lo = b[2 * d];
      const double hi = b[2 * d + 1];
      const double c = x[d][i];
      const double r = radius[i];
      switch (series.select_mode) {
        case 'P': inside = c - r >= lo && c + r <= hi; break;   // entirely inside
        case 'I': inside = c + r >= lo && c - r <= hi; break;   // inside or touching the box
        default: inside = c >= lo && c <= hi; break;            // centre inside
      }
    }
    if (inside) out.push_back(static_cast<std::uint32_t>(i));
  }
  return out;
}

void write_vtp_file(const std::filesystem::path& file, const ParticleStore& store,
                    std::span<const std::uint32_t> selected, std::span<const VtpField> fields, double time) {
  const std::size_t n = selected.size();
  std::vector<Array> point_data;
  for (const VtpField& f : fields) point_data.push_back(gather(store, selected, f));
  Array points = gather(store, selected, vector_field("coordinates", Real::X));
  Array connectivity{"connectivity", "Int64", 1, {}, std::vector<std::int64_t>(n)};
  Array offsets{"offsets", "Int64", 1, {}, std::vector<std::int64_t>(n)};
  for (std::size_t k = 0; k < n; ++k) {
    connectivity.ints[k] = static_cast<std::int64_t>(k);
    offsets.ints[k] = static_cast<std::int64_t>(k + 1);
  }

  std::uint64_t offset = 0;
  const auto next = [&](const Array& a) {
    const std::uint64_t at = offset;
    offset += sizeof(std::uint64_t) + a.bytes();
    return at;
  };
  std::string scalars, vectors;
  for (const Array& a : point_data) {
    if (a.components == 1 && scalars.empty()) scalars = a.name;
    if (a.components == 3 && vectors.empty()) vectors = a.name;
  }
  std::string head = "<?xml version=\"1.0\"?>\n<!-- Time = " + format_real(time) + " s -->\n";
  head += "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"" + std::string(byte_order()) +
          "\" header_type=\"UInt64\">\n  <PolyData>\n";
  head += "    <Piece NumberOfPoints=\"" + std::to_string(n) + "\" NumberOfVerts=\"" + std::to_string(n) +
          "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
  head += "      <PointData";
  if (!scalars.empty()) head += " Scalars=\"" + xml_escape(scalars) + "\"";
  if (!vectors.empty()) head += " Vectors=\"" + xml_escape(vectors) + "\"";
  head += ">\n";
  for (const Array& a : point_data) {
    const std::uint64_t at = next(a);
    head += "        " + header_line(a, at) + "\n";
  }
  const std::uint64_t points_offset = next(points);
  head += "      </PointData>\n      <Points>\n        " + header_line(points, points_offset) + "\n      </Points>\n";
  // One offset per statement: the order of evaluation inside one expression is unspecified.
  const std::uint64_t connectivity_offset = next(connectivity);
  const std::uint64_t offsets_offset = next(offsets);
  head += "      <Verts>\n        " + header_line(connectivity, connectivity_offset) + "\n        " +
          header_line(offsets, offsets_offset) + "\n      </Verts>\n";
  head += "    </Piece>\n  </PolyData>\n  <AppendedData encoding=\"raw\">\n   _";

  const std::filesystem::path temporary = temporary_path(file);
  {
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> out(std::fopen(temporary.c_str(), "wb"), &std::fclose);
    if (!out) throw std::runtime_error("cannot create " + temporary.string());
    bool ok = std::fwrite(head.data(), 1, head.size(), out.get()) == head.size();
    const auto put = [&](const Array& a) {
      const std::uint64_t bytes = a.bytes();
      ok = ok && std::fwrite(&bytes, sizeof bytes, 1, out.get()) == 1;
      if (bytes > 0) ok = ok && std::fwrite(a.data(), 1, bytes, out.get()) == bytes;
    };
    for (const Array& a : point_data) put(a);
    put(points);
    put(connectivity);
    put(offsets);
    const std::string tail = "\n  </AppendedData>\n</VTKFile>\n";
    ok = ok && std::fwrite(tail.data(), 1, tail.size(), out.get()) == tail.size() && std::fflush(out.get()) == 0;
    if (!ok) {
      out.reset();
      std::error_code ec;
      std::filesystem::remove(temporary, ec);
      throw std::runtime_error("cannot write " + temporary.string() + " (disk full?)");
    }
  }
  commit_file(temporary, file);
}

VtpSeries::VtpSeries(VtpSeriesSettings settings, std::filesystem::path run_dir)
    : settings_(std::move(settings)), run_dir_(std::move(run_dir)) {}

std::filesystem::path VtpSeries::pvd_path() const { return run_dir_ / (settings_.filebase + ".pvd"); }

std::string VtpSeries::vtp_name(int frame) const {
  std::string name = settings_.filebase;
  if (settings_.time_dependent_filename) {
    char digits[32];
    std::snprintf(digits, sizeof digits, "_%0*d", settings_.frame_digits, frame);
    name += digits;
  }
  name += ".vtp";
  return settings_.folder.empty() ? name : (settings_.folder / name).string();
}

std::filesystem::path VtpSeries::vtp_path(int frame) const { return run_dir_ / vtp_name(frame); }

std::filesystem::path VtpSeries::superseded() const {
  return superseded_folder(run_dir_, settings_.run_name.empty() ? settings_.filebase : settings_.run_name);
}

std::vector<std::filesystem::path> VtpSeries::existing_outputs() const {
  std::vector<std::filesystem::path> out;
  std::error_code ec;
  if (std::filesystem::exists(pvd_path(), ec)) out.push_back(pvd_path());
  const std::filesystem::path folder = run_dir_ / settings_.folder;
  const std::string prefix = settings_.filebase;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() < 4 || name.compare(name.size() - 4, 4, ".vtp") != 0) continue;
    const bool numbered = name.size() > prefix.size() + 5 && name.compare(0, prefix.size() + 1, prefix + "_") == 0 &&
                          std::all_of(name.begin() + static_cast<std::ptrdiff_t>(prefix.size() + 1), name.end() - 4,
                                      [](char ch) { return ch >= '0' && ch <= '9'; });
    if (name == prefix + ".vtp" || numbered) out.push_back(entry.path());
  }
  return out;
}

void VtpSeries::start(double time, double dt, bool restart) {
  entries_.clear();
  next_frame_ = settings_.first_frame;
  const std::filesystem::path folder = run_dir_ / settings_.folder;
  if (!restart) {
    const auto existing = existing_outputs();
    if (!existing.empty())
      throw std::runtime_error(existing.front().string() + " exists; a NEW run does not overwrite the files of "
                               "the VTK series " + settings_.filebase + ": move them away, change the file "
                               "base name, or continue with RUN_TYPE = 'RESTART_1'");
  } else if (std::filesystem::exists(pvd_path())) {
    std::vector<PvdEntry> later;
    remove_stale_temporaries(folder, settings_.filebase);
    remove_stale_temporaries(run_dir_, settings_.filebase + ".pvd");
    const std::string text = read_text(pvd_path());
    const double limit = time + 1e-12 * std::max(std::abs(time), std::abs(dt));
    std::size_t at = 0;
    while ((at = text.find("<DataSet", at)) != std::string::npos) {
      const std::size_t end = text.find('>', at);
      if (end == std::string::npos) break;
      const std::string element = text.substr(at, end - at);
      at = end;
      const auto step = attribute_of(element, "timestep");
      const auto file = attribute_of(element, "file");
      if (!step || !file) continue;
      PvdEntry entry;
      entry.time = std::strtod(step->c_str(), nullptr);
      entry.file = *file;
      entry.frame = frame_of(*file).value_or(next_frame_);
      if (entry.time > limit) {
        later.push_back(std::move(entry));
        continue;
      }
      next_frame_ = std::max(next_frame_, entry.frame + 1);
      entries_.push_back(std::move(entry));
    }
    if (!settings_.time_dependent_filename && entries_.size() > 1) entries_.erase(entries_.begin(), entries_.end() - 1);
    // Frames after the restart time would be overwritten as the continued run reaches them: they
    // move aside, with a .pvd listing them, so that nothing the stopped run wrote is lost.
    std::vector<PvdEntry> moved;
    for (PvdEntry& entry : later) {
      const std::filesystem::path file = run_dir_ / entry.file;
      std::error_code exists_ec;
      if (!std::filesystem::exists(file, exists_ec)) continue;
      if (std::any_of(entries_.begin(), entries_.end(), [&](const PvdEntry& kept) { return kept.file == entry.file; }))
        continue;  // TIME_DEPENDENT_FILENAME = .F.: one file, listed for a kept time too
      entry.file = set_aside(file, superseded()).filename().string();
      moved.push_back(std::move(entry));
    }
    if (!moved.empty()) write_aside(superseded(), pvd_path().filename().string(), pvd_text(moved));
  }
  std::error_code ec;
  if (!settings_.folder.empty()) std::filesystem::create_directories(folder, ec);
  if (ec) throw std::runtime_error("cannot create the folder " + folder.string() + ": " + ec.message());
  clock_ = settings_.interval > 0.0 ? OutputClock(settings_.interval, time, dt, restart) : OutputClock();
}

bool VtpSeries::maybe_write(const ParticleStore& store, double time, double dt) {
  if (!clock_.due(time, dt)) return false;
  clock_.done(time, dt);
  if (settings_.t_start && time + 0.1 * dt < *settings_.t_start) return false;
  if (settings_.t_end && time - 0.1 * dt > *settings_.t_end) return false;
  write(store, time);
  return true;
}

std::filesystem::path VtpSeries::write(const ParticleStore& store, double time) {
  const int frame = next_frame_;
  const std::vector<std::uint32_t> selected = select_particles(store, settings_);
  std::vector<VtpField> fields = settings_.fields;
  if (settings_.all_runtime_columns)
    for (std::size_t c = static_cast<std::size_t>(Real::Count); c < store.real_column_count(); ++c)
      fields.push_back(real_field(store.real_column_name(c), store.real_column_name(c)));
  const std::filesystem::path file = vtp_path(frame);
  std::error_code ec;
  if (settings_.time_dependent_filename && std::filesystem::exists(file, ec)) {
    // A frame the .pvd does not list: written by a run killed before it rewrote the .pvd. Kept.
    set_aside(file, superseded());
  }
  write_vtp_file(file, store, selected, fields, time);
  PvdEntry entry{time, vtp_name(frame), frame};
  if (!settings_.time_dependent_filename) entries_.clear();
  entries_.push_back(std::move(entry));
  ++next_frame_;
  write_pvd();
  return file;
}

void VtpSeries::write_pvd() const { write_text_atomically(pvd_path(), pvd_text(entries_)); }

VtpOutput::VtpOutput(std::vector<VtpSeriesSettings> settings, const std::filesystem::path& run_dir) {
  for (VtpSeriesSettings& s : settings) series_.emplace_back(std::move(s), run_dir);
}

void VtpOutput::add_field(const std::string& column, const std::string& vtk_name) {
  for (VtpSeries& s : series_) {
    if (s.settings().all_runtime_columns) continue;  // has every runtime column already
    s.settings().fields.push_back(real_field(vtk_name, column));
  }
}

void VtpOutput::start(double time, double dt, bool restart) {
  for (VtpSeries& s : series_) s.start(time, dt, restart);
}

int VtpOutput::maybe_write(const ParticleStore& store, double time, double dt) {
  int written = 0;
  for (VtpSeries& s : series_) written += s.maybe_write(store, time, dt) ? 1 : 0;
  return written;
}

std::vector<std::filesystem::path> VtpOutput::existing_outputs() const {
  std::vector<std::filesystem::path> out;
  for (const VtpSeries& s : series_)
    for (auto& p : s.existing_outputs()) out.push_back(std::move(p));
  return out;
}

}  // namespace tribofix::des::io

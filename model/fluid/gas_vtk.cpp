#include "model/fluid/gas_vtk.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "des/io/atomic_file.h"

namespace tribofix::fluid {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// VTK regions l the deck mentions (any VTK_*(l) keyword or FRAME(l), as the output validation).
std::set<int> mentioned_regions(const input::Deck& deck) {
  std::set<int> regions;
  for (const auto& [key, entry] : deck.entries()) {
    const std::string& name = key.first;
    if (name.rfind("VTK_", 0) != 0 && name != "FRAME") continue;
    const input::Keyword* keyword = deck.registry().find(name);
    if (!keyword || keyword->dims.empty() || keyword->dims[0].lower != 0 || keyword->dims[0].upper != 100) continue;
    regions.insert(key.second.at[0]);
  }
  return regions;
}

std::string number(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

}  // namespace

std::vector<GasVtkRegion> gas_vtk_regions_from_deck(const input::Deck& deck) {
  std::vector<GasVtkRegion> out;
  if (!deck.logical("WRITE_VTK_FILES")) return out;
  const std::string vtu_dir = deck.defined("VTU_DIR") ? deck.string("VTU_DIR") : "";
  for (const int l : mentioned_regions(deck)) {
    if (deck.string("VTK_DATA", l) != "C") continue;  // 'C' is MFIX's default
    GasVtkRegion r;
    r.region = l;
    r.filebase = deck.defined("VTK_FILEBASE", l) ? deck.string("VTK_FILEBASE", l) : "";
    r.interval = deck.real_if_defined("VTK_DT", l).value_or(0.0);
    r.t_start = deck.real_if_defined("VTK_T_START", l);
    r.t_end = deck.real_if_defined("VTK_T_END", l);
    const char* faces[6] = {"VTK_X_W", "VTK_X_E", "VTK_Y_S", "VTK_Y_N", "VTK_Z_B", "VTK_Z_T"};
    for (int f = 0; f < 6; ++f)
      r.bounds[static_cast<std::size_t>(f)] = deck.real_if_defined(faces[f], l).value_or(f % 2 ? kInf : -kInf);
    r.ep_g = deck.logical("VTK_EP_G", l);
    r.p_g = deck.logical("VTK_P_G", l);
    r.vel_g = deck.logical("VTK_VEL_G", l);
    r.u_g = deck.logical("VTK_U_G", l);
    r.v_g = deck.logical("VTK_V_G", l);
    r.w_g = deck.logical("VTK_W_G", l);
    r.ro_g = deck.logical("VTK_RO_G", l);
    r.mu_g = deck.logical("VTK_MU_G", l);
    r.first_frame = static_cast<int>(deck.integer("FRAME", l)) + 1;
    r.time_dependent_filename = deck.logical("TIME_DEPENDENT_FILENAME");
    r.folder = vtu_dir == "." ? "" : vtu_dir;
    out.push_back(std::move(r));
  }
  return out;
}

std::array<std::array<int, 2>, 3> gas_vtk_cells(const grid::CartesianGrid& grid, const GasVtkRegion& region) {
  std::array<std::array<int, 2>, 3> range{};
  for (int a = 0; a < 3; ++a) {
    int lo = grid.cells(a), hi = 0;
    for (int m = 0; m < grid.cells(a); ++m) {
      const double c = grid.centre(a, m);
      if (c >= region.bounds[static_cast<std::size_t>(2 * a)] && c <= region.bounds[static_cast<std::size_t>(2 * a + 1)]) {
        lo = std::min(lo, m);
        hi = std::max(hi, m + 1);
      }
    }
    range[static_cast<std::size_t>(a)] = {lo, std::max(lo, hi)};
  }
  return range;
}

void write_gas_vtu(const std::filesystem::path& file, const GasSolver& solver, const GasVtkRegion& region, double time) {
  const grid::CartesianGrid& g = solver.grid();
  const auto range = gas_vtk_cells(g, region);
  const int ni = range[0][1] - range[0][0], nj = range[1][1] - range[1][0], nk = range[2][1] - range[2][0];
  const std::size_t cells = static_cast<std::size_t>(ni) * static_cast<std::size_t>(nj) * static_cast<std::size_t>(nk);
  const std::size_t points = cells ? static_cast<std::size_t>(ni + 1) * static_cast<std::size_t>(nj + 1) *
                                         static_cast<std::size_t>(nk + 1)
                                   : 0;
  std::ostringstream x;
  x.precision(17);
  x << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
    << " <UnstructuredGrid>\n  <FieldData>\n   <DataArray type=\"Float64\" Name=\"TIME\" NumberOfTuples=\"1\" "
       "format=\"ascii\">"
    << number(time) << "</DataArray>\n  </FieldData>\n"
    << "  <Piece NumberOfPoints=\"" << points << "\" NumberOfCells=\"" << cells << "\">\n   <Points>\n"
    << "    <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (int k = 0; k <= (cells ? nk : -1); ++k)
    for (int j = 0; j <= nj; ++j)
      for (int i = 0; i <= ni; ++i)
        x << g.face_position(0, range[0][0] + i) << " " << g.face_position(1, range[1][0] + j) << " "
          << g.face_position(2, range[2][0] + k) << "\n";
  x << "    </DataArray>\n   </Points>\n   <Cells>\n"
    << "    <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  const auto point = [&](int i, int j, int k) {
    return static_cast<long long>(i) + static_cast<long long>(ni + 1) * (j + static_cast<long long>(nj + 1) * k);
  };
  // VTK_VOXEL (11): corners in x-fastest order.
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i)
        x << point(i, j, k) << " " << point(i + 1, j, k) << " " << point(i, j + 1, k) << " " << point(i + 1, j + 1, k)
          << " " << point(i, j, k + 1) << " " << point(i + 1, j, k + 1) << " " << point(i, j + 1, k + 1) << " "
          << point(i + 1, j + 1, k + 1) << "\n";
  x << "    </DataArray>\n    <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t c = 1; c <= cells; ++c) x << 8 * c << "\n";
  x << "    </DataArray>\n    <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t c = 0; c < cells; ++c) x << "11\n";
  x << "    </DataArray>\n   </Cells>\n   <CellData>\n";
  const auto for_cells = [&](auto value) {
    for (int k = range[2][0]; k < range[2][1]; ++k)
      for (int j = range[1][0]; j < range[1][1]; ++j)
        for (int i = range[0][0]; i < range[0][1]; ++i) value(g.cell(i, j, k));
  };
  const auto scalar = [&](const char* name, auto value) {
    x << "    <DataArray type=\"Float64\" Name=\"" << name << "\" format=\"ascii\">\n";
    for_cells([&](std::size_t c) { x << value(c) << "\n"; });
    x << "    </DataArray>\n";
  };
  const std::span<const double> ep = solver.volume_fraction_field();
  const std::span<const double> rho = solver.density_field();
  if (region.ep_g) scalar("EP_G", [&](std::size_t c) { return ep[c]; });
  if (region.p_g) scalar("P_G", [&](std::size_t c) { return solver.pressure(c); });
  if (region.vel_g) {
    x << "    <DataArray type=\"Float64\" Name=\"Gas_Velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for_cells([&](std::size_t c) {
      const std::array<double, 3> v = solver.velocity_at_centre(c);
      x << v[0] << " " << v[1] << " " << v[2] << "\n";
    });
    x << "    </DataArray>\n";
  }
  static const char* const names[3] = {"U_G", "V_G", "W_G"};
  const bool components[3] = {region.u_g, region.v_g, region.w_g};
  for (std::size_t a = 0; a < 3; ++a)
    if (components[a]) scalar(names[a], [&](std::size_t c) { return solver.velocity_at_centre(c)[a]; });
  if (region.ro_g) scalar("RO_G", [&](std::size_t c) { return rho[c]; });
  if (region.mu_g) scalar("MU_G", [&](std::size_t) { return solver.settings().viscosity; });
  x << "   </CellData>\n  </Piece>\n </UnstructuredGrid>\n</VTKFile>\n";
  des::io::write_text_atomically(file, x.str());
}

GasVtkOutput::GasVtkOutput(std::vector<GasVtkRegion> regions, std::filesystem::path run_dir,
                           std::filesystem::path superseded)
    : run_dir_(std::move(run_dir)), superseded_(std::move(superseded)) {
  for (GasVtkRegion& r : regions) series_.push_back({std::move(r), {}, {}, 0});
}

std::filesystem::path GasVtkOutput::pvd_path(const Series& s) const { return run_dir_ / (s.region.filebase + ".pvd"); }

void GasVtkOutput::start(double time, double dt, bool restart) {
  for (Series& s : series_) {
    s.entries.clear();
    s.next_frame = s.region.first_frame;
    const std::filesystem::path pvd = pvd_path(s);
    if (!restart && std::filesystem::exists(pvd))
      throw std::runtime_error(pvd.string() + " exists; a NEW run does not overwrite the files of the VTK series " +
                               s.region.filebase + ": move them away, change VTK_FILEBASE(" +
                               std::to_string(s.region.region) + "), or continue with RUN_TYPE = 'RESTART_1'");
    if (restart && std::filesystem::exists(pvd)) {
      // Keep the entries up to the restart time; later frames are set aside below.
      std::vector<Entry> later;
      std::ifstream in(pvd);
      std::stringstream text;
      text << in.rdbuf();
      const std::string t = text.str();
      const double limit = time + 1e-12 * std::max(std::fabs(time), std::fabs(dt));
      for (std::size_t at = 0; (at = t.find("<DataSet", at)) != std::string::npos;) {
        const std::size_t end = t.find('>', at);
        if (end == std::string::npos) break;
        const std::string element = t.substr(at, end - at);
        at = end;
        const std::size_t ts = element.find("timestep=\""), fs = element.find("file=\"");
        if (ts == std::string::npos || fs == std::string::npos) continue;
        const double when = std::strtod(element.c_str() + ts + 10, nullptr);
        const std::string name = element.substr(fs + 6, element.find('"', fs + 6) - fs - 6);
        if (when > limit) {
          later.push_back({when, name});
          continue;
        }
        s.entries.push_back({when, name});
        ++s.next_frame;
      }
      // Frames after the restart time would be overwritten as the continued run reaches them:
      // they move aside with a .pvd listing them (as the particles' VtpSeries does).
      std::vector<Entry> moved;
      for (Entry& e : later) {
        const std::filesystem::path file = run_dir_ / e.file;
        std::error_code ec;
        if (!std::filesystem::exists(file, ec)) continue;
        if (std::any_of(s.entries.begin(), s.entries.end(), [&](const Entry& kept) { return kept.file == e.file; }))
          continue;  // TIME_DEPENDENT_FILENAME = .F.: one file, listed for a kept time too
        e.file = des::io::set_aside(file, superseded_).filename().string();
        moved.push_back(std::move(e));
      }
      if (!moved.empty()) des::io::write_aside(superseded_, pvd_path(s).filename().string(), pvd_text(moved));
    }
    if (!s.region.folder.empty()) {
      std::error_code ec;
      std::filesystem::create_directories(run_dir_ / s.region.folder, ec);
      if (ec) throw std::runtime_error("cannot create the folder " + (run_dir_ / s.region.folder).string());
    }
    s.clock = s.region.interval > 0.0 ? des::io::OutputClock(s.region.interval, time, dt, restart) : des::io::OutputClock();
  }
}

int GasVtkOutput::maybe_write(const GasSolver& solver, double time, double dt) {
  int written = 0;
  for (Series& s : series_) {
    if (!s.clock.due(time, dt)) continue;
    s.clock.done(time, dt);
    if (s.region.t_start && time + 0.1 * dt < *s.region.t_start) continue;
    if (s.region.t_end && time - 0.1 * dt > *s.region.t_end) continue;
    std::string name = s.region.filebase;
    if (s.region.time_dependent_filename) {
      char digits[32];
      std::snprintf(digits, sizeof digits, "_%04d", s.next_frame);
      name += digits;
    }
    name += ".vtu";
    const std::string relative = s.region.folder.empty() ? name : (s.region.folder / name).string();
    std::error_code exists_ec;
    if (s.region.time_dependent_filename && std::filesystem::exists(run_dir_ / relative, exists_ec))
      des::io::set_aside(run_dir_ / relative, superseded_);  // a frame no .pvd lists (killed before the .pvd): kept
    write_gas_vtu(run_dir_ / relative, solver, s.region, time);
    if (!s.region.time_dependent_filename) s.entries.clear();
    s.entries.push_back({time, relative});
    ++s.next_frame;
    write_pvd(s);
    ++written;
  }
  return written;
}

std::string GasVtkOutput::pvd_text(const std::vector<Entry>& entries) {
  std::string text = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
                     " <Collection>\n";
  for (const Entry& e : entries)
    text += "  <DataSet timestep=\"" + number(e.time) + "\" group=\"\" part=\"0\" file=\"" + e.file + "\"/>\n";
  text += " </Collection>\n</VTKFile>\n";
  return text;
}

void GasVtkOutput::write_pvd(const Series& s) const { des::io::write_text_atomically(pvd_path(s), pvd_text(s.entries)); }

}  // namespace tribofix::fluid

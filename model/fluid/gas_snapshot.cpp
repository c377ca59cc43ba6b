#include "model/fluid/gas_snapshot.h"

#include <hdf5.h>

#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "des/io/atomic_file.h"

namespace tribofix::fluid {
namespace {

// Closes an HDF5 identifier on scope exit.
class H5Id {
 public:
  H5Id(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~H5Id() {
    if (id_ >= 0) close_(id_);
  }
  H5Id(const H5Id&) = delete;
  H5Id& operator=(const H5Id&) = delete;
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

void write_array(hid_t file, const char* name, const std::vector<double>& data, const std::vector<hsize_t>& dims,
                 const std::string& path) {
  H5Id space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
  H5Id set(H5Dcreate2(file, name, H5T_NATIVE_DOUBLE, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  if (!space.ok() || !set.ok() || H5Dwrite(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0)
    throw std::runtime_error("writing dataset " + std::string(name) + " of " + path + " failed");
}

std::string snapshot_name(const std::string& run_name, long index) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "_gas_%05ld.h5", index);
  return run_name + buffer;
}

}  // namespace

GasSnapshots::GasSnapshots(std::filesystem::path run_dir, std::string run_name, double interval)
    : run_dir_(std::move(run_dir)), run_name_(std::move(run_name)), interval_(interval) {}

void GasSnapshots::restore(std::vector<Entry> written, double next_time) {
  written_ = std::move(written);
  next_time_ = next_time;
}

void GasSnapshots::maybe_write(const GasSolver& solver, double time, bool force) {
  if (!force && (!(interval_ > 0.0) || time < next_time_ * (1.0 - 1e-12))) return;
  if (!written_.empty() && written_.back().time == time) return;
  const long index = written_.empty() ? 0 : written_.back().index + 1;
  write_snapshot(solver, run_dir_ / snapshot_name(run_name_, index), time);
  written_.push_back({index, time});
  write_xdmf(solver);
  if (interval_ > 0.0) {
    if (next_time_ <= time * (1.0 + 1e-12)) next_time_ = time;
    while (next_time_ <= time * (1.0 + 1e-12)) next_time_ += interval_;
  }
}

void GasSnapshots::write_snapshot(const GasSolver& solver, const std::filesystem::path& file, double time) const {
  const grid::CartesianGrid& g = solver.grid();
  const std::filesystem::path temporary = des::io::temporary_path(file);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  try {
    H5Id h5(H5Fcreate(temporary.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    if (!h5.ok()) throw std::runtime_error("cannot create " + temporary.string());
    const std::vector<hsize_t> dims{static_cast<hsize_t>(g.cells(2)), static_cast<hsize_t>(g.cells(1)),
                                    static_cast<hsize_t>(g.cells(0))};
    const std::size_t n = g.cell_count();
    std::vector<double> values(solver.volume_fraction_field().begin(), solver.volume_fraction_field().end());
    write_array(h5.get(), "EP_G", values, dims, file.string());
    values.assign(solver.pressure_field().begin(), solver.pressure_field().end());
    write_array(h5.get(), "P_G", values, dims, file.string());
    static const char* const names[3] = {"U_G", "V_G", "W_G"};
    for (int a = 0; a < 3; ++a) {
      for (std::size_t c = 0; c < n; ++c) values[c] = solver.velocity_at_centre(c)[static_cast<std::size_t>(a)];
      write_array(h5.get(), names[a], values, dims, file.string());
    }
    static const char* const axes[3] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
      std::vector<double> nodes(static_cast<std::size_t>(g.cells(a)) + 1);
      for (int m = 0; m <= g.cells(a); ++m) nodes[static_cast<std::size_t>(m)] = g.face_position(a, m);
      write_array(h5.get(), axes[a], nodes, {static_cast<hsize_t>(nodes.size())}, file.string());
    }
    H5Id space(H5Screate(H5S_SCALAR), H5Sclose);
    H5Id attribute(H5Acreate2(h5.get(), "time", H5T_NATIVE_DOUBLE, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    if (!attribute.ok() || H5Awrite(attribute.get(), H5T_NATIVE_DOUBLE, &time) < 0)
      throw std::runtime_error("writing the time of " + file.string() + " failed");
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);  // the half-written file goes, the outputs stay
    throw;
  }
  // A snapshot of this number exists only when a run wrote it after the restart this run continues
  // from, and then stopped: kept in the superseded folder, not overwritten.
  std::error_code ec;
  if (std::filesystem::exists(file, ec)) des::io::set_aside(file, des::io::superseded_folder(run_dir_, run_name_));
  des::io::commit_file(temporary, file);  // fsync, rename, fsync of the folder
}

void GasSnapshots::write_xdmf(const GasSolver& solver) const {
  const grid::CartesianGrid& g = solver.grid();
  std::ostringstream x;
  x.precision(17);
  const std::string cells = std::to_string(g.cells(2)) + " " + std::to_string(g.cells(1)) + " " + std::to_string(g.cells(0));
  const std::string nodes =
      std::to_string(g.cells(2) + 1) + " " + std::to_string(g.cells(1) + 1) + " " + std::to_string(g.cells(0) + 1);
  x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
    << "  <Grid Name=\"gas\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const Entry& e : written_) {
    const std::string file = snapshot_name(run_name_, e.index);
    x << "   <Grid Name=\"gas_" << e.index << "\" GridType=\"Uniform\">\n"
      << "    <Time Value=\"" << e.time << "\"/>\n"
      << "    <Topology TopologyType=\"3DRectMesh\" Dimensions=\"" << nodes << "\"/>\n"
      << "    <Geometry GeometryType=\"VXVYVZ\">\n";
    const char* axes[3] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a)
      x << "     <DataItem Dimensions=\"" << g.cells(a) + 1 << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">"
        << file << ":/" << axes[a] << "</DataItem>\n";
    x << "    </Geometry>\n";
    for (const char* name : {"EP_G", "P_G", "U_G", "V_G", "W_G"})
      x << "    <Attribute Name=\"" << name << "\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
        << "     <DataItem Dimensions=\"" << cells << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << file
        << ":/" << name << "</DataItem>\n    </Attribute>\n";
    x << "   </Grid>\n";
  }
  x << "  </Grid>\n </Domain>\n</Xdmf>\n";
  const std::filesystem::path target = run_dir_ / (run_name_ + "_gas.xmf");
  des::io::write_text_atomically(target, x.str());
}

}  // namespace tribofix::fluid

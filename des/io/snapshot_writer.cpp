#include "des/io/snapshot_writer.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

#include "des/io/atomic_file.h"
#include "des/io/h5_util.h"
#include "des/io/xml_text.h"

namespace tribofix::des::io {
namespace {

constexpr const char* kSuffix = "_particles_";
constexpr const char* kVertices = kSnapshotVertices;
constexpr const char* kXdmfGroup = kSnapshotXdmfGroup;

struct FixedVector {
  const char* name;
  Real first;
};
constexpr FixedVector kFixedVectors[] = {
    {"position", Real::X}, {"velocity", Real::VX}, {"angular_velocity", Real::WX},
    {"force", Real::FX},   {"torque", Real::TX},
};

std::vector<SnapshotColumns> plan(const ParticleStore& store) {
  std::vector<SnapshotColumns> out;
  std::vector<bool> used(store.real_column_count(), false);
  std::map<std::string, std::size_t> by_name;
  for (std::size_t c = 0; c < store.real_column_count(); ++c) by_name[store.real_column_name(c)] = c;

  for (std::size_t c = 0; c < store.real_column_count(); ++c) {
    if (used[c]) continue;
    const std::string& name = store.real_column_name(c);
    SnapshotColumns p;
    for (const FixedVector& v : kFixedVectors) {
      if (c == static_cast<std::size_t>(v.first)) {
        p.dataset.name = v.name;
        for (std::size_t k = 0; k < 3; ++k) p.indices.push_back(c + k);
      }
    }
    // Runtime triples NAME_x, NAME_y, NAME_z become the vector NAME.
    if (p.indices.empty() && c >= static_cast<std::size_t>(Real::Count) && name.size() > 2 &&
        name.compare(name.size() - 2, 2, "_x") == 0) {
      const std::string base = name.substr(0, name.size() - 2);
      const auto y = by_name.find(base + "_y");
      const auto z = by_name.find(base + "_z");
      if (y != by_name.end() && z != by_name.end() && !used[y->second] && !used[z->second]) {
        p.dataset.name = base;
        p.indices = {c, y->second, z->second};
      }
    }
    if (p.indices.empty()) {
      p.dataset.name = name;
      p.indices = {c};
    }
    for (std::size_t i : p.indices) {
      used[i] = true;
      p.dataset.columns.push_back(store.real_column_name(i));
    }
    out.push_back(std::move(p));
  }
  for (std::size_t c = 0; c < store.int_column_count(); ++c) {
    SnapshotColumns p;
    p.dataset.name = store.int_column_name(c);
    p.dataset.columns = {p.dataset.name};
    p.dataset.integer = true;
    p.indices = {c};
    out.push_back(std::move(p));
  }
  std::map<std::string, std::string> seen;
  for (const SnapshotColumns& p : out) {
    const std::string& n = p.dataset.name;
    if (n.empty() || n.find('/') != std::string::npos || n == kXdmfGroup)
      throw std::runtime_error("particle column '" + p.dataset.columns.front() +
                               "' cannot name a snapshot dataset (empty, 'xdmf' or containing '/')");
    const auto [it, inserted] = seen.emplace(n, p.dataset.columns.front());
    if (!inserted)
      throw std::runtime_error("particle columns '" + it->second + "' and '" + p.dataset.columns.front() +
                               "' both make the snapshot dataset '" + n + "'; rename one of them");
  }
  return out;
}

std::string join_lines(const std::vector<std::string>& items) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? "\n" : "") + items[i];
  return out;
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = text.find('\n', start);
    out.push_back(text.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

// "RUN_particles_000012.h5" -> 12; nullopt for other names.
std::optional<std::size_t> snapshot_number(const std::string& file_name, const std::string& run_name) {
  const std::string prefix = run_name + kSuffix;
  if (file_name.size() <= prefix.size() + 3 || file_name.compare(0, prefix.size(), prefix) != 0) return {};
  if (file_name.compare(file_name.size() - 3, 3, ".h5") != 0) return {};
  const std::string digits = file_name.substr(prefix.size(), file_name.size() - prefix.size() - 3);
  if (digits.size() < 6 || digits.size() > 18 || !std::all_of(digits.begin(), digits.end(), [](char ch) { return std::isdigit(static_cast<unsigned char>(ch)); }))
    return {};
  return static_cast<std::size_t>(std::stoull(digits));
}

std::string data_item(const std::string& file, const std::string& dataset, std::size_t count, bool vector,
                      bool integer) {
  std::string dims = std::to_string(count);
  if (vector) dims += " 3";
  return "<DataItem Dimensions=\"" + dims + "\" NumberType=\"" + (integer ? "Int" : "Float") +
         "\" Precision=\"8\" Format=\"HDF\">" + xml_escape(file) + ":/" + xml_escape(dataset) + "</DataItem>";
}

}  // namespace

std::vector<SnapshotColumns> snapshot_columns(const ParticleStore& store) { return plan(store); }

std::string join_snapshot_lines(const std::vector<std::string>& items) { return join_lines(items); }

std::vector<SnapshotDataset> snapshot_layout(const ParticleStore& store) {
  std::vector<SnapshotDataset> out;
  for (SnapshotColumns& p : plan(store)) out.push_back(std::move(p.dataset));
  return out;
}

std::optional<double> snapshot_interval(const input::Deck& deck) { return deck.real_if_defined("PART_SNAPSHOT_DT"); }

namespace {

// The gas (or any GridSnapshot) grid of a record: a 3DRectMesh with cell attributes.
std::string xdmf_rect_grid(const SnapshotRecord& record) {
  const std::array<std::size_t, 3>& n = record.grid_cells;
  const std::string cells = std::to_string(n[2]) + " " + std::to_string(n[1]) + " " + std::to_string(n[0]);
  const std::string nodes = std::to_string(n[2] + 1) + " " + std::to_string(n[1] + 1) + " " + std::to_string(n[0] + 1);
  const std::string file = xml_escape(record.file);
  const std::string group = xml_escape(record.grid_group);
  std::string out = "        <Grid Name=\"" + group + "\" GridType=\"Uniform\">\n"
                    "          <Topology TopologyType=\"3DRectMesh\" Dimensions=\"" + nodes + "\"/>\n"
                    "          <Geometry GeometryType=\"VXVYVZ\">\n";
  const char* axes[3] = {"x", "y", "z"};
  for (std::size_t a = 0; a < 3; ++a)
    out += "            <DataItem Dimensions=\"" + std::to_string(n[a] + 1) +
           "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" + file + ":/" + group + "/" + axes[a] +
           "</DataItem>\n";
  out += "          </Geometry>\n";
  for (const std::string& field : record.grid_fields)
    out += "          <Attribute Name=\"" + xml_escape(field) + "\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
           "            <DataItem Dimensions=\"" + cells + "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" +
           file + ":/" + group + "/" + xml_escape(field) + "</DataItem>\n          </Attribute>\n";
  return out + "        </Grid>\n";
}

std::string xdmf_particle_grid(const SnapshotRecord& record);

}  // namespace

std::string xdmf_grid(const SnapshotRecord& record) {
  if (record.grid_group.empty()) return xdmf_particle_grid(record);
  // Both phases at one time: a spatial collection of the particle grid and the gas grid.
  char name[64];
  std::snprintf(name, sizeof name, "snapshot_%06zu", record.number);
  return "      <Grid Name=\"" + std::string(name) + "\" GridType=\"Collection\" CollectionType=\"Spatial\">\n" +
         "        <Time Value=\"" + format_real(record.time) + "\"/>\n" + xdmf_particle_grid(record) +
         xdmf_rect_grid(record) + "      </Grid>\n";
}

namespace {

std::string xdmf_particle_grid(const SnapshotRecord& record) {
  char name[64];
  std::snprintf(name, sizeof name, "particles_%06zu", record.number);
  std::string out = "      <Grid Name=\"" + std::string(name) + "\" GridType=\"";
  const std::string time = "        <Time Value=\"" + format_real(record.time) + "\"/>\n";
  if (record.count == 0) {
    // An empty Polyvertex grid makes ParaView's XDMF readers fail (or crash); an empty tree is
    // read by all of them as a time with no particles.
    return out + "Tree\">\n" + time + "      </Grid>\n";
  }
  out += "Uniform\">\n" + time;
  const std::size_t n = record.count;
  out += "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + std::to_string(n) +
         "\" NodesPerElement=\"1\">\n          " +
         data_item(record.file, std::string(kXdmfGroup) + "/" + kVertices, n, false, true) + "\n        </Topology>\n";
  for (const SnapshotDataset& d : record.datasets) {
    if (d.name != "position") continue;
    out += "        <Geometry GeometryType=\"XYZ\">\n          " + data_item(record.file, d.name, n, true, false) +
           "\n        </Geometry>\n";
  }
  for (const SnapshotDataset& d : record.datasets) {
    if (d.name == "position") continue;
    const bool vector = d.columns.size() == 3;
    out += "        <Attribute Name=\"" + xml_escape(d.name) + "\" AttributeType=\"" + (vector ? "Vector" : "Scalar") +
           "\" Center=\"Node\">\n          " + data_item(record.file, d.name, n, vector, d.integer) +
           "\n        </Attribute>\n";
  }
  return out + "      </Grid>\n";
}

}  // namespace

SnapshotRecord read_snapshot_record(const std::filesystem::path& file) {
  SnapshotRecord record;
  record.file = file.filename().string();
  try {
    h5::Handle h5 = h5::open_file_read_only(file.string());
    const hid_t root = h5.get();
    record.time = h5::read_double_attribute(root, "time");
    record.nstep = static_cast<long>(h5::read_int64_attribute(root, "nstep"));
    record.count = static_cast<std::size_t>(h5::read_int64_attribute(root, "count"));
    for (const std::string& name : split_lines(h5::read_string_attribute(root, "datasets"))) {
      if (name.empty()) continue;
      const h5::DatasetShape shape = h5::dataset_shape(root, name);
      SnapshotDataset d;
      d.name = name;
      d.integer = shape.type_class == H5T_INTEGER;
      h5::Handle dataset(H5Dopen2(root, name.c_str(), H5P_DEFAULT), H5Dclose);
      d.columns = split_lines(h5::read_string_attribute(dataset.get(), "columns"));
      record.datasets.push_back(std::move(d));
    }
    if (H5Lexists(root, "gas", H5P_DEFAULT) > 0) {
      h5::Handle group = h5::open_group(root, "gas");
      record.grid_group = "gas";
      for (std::size_t a = 0; a < 3; ++a) {
        const h5::DatasetShape shape = h5::dataset_shape(group.get(), std::string(1, "xyz"[a]));
        record.grid_cells[a] = shape.dims.empty() ? 0 : static_cast<std::size_t>(shape.dims[0]) - 1;
      }
      record.grid_fields = split_lines(h5::read_string_attribute(group.get(), "fields"));
    }
  } catch (const h5::Error& e) {
    throw std::runtime_error(file.string() + ": not a readable particle snapshot: " + e.what());
  }
  return record;
}

SnapshotWriter::SnapshotWriter(std::filesystem::path run_dir, std::string run_name, double interval)
    : run_dir_(std::move(run_dir)), run_name_(std::move(run_name)), interval_(interval) {
  if (interval_ < 0.0) throw std::invalid_argument("snapshot interval must not be negative");
}

std::filesystem::path SnapshotWriter::index_path() const { return run_dir_ / (run_name_ + "_particles.xmf"); }

std::filesystem::path SnapshotWriter::snapshot_path(std::size_t number) const {
  char digits[32];
  std::snprintf(digits, sizeof digits, "%06zu", number);
  return run_dir_ / (run_name_ + kSuffix + digits + ".h5");
}

void SnapshotWriter::start(double time, double dt, bool restart) {
  records_.clear();
  entries_.clear();
  next_number_ = 0;
  std::vector<std::pair<std::size_t, std::filesystem::path>> found;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(run_dir_.empty() ? "." : run_dir_, ec)) {
    const auto number = snapshot_number(entry.path().filename().string(), run_name_);
    if (number) found.emplace_back(*number, entry.path());
  }
  if (!restart) {
    if (!found.empty() || std::filesystem::exists(index_path()))
      throw std::runtime_error("particle snapshots of run " + run_name_ + " exist in " + run_dir_.string() +
                               " (" + (found.empty() ? index_path() : found.front().second).filename().string() +
                               "); a NEW run does not overwrite them: move them away or continue with "
                               "RUN_TYPE = 'RESTART_1'");
  } else {
    remove_stale_temporaries(run_dir_, run_name_ + kSuffix);
    std::sort(found.begin(), found.end());
    const double limit = time + 1e-12 * std::max(std::abs(time), std::abs(dt));
    for (const auto& [number, path] : found) {
      SnapshotRecord record = read_snapshot_record(path);
      record.number = number;
      if (record.time > limit) {
        // Written after the restart by the run that stopped; the continued run reuses its number.
        set_aside(path, superseded_folder(run_dir_, run_name_));
        continue;
      }
      entries_.push_back(xdmf_grid(record));
      records_.push_back(std::move(record));
      next_number_ = number + 1;
    }
    write_index();
  }
  clock_ = interval_ > 0.0 ? OutputClock(interval_, time, dt, restart) : OutputClock();
}

bool SnapshotWriter::maybe_write(const ParticleStore& store, double time, double dt, long nstep) {
  if (!clock_.due(time, dt)) return false;
  write(store, time, nstep);
  clock_.done(time, dt);
  return true;
}

void write_snapshot_grid(hid_t root, const GridSnapshot& grid, SnapshotRecord& record) {
  h5::Handle group = h5::create_group(root, grid.group);
  std::size_t cells = 1;
  for (std::size_t a = 0; a < 3; ++a) {
    const std::vector<double>& nodes = grid.nodes[a];
    if (nodes.size() < 2) throw h5::Error("grid " + grid.group + " has fewer than 2 nodes along an axis");
    const hsize_t dims[1] = {nodes.size()};
    h5::write_dataset(group.get(), std::string(1, "xyz"[a]), H5T_NATIVE_DOUBLE, nodes.data(), dims);
    record.grid_cells[a] = nodes.size() - 1;
    cells *= nodes.size() - 1;
  }
  std::vector<std::string> names;
  for (const auto& [name, values] : grid.fields) {
    if (values.size() != cells) throw h5::Error("grid field " + name + " does not have one value per cell");
    const hsize_t dims[3] = {record.grid_cells[2], record.grid_cells[1], record.grid_cells[0]};
    h5::write_dataset(group.get(), name, H5T_NATIVE_DOUBLE, values.data(), dims);
    names.push_back(name);
  }
  h5::write_attribute(group.get(), "fields", join_lines(names));
  record.grid_group = grid.group;
  record.grid_fields = std::move(names);
}

std::filesystem::path SnapshotWriter::write(const ParticleStore& store, double time, long nstep) {
  const std::vector<SnapshotColumns> planned = plan(store);
  const std::size_t n = store.size();
  SnapshotRecord record;
  record.number = next_number_;
  record.time = time;
  record.nstep = nstep;
  record.count = n;
  const std::filesystem::path target = snapshot_path(record.number);
  record.file = target.filename().string();
  const std::filesystem::path temporary = temporary_path(target);
  try {
    {
      h5::Handle h5 = h5::create_file(temporary.string());
      const hid_t root = h5.get();
      h5::write_attribute(root, "format_version", static_cast<std::int64_t>(kSnapshotFormatVersion));
      h5::write_attribute(root, "time", time);
      h5::write_attribute(root, "nstep", static_cast<std::int64_t>(nstep));
      h5::write_attribute(root, "count", static_cast<std::int64_t>(n));
      h5::write_attribute(root, "run_name", run_name_);
      std::vector<std::string> names;
      for (const SnapshotColumns& p : planned) {
        const std::string& name = p.dataset.name;
        if (p.dataset.integer) {
          const hsize_t dims[1] = {n};
          h5::write_dataset(root, name, H5T_NATIVE_INT64, store.integer(static_cast<Int>(p.indices[0])), dims);
        } else if (p.indices.size() == 1) {
          const hsize_t dims[1] = {n};
          h5::write_dataset(root, name, H5T_NATIVE_DOUBLE, store.column(p.indices[0]), dims);
        } else {
          scratch_.resize(3 * n);
          for (std::size_t k = 0; k < 3; ++k) {
            const double* column = store.column(p.indices[k]);
            for (std::size_t i = 0; i < n; ++i) scratch_[3 * i + k] = column[i];
          }
          const hsize_t dims[2] = {n, 3};
          h5::write_dataset(root, name, H5T_NATIVE_DOUBLE, scratch_.data(), dims);
        }
        h5::Handle dataset(H5Dopen2(root, name.c_str(), H5P_DEFAULT), H5Dclose);
        h5::write_attribute(dataset.get(), "columns", join_lines(p.dataset.columns));
        names.push_back(name);
        record.datasets.push_back(p.dataset);
      }
      h5::write_attribute(root, "datasets", join_lines(names));
      h5::Handle xdmf = h5::create_group(root, kXdmfGroup);
      std::vector<std::int64_t> vertices(n);
      for (std::size_t i = 0; i < n; ++i) vertices[i] = static_cast<std::int64_t>(i);
      const hsize_t dims[1] = {n};
      h5::write_dataset(xdmf.get(), kVertices, H5T_NATIVE_INT64, vertices.data(), dims);
      if (grid_source_)
        if (const std::optional<GridSnapshot> grid = grid_source_()) write_snapshot_grid(root, *grid, record);
      if (H5Fflush(root, H5F_SCOPE_GLOBAL) < 0) throw h5::Error("cannot flush");
    }
    commit_file(temporary, target);
  } catch (const std::exception& e) {
    std::error_code ec;
    std::filesystem::remove(temporary, ec);
    throw std::runtime_error("cannot write the particle snapshot " + target.string() + ": " + e.what());
  }
  entries_.push_back(xdmf_grid(record));
  records_.push_back(std::move(record));
  ++next_number_;
  write_index();
  return target;
}

std::filesystem::path SnapshotWriter::next_temporary_path() const { return temporary_path(snapshot_path(next_number_)); }

void SnapshotWriter::commit_written(SnapshotRecord record, double time, double dt) {
  record.number = next_number_;
  const std::filesystem::path target = snapshot_path(record.number);
  record.file = target.filename().string();
  commit_file(temporary_path(target), target);
  entries_.push_back(xdmf_grid(record));
  records_.push_back(std::move(record));
  ++next_number_;
  write_index();
  clock_.done(time, dt);
}

void SnapshotWriter::write_index() const {
  std::string text =
      "<?xml version=\"1.0\" ?>\n"
      "<Xdmf Version=\"2.0\">\n"
      "  <Domain>\n"
      "    <Grid Name=\"" + xml_escape(run_name_) + "_particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const std::string& entry : entries_) text += entry;
  text += "    </Grid>\n  </Domain>\n</Xdmf>\n";
  write_text_atomically(index_path(), text);
}

}  // namespace tribofix::des::io

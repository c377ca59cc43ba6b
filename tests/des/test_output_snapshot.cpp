// HDF5 particle snapshots read back with the HDF5 C API, and their XDMF index.
#include <hdf5.h>

#include "des/io/snapshot_writer.h"
#include "output_test_support.h"

using namespace tribofix;
using tribofix::testing::output::make_store;
using tribofix::testing::output::parse_xml;
using tribofix::testing::output::read_file;
using tribofix::testing::output::ScratchDir;
using tribofix::testing::output::XmlElement;
namespace fs = std::filesystem;

namespace {

// Reads a dataset of doubles or int64 with the plain C API; dims returned.
template <class T>
std::vector<T> read_h5(hid_t file, const std::string& name, std::vector<hsize_t>& dims) {
  const hid_t dataset = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  EXPECT_GE(dataset, 0) << name;
  if (dataset < 0) return {};
  const hid_t space = H5Dget_space(dataset);
  dims.assign(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space)), 0);
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  std::vector<T> values(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
  if (!values.empty()) {
    EXPECT_GE(H5Dread(dataset, std::is_same_v<T, double> ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64, H5S_ALL, H5S_ALL,
                      H5P_DEFAULT, values.data()),
              0);
  }
  H5Sclose(space);
  H5Dclose(dataset);
  return values;
}

double read_time(hid_t file) {
  double t = -1.0;
  const hid_t attribute = H5Aopen(file, "time", H5P_DEFAULT);
  EXPECT_GE(attribute, 0);
  H5Aread(attribute, H5T_NATIVE_DOUBLE, &t);
  H5Aclose(attribute);
  return t;
}

class Snapshots : public ScratchDir {};

TEST_F(Snapshots, HdfHoldsEveryColumnWithTheSameValues) {
  des::ParticleStore store = make_store(9, {"charge", "e_field_x", "e_field_y", "e_field_z", "des_usr_var(1)"});
  des::io::SnapshotWriter writer(dir_, "RUN");
  writer.start(0.0, 1e-3, false);
  const fs::path path = writer.write(store, 0.125, 42);
  EXPECT_EQ(path.filename(), "RUN_particles_000000.h5");

  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  EXPECT_EQ(read_time(file), 0.125);
  std::vector<hsize_t> dims;
  // Vectors packed (n, 3) from the column triples.
  const struct {
    const char* dataset;
    const char* columns[3];
  } vectors[] = {{"position", {"x", "y", "z"}},      {"velocity", {"vx", "vy", "vz"}},
                 {"angular_velocity", {"wx", "wy", "wz"}}, {"force", {"fx", "fy", "fz"}},
                 {"torque", {"tx", "ty", "tz"}},      {"e_field", {"e_field_x", "e_field_y", "e_field_z"}}};
  for (const auto& v : vectors) {
    const std::vector<double> values = read_h5<double>(file, v.dataset, dims);
    ASSERT_EQ(dims, (std::vector<hsize_t>{9, 3})) << v.dataset;
    for (std::size_t k = 0; k < 3; ++k) {
      const double* column = store.column(*store.find_column(v.columns[k]));
      for (std::size_t i = 0; i < 9; ++i) EXPECT_EQ(values[3 * i + k], column[i]) << v.dataset << " " << i;
    }
  }
  for (const char* scalar : {"radius", "mass", "inverse_mass", "inverse_inertia", "charge", "des_usr_var(1)"}) {
    const std::vector<double> values = read_h5<double>(file, scalar, dims);
    ASSERT_EQ(dims, (std::vector<hsize_t>{9})) << scalar;
    const double* column = store.column(*store.find_column(scalar));
    for (std::size_t i = 0; i < 9; ++i) EXPECT_EQ(values[i], column[i]) << scalar;
  }
  const std::vector<std::int64_t> ids = read_h5<std::int64_t>(file, "id", dims);
  const std::vector<std::int64_t> phases = read_h5<std::int64_t>(file, "phase", dims);
  for (std::size_t i = 0; i < 9; ++i) {
    EXPECT_EQ(ids[i], store.integer(des::Int::Id)[i]);
    EXPECT_EQ(phases[i], store.integer(des::Int::Phase)[i]);
  }
  EXPECT_LT(H5Lexists(file, "e_field_x", H5P_DEFAULT), 1) << "a vector's components are not repeated";
  H5Fclose(file);
}

TEST_F(Snapshots, XdmfListsEverySnapshotWithItsTimeAndSize) {
  des::io::SnapshotWriter writer(dir_, "RUN", 0.1);
  const double dt = 0.025;
  writer.start(0.0, dt, false);
  std::vector<std::size_t> sizes;
  std::vector<double> times;
  for (int step = 0; step <= 12; ++step) {
    const double t = step * dt;
    const std::size_t n = step == 8 ? 0 : static_cast<std::size_t>(3 + step);  // one snapshot with no particle
    if (writer.maybe_write(make_store(n, {"charge"}), t, dt, step)) {
      sizes.push_back(n);
      times.push_back(t);
    }
  }
  ASSERT_EQ(times, (std::vector<double>{0.0, 4 * dt, 8 * dt, 12 * dt}));

  std::string error;
  const auto root = parse_xml(read_file(writer.index_path()), error);
  ASSERT_TRUE(root) << error;
  const XmlElement& xdmf = *root->children.front();
  EXPECT_EQ(xdmf.name, "Xdmf");
  const auto collections = xdmf.all("Grid");
  ASSERT_FALSE(collections.empty());
  EXPECT_EQ(collections.front()->attributes.at("CollectionType"), "Temporal");
  const auto& grids = collections.front()->children;
  ASSERT_EQ(grids.size(), times.size());
  for (std::size_t s = 0; s < grids.size(); ++s) {
    const XmlElement& grid = *grids[s];
    const auto time = grid.all("Time");
    ASSERT_EQ(time.size(), 1u);
    EXPECT_EQ(std::stod(time.front()->attributes.at("Value")), times[s]);
    if (sizes[s] == 0) {
      EXPECT_TRUE(grid.all("Topology").empty()) << "an empty snapshot is an empty grid";
      continue;
    }
    const auto topology = grid.all("Topology");
    ASSERT_EQ(topology.size(), 1u);
    EXPECT_EQ(topology.front()->attributes.at("TopologyType"), "Polyvertex");
    EXPECT_EQ(topology.front()->attributes.at("NumberOfElements"), std::to_string(sizes[s]));
    EXPECT_EQ(grid.all("Geometry").front()->attributes.at("GeometryType"), "XYZ");
    std::map<std::string, std::string> attributes;
    for (const XmlElement* a : grid.all("Attribute")) attributes[a->attributes.at("Name")] = a->attributes.at("AttributeType");
    EXPECT_EQ(attributes["velocity"], "Vector");
    EXPECT_EQ(attributes["force"], "Vector");
    EXPECT_EQ(attributes["angular_velocity"], "Vector");
    EXPECT_EQ(attributes["radius"], "Scalar");
    EXPECT_EQ(attributes["charge"], "Scalar");
    EXPECT_EQ(attributes["id"], "Scalar");
    for (const XmlElement* item : grid.all("DataItem")) {
      const std::string& dims = item->attributes.at("Dimensions");
      EXPECT_EQ(dims.substr(0, dims.find(' ')), std::to_string(sizes[s]));
      const std::string& text = item->text;
      const std::string h5 = text.substr(0, text.find(':'));
      EXPECT_TRUE(fs::exists(dir_ / h5)) << text;
      const hid_t file = H5Fopen((dir_ / h5).c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
      EXPECT_GT(H5Lexists(file, text.substr(text.find(":/") + 2).c_str(), H5P_DEFAULT), 0) << text;
      H5Fclose(file);
    }
  }
}

TEST_F(Snapshots, RestartKeepsTheSnapshotsUpToItsTimeAndNumbersOn) {
  {
    des::io::SnapshotWriter writer(dir_, "RUN");
    writer.start(0.0, 0.1, false);
    for (int k = 0; k < 4; ++k) writer.write(make_store(2 + static_cast<std::size_t>(k)), 0.1 * k, k);
  }
  des::io::SnapshotWriter resumed(dir_, "RUN", 0.1);
  resumed.start(0.1, 0.1, true);  // restart written at t = 0.1; snapshots at 0.2 and 0.3 came after it
  ASSERT_EQ(resumed.snapshots().size(), 2u);
  EXPECT_EQ(resumed.snapshots()[1].time, 0.1);
  EXPECT_EQ(resumed.snapshots()[1].count, 3u);
  EXPECT_EQ(resumed.clock().next(), 0.2);
  EXPECT_TRUE(resumed.maybe_write(make_store(7), 0.2, 0.1, 2));
  EXPECT_EQ(resumed.snapshots().back().file, "RUN_particles_000002.h5");
  EXPECT_EQ(resumed.snapshots().back().count, 7u);
  const std::string index = read_file(resumed.index_path());
  EXPECT_NE(index.find("RUN_particles_000002.h5:/position"), std::string::npos);
  EXPECT_EQ(index.find("RUN_particles_000003.h5"), std::string::npos) << "the stale snapshot left the index";
  EXPECT_NE(index.find("NumberOfElements=\"7\""), std::string::npos);
}

TEST_F(Snapshots, NewRunDoesNotOverwrite) {
  {
    des::io::SnapshotWriter writer(dir_, "RUN");
    writer.start(0.0, 0.1, false);
    writer.write(make_store(1), 0.0, 0);
  }
  des::io::SnapshotWriter again(dir_, "RUN");
  try {
    again.start(0.0, 0.1, false);
    FAIL() << "expected a refusal";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("RUN_particles_000000.h5"), std::string::npos) << e.what();
  }
  des::io::SnapshotWriter other(dir_, "OTHER");
  EXPECT_NO_THROW(other.start(0.0, 0.1, false)) << "another run name is another series";
}

TEST_F(Snapshots, CollidingDatasetNamesAreRefused) {
  des::ParticleStore store = make_store(1, {"velocity"});
  EXPECT_THROW(des::io::snapshot_layout(store), std::runtime_error);
}

TEST_F(Snapshots, IntervalKeyword) {
  tribofix::testing::output::DeckFixture none("RUN_NAME = 'A'\n");
  EXPECT_FALSE(des::io::snapshot_interval(none.deck));
  tribofix::testing::output::DeckFixture given("PART_SNAPSHOT_DT = 0.05\n");
  ASSERT_FALSE(given.diagnostics.has_errors()) << given.messages();
  EXPECT_EQ(des::io::snapshot_interval(given.deck), 0.05);
  tribofix::testing::output::DeckFixture bad("PART_SNAPSHOT_DT = -1.0\n");
  EXPECT_TRUE(bad.diagnostics.has_errors());
}

}  // namespace

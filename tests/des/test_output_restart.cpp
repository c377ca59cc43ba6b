// The particle section of the restart file: bit-identical round trip of every column, clear
// errors when the columns differ, and the array helpers for other DEM state.
#include <cstring>
#include <limits>

#include "des/io/particle_restart.h"
#include "model/run/restart_file.h"
#include "output_test_support.h"

using namespace tribofix;
using tribofix::testing::output::make_store;
using tribofix::testing::output::ScratchDir;
namespace fs = std::filesystem;

namespace {

// Other DEM state as the lead would save it: pair keys and 3-wide springs, a counter, a flag.
class ContactHistory final : public run::RestartSection {
 public:
  const char* name() const override { return "contacts"; }
  void write(hid_t group) const override {
    des::io::write_restart_array(group, "keys", std::span<const std::uint64_t>(keys));
    des::io::write_restart_array(group, "spring", std::span<const double>(spring), 3);
    des::io::write_restart_array(group, "pairs", std::span<const std::int64_t>(pairs), 2);
    des::io::write_restart_value(group, "escapes", escapes);
    des::io::write_restart_value(group, "max_ratio", max_ratio);
  }
  void read(hid_t group) override {
    keys = des::io::read_restart_uint64s(group, "keys");
    spring = des::io::read_restart_doubles(group, "spring", 3);
    pairs = des::io::read_restart_int64s(group, "pairs", 2);
    escapes = des::io::read_restart_integer(group, "escapes");
    max_ratio = des::io::read_restart_real(group, "max_ratio");
  }
  std::vector<std::uint64_t> keys;
  std::vector<double> spring;
  std::vector<std::int64_t> pairs;
  std::int64_t escapes = 0;
  double max_ratio = 0.0;
};

bool same_bits(const double* a, const double* b, std::size_t n) { return n == 0 || std::memcmp(a, b, n * sizeof(double)) == 0; }

class ParticleRestart : public ScratchDir {
 protected:
  fs::path file() const { return dir_ / "RUN_RES.h5"; }
  void save(des::ParticleStore& store, std::vector<run::RestartSection*> parts = {}) {
    des::io::ParticleRestartSection section(store);
    for (auto* p : parts) section.add_part(*p);
    run::write_restart(file(), run::RunState{0.25, 1e-4, 2500}, "RUN", {&section});
  }
  std::string load_error(des::ParticleStore& store) {
    des::io::ParticleRestartSection section(store);
    try {
      run::read_restart(file(), {&section});
    } catch (const run::RestartError& e) {
      return e.what();
    }
    return "";
  }
};

TEST_F(ParticleRestart, EveryColumnRoundTripsBitIdentical) {
  des::ParticleStore store = make_store(57, {"charge", "des_usr_var(1)"});
  // Values a text format would not keep exactly.
  double* charge = store.column(*store.find_column("charge"));
  charge[0] = -0.0;
  charge[1] = std::numeric_limits<double>::denorm_min();
  charge[2] = std::numeric_limits<double>::infinity();
  charge[3] = std::numeric_limits<double>::quiet_NaN();
  charge[4] = 0.1 + 0.2;
  store.set_next_id(1234);
  ContactHistory history;
  history.keys = {1ULL << 63, 42, 7};
  history.spring = {1e-300, -2.5, 3.0 / 7.0, 4, 5, 6};
  history.pairs = {-1, 2, 3, 4};
  history.escapes = 17;
  history.max_ratio = 0.1 / 3.0;
  save(store, {&history});

  des::ParticleStore restored;
  restored.add_column("des_usr_var(1)");  // another order of adding than the saved run: fine
  restored.add_column("charge");
  ContactHistory restored_history;
  des::io::ParticleRestartSection section(restored);
  section.add_part(restored_history);
  const run::RunState state = run::read_restart(file(), {&section});
  EXPECT_EQ(state.nstep, 2500);

  ASSERT_EQ(restored.size(), store.size());
  EXPECT_EQ(restored.next_id(), 1234);
  ASSERT_EQ(restored.real_column_count(), store.real_column_count());
  for (std::size_t c = 0; c < store.real_column_count(); ++c) {
    const auto other = restored.find_column(store.real_column_name(c));
    ASSERT_TRUE(other) << store.real_column_name(c);
    EXPECT_TRUE(same_bits(store.column(c), restored.column(*other), store.size())) << store.real_column_name(c);
  }
  for (std::size_t c = 0; c < store.int_column_count(); ++c) {
    const auto column = static_cast<des::Int>(c);
    EXPECT_EQ(std::memcmp(store.integer(column), restored.integer(column), store.size() * sizeof(std::int64_t)), 0)
        << store.int_column_name(c);
  }
  EXPECT_EQ(restored_history.keys, history.keys);
  EXPECT_EQ(restored_history.spring, history.spring);
  EXPECT_EQ(restored_history.pairs, history.pairs);
  EXPECT_EQ(restored_history.escapes, 17);
  EXPECT_EQ(restored_history.max_ratio, history.max_ratio);
}

TEST_F(ParticleRestart, EmptyStoreRoundTrips) {
  des::ParticleStore store = make_store(0, {"charge"});
  store.set_next_id(99);
  save(store);
  des::ParticleStore restored = make_store(3, {"charge"});
  EXPECT_EQ(load_error(restored), "");
  EXPECT_EQ(restored.size(), 0u);
  EXPECT_EQ(restored.next_id(), 99);
}

TEST_F(ParticleRestart, ColumnTheRunHasButTheFileLacksIsNamed) {
  des::ParticleStore store = make_store(5);
  save(store);
  des::ParticleStore restored;
  restored.add_column("charge");
  const std::string message = load_error(restored);
  EXPECT_NE(message.find("RUN_RES.h5"), std::string::npos) << message;
  EXPECT_NE(message.find("no real column 'charge'"), std::string::npos) << message;
  EXPECT_EQ(restored.size(), 0u) << "the store is untouched when the columns differ";
}

TEST_F(ParticleRestart, RuntimeColumnsOfTheFileAreTakenIntoTheRun) {
  // A run creates its runtime columns (charge, wall springs) as it goes, after its restart is
  // read: the restored store takes them from the file, values and all.
  des::ParticleStore store = make_store(5, {"charge"});
  const double* charge = store.column(*store.find_column("charge"));
  save(store);
  des::ParticleStore restored;
  des::io::ParticleRestartSection section(restored);
  run::read_restart(file(), {&section});
  ASSERT_TRUE(restored.find_column("charge"));
  const double* back = restored.column(*restored.find_column("charge"));
  for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(std::memcmp(&back[i], &charge[i], sizeof(double)), 0);
}

TEST_F(ParticleRestart, MissingPartIsNamed) {
  des::ParticleStore store = make_store(2);
  save(store);
  des::ParticleStore restored;
  ContactHistory history;
  des::io::ParticleRestartSection section(restored);
  section.add_part(history);
  try {
    run::read_restart(file(), {&section});
    FAIL() << "expected an error";
  } catch (const run::RestartError& e) {
    EXPECT_NE(std::string(e.what()).find("no part 'contacts'"), std::string::npos) << e.what();
  }
}

TEST_F(ParticleRestart, ArrayOfTheWrongWidthOrTypeIsNamed) {
  class Writer final : public run::RestartSection {
   public:
    const char* name() const override { return "state"; }
    void write(hid_t group) const override {
      const std::vector<double> v(6, 1.0);
      des::io::write_restart_array(group, "spring", std::span<const double>(v), 3);
    }
    void read(hid_t group) override {
      try {
        des::io::read_restart_doubles(group, "spring", 2);
      } catch (const run::RestartError& e) {
        width_error = e.what();
      }
      try {
        des::io::read_restart_int64s(group, "spring", 3);
      } catch (const run::RestartError& e) {
        type_error = e.what();
      }
      try {
        des::io::read_restart_doubles(group, "absent");
      } catch (const run::RestartError& e) {
        missing_error = e.what();
      }
    }
    std::string width_error, type_error, missing_error;
  } section;
  run::write_restart(file(), run::RunState{}, "RUN", {&section});
  run::read_restart(file(), {&section});
  EXPECT_NE(section.width_error.find("/state/spring has rows of 3 values, expected 2"), std::string::npos)
      << section.width_error;
  EXPECT_NE(section.type_error.find("stored as float64, expected int64"), std::string::npos) << section.type_error;
  EXPECT_NE(section.missing_error.find("/state/absent is missing"), std::string::npos) << section.missing_error;
}

TEST_F(ParticleRestart, ColumnNamesThatCannotNameADatasetAreRefused) {
  des::ParticleStore store = make_store(1, {"a/b"});
  des::io::ParticleRestartSection section(store);
  EXPECT_THROW(run::write_restart(file(), run::RunState{}, "RUN", {&section}), run::RestartError);
  EXPECT_FALSE(fs::exists(file())) << "a failed write leaves no restart";
  // run::write_restart does not yet remove its temporary when a section throws (reported to the
  // lead); the previous restart is never touched, which is what matters here.
  for (const auto& entry : fs::directory_iterator(dir_))
    if (entry.path().filename().string().find(".tmp.") != std::string::npos) fs::remove(entry.path());
}

}  // namespace

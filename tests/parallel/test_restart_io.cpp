// The collective restart at 1, 2 and 4 ranks (docs/parallel.md "The DEM on N ranks", Restart):
// the id-keyed contact history writer (model/parallel/pair_history_io.h) and the two-pass
// restart writer (model/run/collective_restart.h): rank 0's serial sections, every rank's
// collective part, the rename after both, and an old restart kept when a pass fails.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "des/io/h5_util.h"
#include "des/io/particle_restart.h"
#include "model/parallel/mpi_util.h"
#include "model/parallel/pair_history_io.h"
#include "model/parallel/parallel_particle_io.h"
#include "model/run/collective_restart.h"
#include "parallel/mpi_test_support.h"

namespace tribofix::parallel {
namespace {

using testing::world_rank;
using testing::world_size;
namespace h5 = des::io::h5;

// A folder every rank agrees on (rank 0's pid), removed at the end of the test.
struct SharedDir {
  std::filesystem::path path;
  explicit SharedDir(const char* tag) {
    long pid = static_cast<long>(getpid());
    MPI_Bcast(&pid, 1, MPI_LONG, 0, MPI_COMM_WORLD);
    path = std::filesystem::temp_directory_path() / ("tribofix_rio_" + std::to_string(pid) + "_" + tag);
    if (world_rank() == 0) {
      std::filesystem::remove_all(path);
      std::filesystem::create_directories(path);
    }
    MPI_Barrier(MPI_COMM_WORLD);
  }
  ~SharedDir() {
    MPI_Barrier(MPI_COMM_WORLD);
    if (world_rank() == 0) std::filesystem::remove_all(path);
  }
};

// Rank r's entries: 3 r + 1 of them (rank 1 has none when there are several ranks, so a rank
// without rows takes part), ids and values that name the rank and the entry (non-integral
// doubles, negative springs: the orientation and the bits must survive).
std::vector<PairHistory> entries_of(int rank, int ranks) {
  const int n = ranks > 1 && rank == 1 ? 0 : 3 * rank + 1;
  std::vector<PairHistory> out(static_cast<std::size_t>(n));
  for (int e = 0; e < n; ++e) {
    PairHistory& h = out[static_cast<std::size_t>(e)];
    h.lo = 1000 * rank + e;
    h.hi = h.lo + 7 + rank;
    for (std::size_t k = 0; k < 5; ++k)
      h.values[k] = (k < 3 ? -1.0 : 1.0) * (0.1 + rank) * (e + 1) / 3.0 + 1e-17 * static_cast<double>(k);
  }
  return out;
}

std::vector<PairHistory> all_entries(int ranks) {
  std::vector<PairHistory> all;
  for (int r = 0; r < ranks; ++r)
    for (const PairHistory& h : entries_of(r, ranks)) all.push_back(h);
  return all;
}

void expect_equal(const std::vector<PairHistory>& got, const std::vector<PairHistory>& expected) {
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t e = 0; e < got.size(); ++e) {
    EXPECT_EQ(got[e].lo, expected[e].lo) << e;
    EXPECT_EQ(got[e].hi, expected[e].hi) << e;
    for (std::size_t k = 0; k < 5; ++k) EXPECT_EQ(got[e].values[k], expected[e].values[k]) << e << " " << k;
  }
}

// Every rank's entries in one file, read back on every rank with the serial reader: rank 0's
// rows, then rank 1's, ..., bit for bit, and the layout attribute that tells the readers apart.
TEST(PairHistoryIo, CollectiveWriteReadsBackInRankOrder) {
  SharedDir dir("history");
  const std::filesystem::path file = dir.path / "history.h5";
  {
    h5::Handle h5 = create_collective_file(MPI_COMM_WORLD, file);
    h5::Handle group = h5::create_group(h5.get(), "contact_history");
    write_pair_history_collective(MPI_COMM_WORLD, group.get(), entries_of(world_rank(), world_size()));
  }
  MPI_Barrier(MPI_COMM_WORLD);
  h5::Handle h5(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  ASSERT_TRUE(h5.ok());
  h5::Handle group = h5::open_group(h5.get(), "contact_history");
  EXPECT_TRUE(is_pair_history(group.get()));
  EXPECT_EQ(h5::read_int64_attribute(group.get(), "entries"), static_cast<std::int64_t>(all_entries(world_size()).size()));
  expect_equal(read_pair_history(group.get()), all_entries(world_size()));
}

// No entries on any rank: empty datasets of the right widths, read back as none.
TEST(PairHistoryIo, NoEntriesAnywhere) {
  SharedDir dir("empty");
  const std::filesystem::path file = dir.path / "history.h5";
  {
    h5::Handle h5 = create_collective_file(MPI_COMM_WORLD, file);
    h5::Handle group = h5::create_group(h5.get(), "contact_history");
    write_pair_history_collective(MPI_COMM_WORLD, group.get(), {});
  }
  MPI_Barrier(MPI_COMM_WORLD);
  h5::Handle h5(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  h5::Handle group = h5::open_group(h5.get(), "contact_history");
  EXPECT_TRUE(is_pair_history(group.get()));
  EXPECT_TRUE(read_pair_history(group.get()).empty());
}

// The serial restart's list-order layout (pairs, spring, state) is not the id-keyed one.
TEST(PairHistoryIo, ListOrderLayoutIsNotIdKeyed) {
  SharedDir dir("serial");
  if (world_rank() == 0) {
    const std::filesystem::path file = dir.path / "serial.h5";
    h5::Handle h5(H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    h5::Handle group = h5::create_group(h5.get(), "contact_history");
    des::io::write_restart_value(group.get(), "pairs", std::int64_t{1});
    const std::vector<double> spring{1, 2, 3}, state{4, 5};
    des::io::write_restart_array(group.get(), "spring", std::span<const double>(spring), 3);
    des::io::write_restart_array(group.get(), "state", std::span<const double>(state), 2);
    EXPECT_FALSE(is_pair_history(group.get()));
  }
}

// A serial section whose value differs per rank (as a module's per-rank counters do): pass 1
// writes rank 0's.
class RankValueSection final : public io::RestartSection {
 public:
  explicit RankValueSection(bool fail = false) : fail_(fail) {}
  const char* name() const override { return "serial_part"; }
  void write(hid_t group) const override {
    if (fail_) throw io::RestartError("serial section failed on purpose");
    des::io::write_restart_value(group, "rank", static_cast<std::int64_t>(world_rank()));
  }
  void read(hid_t) override {}

 private:
  bool fail_;
};

// A distributed section: a serial attribute (pass 1) and every rank's history (pass 2).
class HistorySection final : public run::CollectiveRestartSection {
 public:
  explicit HistorySection(bool fail = false) : fail_(fail) {}
  const char* name() const override { return "distributed"; }
  void write(hid_t group) const override { des::io::write_restart_value(group, "serial_pass", std::int64_t{1}); }
  void write_collective(MPI_Comm comm, hid_t group) const override {
    if (fail_) throw io::RestartError("collective section failed on purpose");  // on every rank alike
    h5::Handle sub = h5::create_group(group, "contact_history");
    write_pair_history_collective(comm, sub.get(), entries_of(world_rank(), world_size()));
  }
  void read(hid_t) override {}

 private:
  bool fail_;
};

bool temporaries_left(const std::filesystem::path& dir) {
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().filename().string().find(".tmp") != std::string::npos) return true;
  return false;
}

TEST(CollectiveRestart, SerialPassIsRankZerosAndCollectivePassIsEveryRanks) {
  SharedDir dir("restart");
  const std::filesystem::path file = dir.path / "RUN_RES.h5";
  const RankValueSection serial;
  const HistorySection distributed;
  run::write_restart_collective(MPI_COMM_WORLD, file, run::RunState{0.25, 1e-3, 17}, "RUN", {&serial, &distributed});
  ASSERT_TRUE(std::filesystem::exists(file));
  EXPECT_FALSE(temporaries_left(dir.path));
  // The serial reader reads it (every rank): /run, rank 0's value, both passes' parts.
  const run::RunState state = run::read_restart(file);
  EXPECT_EQ(state.time, 0.25);
  EXPECT_EQ(state.nstep, 17);
  h5::Handle h5(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  h5::Handle s = h5::open_group(h5.get(), "serial_part");
  EXPECT_EQ(des::io::read_restart_integer(s.get(), "rank"), 0);
  h5::Handle d = h5::open_group(h5.get(), "distributed");
  EXPECT_EQ(des::io::read_restart_integer(d.get(), "serial_pass"), 1);
  h5::Handle history = h5::open_group(d.get(), "contact_history");
  expect_equal(read_pair_history(history.get()), all_entries(world_size()));
}

// A failure in either pass: every rank throws (rank 0's text), the previous restart is byte for
// byte the same, and no temporary is left.
TEST(CollectiveRestart, FailureKeepsThePreviousRestart) {
  SharedDir dir("failure");
  const std::filesystem::path file = dir.path / "RUN_RES.h5";
  const RankValueSection serial;
  const HistorySection distributed;
  run::write_restart_collective(MPI_COMM_WORLD, file, run::RunState{0.5, 1e-3, 3}, "RUN", {&serial, &distributed});
  const auto bytes = [&] {
    std::ifstream in(file, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  const std::string before = bytes();
  ASSERT_FALSE(before.empty());
  for (const bool serial_fails : {true, false}) {
    const RankValueSection s(serial_fails);
    const HistorySection c(!serial_fails);
    std::string message;
    try {
      run::write_restart_collective(MPI_COMM_WORLD, file, run::RunState{0.75, 1e-3, 4}, "RUN", {&s, &c});
    } catch (const io::RestartError& e) {
      message = e.what();
    }
    EXPECT_NE(message.find(serial_fails ? "serial section failed" : "collective section failed"), std::string::npos)
        << "rank " << world_rank() << ": '" << message << "'";
    MPI_Barrier(MPI_COMM_WORLD);
    EXPECT_EQ(bytes(), before) << (serial_fails ? "pass 1" : "pass 2");
    EXPECT_FALSE(temporaries_left(dir.path));
    EXPECT_EQ(run::read_restart(file).time, 0.5);
    MPI_Barrier(MPI_COMM_WORLD);  // before rank 0 starts the next attempt's temporary
  }
}

}  // namespace
}  // namespace tribofix::parallel

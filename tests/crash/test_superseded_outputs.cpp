// Issue 8 item 4, "nothing lost": a continued run (RESTART_1 from time T) does not overwrite what
// the stopped run wrote after T. MFIX numbers its VTK frames on from the restart's frame counter
// and overwrites the later files (and its SPx records past the restart); TriboFIX moves them, with
// an index of their own, to RUN_NAME_superseded/ before writing anything.
#include <gtest/gtest.h>

#include "des/io/atomic_file.h"
#include "des/io/monitor_csv.h"
#include "des/io/snapshot_writer.h"
#include "des/io/vtp_writer.h"
#include "des/output_test_support.h"

namespace des = tribofix::des;
using namespace tribofix::testing::output;

using Superseded = ScratchDir;

namespace {
const char* const kTwoRegionsForCrash =
    "RUN_NAME = 'RUN'\n"
    "WRITE_VTK_FILES = .T.\n"
    "VTK_DATA(1) = 'P'  VTK_FILEBASE(1) = 'ALL'  VTK_DT(1) = 0.1  VTK_PART_VEL(1) = .T.\n";
}  // namespace

TEST_F(Superseded, SnapshotsAfterTheRestartTimeAreMovedNotOverwritten) {
  {
    des::io::SnapshotWriter writer(dir_, "RUN");
    writer.start(0.0, 0.1, false);
    for (int k = 0; k < 4; ++k) writer.write(make_store(2 + static_cast<std::size_t>(k)), 0.1 * k, k);
  }
  const std::string later2 = read_file(dir_ / "RUN_particles_000002.h5");
  const std::string later3 = read_file(dir_ / "RUN_particles_000003.h5");
  const std::string kept1 = read_file(dir_ / "RUN_particles_000001.h5");
  des::io::SnapshotWriter resumed(dir_, "RUN", 0.1);
  resumed.start(0.1, 0.1, true);
  const fs::path aside = des::io::superseded_folder(dir_, "RUN");
  EXPECT_EQ(read_file(aside / "RUN_particles_000002.h5"), later2);
  EXPECT_EQ(read_file(aside / "RUN_particles_000003.h5"), later3);
  EXPECT_FALSE(fs::exists(dir_ / "RUN_particles_000002.h5"));
  EXPECT_EQ(read_file(dir_ / "RUN_particles_000001.h5"), kept1);
  resumed.write(make_store(9), 0.2, 2);
  EXPECT_EQ(des::io::read_snapshot_record(dir_ / "RUN_particles_000002.h5").count, 9u);
  EXPECT_EQ(read_file(aside / "RUN_particles_000002.h5"), later2) << "the kept snapshot was touched";

  // A second restart from the same time keeps both generations (name.1).
  des::io::SnapshotWriter again(dir_, "RUN", 0.1);
  again.start(0.1, 0.1, true);
  EXPECT_EQ(des::io::read_snapshot_record(aside / "RUN_particles_000002.h5.1").count, 9u);
  EXPECT_EQ(read_file(aside / "RUN_particles_000002.h5"), later2);
}

TEST_F(Superseded, VtkFramesAfterTheRestartTimeAreMovedWithTheirPvd) {
  DeckFixture input(kTwoRegionsForCrash);
  ASSERT_FALSE(input.diagnostics.has_errors()) << input.messages();
  const des::ParticleStore store = make_store(3);
  {
    des::io::VtpOutput output(des::io::vtp_series_from_deck(input.deck, "RUN"), dir_);
    output.start(0.0, 0.1, false);
    for (int step = 0; step <= 3; ++step) output.maybe_write(store, 0.1 * step, 0.1);  // frames 0..3 (FRAME = -1)
  }
  const std::string frame2 = read_file(dir_ / "ALL_0002.vtp");
  des::io::VtpOutput resumed(des::io::vtp_series_from_deck(input.deck, "RUN"), dir_);
  resumed.start(0.1, 0.1, true);
  const fs::path aside = des::io::superseded_folder(dir_, "RUN");
  EXPECT_EQ(read_file(aside / "ALL_0002.vtp"), frame2);
  EXPECT_TRUE(fs::exists(aside / "ALL_0003.vtp"));
  const std::string pvd = read_file(aside / "ALL.pvd");
  EXPECT_NE(pvd.find("file=\"ALL_0002.vtp\""), std::string::npos) << pvd;
  EXPECT_NE(pvd.find("file=\"ALL_0003.vtp\""), std::string::npos) << pvd;
  EXPECT_EQ(pvd.find("ALL_0001.vtp"), std::string::npos) << pvd;
  EXPECT_TRUE(fs::exists(dir_ / "ALL_0001.vtp"));
  resumed.maybe_write(store, 0.2, 0.1);
  EXPECT_TRUE(fs::exists(dir_ / "ALL_0002.vtp"));
  EXPECT_EQ(read_file(aside / "ALL_0002.vtp"), frame2);
}

TEST_F(Superseded, AFrameTheIndexDoesNotListIsKept) {
  DeckFixture input(kTwoRegionsForCrash);
  const des::ParticleStore store = make_store(3);
  {
    des::io::VtpOutput output(des::io::vtp_series_from_deck(input.deck, "RUN"), dir_);
    output.start(0.0, 0.1, false);
    output.maybe_write(store, 0.0, 0.1);
  }
  // A run killed between writing frame 1 and rewriting the .pvd.
  std::ofstream(dir_ / "ALL_0001.vtp") << "orphan";
  des::io::VtpOutput resumed(des::io::vtp_series_from_deck(input.deck, "RUN"), dir_);
  resumed.start(0.0, 0.1, true);
  resumed.maybe_write(store, 0.1, 0.1);
  EXPECT_EQ(read_file(des::io::superseded_folder(dir_, "RUN") / "ALL_0001.vtp"), "orphan");
}

TEST_F(Superseded, MonitorRowsAfterTheRestartTimeAndACutRowAreKept) {
  const fs::path file = dir_ / "RUN_monitor.csv";
  const fs::path aside = des::io::superseded_folder(dir_, "RUN");
  {
    des::io::MonitorCsv monitor(file, aside);
    monitor.add_column("particles");
    monitor.start(false);
    for (int k = 0; k <= 4; ++k) {
      monitor.set("particles", 10 + k);
      monitor.write_row(0.1 * k);
    }
  }
  std::ofstream(file, std::ios::app) << "0.5,1";  // a row cut short by a crash
  des::io::MonitorCsv resumed(file, aside);
  resumed.add_column("particles");
  EXPECT_EQ(resumed.start(true, 0.2), 2u);
  EXPECT_EQ(read_file(aside / "RUN_monitor.csv"),
            "time,particles\n"
            "0.30000000000000004,13\n"
            "0.40000000000000002,14\n"
            "0.5,1\n");
  EXPECT_EQ(read_file(file), "time,particles\n0,10\n0.10000000000000001,11\n0.20000000000000001,12\n");
}

TEST_F(Superseded, OnlyOwnTemporariesAreRemoved) {
  std::ofstream(dir_ / "RUN_RES.h5.tmp.12345") << "half a restart";
  std::ofstream(dir_ / "RUN_notes.tmp.txt") << "the user's";
  EXPECT_EQ(des::io::remove_stale_temporaries(dir_, "RUN_"), 1);
  EXPECT_FALSE(fs::exists(dir_ / "RUN_RES.h5.tmp.12345"));
  EXPECT_TRUE(fs::exists(dir_ / "RUN_notes.tmp.txt"));
  fs::remove(dir_ / "RUN_notes.tmp.txt");  // the fixture fails on any ".tmp." left
}

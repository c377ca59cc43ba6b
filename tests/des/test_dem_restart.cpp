// Issue 3 item 6: a run continued from its restart is bit-identical to the uninterrupted run
// (0 -> 2T against 0 -> T + RESTART_1 -> 2T, every particle array compared bit for bit), driven
// through the real executable on a small settling bed.
#include <gtest/gtest.h>

#include <hdf5.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "cli/cli_support.h"
#include "support/restart_arrays.h"

namespace fs = std::filesystem;
using tribofix::testing::particle_arrays;
using tribofix::testing::run_tribofix;
using tribofix::testing::TempDir;

namespace {

const char* const kCase = R"(RUN_NAME = 'BED'
RUN_TYPE = 'NEW'
TIME = 0.0  DT = 2.0E-3
X_MIN = 0.0  X_MAX = 0.01  Y_MIN = 0.0  Y_MAX = 0.03  Z_MIN = 0.0  Z_MAX = 0.01
RO_G0 = 0.0
MMAX = 1  SOLIDS_MODEL(1) = 'DEM'  D_P0(1) = 1.0E-3  RO_S0(1) = 1000.0
GENER_PART_CONFIG = .T.
IC_X_W(1) = 0.0  IC_X_E(1) = 0.01  IC_Y_S(1) = 0.001  IC_Y_N(1) = 0.012  IC_Z_B(1) = 0.0  IC_Z_T(1) = 0.01
IC_EP_G(1) = 0.75  IC_EP_S(1,1) = 0.25  IC_DES_RAND(1,1) = 0.5
DES_COLL_MODEL = 'HERTZIAN'
E_YOUNG(1) = 1.0E6  V_POISSON(1) = 0.3  EW_YOUNG = 1.0E6  VW_POISSON = 0.3
DES_EN_INPUT(1) = 0.7  DES_EN_WALL_INPUT(1) = 0.7  DES_ET_INPUT(1) = 0.8  DES_ET_WALL_INPUT(1) = 0.8
MEW = 0.3  MEW_W = 0.3  MEW_R = 0.02  MEW_RW = 0.02
)";

}  // namespace

TEST(DemRestart, ContinuedRunIsBitIdenticalToTheUninterruptedOne) {
  const TempDir whole("restart_whole"), split("restart_split");
  whole.write("mfix.dat", std::string(kCase) + "TSTOP = 0.04\nRES_DT = 0.02\n");
  split.write("mfix.dat", std::string(kCase) + "TSTOP = 0.02\n");
  for (const auto* dir : {&whole, &split}) {
    const auto r = run_tribofix(dir->path(), {"-l", "WARNING"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const auto more = run_tribofix(split.path(), {"RUN_TYPE=RESTART_1", "TSTOP=0.04", "-l", "WARNING"});
  ASSERT_EQ(more.exit_code, 0) << more.err;

  const auto a = particle_arrays(whole.path() / "BED_RES.h5");
  const auto b = particle_arrays(split.path() / "BED_RES.h5");
  ASSERT_FALSE(a.empty());
  ASSERT_EQ(a.size(), b.size());
  bool moved = false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].first, b[k].first);
    EXPECT_TRUE(a[k].second == b[k].second) << a[k].first << " differs";
    if (a[k].first == "/particles/real/vy")
      for (std::size_t i = 0; i + sizeof(double) <= a[k].second.size(); i += sizeof(double)) {
        double v = 0.0;
        std::memcpy(&v, a[k].second.data() + i, sizeof v);
        moved = moved || v != 0.0;
      }
  }
  EXPECT_TRUE(moved) << "the bed did not move: the comparison would prove nothing";
  // The monitor of the continued run holds the rows of both parts, none twice.
  const std::string monitor = tribofix::testing::read_file(split.path() / "BED_monitor.csv");
  EXPECT_EQ(monitor, tribofix::testing::read_file(whole.path() / "BED_monitor.csv"));
}

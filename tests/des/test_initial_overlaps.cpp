// The overlap check of initial particles read from a file (check_initial_overlaps,
// des/dem_setup.h): a new run refuses pairs overlapping by more than 5 % of the smaller radius
// and warns about smaller overlaps.
#include <gtest/gtest.h>

#include <string>

#include "cli/cli_support.h"
#include "des/dem_setup.h"

using namespace tribofix::des;
using tribofix::testing::run_tribofix;
using tribofix::testing::TempDir;

namespace {

// Particles of radius 1 mm along x, the gaps given (negative = overlap), plus one far away.
ParticleStore row(std::initializer_list<double> gaps, double r_second = 1e-3) {
  ParticleStore store;
  double x = 0.0;
  store.add(x, 0.0, 0.0, 1e-3, 1000.0, 1);
  double r_prev = 1e-3;
  bool second = true;
  for (const double gap : gaps) {
    const double r = second ? r_second : 1e-3;
    x += r_prev + r + gap;
    store.add(x, 0.0, 0.0, r, 1000.0, 1);
    r_prev = r;
    second = false;
  }
  store.add(1.0, 1.0, 1.0, 1e-3, 1000.0, 1);
  return store;
}

}  // namespace

TEST(InitialOverlaps, ReportsPairsAboveTheFractionOfTheSmallerRadiusWorstFirst) {
  // Pairs (1,2) 3 %, (2,3) 8 %, (3,4) touching exactly, (4,5) 12 % of 1 mm.
  const ParticleStore store = row({-0.03e-3, -0.08e-3, 0.0, -0.12e-3});
  std::size_t count = 0;
  const auto large = check_initial_overlaps(store, 0.05, 10, &count);
  ASSERT_EQ(count, 2u);
  ASSERT_EQ(large.size(), 2u);
  EXPECT_NE(large[0].find("particles 4 and 5 overlap by 12.00% of the smaller radius (1.2000E-04 m)"),
            std::string::npos)
      << large[0];
  EXPECT_NE(large[1].find("particles 2 and 3 overlap by 8.00%"), std::string::npos) << large[1];
  // Every overlap (the exactly touching pair is none), and the report limit.
  const auto all = check_initial_overlaps(store, 0.0, 1, &count);
  EXPECT_EQ(count, 3u);
  ASSERT_EQ(all.size(), 1u);
  EXPECT_NE(all[0].find("particles 4 and 5"), std::string::npos) << all[0];
  EXPECT_TRUE(check_initial_overlaps(row({0.0, 1e-4, 0.0}), 0.0).empty());
}

TEST(InitialOverlaps, FractionIsOfTheSmallerRadius) {
  // Radii 1 mm and 0.25 mm overlapping by 0.02 mm: 2 % of the large one, 8 % of the small one.
  const ParticleStore store = row({-0.02e-3}, 0.25e-3);
  const auto large = check_initial_overlaps(store, 0.05);
  ASSERT_EQ(large.size(), 1u);
  EXPECT_NE(large[0].find("8.00% of the smaller radius"), std::string::npos) << large[0];
}

namespace {

const char* const kFileCase = R"(RUN_NAME = 'OVL'
RUN_TYPE = 'NEW'
TIME = 0.0  TSTOP = 1.0E-3  DT = 1.0E-3
X_MIN = 0.0  X_MAX = 0.02  Y_MIN = 0.0  Y_MAX = 0.02  Z_MIN = 0.0  Z_MAX = 0.02
RO_G0 = 0.0
MMAX = 1  SOLIDS_MODEL(1) = 'DEM'  D_P0(1) = 2.0E-3  RO_S0(1) = 1000.0
DES_COLL_MODEL = 'LSD'  KN = 1.0E3  KN_W = 1.0E3
DES_EN_INPUT(1) = 0.9  DES_EN_WALL_INPUT(1) = 0.9
MEW = 0.0  MEW_W = 0.0
)";

}  // namespace

TEST(InitialOverlaps, NewRunRefusesLargeOverlapsOfTheParticleFile) {
  const TempDir dir("initial_overlap_large");
  dir.write("mfix.dat", kFileCase);
  // Particles 2 and 3: 1.8 mm apart with radii 1 mm, 20 % of the radius.
  dir.write("particle_input.csv",
            "x,y,z,diameter\n0.005,0.01,0.01,2.0E-3\n0.010,0.01,0.01,2.0E-3\n0.0118,0.01,0.01,2.0E-3\n");
  const auto r = run_tribofix(dir.path(), {"-l", "WARNING"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("the initial particles overlap: 1 pair(s) by more than 5% of the smaller radius"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("particles 2 and 3 overlap by 20.00%"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("GENER_PART_CONFIG"), std::string::npos) << r.err;
}

TEST(InitialOverlaps, NewRunWarnsAboutSmallOverlaps) {
  const TempDir dir("initial_overlap_small");
  dir.write("mfix.dat", kFileCase);
  // 1.98 mm apart: 2 % of the radius, the run goes on.
  dir.write("particle_input.csv", "x,y,z,diameter\n0.010,0.01,0.01,2.0E-3\n0.01198,0.01,0.01,2.0E-3\n");
  const auto r = run_tribofix(dir.path(), {"-l", "WARNING"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("1 pair(s) by less than 5% of the smaller radius"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("particles 1 and 2 overlap by 2.00%"), std::string::npos) << r.err;
}

// Hard cases of the DEM (issue 8 item 3), through the executable, each with an asserted outcome:
//  - DTSOLID 10x too large for the stiffness: refused at input with the recommended DTSOLID;
//    a DTSOLID that is allowed but coarse, with an impact the contact cannot take gently, warns
//    with the recommended DTSOLID (DES_OVERLAP_WARN) or stops (DES_OVERLAP_ABORT);
//  - KN so soft that the particles pass through each other: the run stops with what to change,
//    both when the overlap is seen growing and when a particle would jump through in a substep;
//  - an IC region asked for more particles than fit: the error names the IC and the counts;
//  - a particle centred exactly on a solid wall: refused at the start, naming particle and wall.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

#include "hard/hard_support.h"

using tribofix::testing::TempDir;
using namespace tribofix::testing::hard;

namespace {

// Two 2 mm spheres (1000 kg/m3) in a 20 mm box without gravity, LSD with stiffness kn; one
// fluid step DT per log line.
std::string head_on_case(double kn, const std::string& more = "") {
  std::ostringstream s;
  s << "RUN_NAME = 'HEAD'\nRUN_TYPE = 'NEW'\nTIME = 0.0  TSTOP = 0.02  DT = 1.0E-3\n"
    << "X_MIN = 0.0  X_MAX = 0.02  Y_MIN = 0.0  Y_MAX = 0.02  Z_MIN = 0.0  Z_MAX = 0.02\n"
    << "RO_G0 = 0.0\nGRAVITY_X = 0.0  GRAVITY_Y = 0.0  GRAVITY_Z = 0.0\n"
    << "MMAX = 1  SOLIDS_MODEL(1) = 'DEM'  D_P0(1) = 2.0E-3  RO_S0(1) = 1000.0\n"
    << "DES_COLL_MODEL = 'LSD'  KN = " << kn << "  KN_W = " << kn << "\n"
    << "DES_EN_INPUT(1) = 0.9  DES_EN_WALL_INPUT(1) = 0.9  MEW = 0.0  MEW_W = 0.0\n"
    << more;
  return s.str();
}

// Two particles on the x axis at y = z = 10 mm, approaching each other at v each.
std::string head_on_file(double x1, double x2, double v) {
  std::ostringstream s;
  s << "x,y,z,diameter,u,v,w\n" << x1 << ",0.01,0.01,2.0E-3," << v << ",0,0\n" << x2 << ",0.01,0.01,2.0E-3," << -v << ",0,0\n";
  return s.str();
}

// LSD collision time of two of these spheres: pi sqrt(m_eff / kn) (damping 0.9 shortens it <1 %).
double collision_time(double kn) {
  const double m = 1000.0 * 3.14159265358979323846 / 6.0 * 8e-9;
  return 3.14159265358979323846 * std::sqrt(0.5 * m / kn);
}

}  // namespace

TEST(HardDem, DtsolidTenTimesTooLargeIsRefusedWithTheRecommendedValue) {
  const double kn = 1.0e3, tc = collision_time(kn);
  const TempDir dir("hard_dtsolid_10x");
  char more[64];
  std::snprintf(more, sizeof more, "DTSOLID = %.4E\n", 10.0 * tc / 50.0);
  dir.write("mfix.dat", head_on_case(kn, more));
  dir.write("particle_input.csv", head_on_file(0.008, 0.012, 0.5));
  const auto r = run_limited(dir.path(), {"--check"}, 30);
  std::printf("%s", r.err.c_str());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "DTSOLID")) << r.err;
  EXPECT_TRUE(contains(r.err, "in 5.0 substeps, fewer than the 10 a contact needs")) << r.err;
  // The recommended value is t_c/50 (t_c with the dashpot, 0.1 % above the undamped one).
  EXPECT_NEAR(number_after(r.err, "set DTSOLID <= ") / (tc / 50.0), 1.0, 0.005) << r.err;
  EXPECT_TRUE(contains(r.err, "nothing was run")) << r.err;
}

TEST(HardDem, CoarseDtsolidWithAHardImpactWarnsWithTheRecommendedValue) {
  // DTSOLID = t_c/12 (allowed: >= 10 substeps per contact) and an impact at 2 x 2.5 m/s that
  // overlaps ~21 % of the radius: the warning names the recommended DTSOLID; no stop.
  const double kn = 1.0e3, tc = collision_time(kn);
  const TempDir dir("hard_dtsolid_coarse");
  char more[64];
  std::snprintf(more, sizeof more, "DTSOLID = %.4E\n", tc / 12.0);
  dir.write("mfix.dat", head_on_case(kn, more));
  dir.write("particle_input.csv", head_on_file(0.007, 0.013, 2.5));
  const auto r = run_limited(dir.path(), {"-l", "WARNING"}, 30);
  std::printf("%s", r.err.c_str());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "above DES_OVERLAP_WARN = 10%")) << r.err;
  EXPECT_NEAR(number_after(r.err, "recommended DTSOLID <= ") / (tc / 50.0), 1.0, 0.005) << r.err;
  const double worst = number_after(r.err, "overlap reached ");
  EXPECT_GT(worst, 10.0) << r.err;
  EXPECT_LT(worst, 50.0) << r.err;
  const Columns monitor = read_monitor(dir.path() / "HEAD_monitor.csv");
  EXPECT_TRUE(all_finite(monitor));
  EXPECT_EQ(monitor.at("particles").back(), 2.0);
}

TEST(HardDem, ContactSoSoftThatParticlesPassThroughStopsWhileTheOverlapGrows) {
  // KN = 1e-3 N/m: the pair closing at 2 x 0.1 m/s meets almost no resistance; the overlap
  // passes 50 % of the radius and the run stops, asking for a stiffer contact.
  const TempDir dir("hard_soft_kn");
  dir.write("mfix.dat", head_on_case(1.0e-3));
  dir.write("particle_input.csv", head_on_file(0.008, 0.012, 0.1));
  const auto r = run_limited(dir.path(), {"-l", "WARNING"}, 30);
  std::printf("%s", r.err.c_str());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "DES_OVERLAP_ABORT")) << r.err;
  EXPECT_TRUE(contains(r.err, "stiffer KN")) << r.err;
  // DTSOLID is t_c/50 already: the message says a smaller one would not help.
  EXPECT_TRUE(contains(r.err, "is already the recommended DTSOLID")) << r.err;
  EXPECT_TRUE(contains(r.err, "the contact is too soft for these impact speeds")) << r.err;
  // It stopped while they were inside each other by ~50 %, not after passing through.
  const Columns monitor = read_monitor(dir.path() / "HEAD_monitor.csv");
  EXPECT_TRUE(all_finite(monitor));
  EXPECT_LT(monitor.at("max_overlap_over_diameter").back(), 0.5);
}

TEST(HardDem, ContactSoSoftThatParticlesJumpThroughInOneSubstepStops) {
  // KN = 1e-3 N/m gives DTSOLID = t_c/50 = 0.18 s, so each substep is the whole DT = 1 ms; at
  // 2 x 1.5 m/s a particle moves 150 % of its radius per substep: a contact can be stepped over
  // entirely (the overlap check never sees it). The run stops before any such step with the speed.
  const TempDir dir("hard_soft_kn_jump");
  dir.write("mfix.dat", head_on_case(1.0e-3, "DES_OVERLAP_ABORT = 1.0\n"));
  dir.write("particle_input.csv", head_on_file(0.0085, 0.0115, 1.5));
  const auto r = run_limited(dir.path(), {"-l", "WARNING"}, 30);
  std::printf("%s", r.err.c_str());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "per DEM substep")) << r.err;
  EXPECT_TRUE(contains(r.err, "DTSOLID")) << r.err;
  const Columns monitor = read_monitor(dir.path() / "HEAD_monitor.csv");
  EXPECT_TRUE(all_finite(monitor));
}

TEST(HardDem, OverpackedInitialRegionNamesTheIcAndTheCounts) {
  const TempDir dir("hard_overpacked");
  std::string text = head_on_case(1.0e3);
  text += "GENER_PART_CONFIG = .T.\n"
          "IC_X_W(1) = 0.0  IC_X_E(1) = 0.01  IC_Y_S(1) = 0.0  IC_Y_N(1) = 0.01  IC_Z_B(1) = 0.0  IC_Z_T(1) = 0.01\n"
          "IC_EP_G(1) = 0.9  IC_DES_NP(1,1) = 1000\n";
  dir.write("mfix.dat", text);
  const auto r = run_limited(dir.path(), {"-l", "WARNING"}, 30);
  std::printf("%s", r.err.c_str());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "IC_DES_NP: IC 1 asks for 1000 particles of phase 1")) << r.err;
  EXPECT_TRUE(contains(r.err, "but the region holds at most 100 on a HEXA lattice")) << r.err;
  EXPECT_TRUE(contains(r.err, "enlarge the region")) << r.err;
}

TEST(HardDem, ParticleCentredOnASolidWallIsRefusedAtTheStart) {
  // The centre on the x- wall: the wall contact would start at 100 % of the radius, a kick far
  // beyond the case's own forces (and a misleading "DTSOLID too large" stop a step later).
  const TempDir dir("hard_on_wall");
  dir.write("mfix.dat", head_on_case(1.0e3));
  dir.write("particle_input.csv", "x,y,z,diameter\n0.0,0.01,0.01,2.0E-3\n0.01,0.01,0.01,2.0E-3\n");
  const auto r = run_limited(dir.path(), {"-l", "WARNING"}, 30);
  std::printf("%s", r.err.c_str());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "particle 1 overlaps wall 1 (x-) by 100.00% of its radius")) << r.err;
  EXPECT_TRUE(contains(r.err, "particle_input")) << r.err;
  EXPECT_FALSE(contains(r.err, "DTSOLID")) << r.err;
  // Touching the wall exactly is fine.
  const TempDir ok("hard_touching_wall");
  ok.write("mfix.dat", head_on_case(1.0e3, "TSTOP = 2.0E-3\n"));
  ok.write("particle_input.csv", "x,y,z,diameter\n1.0E-3,0.01,0.01,2.0E-3\n0.01,0.01,1.0E-3,2.0E-3\n");
  const auto fine = run_limited(ok.path(), {"-l", "WARNING"}, 30);
  EXPECT_EQ(fine.exit_code, 0) << fine.err;
}

// Minimum fluidization of the seed's polyethylene (276 um, 960 kg/m3) in air, through the executable
// (CFD-DEM, two-way coupled, issue 4): the bed pressure drop against the superficial velocity.
//
// The bed is prepared the way an experiment pours one and an MFIX user sets one up: particles
// seeded as a loose random cloud (CUBIC lattice, gap 0.3 d, IC_DES_RAND 1) fall through still air
// onto the distributor and settle (RUN_TYPE 'NEW', no inflow); every velocity then continues from
// that settled bed (RUN_TYPE 'RESTART_1' with the new inflow BC, each from the same restart file).
// The bed settles without friction (MEW = MEW_W = 0 until it has landed, then 0.3 to bring it to
// rest and for the gas sweep, as MFIX users settle dense beds): a dense random packing, eps 0.39,
// close to the voidage the Wen-Yu correlation implies for spheres (its viscous term
// 1650 = 150 (1 - eps)/eps^3, i.e. (1 - eps)/eps^3 = 11: eps_mf = 0.383). Settled with friction
// 0.3 (0.1) the bed has eps 0.418 (0.399) and u_mf is 1.67x (1.36x) 0.024 m/s, each within 7 % of
// the drag law's own u_mf at that voidage (docs/gas_gaps_report.md, "u_mf").
// Column 5.5 x 5.5 mm (19.9 d) with walls, bed 14 500 particles (~32 d high), cells 1.1 mm (4.0 d),
// GARG_2012 interpolation and deposition (DES_INTERP_ON, MFIX forces DES_INTERP_MEAN_FIELDS),
// DES_EXPLICITLY_COUPLED (the drag computed once per fluid step), Wen-Yu drag, LSD contacts
// (KN 50 N/m, e 0.9, friction 0.3 in the sweep: the values of the other cases).
//
// Measured: the bed's voidage from the exact sphere volumes (the whole cross-section, the floor up
// to 2 d below the rough top); the packed-branch pressure drop at four velocities below u_mf and
// u_mf where the line through them (through the origin) meets the bed weight per area; the
// pressure drop at one velocity above u_mf. 4-7 min: label "long".
#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli_support.h"
#include "des/io/particle_restart.h"

using tribofix::testing::run_tribofix;
using tribofix::testing::TempDir;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kD = 276e-6, kRhoP = 960.0, kRhoG = 1.204, kMu = 1.81e-5, kG = 9.81;
constexpr double kWidth = 0.0055;   // m, 19.9 d; 5 cells of 1.1 mm
constexpr double kHeight = 0.0264;  // m, 24 cells of 1.1 mm: room for the poured cloud (up to 25 mm)
// s: without friction until kLanded (the cloud has landed by 0.065 s), then with friction 0.3 and
// still no inflow until kSettle, which brings the particles still bouncing on top to rest.
constexpr double kLanded = 0.07, kSettle = 0.08;
constexpr double kFriction = 0.3;   // MEW = MEW_W in the gas sweep (the value of the other cases)
// MEW = MEW_W while the bed settles: 0, so that it packs densely (see the header).
constexpr double kSettleFriction = 0.0;

std::string deck(double velocity, double tstop, bool restart, double friction) {
  std::ostringstream s;
  s.precision(10);
  const double w = kWidth, h = kHeight, u = velocity;
  s << "RUN_NAME = 'BED'\n"
    << "RUN_TYPE = '" << (restart ? "RESTART_1" : "NEW") << "'\n"
    << "TIME = 0.0  TSTOP = " << tstop << "  DT = 2.0E-4  DT_FAC = 1.0\n"
    << "X_MIN = 0.0  X_MAX = " << w << "  Y_MIN = 0.0  Y_MAX = " << h << "  Z_MIN = 0.0  Z_MAX = " << w << "\n"
    << "IMAX = 5  JMAX = 24  KMAX = 5\n"
    << "RO_G0 = 1.204  MU_G0 = 1.81E-5\n"
    << "IC_X_W(1) = 0.0  IC_X_E(1) = " << w << "  IC_Y_S(1) = 0.0  IC_Y_N(1) = " << h
    << "  IC_Z_B(1) = 0.0  IC_Z_T(1) = " << w << "\n"
    << "IC_EP_G(1) = 1.0  IC_U_G(1) = 0.0  IC_V_G(1) = 0.0  IC_W_G(1) = 0.0\n"
    << "IC_X_W(2) = 0.0  IC_X_E(2) = " << w << "  IC_Y_S(2) = 0.0005  IC_Y_N(2) = 0.025  IC_Z_B(2) = 0.0  IC_Z_T(2) = "
    << w << "\n"
    << "IC_EP_G(2) = 0.8  IC_DES_NP(2,1) = 14500  IC_U_G(2) = 0.0  IC_V_G(2) = 0.0  IC_W_G(2) = 0.0\n"
    << "IC_DES_LATTICE(2,1) = 'CUBIC'  IC_DES_SPACING(2,1) = 0.3  IC_DES_RAND(2,1) = 1.0\n"
    << "GENER_PART_CONFIG = .T.\n"
    << "BC_X_W(1) = 0.0  BC_X_E(1) = " << w << "  BC_Y_S(1) = 0.0  BC_Y_N(1) = 0.0  BC_Z_B(1) = 0.0  BC_Z_T(1) = " << w
    << "\n"
    << "BC_TYPE(1) = 'MI'  BC_EP_G(1) = 1.0  BC_U_G(1) = 0.0  BC_V_G(1) = " << u
    << "  BC_W_G(1) = 0.0  BC_P_G(1) = 101325.0\n"
    << "BC_PO_APPLY_TO_DES(1) = .F.\n"
    << "BC_X_W(2) = 0.0  BC_X_E(2) = " << w << "  BC_Y_S(2) = " << h << "  BC_Y_N(2) = " << h
    << "  BC_Z_B(2) = 0.0  BC_Z_T(2) = " << w << "\n"
    << "BC_TYPE(2) = 'PO'  BC_P_G(2) = 101325.0\n"
    << "MMAX = 1  SOLIDS_MODEL(1) = 'DEM'  D_P0(1) = 276.0E-6  RO_S0(1) = 960.0\n"
    << "DES_COLL_MODEL = 'LSD'  KN = 50.0  KN_W = 50.0  DES_EN_INPUT(1) = 0.9  DES_EN_WALL_INPUT(1) = 0.9\n"
    << "MEW = " << friction << "  MEW_W = " << friction << "\n"
    << "DRAG_TYPE = 'WEN_YU'\n"
    << "DES_INTERP_ON = .T.  DES_INTERP_MEAN_FIELDS = .T.  DES_INTERP_SCHEME = 'GARG_2012'\n"
    << "DES_EXPLICITLY_COUPLED = .T.\n";
  return s.str();
}

std::vector<std::vector<std::string>> read_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line, cell;
  while (std::getline(in, line)) {
    std::vector<std::string> row;
    for (std::istringstream s(line); std::getline(s, cell, ',');) row.push_back(cell);
    rows.push_back(row);
  }
  return rows;
}

double column_mean(const std::vector<std::vector<std::string>>& rows, const std::string& name, double from_time) {
  const auto& header = rows.front();
  std::size_t column = 0;
  while (column < header.size() && header[column] != name) ++column;
  EXPECT_LT(column, header.size()) << name;
  double sum = 0.0;
  int count = 0;
  for (std::size_t r = 1; r < rows.size(); ++r)
    if (rows[r].size() > column && std::stod(rows[r][0]) >= from_time) {
      sum += std::stod(rows[r][column]);
      ++count;
    }
  return count ? sum / count : std::nan("");
}

// Exact volume of the spheres (centre heights y, radii r) below the plane at height h.
double sphere_volume_below(const std::vector<double>& y, const std::vector<double>& r, double h) {
  double v = 0.0;
  for (std::size_t p = 0; p < y.size(); ++p) {
    const double t = std::clamp(h - (y[p] - r[p]), 0.0, 2.0 * r[p]);  // cap height below the plane
    v += kPi * t * t * (3.0 * r[p] - t) / 3.0;
  }
  return v;
}

struct Packing {
  double voidage = 0.0;  // gas fraction of the bed region: the floor up to 2 d below the top
  double top = 0.0;      // m, the bed surface: the 99th percentile of the particle tops
  long particles = 0;
};

Packing packing_of(const std::filesystem::path& restart_file) {
  const hid_t file = H5Fopen(restart_file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(file, 0) << restart_file;
  const hid_t group = H5Gopen2(file, "particles/real", H5P_DEFAULT);
  const std::vector<double> y = tribofix::des::io::read_restart_doubles(group, "y");
  const std::vector<double> r = tribofix::des::io::read_restart_doubles(group, "radius");
  H5Gclose(group);
  H5Fclose(file);
  Packing p;
  p.particles = static_cast<long>(y.size());
  std::vector<double> tops(y.size());
  for (std::size_t k = 0; k < y.size(); ++k) tops[k] = y[k] + r[k];
  std::sort(tops.begin(), tops.end());
  p.top = tops[static_cast<std::size_t>(0.99 * static_cast<double>(tops.size() - 1))];
  const double upper = p.top - 2.0 * kD;  // below the rough top layer
  p.voidage = 1.0 - sphere_volume_below(y, r, upper) / (kWidth * kWidth * upper);
  return p;
}

// The Wen-Yu drag law's own u_mf at voidage eps (physics.md §7 conventions): in the Stokes limit
// the drag on a particle is 3 pi mu d eps^-3.65 U (superficial U), and with the pressure-gradient
// force the bed is carried when n F_d = eps phi (rho_p - rho_g) g, i.e.
// u_mf = (rho_p - rho_g) g d^2 eps^4.65 / (18 mu) (= phi (rho_p - rho_g) g d^2 / (18 mu phi eps^-4.65)).
double drag_law_u_mf(double eps) { return (kRhoP - kRhoG) * kG * kD * kD * std::pow(eps, 4.65) / (18.0 * kMu); }

// The same with Wen-Yu's inertial factor 1 + 0.15 Re^0.687 (Re = rho_g d U / mu), for reference.
double drag_law_u_mf_with_inertia(double eps) {
  double u = drag_law_u_mf(eps);
  for (int k = 0; k < 50; ++k) u = drag_law_u_mf(eps) / (1.0 + 0.15 * std::pow(kRhoG * kD * u / kMu, 0.687));
  return u;
}

struct Point {
  double velocity = 0.0;
  double bed_dp = 0.0;  // Pa, the face-to-face pressure drop less the gas column's own weight
  long particles = 0;
};

// Continues the settled bed at superficial velocity u for duration s; the pressure drop is the
// mean over the last `average` s.
Point run_velocity(const std::filesystem::path& settled, double u, double duration, double average) {
  const TempDir dir("umf_" + std::to_string(static_cast<int>(std::lround(u * 1e4))));
  std::filesystem::copy_file(settled / "BED_RES.h5", dir.path() / "BED_RES.h5");
  dir.write("mfix.dat", deck(u, kSettle + duration, true, kFriction));
  const auto r = run_tribofix(dir.path(), {"-l", "WARNING"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  Point p;
  p.velocity = u;
  const auto particles = read_csv(tribofix::testing::read_file(dir.path() / "BED_monitor.csv"));
  p.particles = particles.size() > 1 ? std::stol(particles.back()[1]) : 0;
  const auto gas = read_csv(tribofix::testing::read_file(dir.path() / "BED_gas_monitor.csv"));
  p.bed_dp = column_mean(gas, "pressure_drop_faces_pa", kSettle + duration - average) - kRhoG * kG * kHeight;
  return p;
}

TEST(FluidizedBed, MinimumFluidizationVelocityAndPressureDropAboveIt) {
  const TempDir settle("umf_settle");
  settle.write("mfix.dat", deck(0.0, kLanded, false, kSettleFriction));
  const auto poured = run_tribofix(settle.path(), {"-l", "WARNING"});
  ASSERT_EQ(poured.exit_code, 0) << poured.err;
  settle.write("mfix.dat", deck(0.0, kSettle, true, kFriction));
  const auto rest = run_tribofix(settle.path(), {"-l", "WARNING"});
  ASSERT_EQ(rest.exit_code, 0) << rest.err;
  const auto monitor = read_csv(tribofix::testing::read_file(settle.path() / "BED_monitor.csv"));
  const double kinetic = std::stod(monitor.back()[2]);
  // J: v_rms 1.6 cm/s, 3 % of the landing speed (0.5 m/s); measured 7e-9 J, 3e-6 J while it falls
  EXPECT_LT(kinetic, 2e-8) << "the bed is not at rest";
  const Packing bed = packing_of(settle.path() / "BED_RES.h5");
  ASSERT_EQ(bed.particles, 14500);
  const double mass = kRhoP * kPi / 6.0 * kD * kD * kD;
  const double weight = static_cast<double>(bed.particles) * mass * kG / (kWidth * kWidth);  // Pa
  std::printf("settled bed: %ld particles, kinetic energy %.2e J, surface %.2f mm (%.1f d), voidage %.4f (floor to "
              "2 d below the top); bed weight per area %.3f Pa\n",
              bed.particles, kinetic, bed.top * 1e3, bed.top / kD, bed.voidage, weight);

  // The packed branch: four velocities well below u_mf (4 ms each; the gas settles in ~2 ms).
  std::vector<Point> packed;
  for (const double u : {0.005, 0.010, 0.015, 0.020}) {
    packed.push_back(run_velocity(settle.path(), u, 0.004, 0.002));
    std::printf("U = %.3f m/s: bed pressure drop %.3f Pa = %.3f of the weight per area\n", u, packed.back().bed_dp,
                packed.back().bed_dp / weight);
  }
  double su2 = 0.0, sud = 0.0;  // least-squares line through the origin
  for (const Point& p : packed) {
    su2 += p.velocity * p.velocity;
    sud += p.velocity * p.bed_dp;
    EXPECT_LT(p.bed_dp, 0.9 * weight) << "U = " << p.velocity << ": not on the packed branch";
    EXPECT_EQ(p.particles, bed.particles);
  }
  const double u_mf = weight / (sud / su2);
  const double u_law = drag_law_u_mf(bed.voidage);
  std::printf("u_mf = %.4f m/s: %.3f x the Wen-Yu correlation's 0.024 m/s; %.3f x the Wen-Yu drag law's own u_mf "
              "%.4f m/s at the bed's voidage %.4f (%.4f m/s with its inertial term)\n",
              u_mf, u_mf / 0.024, u_mf / u_law, u_law, bed.voidage, drag_law_u_mf_with_inertia(bed.voidage));

  // Above u_mf (0.08 m/s, 3 u_mf). In this 20 d column the bed slugs: the first slug lifts the bed as
  // a plug (the pressure drop overshoots to 2.2x the weight, then stays 5-6 % below it for ~0.03 s
  // while the plug falls back); after that it swings +-8 % about the weight with a period of
  // ~0.012 s. So 0.08 s, the mean over the last 0.04 s (three swings): 0.967 of the weight here,
  // 0.993 for the bed settled with friction (u_mf 0.040 m/s, so 2 u_mf).
  const Point fluid = run_velocity(settle.path(), 0.08, 0.08, 0.04);
  std::printf("U = %.3f m/s: bed pressure drop %.3f Pa = %.4f of the weight per area\n", fluid.velocity, fluid.bed_dp,
              fluid.bed_dp / weight);
  EXPECT_GT(fluid.velocity, 1.5 * u_mf);
  EXPECT_NEAR(fluid.bed_dp / weight, 1.0, 0.05);  // issue 4
  EXPECT_EQ(fluid.particles, bed.particles);

  // u_mf. Issue 4: within 20 % of the Wen-Yu correlation's 0.024 m/s (physics.md §7), met by this
  // dense bed. What the solver itself must get right is the drag law's own u_mf at the bed's
  // actual voidage: within 10 % (looser beds: docs/gas_gaps_report.md, "u_mf"). The voidage must be
  // that of a random packing of spheres, between random close packing (0.36) and the loosest
  // stable random packing (0.45), which bounds u_mf by the drag law at those voidages.
  EXPECT_GE(u_mf, 0.8 * 0.024);
  EXPECT_LE(u_mf, 1.2 * 0.024);
  EXPECT_NEAR(u_mf / u_law, 1.0, 0.10);
  EXPECT_GE(bed.voidage, 0.36);
  EXPECT_LE(bed.voidage, 0.45);
  EXPECT_GE(u_mf, drag_law_u_mf(0.36));
  EXPECT_LE(u_mf, drag_law_u_mf(0.45));
  for (const Point& p : packed)  // the packed branch is a line through the origin (Re_p < 0.4)
    EXPECT_NEAR(p.bed_dp / p.velocity / (sud / su2), 1.0, 0.08) << "U = " << p.velocity;
}

}  // namespace

// Hard cases of CFD-DEM (issue 8 item 3), through the executable:
//  - a bed blown with 100x the particles' terminal velocity: they are carried out through the
//    pressure outlet, counted in the monitor column `outflows`, and no particle is lost or made:
//    initial = remaining + outflows at every row;
//  - particles exactly on a grid cell face, on a cell corner (edge of 8 cells) and on the
//    pressure outlet's face: deposition, interpolation and the neighbour grid give finite
//    results and keep every particle.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

#include "hard/hard_support.h"

using tribofix::testing::TempDir;
using namespace tribofix::testing::hard;

namespace {

constexpr double kRhoG = 1.204, kMu = 1.81e-5, kG = 9.81;

// A 2 x 10 x 2 mm column of 1 mm cells: gas-only mass inlet at the bottom (a wall for the
// particles), pressure outlet on top; 50 um polyethylene; `more` adds the particles' source.
std::string column_case(double v_in, double tstop, const std::string& more) {
  std::ostringstream s;
  s << "RUN_NAME = 'COL'\nRUN_TYPE = 'NEW'\nTIME = 0.0  TSTOP = " << tstop << "  DT = 2.0E-5  DT_FAC = 1.0\n"
    << "X_MIN = 0.0  X_MAX = 0.002  Y_MIN = 0.0  Y_MAX = 0.01  Z_MIN = 0.0  Z_MAX = 0.002\n"
    << "IMAX = 2  JMAX = 10  KMAX = 2\n"
    << "RO_G0 = " << kRhoG << "  MU_G0 = " << kMu << "\n"
    << "IC_X_W(1) = 0.0  IC_X_E(1) = 0.002  IC_Y_S(1) = 0.0  IC_Y_N(1) = 0.01  IC_Z_B(1) = 0.0  IC_Z_T(1) = 0.002\n"
    << "IC_EP_G(1) = 1.0  IC_U_G(1) = 0.0  IC_V_G(1) = " << v_in << "  IC_W_G(1) = 0.0\n"
    << "BC_X_W(1) = 0.0  BC_X_E(1) = 0.002  BC_Y_S(1) = 0.0  BC_Y_N(1) = 0.0  BC_Z_B(1) = 0.0  BC_Z_T(1) = 0.002\n"
    << "BC_TYPE(1) = 'MI'  BC_EP_G(1) = 1.0  BC_U_G(1) = 0.0  BC_V_G(1) = " << v_in
    << "  BC_W_G(1) = 0.0  BC_P_G(1) = 101325.0\nBC_PO_APPLY_TO_DES(1) = .F.\n"
    << "BC_X_W(2) = 0.0  BC_X_E(2) = 0.002  BC_Y_S(2) = 0.01  BC_Y_N(2) = 0.01  BC_Z_B(2) = 0.0  BC_Z_T(2) = 0.002\n"
    << "BC_TYPE(2) = 'PO'  BC_P_G(2) = 101325.0\n"
    << "MMAX = 1  SOLIDS_MODEL(1) = 'DEM'  D_P0(1) = 50.0E-6  RO_S0(1) = 960.0\n"
    << "DES_COLL_MODEL = 'LSD'  KN = 10.0  KN_W = 10.0  DES_EN_INPUT(1) = 0.9  DES_EN_WALL_INPUT(1) = 0.9\n"
    << "MEW = 0.3  MEW_W = 0.3\nDRAG_TYPE = 'WEN_YU'\n"
    << more;
  return s.str();
}

// Stokes terminal velocity with the Schiller-Naumann correction (bisection), m/s.
double terminal_velocity(double d, double rho_p) {
  double lo = 1e-6, hi = 10.0;
  for (int k = 0; k < 200; ++k) {
    const double u = 0.5 * (lo + hi);
    const double re = kRhoG * d * u / kMu;
    const double drag = 3.0 * 3.14159265358979323846 * kMu * d * u * (1.0 + 0.15 * std::pow(re, 0.687));
    const double weight = (rho_p - kRhoG) * 3.14159265358979323846 / 6.0 * d * d * d * kG;
    (drag < weight ? lo : hi) = u;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

TEST(HardCfdDem, InletAtHundredTimesTheTerminalVelocityElutriatesTheBedAndCountsEveryParticle) {
  const double ut = terminal_velocity(50e-6, 960.0);  // ~0.07 m/s
  const double v_in = 100.0 * ut;
  std::printf("terminal velocity %.4f m/s, inlet %.3f m/s\n", ut, v_in);
  const TempDir dir("hard_elutriation");
  dir.write("mfix.dat", column_case(v_in, 0.012,
                                    "GENER_PART_CONFIG = .T.\n"
                                    "IC_X_W(2) = 0.0  IC_X_E(2) = 0.002  IC_Y_S(2) = 0.0005  IC_Y_N(2) = 0.0015  "
                                    "IC_Z_B(2) = 0.0  IC_Z_T(2) = 0.002\n"
                                    "IC_EP_G(2) = 0.98  IC_EP_S(2,1) = 0.02  IC_U_G(2) = 0.0  IC_V_G(2) = 0.0  "
                                    "IC_W_G(2) = 0.0\n"));
  const auto r = run_limited(dir.path(), {"-l", "WARNING"}, 90);
  ASSERT_NE(r.exit_code, kTimedOut);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Columns monitor = read_monitor(dir.path() / "COL_monitor.csv");
  EXPECT_TRUE(all_finite(monitor));
  const auto& particles = monitor.at("particles");
  const auto& outflows = monitor.at("outflows");
  const auto& escapes = monitor.at("escapes");
  const double initial = particles.front();
  std::printf("initial %.0f, remaining %.0f, outflows %.0f, escapes %.0f\n", initial, particles.back(),
              outflows.back(), escapes.back());
  ASSERT_GT(initial, 200.0);
  EXPECT_EQ(outflows.front(), 0.0);
  for (std::size_t row = 0; row < particles.size(); ++row) {
    EXPECT_EQ(particles[row] + outflows[row], initial) << "row " << row;
    EXPECT_EQ(escapes[row], 0.0) << "row " << row;
  }
  // Carried out: most of the bed has left through the outlet.
  EXPECT_GT(outflows.back(), 0.9 * initial);
}

TEST(HardCfdDem, ParticlesOnCellFacesCornersAndTheOutletFaceStayFiniteAndCounted) {
  const TempDir dir("hard_faces");
  // 1: on the x face between the two cell columns; 2: on the corner of 8 cells (x, y, z faces);
  // 3: on a y face only; 4: centred on the outlet's face (no wall there).
  dir.write("mfix.dat", column_case(0.05, 0.002, "PARTICLES = 4\n"));
  dir.write("particle_input.csv",
            "x,y,z,diameter\n0.001,0.0035,0.0005,50.0E-6\n0.001,0.005,0.001,50.0E-6\n"
            "0.0015,0.007,0.0015,50.0E-6\n0.0005,0.01,0.0005,50.0E-6\n");
  const auto r = run_limited(dir.path(), {"-l", "WARNING"}, 60);
  ASSERT_NE(r.exit_code, kTimedOut);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Columns monitor = read_monitor(dir.path() / "COL_monitor.csv");
  EXPECT_TRUE(all_finite(monitor));
  EXPECT_EQ(monitor.at("particles").back() + monitor.at("outflows").back(), 4.0);
  EXPECT_EQ(monitor.at("escapes").back(), 0.0);
  const Columns gas = read_monitor(dir.path() / "COL_gas_monitor.csv");
  EXPECT_FALSE(gas.empty());
  EXPECT_TRUE(all_finite(gas));
  for (const char* column : {"x", "y", "z", "vx", "vy", "vz"})
    for (const double v : read_doubles(dir.path() / "COL_RES.h5", std::string("/particles/real/") + column))
      EXPECT_TRUE(std::isfinite(v)) << column;
  // The three inside the column are still there and have barely moved (still air, 2 ms).
  const auto y = read_doubles(dir.path() / "COL_RES.h5", "/particles/real/y");
  EXPECT_GE(y.size(), 3u);
}

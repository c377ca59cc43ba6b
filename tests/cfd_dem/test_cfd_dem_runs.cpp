// CFD-DEM through the real executable: the gas stage, the DEM stage and their coupling
// (model/run/cfd_dem_link) together, against analytic solutions.
//   settling: one particle in still gas reaches the drag law's terminal velocity (MFIX DEM06)
//   bed:      a fluidized bed's pressure drop equals its weight per area (long label: see CMake)
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <sstream>
#include <string>

#include "cli/cli_support.h"
#include "support/restart_arrays.h"

namespace fs = std::filesystem;
using tribofix::testing::particle_arrays;
using tribofix::testing::run_tribofix;
using tribofix::testing::TempDir;

namespace {

constexpr double kRhoG = 1.204, kMu = 1.81e-5, kG = 9.81;

// A column of dx x height x dx with a pressure outlet on top and still air, one particle.
std::string settling_case(double d, double rho_p, double height, double tstop, double dt, const std::string& drag) {
  std::ostringstream s;
  s << "RUN_NAME = 'SETTLE'\nRUN_TYPE = 'NEW'\nTIME = 0.0  TSTOP = " << tstop << "  DT = " << dt << "  DT_FAC = 1.0\n"
    << "X_MIN = 0.0  X_MAX = 0.002  Y_MIN = 0.0  Y_MAX = " << height << "  Z_MIN = 0.0  Z_MAX = 0.002\n"
    << "IMAX = 2  JMAX = " << static_cast<int>(std::lround(height / 1e-3)) << "  KMAX = 2\n"
    << "RO_G0 = " << kRhoG << "  MU_G0 = " << kMu << "\n"
    << "IC_X_W(1) = 0.0  IC_X_E(1) = 0.002  IC_Y_S(1) = 0.0  IC_Y_N(1) = " << height
    << "  IC_Z_B(1) = 0.0  IC_Z_T(1) = 0.002\n"
    << "IC_EP_G(1) = 1.0  IC_U_G(1) = 0.0  IC_V_G(1) = 0.0  IC_W_G(1) = 0.0\n"
    << "BC_X_W(1) = 0.0  BC_X_E(1) = 0.002  BC_Y_S(1) = " << height << "  BC_Y_N(1) = " << height
    << "  BC_Z_B(1) = 0.0  BC_Z_T(1) = 0.002\nBC_TYPE(1) = 'PO'  BC_P_G(1) = 101325.0\n"
    << "MMAX = 1  SOLIDS_MODEL(1) = 'DEM'  D_P0(1) = " << d << "  RO_S0(1) = " << rho_p << "\nPARTICLES = 1\n"
    << "DES_COLL_MODEL = 'LSD'  KN = 10.0  KN_W = 10.0  DES_EN_INPUT(1) = 0.9  DES_EN_WALL_INPUT(1) = 0.9\n"
    << "MEW = 0.0  MEW_W = 0.0\nDRAG_TYPE = '" << drag << "'\nDES_ONEWAY_COUPLED = .T.\n";
  return s.str();
}

double bisect(const std::function<double(double)>& f, double lo, double hi) {
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (f(lo) < 0.0) == (f(mid) < 0.0) ? lo = mid : hi = mid;
  }
  return 0.5 * (lo + hi);
}

// Wen & Yu terminal velocity (physics.md §7): (rho_p - rho_g) V g = (pi/8) Cd rho_g d^2 eps^-1.65 u^2,
// Cd = 24/Re (1 + 0.15 Re^0.687), Re = eps rho_g d u / mu; buoyancy from the hydrostatic -V grad p.
double wen_yu_terminal(double d, double rho_p, double eps) {
  const double volume = 3.14159265358979323846 / 6.0 * d * d * d;
  return bisect(
      [&](double u) {
        const double re = eps * kRhoG * d * u / kMu;
        const double cd = 24.0 / re * (1.0 + 0.15 * std::pow(re, 0.687));
        return (rho_p - kRhoG) * volume * kG - 3.14159265358979323846 / 8.0 * cd * kRhoG * d * d * std::pow(eps, -1.65) * u * u;
      },
      1e-9, 10.0);
}

double final_particle_vy(const fs::path& restart) {
  for (const auto& [name, bytes] : particle_arrays(restart))
    if (name == "/particles/real/vy" && bytes.size() >= sizeof(double)) {
      double v = 0.0;
      std::memcpy(&v, bytes.data(), sizeof v);
      return v;
    }
  ADD_FAILURE() << "no vy in " << restart;
  return std::nan("");
}

void expect_terminal_velocity(double d, double rho_p, double height, double tstop, double dt) {
  const TempDir dir("cfd_dem_settling");
  dir.write("mfix.dat", settling_case(d, rho_p, height, tstop, dt, "WEN_YU"));
  std::ostringstream particle;
  particle << "x,y,z,phase_id,diameter\n0.001," << height - 1e-3 << ",0.001,1," << d << "\n";
  dir.write("particle_input.csv", particle.str());
  const auto r = run_tribofix(dir.path(), {"-l", "WARNING"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The particle's own volume in its 1 mm^3 cell sets eps (Wen-Yu's eps^-2.65 on the drag).
  const double eps = 1.0 - 3.14159265358979323846 / 6.0 * d * d * d / 1e-9;
  const double expected = wen_yu_terminal(d, rho_p, eps);
  const double v = -final_particle_vy(dir.path() / "SETTLE_RES.h5");
  const double re = kRhoG * d * expected / kMu;
  std::printf("d = %g m: terminal velocity %.6f m/s, Wen-Yu %.6f m/s (Re %.3f)\n", d, v, expected, re);
  EXPECT_NEAR(v / expected, 1.0, 0.01);
}

TEST(CfdDemRuns, SettlingParticleReachesTheStokesRegimeTerminalVelocity) {
  expect_terminal_velocity(50e-6, 960.0, 0.010, 0.05, 2e-4);  // Re 0.2, tau 7 ms
}

TEST(CfdDemRuns, SettlingParticleReachesTheIntermediateReTerminalVelocity) {
  expect_terminal_velocity(150e-6, 960.0, 0.10, 0.25, 5e-4);  // Re 4, tau 45 ms
}

}  // namespace

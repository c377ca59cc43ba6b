// A packed bed of fixed particles (issue 4 validation): gas through a random packing of ~3000
// glass beads held in place, pressure gradient inside the bed against Ergun (1952) at the bed's
// measured voidage, through the real executable.
//
//   1. The packing: the beads, seeded loosely (GENER_PART_CONFIG), settle under gravity in a pure
//      DEM run (RO_G0 = 0); their positions go to particle_input.csv of the gas runs.
//   2. The gas runs: no gravity, a case plugin (usr_fixed_bed.cpp) zeroes the particles' forces
//      and velocities at usr1_des (after the gas forces were added, before the integration), so
//      they stay exactly where they settled. MFIX has no keyword for fixed DEM particles; its
//      tutorials do the same in usr hooks. Air enters at the bottom (MI) at U and leaves at the
//      top (PO); the side walls are FSW (the bed's own resistance, no wall shear).
//   3. dP/L between two cell-centre layers well inside the bed; the voidage of the slab between
//      them from the particle geometry (exact sphere-slab volumes). One gas cell across the
//      column: the lateral voidage profile of a packing at walls (looser next to them) would
//      otherwise let the gas bypass along the walls, which Ergun does not model; SQUARE_DPVM
//      deposition (width 2 diameters) smooths the layering of the packing along the flow.
//
// Expected: GIDASPOW is Ergun for eps < 0.8 per particle (DgA = 150 eps_s mu/(eps d^2) +
// 1.75 rho |u-v|/d), so -dp/dy = DgA eps_s U/eps^2 = Ergun; within 5 %. WEN_YU's packed-bed
// value, DgA_WY eps_s U/eps^2, is checked against its own closed form and its distance from
// Ergun printed (it is not a packed-bed correlation).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli_support.h"
#include "support/restart_arrays.h"

namespace fs = std::filesystem;
using tribofix::testing::particle_arrays;
using tribofix::testing::run_tribofix;
using tribofix::testing::TempDir;

namespace {

constexpr double kD = 1.0e-3, kRhoS = 2500.0, kRhoG = 1.204, kMu = 1.81e-5;
constexpr double kWidth = 0.012;   // column 12 x 12 mm (12 diameters)
constexpr double kSeedHeight = 0.036;
constexpr double kDy = 0.002;      // gas cells 12 x 2 x 12 mm

const char* const kFixedBedPlugin = R"(// Holds every particle where it is (tests/cfd_dem/test_packed_bed.cpp).
#include <cstddef>
#include <initializer_list>
#include "usr/tribofix_usr.h"
extern "C" void tfx_usr1_des(tfx_context* ctx) {
  const std::size_t n = tfx_particle_count(ctx);
  for (const char* name : {"fx", "fy", "fz", "tx", "ty", "tz", "vx", "vy", "vz", "wx", "wy", "wz"}) {
    double* column = tfx_particle_column(ctx, name);
    if (column == nullptr) {
      tfx_fail(ctx, "usr_fixed_bed: a particle column is missing");
      return;
    }
    for (std::size_t p = 0; p < n; ++p) column[p] = 0.0;
  }
}
)";

std::string settle_case() {
  std::ostringstream s;
  s << "RUN_NAME = 'PACK'\nRUN_TYPE = 'NEW'\nTIME = 0.0  TSTOP = 0.15\n"
    << "X_MIN = 0.0  X_MAX = " << kWidth << "  Y_MIN = 0.0  Y_MAX = " << kSeedHeight << "  Z_MIN = 0.0  Z_MAX = " << kWidth
    << "\nIMAX = 4  JMAX = 12  KMAX = 4\nRO_G0 = 0.0\n"
    << "IC_X_W(1) = 0.0  IC_X_E(1) = " << kWidth << "  IC_Y_S(1) = 0.0  IC_Y_N(1) = " << kSeedHeight
    << "  IC_Z_B(1) = 0.0  IC_Z_T(1) = " << kWidth << "\n"
    << "IC_EP_G(1) = 0.7  IC_EP_S(1,1) = 0.3  IC_DES_RAND(1,1) = 1.0\nGENER_PART_CONFIG = .T.\n"
    << "MMAX = 1  SOLIDS_MODEL(1) = 'DEM'  D_P0(1) = " << kD << "  RO_S0(1) = " << kRhoS << "\n"
    << "DES_COLL_MODEL = 'LSD'  KN = 50.0  KN_W = 50.0  DES_EN_INPUT(1) = 0.3  DES_EN_WALL_INPUT(1) = 0.3\n"
    << "MEW = 0.3  MEW_W = 0.3\n";
  return s.str();
}

std::string gas_case(double u, const std::string& drag, double height, std::size_t particles, const std::string& usr) {
  std::ostringstream s;
  s.precision(17);
  const auto box = [&](int bc, double xw, double xe, double ys, double yn, double zb, double zt) {
    s << "BC_X_W(" << bc << ") = " << xw << "  BC_X_E(" << bc << ") = " << xe << "  BC_Y_S(" << bc << ") = " << ys
      << "  BC_Y_N(" << bc << ") = " << yn << "  BC_Z_B(" << bc << ") = " << zb << "  BC_Z_T(" << bc << ") = " << zt << "\n";
  };
  s << "RUN_NAME = 'PB'\nRUN_TYPE = 'NEW'\nTIME = 0.0  TSTOP = 0.005  DT = 1.0E-3  DT_FAC = 1.0\n"
    << "X_MIN = 0.0  X_MAX = " << kWidth << "  Y_MIN = 0.0  Y_MAX = " << height << "  Z_MIN = 0.0  Z_MAX = " << kWidth
    << "\nIMAX = 1  JMAX = " << std::lround(height / kDy) << "  KMAX = 1\n"
    << "GRAVITY_X = 0.0  GRAVITY_Y = 0.0  GRAVITY_Z = 0.0\nRO_G0 = " << kRhoG << "  MU_G0 = " << kMu << "\n"
    << "IC_X_W(1) = 0.0  IC_X_E(1) = " << kWidth << "  IC_Y_S(1) = 0.0  IC_Y_N(1) = " << height
    << "  IC_Z_B(1) = 0.0  IC_Z_T(1) = " << kWidth << "\nIC_EP_G(1) = 1.0  IC_U_G(1) = 0.0  IC_V_G(1) = " << u
    << "  IC_W_G(1) = 0.0\n";
  box(1, 0.0, kWidth, 0.0, 0.0, 0.0, kWidth);
  s << "BC_TYPE(1) = 'MI'  BC_EP_G(1) = 1.0  BC_U_G(1) = 0.0  BC_V_G(1) = " << u << "  BC_W_G(1) = 0.0\n";
  box(2, 0.0, kWidth, height, height, 0.0, kWidth);
  s << "BC_TYPE(2) = 'PO'  BC_P_G(2) = 0.0\n";
  box(3, 0.0, 0.0, 0.0, height, 0.0, kWidth);
  box(4, kWidth, kWidth, 0.0, height, 0.0, kWidth);
  box(5, 0.0, kWidth, 0.0, height, 0.0, 0.0);
  box(6, 0.0, kWidth, 0.0, height, kWidth, kWidth);
  s << "BC_TYPE(3) = 'FSW'  BC_TYPE(4) = 'FSW'  BC_TYPE(5) = 'FSW'  BC_TYPE(6) = 'FSW'\n"
    << "MMAX = 1  SOLIDS_MODEL(1) = 'DEM'  D_P0(1) = " << kD << "  RO_S0(1) = " << kRhoS << "  PARTICLES = " << particles
    << "\nDES_COLL_MODEL = 'LSD'  KN = 50.0  KN_W = 50.0  DES_EN_INPUT(1) = 0.3  DES_EN_WALL_INPUT(1) = 0.3\n"
    << "MEW = 0.3  MEW_W = 0.3\nDRAG_TYPE = '" << drag << "'\n"
    << "DES_INTERP_ON = .T.  DES_INTERP_MEAN_FIELDS = .T.  DES_INTERP_SCHEME = 'SQUARE_DPVM'  DES_INTERP_WIDTH = "
    << 2.0 * kD << "\nCALL_USR = .T.\n" << usr;
  return s.str();
}

std::vector<double> doubles(const tribofix::testing::RestartArrays& arrays, const std::string& name) {
  for (const auto& [path, bytes] : arrays)
    if (path == name) {
      std::vector<double> v(bytes.size() / sizeof(double));
      std::memcpy(v.data(), bytes.data(), v.size() * sizeof(double));
      return v;
    }
  ADD_FAILURE() << "no " << name;
  return {};
}

// Volume of a sphere (centre y, radius r) between the planes y0 < y1.
double slab_volume(double y, double r, double y0, double y1) {
  const auto below = [&](double plane) {  // the cap below `plane`
    const double h = std::clamp(plane - (y - r), 0.0, 2.0 * r);
    return std::numbers::pi * h * h * (3.0 * r - h) / 3.0;
  };
  return below(y1) - below(y0);
}

double ergun(double u, double eps) {
  return 150.0 * kMu * u * (1 - eps) * (1 - eps) / (eps * eps * eps * kD * kD) +
         1.75 * kRhoG * u * u * (1 - eps) / (eps * eps * eps * kD);
}

// Wen & Yu's packed-bed gradient: DgA eps_s U/eps^2, DgA = 3/4 C_d eps rho |u| eps^-2.65/d at the
// interstitial slip U/eps, C_d Schiller-Naumann on Re = eps rho d |u|/mu.
double wen_yu_bed(double u, double eps) {
  const double slip = u / eps, re = eps * kRhoG * kD * slip / kMu;
  const double cd = 24.0 / re * (1.0 + 0.15 * std::pow(re, 0.687));
  const double dga = 0.75 * cd * eps * kRhoG * slip * std::pow(eps, -2.65) / kD;
  return dga * (1.0 - eps) * u / (eps * eps);
}

TEST(PackedBed, PressureGradientOfFixedParticlesMatchesErgun) {
  // ---- 1. the packing ----
  const TempDir settle("packed_bed_settle");
  settle.write("mfix.dat", settle_case());
  const auto s = run_tribofix(settle.path(), {"-l", "WARNING"});
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const auto arrays = particle_arrays(settle.path() / "PACK_RES.h5");
  const std::vector<double> x = doubles(arrays, "/particles/real/x"), y = doubles(arrays, "/particles/real/y"),
                            z = doubles(arrays, "/particles/real/z"), r = doubles(arrays, "/particles/real/radius");
  const std::vector<double> vy = doubles(arrays, "/particles/real/vy");
  const std::size_t n = x.size();
  ASSERT_GT(n, 2000u);
  double top = 0.0, speed = 0.0;
  for (std::size_t p = 0; p < n; ++p) {
    top = std::max(top, y[p] + r[p]);
    speed = std::max(speed, std::fabs(vy[p]));
  }
  EXPECT_LT(speed, 1e-3) << "the bed has not come to rest";
  std::ostringstream csv;
  csv.precision(17);
  csv << "x,y,z,phase_id,diameter\n";
  for (std::size_t p = 0; p < n; ++p) csv << x[p] << "," << y[p] << "," << z[p] << ",1," << 2.0 * r[p] << "\n";

  // ---- the measuring slab: cell centres j1 and j2, 2 diameters (the deposition width) and more
  // from the bottom and from the bed surface ----
  const int j1 = 2;                                                            // y = 5 mm
  const int j2 = static_cast<int>(std::floor((top - 3.0 * kD) / kDy - 0.5));  // centre <= top - 3 d
  ASSERT_GE(j2, j1 + 3) << "bed too shallow: top " << top;
  const double y1 = (j1 + 0.5) * kDy, y2 = (j2 + 0.5) * kDy;
  double solids = 0.0;
  for (std::size_t p = 0; p < n; ++p) solids += slab_volume(y[p], r[p], y1, y2);
  const double eps = 1.0 - solids / ((y2 - y1) * kWidth * kWidth);
  const double height = std::ceil((top + 4.0 * kD) / kDy) * kDy;
  std::printf("packing: %zu beads of %.1f mm, bed top %.2f mm, voidage %.4f between y = %.1f and %.1f mm\n", n, kD * 1e3,
              top * 1e3, eps, y1 * 1e3, y2 * 1e3);
  EXPECT_GT(eps, 0.33);
  EXPECT_LT(eps, 0.48);

  // ---- 2./3. the gas runs ----
  std::string library;  // the plugin, built by the first run and loaded by the others
  const auto gradient = [&](double u, const std::string& drag) {
    const TempDir dir("packed_bed_" + drag + "_" + std::to_string(static_cast<int>(std::lround(u * 1e3))));
    std::string usr;
    if (library.empty()) dir.write("usr_fixed_bed.cpp", kFixedBedPlugin);
    else usr = "USR_LIBRARY = '" + library + "'\n";
    dir.write("mfix.dat", gas_case(u, drag, height, n, usr));
    dir.write("particle_input.csv", csv.str());
    const auto g = run_tribofix(dir.path(), {"-l", "WARNING"});
    EXPECT_EQ(g.exit_code, 0) << g.err;
    if (library.empty()) {
      const fs::path built = fs::temp_directory_path() / ("tribofix_packed_bed_plugin_" + std::to_string(::getpid()) + ".so");
      fs::copy_file(dir.path() / "libtribofix_usr.so", built, fs::copy_options::overwrite_existing);
      library = built.string();
    }
    const auto result = particle_arrays(dir.path() / "PB_RES.h5");
    double moving = 0.0;
    for (const char* v : {"/particles/real/vx", "/particles/real/vy", "/particles/real/vz"})
      for (const double value : doubles(result, v)) moving = std::max(moving, std::fabs(value));
    EXPECT_EQ(moving, 0.0) << "the particles were not held";
    const std::vector<double> p = doubles(particle_arrays(dir.path() / "PB_RES.h5", "gas"), "/gas/P_G");
    if (p.size() <= static_cast<std::size_t>(j2)) return std::nan("");
    return (p[static_cast<std::size_t>(j1)] - p[static_cast<std::size_t>(j2)]) / (y2 - y1);
  };
  // U from Re_p = 0.7 (viscous) to 33 (a third inertial): both Ergun terms.
  for (const double u : {0.01, 0.1, 0.5}) {
    const double measured = gradient(u, "GIDASPOW");
    const double expected = ergun(u, eps);
    std::printf("GIDASPOW U = %.2f m/s (Re_p %.1f): -dp/dy %.1f Pa/m, Ergun %.1f Pa/m, ratio %.4f\n", u,
                kRhoG * kD * u / kMu, measured, expected, measured / expected);
    EXPECT_NEAR(measured / expected, 1.0, 0.05);
  }
  for (const double u : {0.01, 0.5}) {
    const double measured = gradient(u, "WEN_YU");
    std::printf("WEN_YU   U = %.2f m/s: -dp/dy %.1f Pa/m, its closed form %.1f Pa/m (ratio %.4f), %.3f x Ergun\n", u,
                measured, wen_yu_bed(u, eps), measured / wen_yu_bed(u, eps), measured / ergun(u, eps));
    EXPECT_NEAR(measured / wen_yu_bed(u, eps), 1.0, 0.05);
  }
  if (!library.empty()) fs::remove(library);
}

}  // namespace

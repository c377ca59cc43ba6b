// DRAG_TYPE = 'USER_DRAG' through the real executable: a case plugin exporting tfx_usr_drag
// (usr/tribofix_usr.h; MFIX's usr_drag.f) that reimplements Wen & Yu gives the built-in WEN_YU
// run's particle velocity to 1e-12; without the hook the run is refused with a clear message.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string>

#include "cli/cli_support.h"
#include "support/restart_arrays.h"

namespace fs = std::filesystem;
using tribofix::testing::particle_arrays;
using tribofix::testing::run_tribofix;
using tribofix::testing::TempDir;

namespace {

// One 150 um PE particle settling in still air (the intermediate-Re case of test_cfd_dem_runs),
// two-way coupled so the gas side calls the law too; 0.03 s.
std::string settling_case(const std::string& drag, bool call_usr) {
  std::ostringstream s;
  s << "RUN_NAME = 'UD'\nRUN_TYPE = 'NEW'\nTIME = 0.0  TSTOP = 0.03  DT = 5.0E-4  DT_FAC = 1.0\n"
    << "X_MIN = 0.0  X_MAX = 0.002  Y_MIN = 0.0  Y_MAX = 0.02  Z_MIN = 0.0  Z_MAX = 0.002\n"
    << "IMAX = 2  JMAX = 20  KMAX = 2\nRO_G0 = 1.204  MU_G0 = 1.81E-5\n"
    << "IC_X_W(1) = 0.0  IC_X_E(1) = 0.002  IC_Y_S(1) = 0.0  IC_Y_N(1) = 0.02  IC_Z_B(1) = 0.0  IC_Z_T(1) = 0.002\n"
    << "IC_EP_G(1) = 1.0  IC_U_G(1) = 0.0  IC_V_G(1) = 0.0  IC_W_G(1) = 0.0\n"
    << "BC_X_W(1) = 0.0  BC_X_E(1) = 0.002  BC_Y_S(1) = 0.02  BC_Y_N(1) = 0.02  BC_Z_B(1) = 0.0  BC_Z_T(1) = 0.002\n"
    << "BC_TYPE(1) = 'PO'  BC_P_G(1) = 0.0\n"
    << "MMAX = 1  SOLIDS_MODEL(1) = 'DEM'  D_P0(1) = 150.0E-6  RO_S0(1) = 960.0\nPARTICLES = 1\n"
    << "DES_COLL_MODEL = 'LSD'  KN = 10.0  KN_W = 10.0  DES_EN_INPUT(1) = 0.9  DES_EN_WALL_INPUT(1) = 0.9\n"
    << "MEW = 0.0  MEW_W = 0.0\nDRAG_TYPE = '" << drag << "'\n"
    << (call_usr ? "CALL_USR = .T.\n" : "");
  return s.str();
}

// Wen & Yu (1966) as MFIX's DRAG_WEN_YU, written the way des/coupling/drag_laws.cpp evaluates it
// (same operations in the same order, so the two agree to round-off).
const char* const kWenYuPlugin = R"(#include <cmath>
#include <cstddef>
#include <cstdint>
#include "usr/tribofix_usr.h"
extern "C" void tfx_usr_drag(tfx_context*, size_t, int64_t phase, double ep_g, double mu_g, double rho_g,
                             double vrel, double d_p, double, const double u_g[3], double* dga) {
  if (phase != 1 || !std::isfinite(u_g[0] + u_g[1] + u_g[2])) return;  // leaves *dga NaN: the run stops
  const double re = ep_g * rho_g * d_p * vrel / mu_g;
  const double cd_slip = re > 1000.0 ? 0.44 * vrel
                                     : 24.0 * mu_g / (ep_g * rho_g * d_p) * (1.0 + 0.15 * std::pow(re, 0.687));
  *dga = 0.75 * cd_slip * ep_g * rho_g * std::pow(ep_g, -2.65) / d_p;
}
)";

// Any hook but the drag: the plugin loads, USER_DRAG has nothing to call.
const char* const kNoDragPlugin = R"(#include "usr/tribofix_usr.h"
extern "C" void tfx_usr1(tfx_context*) {}
)";

double final_vy(const fs::path& restart) {
  for (const auto& [name, bytes] : particle_arrays(restart))
    if (name == "/particles/real/vy" && bytes.size() >= sizeof(double)) {
      double v = 0.0;
      std::memcpy(&v, bytes.data(), sizeof v);
      return v;
    }
  ADD_FAILURE() << "no vy in " << restart;
  return std::nan("");
}

const char* const kParticle = "x,y,z,phase_id,diameter\n0.001,0.019,0.001,1,150.0E-6\n";

TEST(UserDrag, PluginWenYuMatchesTheBuiltInLaw) {
  const TempDir builtin("user_drag_builtin");
  builtin.write("mfix.dat", settling_case("WEN_YU", false));
  builtin.write("particle_input.csv", kParticle);
  const auto a = run_tribofix(builtin.path(), {"-l", "WARNING"});
  ASSERT_EQ(a.exit_code, 0) << a.err;

  const TempDir user("user_drag_plugin");
  user.write("mfix.dat", settling_case("USER_DRAG", true));
  user.write("particle_input.csv", kParticle);
  user.write("usr_drag.cpp", kWenYuPlugin);
  const auto b = run_tribofix(user.path(), {"-l", "WARNING"});
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_NE(tribofix::testing::read_file(user.path() / "UD.LOG").find("usr_drag"), std::string::npos);

  const double v_builtin = final_vy(builtin.path() / "UD_RES.h5");
  const double v_user = final_vy(user.path() / "UD_RES.h5");
  std::printf("settling velocity: WEN_YU %.17g m/s, USER_DRAG plugin %.17g m/s\n", v_builtin, v_user);
  ASSERT_LT(v_builtin, -0.1);  // it settles (Wen-Yu terminal velocity ~0.44 m/s)
  EXPECT_NEAR(v_user / v_builtin, 1.0, 1e-12);
}

TEST(UserDrag, RefusedWithoutAPluginDefiningTheHook) {
  const TempDir dir("user_drag_missing");
  dir.write("mfix.dat", settling_case("USER_DRAG", true));
  dir.write("particle_input.csv", kParticle);
  dir.write("usr_other.cpp", kNoDragPlugin);
  const auto r = run_tribofix(dir.path(), {"-l", "WARNING"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("USER_DRAG"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("tfx_usr_drag"), std::string::npos) << r.err;
}

TEST(UserDrag, RefusedBeforeTheRunWithoutCallUsr) {
  const TempDir dir("user_drag_no_call_usr");
  dir.write("mfix.dat", settling_case("USER_DRAG", false));
  dir.write("particle_input.csv", kParticle);
  const auto r = run_tribofix(dir.path(), {"--check"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("mfix.dat:15: DRAG_TYPE:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("CALL_USR"), std::string::npos) << r.err;
}

}  // namespace

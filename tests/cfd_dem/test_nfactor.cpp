// NFACTOR (MFIX init_settling_dem.f): a new CFD-DEM run first takes NFACTOR DEM substeps without
// the gas coupling, TIME unchanged. A single particle in still air then falls freely for
// NFACTOR x DTSOLID before the first fluid step: the initial snapshot (t = 0, written after the
// settling) holds v_y = -g NFACTOR DTSOLID (Euler), where a drag-coupled fall would be slower.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <regex>
#include <string>

#include "cli/cli_support.h"
#include "support/restart_arrays.h"

using tribofix::testing::particle_arrays;
using tribofix::testing::read_file;
using tribofix::testing::run_tribofix;
using tribofix::testing::TempDir;

namespace {

std::string deck(long nfactor) {
  return "RUN_NAME = 'NF'\nRUN_TYPE = 'NEW'\nTIME = 0.0  TSTOP = 0.002  DT = 1.0E-3  DT_FAC = 1.0\n"
         "X_MIN = 0.0  X_MAX = 0.002  Y_MIN = 0.0  Y_MAX = 0.02  Z_MIN = 0.0  Z_MAX = 0.002\n"
         "IMAX = 2  JMAX = 20  KMAX = 2\nRO_G0 = 1.204  MU_G0 = 1.81E-5\n"
         "IC_X_W(1) = 0.0  IC_X_E(1) = 0.002  IC_Y_S(1) = 0.0  IC_Y_N(1) = 0.02  IC_Z_B(1) = 0.0  IC_Z_T(1) = 0.002\n"
         "IC_EP_G(1) = 1.0  IC_U_G(1) = 0.0  IC_V_G(1) = 0.0  IC_W_G(1) = 0.0\n"
         "BC_X_W(1) = 0.0  BC_X_E(1) = 0.002  BC_Y_S(1) = 0.02  BC_Y_N(1) = 0.02  BC_Z_B(1) = 0.0  BC_Z_T(1) = 0.002\n"
         "BC_TYPE(1) = 'PO'  BC_P_G(1) = 0.0\n"
         "MMAX = 1  SOLIDS_MODEL(1) = 'DEM'  D_P0(1) = 150.0E-6  RO_S0(1) = 960.0\nPARTICLES = 1\n"
         "DES_COLL_MODEL = 'LSD'  KN = 10.0  KN_W = 10.0  DES_EN_INPUT(1) = 0.9  DES_EN_WALL_INPUT(1) = 0.9\n"
         "MEW = 0.0  MEW_W = 0.0\nDRAG_TYPE = 'WEN_YU'\nPART_SNAPSHOT_DT = 0.001\nDTSOLID = 2.0E-6\n"
         "NFACTOR = " + std::to_string(nfactor) + "\n";
}

double initial_vy(const std::filesystem::path& snapshot) {
  for (const auto& [name, bytes] : particle_arrays(snapshot, "/"))
    if (name.size() >= 9 && name.compare(name.size() - 9, 9, "/velocity") == 0 && name.find("gas") == std::string::npos &&
        bytes.size() >= 3 * sizeof(double)) {
      double v[3];
      std::memcpy(v, bytes.data(), sizeof v);
      return v[1];
    }
  ADD_FAILURE() << "no velocity in " << snapshot;
  return std::nan("");
}

double run(long nfactor, std::string* log) {
  const TempDir dir("nfactor_" + std::to_string(nfactor));
  dir.write("mfix.dat", deck(nfactor));
  dir.write("particle_input.csv", "x,y,z,phase_id,diameter\n0.001,0.015,0.001,1,150.0E-6\n");
  const auto r = run_tribofix(dir.path(), {"-l", "WARNING"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  if (log) *log = read_file(dir.path() / "NF.LOG");
  return initial_vy(dir.path() / "NF_particles_000000.h5");
}

TEST(Nfactor, SettlingSubstepsWithoutGasBeforeTheFirstFluidStep) {
  std::string log;
  const double settled = run(2500, &log);
  EXPECT_NEAR(settled, -9.80665 * 2500 * 2.0e-6, 1e-9);  // free fall for 5 ms (GRAVITY default): no drag
  EXPECT_NE(log.find("NFACTOR = 2500 substeps without gas coupling"), std::string::npos) << log;
  EXPECT_EQ(run(0, nullptr), 0.0);  // MFIX's default: no settling period
}

}  // namespace

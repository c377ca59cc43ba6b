// The small DEM case of the crash tests: a settling bed (as tests/des/test_dem_restart.cpp) that
// writes a restart every RES_DT, particle snapshots and VTK frames every 0.005 s and a monitor row
// every step, so that a kill at any moment finds outputs of every kind in flight.
#pragma once

#include <string>

namespace tribofix::testing {

inline std::string crash_case(double tstop, double res_dt = 0.01) {
  return std::string(R"(RUN_NAME = 'BED'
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
PART_SNAPSHOT_DT = 0.005
WRITE_VTK_FILES = .T.  VTK_DATA(1) = 'P'  VTK_FILEBASE(1) = 'BED_VTK'  VTK_DT(1) = 0.005
)") + "TSTOP = " + std::to_string(tstop) + "\nRES_DT = " + std::to_string(res_dt) + "\n";
}

}  // namespace tribofix::testing

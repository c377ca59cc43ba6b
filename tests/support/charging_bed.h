// The small charging bed of the electrostatics and batch tests: 1 mm Hertz spheres seeded on the
// floor of a 10 x 30 x 10 mm box, charging against the walls with DIPOLE_LR on (own-cell far field
// with the short-range pairs excluded, forces refreshed every few substeps). No RUN time keywords
// beyond DT: the tests add TSTOP (and RES_DT) themselves.
#pragma once

#include <string>

namespace tribofix::testing {

// ic_top: the seeded region's top, m (it sets how many particles: 0.006 -> 286, 0.012 -> 525).
inline std::string charging_bed(const std::string& ic_top) {
  return std::string(R"(RUN_NAME = 'BED'
RUN_TYPE = 'NEW'
TIME = 0.0  DT = 2.0E-3
X_MIN = 0.0  X_MAX = 0.01  Y_MIN = 0.0  Y_MAX = 0.03  Z_MIN = 0.0  Z_MAX = 0.01
IMAX = 5  JMAX = 15  KMAX = 5
RO_G0 = 0.0
MMAX = 1  SOLIDS_MODEL(1) = 'DEM'  D_P0(1) = 1.0E-3  RO_S0(1) = 1000.0
GENER_PART_CONFIG = .T.
IC_X_W(1) = 0.0  IC_X_E(1) = 0.01  IC_Y_S(1) = 0.0  IC_Z_B(1) = 0.0  IC_Z_T(1) = 0.01
)") + "IC_Y_N(1) = " + ic_top + "\n" + R"(IC_EP_G(1) = 0.75  IC_EP_S(1,1) = 0.25  IC_DES_RAND(1,1) = 0.5
DES_COLL_MODEL = 'HERTZIAN'
E_YOUNG(1) = 1.0E6  V_POISSON(1) = 0.3  EW_YOUNG = 1.0E6  VW_POISSON = 0.3
DES_EN_INPUT(1) = 0.7  DES_EN_WALL_INPUT(1) = 0.7  DES_ET_INPUT(1) = 0.8  DES_ET_WALL_INPUT(1) = 0.8
MEW = 0.3  MEW_W = 0.3
DES_TRIBOCHARGING = .T.
DES_TC_WORK_FUNCTION(1) = 5.1  DES_TC_WALL_WORK_FUNCTION = 4.3  DES_TC_ACCELERATION = 100.0
DES_ES_MODEL = 'DIPOLE_LR'  DES_ES_DIELECTRIC(1) = 2.25  DES_ES_WALL = 'INSULATING'  DES_ES_WALL_DIELECTRIC = 3.5
DES_ES_LR_INTERVAL = 7  DES_ES_INTERVAL = 2  DES_ES_LR_EXCLUDE_SR = .T.  DES_ES_LR_INTERPOLATE = .F.
)";
}

}  // namespace tribofix::testing

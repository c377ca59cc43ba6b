// The gas solver's keywords, read and checked once (mfix.md §4.1, §4.3, §4.8):
// properties RO_G0 / MW_AVG + P_REF (+ IC_T_G, constant temperature), MU_G0; numerics MAX_NIT,
// TOL_RESID, TOL_DIVERGE, UR_FAC, DISCRETIZE, LEQ_METHOD/IT/TOL/PC; time step DT, DT_MIN, DT_MAX,
// DT_FAC. Equation types follow MFIX's numbering: 1 pressure (correction), 3/4/5 U/V/W.
#pragma once

#include <array>
#include <string>

#include "model/fluid/convection_scheme.h"
#include "model/fluid/krylov_solver.h"
#include "model/input/deck.h"
#include "model/input/diagnostics.h"

namespace tribofix::fluid {

// Universal gas constant in J/(kmol K) (MW_AVG is in kg/kmol).
inline constexpr double kGasConstant = 8314.462618;

// A gas phase exists: RO_G0 given and non-zero, or RO_G0 undefined with MW_AVG (ideal gas).
// RO_G0 = 0 is MFIX's pure granular run.
bool gas_requested(const input::Deck& deck);

struct GasSettings {
  // Properties. Constant density when ideal_gas is false.
  bool ideal_gas = false;
  double density = 0.0;           // RO_G0, kg/m3
  double molecular_weight = 0.0;  // MW_AVG, kg/kmol
  double reference_pressure = 0.0;  // P_REF, Pa: absolute pressure = P_G + P_REF
  double viscosity = 0.0;         // MU_G0, Pa s
  std::array<double, 3> gravity{0.0, 0.0, 0.0};

  // SIMPLE outer iterations.
  int max_iterations = 500;       // MAX_NIT
  double tolerance = 1e-3;        // TOL_RESID
  double divergence = 1e4;        // TOL_DIVERGE
  double relax_pressure = 0.8;    // UR_FAC(1)
  std::array<double, 3> relax_velocity{0.5, 0.5, 0.5};  // UR_FAC(3..5)
  std::array<Limiter, 3> convection{Limiter::Upwind, Limiter::Upwind, Limiter::Upwind};  // DISCRETIZE(3..5)
  LinearSettings pressure;                // LEQ_*(1)
  std::array<LinearSettings, 3> momentum;  // LEQ_*(3..5)

  // Time step (MFIX ADJUSTDT): DT_FAC = 1 keeps DT constant.
  double dt_min = 1e-6;
  double dt_max = 1.0;
  double dt_factor = 0.9;
};

// Reads the settings; every problem goes to diagnostics (file:line: KEYWORD: message).
GasSettings gas_settings_from_deck(const input::Deck& deck, const std::string& input_file,
                                   input::Diagnostics& diagnostics);

}  // namespace tribofix::fluid

// A still gas under gravity (hydrostatic initial pressure, nothing moves) and a packed bed of
// fixed solids given through the particle coupling interface (eps_g and F_gs) against Ergun.
#include <gtest/gtest.h>

#include <cmath>

#include "gas/gas_test_support.h"

namespace {

using tribofix::testing::advance;
using tribofix::testing::make_gas_case;

const std::string kBox =
    "RUN_NAME = 'STILL'  RUN_TYPE = 'NEW'  TIME = 0.0  TSTOP = 1.0  DT = 1.0E-3\n"
    "X_MIN = 0.0  X_MAX = 0.01  Y_MIN = 0.0  Y_MAX = 0.04  Z_MIN = 0.0  Z_MAX = 0.01\n"
    "IMAX = 4  JMAX = 16  KMAX = 4  MU_G0 = 1.8E-5\n"
    "IC_X_W(1) = 0.0  IC_X_E(1) = 0.01  IC_Y_S(1) = 0.0  IC_Y_N(1) = 0.04  IC_Z_B(1) = 0.0  IC_Z_T(1) = 0.01\n"
    "IC_EP_G(1) = 1.0\n";
const std::string kTopOutlet =
    "BC_TYPE(1) = 'PO'  BC_X_W(1) = 0.0  BC_X_E(1) = 0.01  BC_Y_S(1) = 0.04  BC_Y_N(1) = 0.04\n"
    "BC_Z_B(1) = 0.0  BC_Z_T(1) = 0.01  BC_P_G(1) = 50.0\n";

double max_speed(const tribofix::fluid::GasSolver& s) {
  double v = 0.0;
  for (int a = 0; a < 3; ++a)
    for (double u : s.face_velocities(a)) v = std::max(v, std::fabs(u));
  return v;
}

TEST(GasHydrostatic, InitialPressureIsHydrostaticAndTheGasStaysStill) {
  auto c = make_gas_case(kBox + "RO_G0 = 1.2\n" + kTopOutlet);
  ASSERT_TRUE(c->solver);
  tribofix::fluid::GasSolver& s = *c->solver;
  const auto& g = s.grid();
  const double gravity = 9.80665, top_ghost = 0.04 + 0.5 * g.spacing(1);
  for (int j = 0; j < g.cells(1); ++j)
    EXPECT_NEAR(s.pressure(g.cell(1, j, 2)), 50.0 + 1.2 * gravity * (top_ghost - g.centre(1, j)), 1e-12 * 50.0);
  ASSERT_GT(advance(s, 1e-3, 20), 0);
  std::printf("still gas with an outlet: max |u| after 20 steps = %.3e m/s\n", max_speed(s));
  EXPECT_LT(max_speed(s), 1e-10);
  EXPECT_NEAR(s.pressure(g.cell(0, 0, 0)), 50.0 + 1.2 * gravity * (top_ghost - g.centre(1, 0)), 1e-9);
}

TEST(GasHydrostatic, ClosedBoxStaysStill) {
  auto c = make_gas_case(kBox + "RO_G0 = 1.2\n");
  ASSERT_TRUE(c->solver);
  ASSERT_GT(advance(*c->solver, 1e-3, 20), 0);
  EXPECT_LT(max_speed(*c->solver), 1e-10);
  const auto& g = c->solver->grid();
  // P_G = 0 at the highest cell centre.
  EXPECT_NEAR(c->solver->pressure(g.cell(0, g.cells(1) - 1, 0)), 0.0, 1e-12);
}

TEST(GasHydrostatic, IdealGasHasTheIsothermalProfile) {
  auto c = make_gas_case(kBox + "MW_AVG = 28.96  IC_T_G(1) = 300.0\n" +
                         "BC_TYPE(1) = 'PO'  BC_X_W(1) = 0.0  BC_X_E(1) = 0.01  BC_Y_S(1) = 0.04  BC_Y_N(1) = 0.04\n"
                         "BC_Z_B(1) = 0.0  BC_Z_T(1) = 0.01  BC_P_G(1) = 101325.0\n");
  ASSERT_TRUE(c->solver);
  tribofix::fluid::GasSolver& s = *c->solver;
  const auto& g = s.grid();
  const double scale = 28.96 * 9.80665 / (tribofix::fluid::kGasConstant * 300.0);
  const double y = g.centre(1, 0), top_ghost = 0.04 + 0.5 * g.spacing(1);
  EXPECT_NEAR(s.pressure(g.cell(0, 0, 0)), 101325.0 * std::exp(scale * (top_ghost - y)), 1e-9 * 101325.0);
  EXPECT_NEAR(s.density_field()[0], s.pressure(0) * 28.96 / (tribofix::fluid::kGasConstant * 300.0), 1e-12);
  ASSERT_GT(advance(s, 1e-3, 10), 0);
  std::printf("still ideal gas: max |u| after 10 steps = %.3e m/s\n", max_speed(s));
  EXPECT_LT(max_speed(s), 1e-6);
}

// Fixed particles: eps_g = 0.4 and beta from Ergun's form (Gidaspow's dense branch) at the
// interstitial velocity U / eps, set through the coupling interface. Model A steady balance:
// eps dp/dy = -F_gs u = -beta U / eps  ->  dp/dy = -beta U / eps^2 = Ergun's pressure gradient.
TEST(GasPackedBed, PressureDropMatchesErgunWithin5Percent) {
  const double eps = 0.4, superficial = 0.1, d = 1e-3, mu = 1.8e-5, rho = 1.2;
  const double phi = 1.0 - eps;
  const double beta = 150.0 * phi * phi * mu / (eps * d * d) + 1.75 * phi * rho * (superficial / eps) / d;
  const std::string deck =
      "RUN_NAME = 'BED'  RUN_TYPE = 'NEW'  TIME = 0.0  TSTOP = 1.0  DT = 1.0E-3\n"
      "X_MIN = 0.0  X_MAX = 0.01  Y_MIN = 0.0  Y_MAX = 0.05  Z_MIN = 0.0  Z_MAX = 0.01\n"
      "IMAX = 4  JMAX = 20  KMAX = 4  RO_G0 = 1.2  MU_G0 = 1.8E-5  GRAVITY = 0.0\n"
      "MAX_NIT = 500  TOL_RESID = 1.0E-6  LEQ_IT(1) = 200  LEQ_TOL(1) = 1.0E-10\n"
      "IC_X_W(1) = 0.0  IC_X_E(1) = 0.01  IC_Y_S(1) = 0.0  IC_Y_N(1) = 0.05  IC_Z_B(1) = 0.0  IC_Z_T(1) = 0.01\n"
      "IC_EP_G(1) = 0.4  IC_P_G(1) = 0.0\n"
      "BC_TYPE(1) = 'MI'  BC_X_W(1) = 0.0  BC_X_E(1) = 0.01  BC_Y_S(1) = 0.0  BC_Y_N(1) = 0.0\n"
      "BC_Z_B(1) = 0.0  BC_Z_T(1) = 0.01  BC_EP_G(1) = 0.4  BC_V_G(1) = 0.25\n"
      "BC_TYPE(2) = 'PO'  BC_X_W(2) = 0.0  BC_X_E(2) = 0.01  BC_Y_S(2) = 0.05  BC_Y_N(2) = 0.05\n"
      "BC_Z_B(2) = 0.0  BC_Z_T(2) = 0.01  BC_P_G(2) = 0.0\n"
      // Free-slip side walls: the bed's friction is all in beta.
      "BC_TYPE(3) = 'FSW'  BC_X_W(3) = 0.0  BC_X_E(3) = 0.0  BC_Y_S(3) = 0.0  BC_Y_N(3) = 0.05  BC_Z_B(3) = 0.0  BC_Z_T(3) = 0.01\n"
      "BC_TYPE(4) = 'FSW'  BC_X_W(4) = 0.01  BC_X_E(4) = 0.01  BC_Y_S(4) = 0.0  BC_Y_N(4) = 0.05  BC_Z_B(4) = 0.0  BC_Z_T(4) = 0.01\n"
      "BC_TYPE(5) = 'FSW'  BC_X_W(5) = 0.0  BC_X_E(5) = 0.01  BC_Y_S(5) = 0.0  BC_Y_N(5) = 0.05  BC_Z_B(5) = 0.0  BC_Z_T(5) = 0.0\n"
      "BC_TYPE(6) = 'FSW'  BC_X_W(6) = 0.0  BC_X_E(6) = 0.01  BC_Y_S(6) = 0.0  BC_Y_N(6) = 0.05  BC_Z_B(6) = 0.01  BC_Z_T(6) = 0.01\n";
  auto c = make_gas_case(deck);
  ASSERT_TRUE(c->solver);
  tribofix::fluid::GasSolver& s = *c->solver;
  for (double& f : s.drag_coefficient()) f = beta;  // fixed particles: drag_source stays 0
  ASSERT_GT(advance(s, 1e-3, 30), 0);
  const auto& g = s.grid();
  const int j1 = 3, j2 = 16;
  const double measured = (s.layer_mean_pressure(1, j1) - s.layer_mean_pressure(1, j2)) / (g.centre(1, j2) - g.centre(1, j1));
  const double ergun = 150.0 * phi * phi * mu * superficial / (eps * eps * eps * d * d) +
                       1.75 * phi * rho * superficial * superficial / (eps * eps * eps * d);
  std::printf("packed bed: beta %.1f kg/m3/s, dp/L = %.2f Pa/m, Ergun %.2f Pa/m (%.3f %%)\n", beta, measured, ergun,
              100.0 * (measured - ergun) / ergun);
  EXPECT_NEAR(measured, ergun, 0.05 * ergun);
  // The coupling's outputs: the gas velocity at a centre and the pressure gradient there.
  const std::size_t middle = g.cell(1, 10, 1);
  EXPECT_NEAR(s.velocity_at_centre(middle)[1], superficial / eps, 1e-6);
  EXPECT_NEAR(s.pressure_gradient(middle)[1], -ergun, 0.05 * ergun);
}

}  // namespace

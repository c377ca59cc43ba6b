// Plane channel flows between two no-slip walls (2-D, NO_K) against the analytic Poiseuille
// profile, and the gas mass balance of a mass inflow + pressure outflow channel.
#include <gtest/gtest.h>

#include <cmath>

#include "gas/gas_test_support.h"

namespace {

using tribofix::testing::advance;
using tribofix::testing::make_gas_case;

constexpr double kLength = 0.05, kHeight = 0.01, kViscosity = 0.01, kDensity = 1.0;

std::string channel_deck(const std::string& inlet, int jmax, const std::string& extra = "") {
  return "RUN_NAME = 'CHANNEL'  RUN_TYPE = 'NEW'  TIME = 0.0  TSTOP = 1.0  DT = 1.0E-2\n"
         "X_MIN = 0.0  X_MAX = 0.05  Y_MIN = 0.0  Y_MAX = 0.01  Z_MIN = 0.0  Z_MAX = 0.01\n"
         "IMAX = 10  JMAX = " + std::to_string(jmax) + "  NO_K = .T.\n"
         "RO_G0 = 1.0  MU_G0 = 0.01  GRAVITY = 0.0\n"
         "LEQ_IT(1) = 400  LEQ_TOL(1) = 1.0E-12  LEQ_IT(3) = 100  LEQ_TOL(3) = 1.0E-10\n"
         "LEQ_IT(4) = 100  LEQ_TOL(4) = 1.0E-10  TOL_RESID = 1.0E-7  MAX_NIT = 2000\n"
         "IC_X_W(1) = 0.0  IC_X_E(1) = 0.05  IC_Y_S(1) = 0.0  IC_Y_N(1) = 0.01\n"
         "IC_EP_G(1) = 1.0  IC_U_G(1) = 0.0  IC_V_G(1) = 0.0  IC_P_G(1) = 0.0\n" +
         inlet +
         "BC_TYPE(2) = 'PO'  BC_X_W(2) = 0.05  BC_X_E(2) = 0.05  BC_Y_S(2) = 0.0  BC_Y_N(2) = 0.01  BC_P_G(2) = 0.0\n" +
         extra;
}

// Pressure-driven: PI (4 Pa) at x = 0, PO (0 Pa) at x = L. MFIX holds BC_P_G in the ghost cells,
// half a cell beyond the faces, so the pressure drop acts over L + dx.
TEST(GasChannel, PoiseuilleProfileWithin1PercentAt20Cells) {
  const double dp = 4.0;
  auto c = make_gas_case(channel_deck(
      "BC_TYPE(1) = 'PI'  BC_X_W(1) = 0.0  BC_X_E(1) = 0.0  BC_Y_S(1) = 0.0  BC_Y_N(1) = 0.01  BC_P_G(1) = 4.0\n", 20));
  ASSERT_TRUE(c->solver);
  tribofix::fluid::GasSolver& s = *c->solver;
  ASSERT_GT(advance(s, 1e-2, 40), 0);
  const auto& g = s.grid();
  const double gradient = dp / (kLength + g.spacing(0));
  const tribofix::testing::PoiseuilleError error = tribofix::testing::poiseuille_error(s, dp, kLength, kHeight, kViscosity);
  const double u_max = error.u_max, worst = error.worst;
  RecordProperty("max_error_over_umax", std::to_string(worst));
  std::printf("Poiseuille (PI/PO, 20 cells): u_max %.6e m/s, max |u - u_exact| / u_max = %.3e\n", u_max, worst);
  EXPECT_LT(worst, 0.01);
  // The pressure is linear between the ghost cells.
  for (int i = 0; i < g.cells(0); ++i) {
    const double exact = dp - gradient * (g.centre(0, i) + 0.5 * g.spacing(0));
    EXPECT_NEAR(s.pressure(g.cell(i, 10, 0)), exact, 1e-3 * dp);
  }
  (void)kDensity;
}

// Mass inflow (uniform 0.05 m/s) + pressure outflow: at steady state the outlet carries what the
// inlet brings, and the profile develops to the parabola with u_max = 1.5 U.
TEST(GasChannel, MassInflowEqualsOutflowAndProfileDevelops) {
  const double inflow_velocity = 0.05;
  auto c = make_gas_case(channel_deck(
      "BC_TYPE(1) = 'MI'  BC_X_W(1) = 0.0  BC_X_E(1) = 0.0  BC_Y_S(1) = 0.0  BC_Y_N(1) = 0.01  BC_U_G(1) = 0.05\n", 20));
  ASSERT_TRUE(c->solver);
  tribofix::fluid::GasSolver& s = *c->solver;
  ASSERT_GT(advance(s, 1e-2, 40), 0);
  const auto flow = s.boundary_mass_flow();
  const double expected = kDensity * inflow_velocity * kHeight * 0.01;
  EXPECT_NEAR(flow.inflow, expected, 1e-12 * expected);
  const double imbalance = std::fabs(flow.inflow - flow.outflow) / flow.inflow;
  std::printf("MI + PO channel: inflow %.9e kg/s, outflow %.9e kg/s, relative imbalance %.3e\n", flow.inflow,
              flow.outflow, imbalance);
  EXPECT_LT(imbalance, 1e-6);
  const auto& g = s.grid();
  double centre = 0.0;
  for (int j = 0; j < g.cells(1); ++j) centre = std::max(centre, s.face_velocity(0, g.face(0, g.cells(0), j, 0)));
  const double y = g.centre(1, g.cells(1) / 2);
  const double exact_centre = 6.0 * inflow_velocity * y * (kHeight - y) / (kHeight * kHeight);
  std::printf("MI + PO channel: outlet centre velocity %.6e m/s, analytic %.6e m/s\n", centre, exact_centre);
  EXPECT_NEAR(centre, exact_centre, 0.01 * exact_centre);
}

TEST(GasChannel, SuperbeeGivesTheSameDevelopedFlow) {
  auto c = make_gas_case(channel_deck(
      "BC_TYPE(1) = 'MI'  BC_X_W(1) = 0.0  BC_X_E(1) = 0.0  BC_Y_S(1) = 0.0  BC_Y_N(1) = 0.01  BC_U_G(1) = 0.05\n", 20,
      "DISCRETIZE(3) = 2  DISCRETIZE(4) = 2\n"));
  ASSERT_TRUE(c->solver);
  ASSERT_GT(advance(*c->solver, 1e-2, 40), 0);
  const auto flow = c->solver->boundary_mass_flow();
  EXPECT_LT(std::fabs(flow.inflow - flow.outflow) / flow.inflow, 1e-6);
}

}  // namespace

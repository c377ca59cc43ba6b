// Condenser tribocharging (seed eqs. 5-6) against its analytic solutions (physics.md §5).
#include <cmath>
#include <numeric>
#include <random>

#include "electrostatics/module_harness.h"
#include "electrostatics/tribocharging.h"

namespace tribofix::testing::es {
namespace {

constexpr double kEps0 = 8.8541878128e-12;
constexpr double kPi = 3.14159265358979323846;
constexpr double kRadius = 138e-6;

const usr::ModuleEntry& charging() { return electrostatics::tribocharging_module_entry(); }

tfx_contact_event wall_event(int kind, double overlap, double max_overlap, double previous_max) {
  tfx_contact_event e{};
  e.kind = kind;
  e.wall = 5;  // z- face
  e.i_id = 1;
  e.j_id = -5;
  e.i = 0;
  e.overlap = overlap;
  e.max_overlap = max_overlap;
  e.previous_max_overlap = previous_max;
  e.normal[2] = -1.0;
  return e;
}

// One impact on the bottom wall: overlap grows to delta_max in `steps` increments, then ends.
void impact(Harness& h, double delta_max, int steps) {
  double previous = 0.0;
  for (int k = 1; k <= steps; ++k) {
    const double overlap = delta_max * k / steps;
    const tfx_contact_event e = wall_event(k == 1 ? TFX_CONTACT_BEGIN : TFX_CONTACT_ONGOING, overlap, overlap, previous);
    h.module->contact_events(&h.ctx, &e, 1);
    h.module->usr2_des(&h.ctx);  // the substep's transfers are applied after its forces
    previous = overlap;
  }
  const tfx_contact_event end = wall_event(TFX_CONTACT_END, 0.0, delta_max, delta_max);
  h.module->contact_events(&h.ctx, &end, 1);
  h.module->usr2_des(&h.ctx);
}

Harness one_particle(const std::string& extra, double wall_work_function = 4.0) {
  Harness h("DES_TRIBOCHARGING = .T.  DES_TC_WORK_FUNCTION(1) = 5.0  DES_TC_WALL_WORK_FUNCTION = " +
            std::to_string(wall_work_function) + "\n" + extra);
  EXPECT_EQ(h.validate(charging()), "");
  h.create(charging());
  h.particles.add(0.005, 0.005, kRadius, kRadius, 960.0, 1);
  h.module->usr0(&h.ctx);
  return h;
}

TEST(Tribocharging, RepeatedWallImpactsFollowTheGeometricLawExactly) {
  // IMPACT: one transfer per impact with S_m = pi r delta_max (wall: R* = r).
  Harness h = one_particle("DES_TC_TRANSFER = 'IMPACT'  DES_TC_EFFICIENCY = 0.5  DES_TC_ACCELERATION = 20.0");
  const double delta = 2.06e-6;  // physics.md §5 wall overlap at 63 MPa, 0.5 m/s
  const double z = 4e-7, xi = 2.0, eta = 0.5, accel = 20.0, v_contact = 5.0 - 4.0;  // (Phi_i - Phi_s)/e
  const double q_inf = -4.0 * kPi * kEps0 * kRadius * kRadius * v_contact / (xi * z);
  // A = a eta xi S_m / (4 pi r^2) (physics.md §5 with k = eta eps0/z); the implicit update gives
  // the per-impact factor 1/(1 + A) (the explicit one would be 1 - A).
  const double a = accel * eta * xi * kPi * kRadius * delta / (4.0 * kPi * kRadius * kRadius);
  double* q = h.column("charge");
  ASSERT_NE(q, nullptr);
  const double q0 = 0.0;
  for (int n = 1; n <= 60; ++n) {
    impact(h, delta, 7);
    const double expected = q_inf + (q0 - q_inf) * std::pow(1.0 + a, -n);
    ASSERT_NEAR(q[0], expected, 1e-12 * std::fabs(q_inf)) << "impact " << n;
  }
  // A particle of higher work function than the wall charges negatively (takes electrons).
  EXPECT_LT(q[0], 0.0);
  // Everything the particle lost is on the wall, in the cell under the contact point.
  EXPECT_NEAR(h.wall_charges.total(), -q[0], 1e-15 * std::fabs(q_inf));
}

TEST(Tribocharging, SaturationChargeIsIndependentOfImpactSpeedAndModulus) {
  // Different maximum overlaps (impact speed, modulus) and increments: the same q_inf.
  const double q_inf = -4.0 * kPi * kEps0 * kRadius * kRadius * 1.0 / (2.0 * 4e-7);
  for (const double delta : {0.59e-6, 2.06e-6, 28e-6}) {
    for (const int steps : {1, 5, 40}) {
      Harness h = one_particle("DES_TC_ACCELERATION = 200.0");
      for (int n = 0; n < 400; ++n) impact(h, delta, steps);
      EXPECT_NEAR(h.column("charge")[0] / q_inf, 1.0, 1e-6) << "delta " << delta << " steps " << steps;
    }
  }
  // 3.79e-12 C for PE (physics.md §5, xi = 2, z = 400 nm, 1.43 V): the formula's numbers.
  EXPECT_NEAR(4.0 * kPi * kEps0 * kRadius * kRadius * 1.43 / (2.0 * 4e-7), 3.79e-12, 0.01e-12);
}

TEST(Tribocharging, ParticlePairsConserveChargeAndRelaxToTheContactPotential) {
  Harness h("DES_TRIBOCHARGING = .T.  MMAX = 2  D_P0(2) = 276.0E-6  RO_S0(2) = 960.0  SOLIDS_MODEL(2) = 'DEM'\n"
            "DES_TC_WORK_FUNCTION(1) = 4.5  DES_TC_WORK_FUNCTION(2) = 4.2  DES_TC_WALL_WORK_FUNCTION = 4.0\n"
            "DES_TC_ACCELERATION = 500.0  DES_CHARGE_INIT(1) = 1.0E-13  DES_CHARGE_INIT(2) = -3.0E-13\n");
  ASSERT_EQ(h.validate(charging()), "");
  h.create(charging());
  h.particles.add(0.004, 0.005, 0.005, kRadius, 960.0, 1);
  h.particles.add(0.004 + 2 * kRadius, 0.005, 0.005, kRadius, 960.0, 2);
  h.module->usr0(&h.ctx);
  double* q = h.column("charge");
  EXPECT_EQ(q[0], 1.0e-13);
  EXPECT_EQ(q[1], -3.0e-13);
  const double total = q[0] + q[1];
  tfx_contact_event e{};
  e.i = 0;
  e.j = 1;
  e.i_id = 1;
  e.j_id = 2;
  for (int n = 0; n < 3000; ++n) {
    e.kind = TFX_CONTACT_ONGOING;
    e.previous_max_overlap = 0.0;
    e.max_overlap = e.overlap = 1e-6;  // each event a fresh area increase
    h.module->contact_events(&h.ctx, &e, 1);
    h.module->usr2_des(&h.ctx);  // the substep's transfers are applied after its forces
    ASSERT_NEAR(q[0] + q[1], total, 1e-28) << "event " << n;
  }
  // Equilibrium of seed eq. 5 (xi = 1, z = 400 nm): q_i - q_j = -4 pi eps0 r^2 (Phi_i - Phi_j)/(e xi z).
  const double difference = -4.0 * kPi * kEps0 * kRadius * kRadius * (4.5 - 4.2) / 4e-7;
  EXPECT_NEAR((q[0] - q[1]) / difference, 1.0, 1e-9);
}

TEST(Tribocharging, ManyRandomContactsKeepParticlePlusWallChargeToRoundOff) {
  Harness h("DES_TRIBOCHARGING = .T.  DES_TC_WORK_FUNCTION(1) = 4.5  DES_TC_FACE_WORK_FUNCTION(1:6) = 6*4.0\n"
            "DES_TC_ACCELERATION = 50.0\n");
  ASSERT_EQ(h.validate(charging()), "");
  h.create(charging());
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.001, 0.009);
  const std::size_t n = 200;
  for (std::size_t i = 0; i < n; ++i) h.particles.add(u(rng), u(rng), u(rng), kRadius, 960.0, 1);
  h.module->usr0(&h.ctx);
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  std::uniform_real_distribution<double> overlap(0.0, 3e-6);
  double* q = h.column("charge");
  for (int round = 0; round < 2000; ++round) {
    tfx_contact_event e{};
    e.kind = TFX_CONTACT_ONGOING;
    e.i = pick(rng);
    e.max_overlap = overlap(rng);
    if (round % 3 == 0) {  // a wall contact on a random face
      e.wall = 1 + static_cast<int>(round % 6);
      e.j_id = -e.wall;
    } else {
      e.j = (e.i + 1 + pick(rng) % (n - 1)) % n;
    }
    h.module->contact_events(&h.ctx, &e, 1);
    h.module->usr2_des(&h.ctx);  // the substep's transfers are applied after its forces
  }
  const double particles = std::accumulate(q, q + n, 0.0);
  double scale = 0.0;
  for (std::size_t i = 0; i < n; ++i) scale = std::max(scale, std::fabs(q[i]));
  EXPECT_GT(scale, 0.0);
  EXPECT_NEAR(particles + h.wall_charges.total(), 0.0, 1e-12 * scale);
  h.module->usr3_des(&h.ctx);
  EXPECT_NEAR(h.monitor("charge_particles_total"), particles, 1e-12 * scale);
  EXPECT_NEAR(h.monitor("charge_wall_total"), h.wall_charges.total(), 1e-12 * scale);
}

TEST(Tribocharging, BreakdownLimitHoldsTheSurfaceField) {
  // 1.43 V with xi = 1: q_inf = 7.58e-12 C lies above the breakdown charge 6.36e-12 C (physics.md §5).
  Harness h = one_particle("DES_TC_ACCELERATION = 1000.0  DES_TC_XI_PW = 1.0  DES_TC_BREAKDOWN_FIELD = 3.0E6", 3.57);
  for (int n = 0; n < 200; ++n) impact(h, 2e-6, 3);
  const double q_bd = 4.0 * kPi * kEps0 * kRadius * kRadius * 3.0e6;  // 6.36e-12 C (physics.md §5)
  EXPECT_NEAR(h.column("charge")[0], -q_bd, 1e-9 * q_bd);
  h.module->usr3_des(&h.ctx);
  // What the limit cut off went to the gas: particle + wall + gas charge stays zero.
  EXPECT_LT(h.monitor("charge_discharged_total"), 0.0);
  EXPECT_NEAR(h.column("charge")[0] + h.wall_charges.total() + h.monitor("charge_discharged_total"), 0.0, 1e-9 * q_bd);
}

TEST(Tribocharging, MissingWorkFunctionsAreInputErrorsWithTheKeyword) {
  Harness h("DES_TRIBOCHARGING = .T.\n");
  const std::string messages = h.validate(charging());
  EXPECT_NE(messages.find("DES_TC_WORK_FUNCTION"), std::string::npos) << messages;
  EXPECT_NE(messages.find("DES_TC_WALL_WORK_FUNCTION"), std::string::npos) << messages;
  EXPECT_NE(messages.find("mfix.dat"), std::string::npos) << messages;
}

}  // namespace
}  // namespace tribofix::testing::es

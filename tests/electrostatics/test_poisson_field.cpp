// DIPOLE_POISSON's mesh far field (electrostatics/poisson_field.h) against closed forms, and the
// module's split (short range minus the cloud pair force, plus the mesh) against the pair force.
#include <cmath>

#include "electrostatics/effective_dipole.h"
#include "electrostatics/force_models.h"
#include "electrostatics/module_harness.h"
#include "electrostatics/poisson_field.h"

namespace tribofix::testing::es {
namespace {

constexpr double kK = 1.0 / (4.0 * 3.14159265358979323846 * 8.8541878128e-12);
using electrostatics::PoissonField;

TEST(PoissonField, CloudPairForceTendsToCoulombAndVanishesAtZero) {
  const double sigma = 1e-4;
  EXPECT_NEAR(electrostatics::cloud_pair_force(1e-12, 1e-12, 2e-3, sigma), kK * 1e-24 / 4e-6, 1e-9 * kK * 1e-24 / 4e-6);
  EXPECT_LT(std::fabs(electrostatics::cloud_pair_force(1e-12, 1e-12, 1e-7, sigma)), 1e-3 * kK * 1e-24 / (sigma * sigma));
}

TEST(PoissonField, OpenBoxCloudsInteractAsTheCloudPairForce) {
  PoissonField field;
  const double sigma = 0.3e-3;
  field.configure({{0, 0, 0}, {0.01, 0.01, 0.01}, {67, 67, 67}}, sigma, PoissonField::Boundary::Open, 1e-10);
  const double centre[3] = {0.00503, 0.00497, 0.0051};
  field.add_charge(centre, 1e-12);
  ASSERT_TRUE(field.solve()) << field.iterations();
  for (const double r : {0.3e-3, 0.8e-3, 1.5e-3, 3.0e-3}) {
    const double probe[3] = {centre[0] + r, centre[1], centre[2]};
    double e[3];
    field.cloud_field(probe, e);
    const double expected = electrostatics::cloud_pair_force(1e-12, 1.0, r, sigma);
    EXPECT_NEAR(e[0] / expected, 1.0, 0.015) << "r = " << r;
    EXPECT_NEAR(e[1] / expected, 0.0, 0.005);
  }
  // A cloud exerts (almost) no force on itself: the same weights spread and gather.
  double self[3];
  field.cloud_field(centre, self);
  EXPECT_LT(std::fabs(self[0]), 1e-3 * kK * 1e-12 / (sigma * sigma));
  std::printf("PCG iterations: %d\n", field.iterations());
}

TEST(PoissonField, GroundedWallPullsWithTheImageForce) {
  PoissonField field;
  field.configure({{0, 0, 0}, {0.01, 0.01, 0.01}, {40, 40, 40}}, 0.3e-3, PoissonField::Boundary::Grounded, 1e-10);
  const double s = 1.5e-3, q = 1e-12;
  const double at[3] = {s, 0.005, 0.005};
  field.add_charge(at, q);
  ASSERT_TRUE(field.solve());
  double e[3];
  field.cloud_field(at, e);
  // Images along x between the plates x = 0 and x = L: -q at -s and 2L - s, +q at 2L + s and -2L + s.
  const double L = 0.01;
  const double f = -kK * q * q / (4 * s * s) + kK * q * q / std::pow(2 * (L - s), 2) - kK * q * q / std::pow(2 * L, 2) +
                   kK * q * q / std::pow(2 * L, 2);
  EXPECT_NEAR(q * e[0] / f, 1.0, 0.03);
  EXPECT_LT(q * e[0], 0.0);  // toward the wall
}

// Two particles in a 5 mm open box with DIPOLE_POISSON: the total force is the pair force
// (DES_ES_CUTOFF = 2: a 119 um cloud, the default mesh of half that spacing, 84^3 nodes).
double poisson_pair(double h, double* expected) {
  Harness harness("DES_ES_MODEL = 'DIPOLE_POISSON'  DES_ES_DIELECTRIC(1) = 2.25  DES_ES_INTERVAL = 1  DES_ES_CUTOFF = 2.0\n");
  harness.domain = des::Domain::box({0.0, 0.0, 0.0}, {0.005, 0.005, 0.005});
  EXPECT_EQ(harness.validate(electrostatics::force_model_module_entry()), "");
  harness.create(electrostatics::force_model_module_entry());
  harness.particles.add(0.0025 - 0.5 * h, 0.0025, 0.0025, 138e-6, 960.0, 1);
  harness.particles.add(0.0025 + 0.5 * h, 0.0025, 0.0025, 138e-6, 960.0, 1);
  harness.module->usr0(&harness.ctx);
  harness.column("charge")[0] = 1e-13;
  harness.column("charge")[1] = 3e-13;
  harness.substep();
  *expected = electrostatics::effective_dipole_pair_force(1e-13, 3e-13, 138e-6, 138e-6, 2.25, 2.25, h);
  return harness.column("fx")[1];
}

TEST(PoissonField, ModuleSplitGivesThePairForceInsideAndBeyondTheCutOff) {
  // Within the cut-off (552 um) the short range carries most of the pair, the mesh the clouds'
  // part (resolved at two nodes per cloud width to ~1.5 %); beyond it the mesh carries all.
  for (const auto& [h, tolerance] : {std::pair{450e-6, 0.02}, std::pair{1.5e-3, 0.03}}) {
    double expected = 0.0;
    const double got = poisson_pair(h, &expected);
    EXPECT_NEAR(got / expected, 1.0, tolerance) << "h = " << h;
  }
}

}  // namespace
}  // namespace tribofix::testing::es

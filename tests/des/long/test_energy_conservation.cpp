// Issue 3 validation: energy conservation for e = 1 without friction, drift < 1e-6 relative over
// 10^4 collisions (label "long": about half a minute).
#include <gtest/gtest.h>

#include "des/elastic_box.h"

TEST(EnergyConservation, TenThousandElasticCollisionsDriftBelowOnePpm) {
  // Velocity Verlet at DTSOLID = t_c/2000: the per-collision error O((dt/t_c)^2) is ~1e-7.
  const tribofix::testing::ElasticBoxResult r = tribofix::testing::run_elastic_box(2000.0, 10000);
  EXPECT_GE(r.collisions, 10000);
  EXPECT_LT(r.worst_relative_error, 1e-6);
}

// 64 particles in a closed box without gravity, e = 1, no friction: the kinetic energy between
// collisions against its start value (shared by the fast test and the long validation).
#pragma once

#include <algorithm>
#include <cmath>

#include "des/contact/collision_time.h"
#include "des/dem_solver.h"

namespace tribofix::testing {

struct ElasticBoxResult {
  long collisions = 0;
  double worst_relative_error = 0.0;  // max |KE - KE0| / KE0 at moments without contacts
};

inline ElasticBoxResult run_elastic_box(double dtsolid_factor, long collisions) {
  using namespace tribofix::des;
  class Counter final : public DesHooks {
   public:
    bool call(DesCallPoint, double, double) override { return true; }
    bool wants_contact_events() const override { return true; }
    bool contact_events(std::span<const tfx_contact_event> events) override {
      for (const auto& e : events) begun += e.kind == TFX_CONTACT_BEGIN ? 1 : 0;
      return true;
    }
    long begun = 0;
  };
  ParticleStore store;
  const double r = 0.5e-3;
  int n = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k, ++n) {
        const std::size_t p = store.add(1e-3 + 2.5e-3 * i, 1e-3 + 2.5e-3 * j, 1e-3 + 2.5e-3 * k, r, 1000.0, 1);
        store.real(Real::VX)[p] = std::sin(1.3 * n);
        store.real(Real::VY)[p] = std::cos(2.1 * n);
        store.real(Real::VZ)[p] = std::sin(0.7 * n + 1.0);
      }
  const contact::PairContact pc = contact::make_lsd(200.0, 2.0 / 7.0, 0.5, 1.0, 0.0, 0.0);
  DemSettings settings;
  settings.integrator = Integrator::VelocityVerlet;
  settings.collision_time = contact::lsd_collision_time(pc, 0.5 * store.real(Real::Mass)[0]);
  settings.dtsolid = settings.collision_time / dtsolid_factor;
  settings.skin = 0.4 * r;
  DemSolver dem(std::move(store), Domain::box({0, 0, 0}, {0.01, 0.01, 0.01}), contact::ContactTable(1, {pc}, {pc}),
                settings);
  Counter counter;
  dem.prepare(false);
  const double e0 = dem.kinetic_energy();
  const double step = settings.collision_time / 2.0;
  ElasticBoxResult result;
  double t = 0.0;
  while (counter.begun < collisions) {
    if (!dem.advance(t, step, {0.0, 0.0, 0.0}, counter)) break;
    t += step;
    if (dem.stats().contacts == 0)
      result.worst_relative_error = std::max(result.worst_relative_error, std::fabs(dem.kinetic_energy() - e0) / e0);
  }
  result.collisions = counter.begun;
  return result;
}

}  // namespace tribofix::testing

// The DEM substep loop against analytic solutions: free fall and bounce (MFIX DEM01 physics),
// energy conservation of elastic frictionless collisions, hooks and hard-case detection.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <ostream>

#include "des/contact/collision_time.h"
#include "des/dem_solver.h"
#include "des/elastic_box.h"

using namespace tribofix::des;
namespace contact = tribofix::des::contact;

namespace {

// Counts hook calls; delivers nothing else.
class CountingHooks final : public DesHooks {
 public:
  bool call(DesCallPoint point, double, double) override {
    ++calls[static_cast<int>(point)];
    return true;
  }
  bool wants_contact_events() const override { return want_events; }
  bool contact_events(std::span<const tfx_contact_event> events) override {
    for (const auto& e : events) ++kinds[e.kind];
    return true;
  }
  int calls[4] = {0, 0, 0, 0};
  long kinds[3] = {0, 0, 0};
  bool want_events = false;
};

constexpr double kDiameter = 0.01;
constexpr double kDensity = 2500.0;

DemSolver one_particle_on_a_floor(double height, double restitution, Integrator integrator, double* dt_out) {
  ParticleStore store;
  store.add(0.05, height + 0.5 * kDiameter, 0.05, 0.5 * kDiameter, kDensity, 1);
  const double kn = 1.0e5;
  const contact::PairContact p = contact::make_lsd(kn, 2.0 / 7.0, 0.5, restitution, 0.0, 0.0);
  const contact::ContactTable table(1, {p}, {p});
  const double m = store.real(Real::Mass)[0];
  DemSettings settings;
  settings.integrator = integrator;
  settings.collision_time = contact::lsd_collision_time(p, m);
  // DTSOLID = t_c/100: Euler and AB2 hand the dashpot a velocity half a step old, a first-order
  // error of ~1.3 % in e at e = 0.6 with t_c/50 (MFIX's default factor) and half that here.
  settings.dtsolid = settings.collision_time / 100.0;
  settings.skin = 0.2 * kDiameter;
  *dt_out = settings.dtsolid;
  return DemSolver(std::move(store), Domain::box({0, 0, 0}, {0.1, 1.0, 0.1}), table, settings);
}

}  // namespace

class FreeFallBounce : public ::testing::TestWithParam<std::tuple<Integrator, double>> {};

TEST_P(FreeFallBounce, ReboundHeightMatchesRestitutionSquared) {
  const auto [integrator, e] = GetParam();
  const double h0 = 0.2;  // drop height of the particle's bottom above the floor, m
  double dtsolid = 0.0;
  DemSolver dem = one_particle_on_a_floor(h0, e, integrator, &dtsolid);
  CountingHooks hooks;
  const std::array<double, 3> g{0.0, -9.81, 0.0};
  dem.prepare(false);
  // Fall (t_f = sqrt(2 h0/g)), bounce, rise to the apex (e t_f later) and stop before the
  // second impact (2 e t_f after the first).
  const double t_fall = std::sqrt(2.0 * h0 / 9.81);
  const double t_end = t_fall * (1.0 + 1.5 * e);
  double t = 0.0, apex = 0.0, v_in = 0.0, v_out = 0.0;
  bool bounced = false;
  const double step = 2 * dtsolid;
  while (t < t_end) {
    const double v_before = dem.particles().real(Real::VY)[0];
    ASSERT_TRUE(dem.advance(t, step, g, hooks)) << dem.failure();
    t += step;
    const double y = dem.particles().real(Real::Y)[0] - 0.5 * kDiameter;
    const double vy = dem.particles().real(Real::VY)[0];
    if (!bounced && vy > 0.0) bounced = true;
    if (bounced) apex = std::max(apex, y);
    // Impact and rebound speeds at the moments the bottom of the particle crosses the floor.
    if (v_in == 0.0 && y <= 0.0) v_in = -v_before;
    if (bounced && v_out == 0.0 && y > 0.0) v_out = vy;
  }
  ASSERT_TRUE(bounced);
  const double v_impact = std::sqrt(2.0 * 9.81 * h0);
  EXPECT_NEAR(v_in, v_impact, 0.002 * v_impact);
  // MFIX DEM01: rebound velocity e v_in within 1 %, apex height e^2 h0 within 2 % (it goes as
  // the square of the velocity).
  EXPECT_NEAR(v_out, e * v_in, 0.01 * e * v_in) << "e = " << e;
  EXPECT_NEAR(apex, e * e * h0, 0.02 * e * e * h0) << "e = " << e;
}

INSTANTIATE_TEST_SUITE_P(Dem01, FreeFallBounce,
                         ::testing::Combine(::testing::Values(Integrator::Euler, Integrator::AdamsBashforth,
                                                              Integrator::VelocityVerlet),
                                            ::testing::Values(1.0, 0.9, 0.8, 0.7, 0.6)));

TEST(DemSolver, CallsDesHooksAtMfixPoints) {
  double dtsolid = 0.0;
  DemSolver dem = one_particle_on_a_floor(0.1, 0.9, Integrator::Euler, &dtsolid);
  CountingHooks hooks;
  dem.prepare(false);
  ASSERT_TRUE(dem.advance(0.0, 10.5 * dtsolid, {0.0, -9.81, 0.0}, hooks));
  EXPECT_EQ(hooks.calls[0], 1);   // usr0_des once per fluid step
  EXPECT_EQ(hooks.calls[1], 11);  // usr1_des every substep: ceil(10.5)
  EXPECT_EQ(hooks.calls[2], 11);  // usr2_des every substep
  EXPECT_EQ(hooks.calls[3], 1);   // usr3_des once
}

TEST(DemSolver, ContactEventsBeginOngoingEnd) {
  double dtsolid = 0.0;
  DemSolver dem = one_particle_on_a_floor(0.01, 0.9, Integrator::VelocityVerlet, &dtsolid);
  CountingHooks hooks;
  hooks.want_events = true;
  dem.prepare(false);
  double t = 0.0;
  for (int k = 0; k < 2000 && hooks.kinds[TFX_CONTACT_END] == 0; ++k, t += 10 * dtsolid)
    ASSERT_TRUE(dem.advance(t, 10 * dtsolid, {0.0, -9.81, 0.0}, hooks));
  EXPECT_EQ(hooks.kinds[TFX_CONTACT_BEGIN], 1);
  EXPECT_EQ(hooks.kinds[TFX_CONTACT_END], 1);
  EXPECT_GE(hooks.kinds[TFX_CONTACT_ONGOING], 20);  // ~50 substeps of contact at DTSOLID = t_c/50
}

TEST(DemSolver, ElasticFrictionlessCollisionsConserveEnergy) {
  // At DTSOLID = t_c/50 each collision gives back its energy to O((dt/t_c)^2): a bounded error,
  // no drift. The 1e-6 over 10^4 collisions of issue 3 needs t_c/2000: tests/des/long.
  const tribofix::testing::ElasticBoxResult r = tribofix::testing::run_elastic_box(50.0, 2000);
  EXPECT_GE(r.collisions, 2000);
  EXPECT_LT(r.worst_relative_error, 1e-3);
}

TEST(DemSolver, NanStopsTheRunWithTheParticleId) {
  double dtsolid = 0.0;
  DemSolver dem = one_particle_on_a_floor(0.1, 0.9, Integrator::Euler, &dtsolid);
  dem.prepare(false);
  dem.particles().real(Real::VX)[0] = std::nan("");
  CountingHooks hooks;
  EXPECT_FALSE(dem.advance(0.0, dtsolid, {0.0, -9.81, 0.0}, hooks));
  EXPECT_NE(dem.failure().find("particle 1 has a non-finite"), std::string::npos) << dem.failure();
}

TEST(DemSolver, TooLargeTimeStepIsCaughtByTheOverlapLimits) {
  // Two particles meeting head on with DTSOLID = twice the collision time (100x too large): one
  // substep takes them from apart to far into each other, and the run stops.
  ParticleStore store;
  // 5 mm apart, closing at 2 m/s, DTSOLID = 5 ms: after one substep the centres are 5 mm
  // apart, i.e. 100 % of a radius into each other.
  store.add(0.0425, 0.5, 0.05, 0.005, kDensity, 1);
  store.add(0.0575, 0.5, 0.05, 0.005, kDensity, 1);
  store.real(Real::VX)[0] = 1.0;
  store.real(Real::VX)[1] = -1.0;
  const contact::PairContact p = contact::make_lsd(1.0e3, 2.0 / 7.0, 0.5, 0.9, 0.0, 0.0);
  DemSettings settings;
  settings.collision_time = contact::lsd_collision_time(p, 0.5 * store.real(Real::Mass)[0]);
  settings.dtsolid = 0.005;
  settings.skin = 0.002;
  DemSolver dem(std::move(store), Domain::box({0, 0, 0}, {0.1, 1.0, 0.1}), contact::ContactTable(1, {p}, {p}), settings);
  dem.prepare(false);
  CountingHooks hooks;
  bool stopped = false;
  for (int k = 0; k < 5 && !stopped; ++k)
    stopped = !dem.advance(k * settings.dtsolid, settings.dtsolid, {0, 0, 0}, hooks);
  ASSERT_TRUE(stopped);
  EXPECT_NE(dem.failure().find("above the 50% at which the run stops"), std::string::npos) << dem.failure();
  EXPECT_NE(dem.failure().find("recommended DTSOLID"), std::string::npos) << dem.failure();
}

TEST(DemSolver, ModeratelyLargeTimeStepWarnsWithTheRecommendedDtsolid) {
  ParticleStore store;
  store.add(0.04, 0.5, 0.05, 0.005, kDensity, 1);
  store.add(0.0505, 0.5, 0.05, 0.005, kDensity, 1);
  store.real(Real::VX)[0] = 1.0;
  const contact::PairContact p = contact::make_lsd(1.0e3, 2.0 / 7.0, 0.5, 0.9, 0.0, 0.0);
  DemSettings settings;
  settings.collision_time = contact::lsd_collision_time(p, 0.5 * store.real(Real::Mass)[0]);
  settings.dtsolid = settings.collision_time / 50.0;
  settings.skin = 0.002;
  DemSolver dem(std::move(store), Domain::box({0, 0, 0}, {0.1, 1.0, 0.1}), contact::ContactTable(1, {p}, {p}), settings);
  dem.prepare(false);
  CountingHooks hooks;
  std::vector<std::string> warnings;
  for (int k = 0; k < 20; ++k) {
    ASSERT_TRUE(dem.advance(k * 10 * settings.dtsolid, 10 * settings.dtsolid, {0, 0, 0}, hooks)) << dem.failure();
    for (auto& w : dem.take_warnings()) warnings.push_back(w);
  }
  // A soft contact at 1 m/s: the overlap reaches ~16 % of the radius (a warning, no stop).
  ASSERT_FALSE(warnings.empty());
  EXPECT_NE(warnings[0].find("recommended DTSOLID"), std::string::npos) << warnings[0];
}

TEST(DemSolver, EscapesAreCountedAndRemoved) {
  ParticleStore store;
  store.add(0.05, 0.5, 0.05, 0.005, kDensity, 1);
  store.add(0.05, 0.5, 0.02, 0.005, kDensity, 1);
  store.real(Real::VX)[0] = 1000.0;  // leaves through x+ in one step: no walls
  const contact::PairContact p = contact::make_lsd(1.0e4, 2.0 / 7.0, 0.5, 0.9, 0.0, 0.0);
  DemSettings settings;
  settings.dtsolid = 1e-4;
  settings.skin = 0.002;
  DemSolver dem(std::move(store), Domain::box({0, 0, 0}, {0.1, 1.0, 0.1}, false), contact::ContactTable(1, {p}, {p}),
                settings);
  dem.prepare(false);
  CountingHooks hooks;
  ASSERT_TRUE(dem.advance(0.0, 1e-3, {0, 0, 0}, hooks));
  EXPECT_EQ(dem.stats().escapes, 1);
  EXPECT_EQ(dem.particles().size(), 1u);
  EXPECT_EQ(dem.particles().integer(Int::Id)[0], 2);
  const auto warnings = dem.take_warnings();
  ASSERT_FALSE(warnings.empty());
  EXPECT_NE(warnings[0].find("particle 1 left the domain"), std::string::npos);
}

// ---- the fused step (integration inside the force sweep) against the plain one ----

namespace {

// Hooks that do nothing: idle ones say so (the solver then fuses), busy ones do not, and the
// event ones also ask for contact events (the solver then keeps MFIX's separate passes).
class QuietHooks final : public DesHooks {
 public:
  enum class Mode { Idle, Busy, Events };
  explicit QuietHooks(Mode mode) : mode_(mode) {}
  bool call(DesCallPoint, double, double) override { return true; }
  bool wants_contact_events() const override { return mode_ == Mode::Events; }
  bool contact_events(std::span<const tfx_contact_event> events) override {
    delivered += static_cast<long>(events.size());
    return true;
  }
  bool acts_at(DesCallPoint) const override { return mode_ != Mode::Idle; }
  long delivered = 0;

 private:
  Mode mode_;
};

struct BedCase {
  Integrator integrator;
  bool hertz;
  int phases;
};

std::ostream& operator<<(std::ostream& os, const BedCase& c) {
  const char* names[] = {"Euler", "AB2", "Verlet"};
  return os << names[static_cast<int>(c.integrator)] << (c.hertz ? " Hertz " : " LSD ") << c.phases << " phase(s)";
}

// A jittered, slightly compressed lattice of 1000 spheres (two sizes with two phases) thrown
// around in a walled box with friction and rolling resistance: rebuilds, re-sorts (every
// rebuild), wall contacts on every face, contacts beginning and ending, across blocks.
DemSolver make_bed(const BedCase& c) {
  ParticleStore store;
  const double r = 0.5e-3, a = 0.999 * 2.0 * r;
  unsigned seed = 12345u;
  auto uniform = [&seed] {  // small LCG: the same bed on every platform
    seed = seed * 1664525u + 1013904223u;
    return static_cast<double>(seed >> 8) / 16777216.0 - 0.5;
  };
  for (int k = 0; k < 10; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 10; ++i) {
        const int phase = c.phases == 2 && (i + j + k) % 3 == 0 ? 2 : 1;
        const double radius = phase == 2 ? 0.9 * r : r;
        const std::size_t p = store.add(r + a * i + 0.01 * r * uniform(), r + a * j + 0.01 * r * uniform(),
                                        r + a * k + 0.01 * r * uniform(), radius, kDensity, phase);
        store.real(Real::VX)[p] = 0.3 * uniform();
        store.real(Real::VY)[p] = 0.3 * uniform();
        store.real(Real::VZ)[p] = 0.3 * uniform();
        store.real(Real::WZ)[p] = 50.0 * uniform();
      }
  auto law = [&](double e) {
    return c.hertz ? contact::make_hertz(1e7, 0.3, 1e7, 0.3, e, 0.8, 0.5, 0.02)
                   : contact::make_lsd(2e3, 2.0 / 7.0, 0.5, e, 0.5, 0.02);
  };
  std::vector<contact::PairContact> pairs{law(0.9)}, walls{law(0.8)};
  if (c.phases == 2) {
    pairs = {law(0.9), law(0.85), law(0.7)};
    walls = {law(0.8), law(0.75)};
  }
  DemSettings settings;
  settings.integrator = c.integrator;
  settings.collision_time = 1e-5;
  settings.dtsolid = c.hertz ? 2e-7 : 4e-7;
  settings.skin = 0.1 * r;
  settings.sort_interval = 1;
  return DemSolver(std::move(store), Domain::box({0, 0, 0}, {10.2 * a, 10.5 * a, 12.0 * a}),
                   contact::ContactTable(c.phases, pairs, walls), settings);
}

// Every real column (positions, velocities, forces, wall springs, AB2 state) and the pair
// payloads, bit for bit.
void expect_same_bits(DemSolver& a, DemSolver& b) {
  ASSERT_EQ(a.particles().size(), b.particles().size());
  ASSERT_EQ(a.particles().real_column_count(), b.particles().real_column_count());
  const std::size_t n = a.particles().size();
  for (std::size_t c = 0; c < a.particles().real_column_count(); ++c)
    EXPECT_EQ(std::memcmp(a.particles().column(c), b.particles().column(c), n * sizeof(double)), 0)
        << a.particles().real_column_name(c);
  ASSERT_EQ(a.neighbors().pair_count(), b.neighbors().pair_count());
  for (std::size_t h : {a.spring_payload(), a.state_payload()})
    EXPECT_EQ(std::memcmp(a.neighbors().payload(h), b.neighbors().payload(h),
                          a.neighbors().pair_count() * a.neighbors().payload_width(h) * sizeof(double)),
              0);
  EXPECT_EQ(a.stats().contacts, b.stats().contacts);
  EXPECT_EQ(a.stats().max_overlap_ratio, b.stats().max_overlap_ratio);
}

}  // namespace

class FusedStep : public ::testing::TestWithParam<BedCase> {};

TEST_P(FusedStep, GivesTheSameBitsAsSeparatePassesAndAsWithEvents) {
  DemSolver idle = make_bed(GetParam()), busy = make_bed(GetParam()), events = make_bed(GetParam());
  QuietHooks idle_hooks(QuietHooks::Mode::Idle), busy_hooks(QuietHooks::Mode::Busy),
      event_hooks(QuietHooks::Mode::Events);
  idle.prepare(false);
  busy.prepare(false);
  events.prepare(false);
  const double dt = 37.5 * idle.settings().dtsolid;  // the last substep of each advance is shortened
  double t = 0.0;
  for (int k = 0; k < 60; ++k, t += dt) {
    ASSERT_TRUE(idle.advance(t, dt, {0.0, 0.0, -9.81}, idle_hooks)) << idle.failure();
    ASSERT_TRUE(busy.advance(t, dt, {0.0, 0.0, -9.81}, busy_hooks)) << busy.failure();
    ASSERT_TRUE(events.advance(t, dt, {0.0, 0.0, -9.81}, event_hooks)) << events.failure();
  }
  EXPECT_GE(idle.neighbors().stats().sorts, 3);  // the test covers rebuilds with re-sorting
  EXPECT_GT(event_hooks.delivered, 0);
  expect_same_bits(idle, busy);
  expect_same_bits(idle, events);
}

INSTANTIATE_TEST_SUITE_P(
    Integrators, FusedStep,
    ::testing::Values(BedCase{Integrator::Euler, true, 1}, BedCase{Integrator::AdamsBashforth, true, 1},
                      BedCase{Integrator::VelocityVerlet, true, 1}, BedCase{Integrator::Euler, false, 1},
                      BedCase{Integrator::Euler, true, 2}, BedCase{Integrator::VelocityVerlet, false, 2}));

TEST(DemSolver, FusedStepStillReportsNanAndEscapes) {
  double dtsolid = 0.0;
  DemSolver dem = one_particle_on_a_floor(0.1, 0.9, Integrator::Euler, &dtsolid);
  dem.prepare(false);
  dem.particles().real(Real::VX)[0] = std::nan("");
  QuietHooks idle(QuietHooks::Mode::Idle);
  EXPECT_FALSE(dem.advance(0.0, dtsolid, {0.0, -9.81, 0.0}, idle));
  EXPECT_NE(dem.failure().find("particle 1 has a non-finite"), std::string::npos) << dem.failure();

  ParticleStore store;
  store.add(0.05, 0.5, 0.05, 0.005, kDensity, 1);
  store.add(0.05, 0.5, 0.02, 0.005, kDensity, 1);
  store.real(Real::VX)[0] = 1000.0;
  const contact::PairContact p = contact::make_lsd(1.0e4, 2.0 / 7.0, 0.5, 0.9, 0.0, 0.0);
  DemSettings settings;
  settings.dtsolid = 1e-4;
  settings.skin = 0.002;
  DemSolver open(std::move(store), Domain::box({0, 0, 0}, {0.1, 1.0, 0.1}, false), contact::ContactTable(1, {p}, {p}),
                 settings);
  open.prepare(false);
  ASSERT_TRUE(open.advance(0.0, 1e-3, {0, 0, 0}, idle));
  EXPECT_EQ(open.stats().escapes, 1);
  ASSERT_EQ(open.particles().size(), 1u);
  EXPECT_EQ(open.particles().integer(Int::Id)[0], 2);
}

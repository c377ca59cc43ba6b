// MFIX DEM03 physics: two particles stacked on the floor, compressed by gravity (and, as DEM03,
// optionally by an extra downward force on the top particle added at usr1_des), damped until at
// rest; the equilibrium overlaps against the analytic ones:
//   wall (bottom particle 1 on the floor):  F_w  = (m1 + m2) g + F_extra
//   pair (top particle 2 on particle 1):    F_pp = m2 g + F_extra
//   LSD:   δ = F / kn
//   Hertz: δ = (F / ((4/3) E* sqrt(R*)))^(2/3), wall: E* from particle 1 and the wall material,
//          R* = r1; pair: E* from the two materials, R* = r1 r2 / (r1 + r2).
// E* is computed here from its definition 1/E* = (1-ν_i²)/E_i + (1-ν_j²)/E_j (not from the
// table), so the test also checks the parameter derivation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "des/contact/collision_time.h"
#include "des/dem_solver.h"

using namespace tribofix::des;
namespace contact = tribofix::des::contact;

namespace {

constexpr double kG = 9.81;

// Adds a downward force on the particle with id 2 (the top one) at usr1_des, as DEM03's usr1_des.
class ExtraForce final : public DesHooks {
 public:
  ExtraForce(DemSolver& dem, double force) : dem_(dem), force_(force) {}
  bool call(DesCallPoint point, double, double) override {
    if (point != DesCallPoint::Usr1 || force_ == 0.0) return true;
    ParticleStore& p = dem_.particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.integer(Int::Id)[i] == 2) p.real(Real::FY)[i] -= force_;
    return true;
  }
  bool wants_contact_events() const override { return false; }
  bool contact_events(std::span<const tfx_contact_event>) override { return true; }

 private:
  DemSolver& dem_;
  double force_;
};

struct Material {
  double young = 0.0, poisson = 0.0;
};

struct StackCase {
  const char* name;
  contact::ContactModel model;
  double r1, rho1, r2, rho2;  // bottom and top particle
  double extra_force;         // N, downward on the top particle, in units of m2 g
  Integrator integrator;
};

std::ostream& operator<<(std::ostream& os, const StackCase& c) { return os << c.name; }

double e_star(const Material& a, const Material& b) {
  return 1.0 / ((1.0 - a.poisson * a.poisson) / a.young + (1.0 - b.poisson * b.poisson) / b.young);
}

}  // namespace

class Dem03Stacked : public ::testing::TestWithParam<StackCase> {};

TEST_P(Dem03Stacked, EquilibriumOverlapsMatchTheAnalyticOnes) {
  const StackCase& c = GetParam();
  const double e = 0.3;
  ParticleStore store;
  // Touching each other and the floor at the start, at rest; x and z at mid box, away from the walls.
  store.add(0.05, c.r1, 0.05, c.r1, c.rho1, 1);
  store.add(0.05, 2.0 * c.r1 + c.r2, 0.05, c.r2, c.rho2, 2);
  const double m1 = store.real(Real::Mass)[0], m2 = store.real(Real::Mass)[1];
  const double f_extra = c.extra_force * m2 * kG;
  const double f_wall = (m1 + m2) * kG + f_extra, f_pair = m2 * kG + f_extra;
  const double r_pair = c.r1 * c.r2 / (c.r1 + c.r2);
  const double mu = 0.3;  // friction on, rolling resistance off (it would only add chatter)

  double delta_wall = 0.0, delta_pair = 0.0;
  std::vector<contact::PairContact> pairs, walls;
  if (c.model == contact::ContactModel::LinearSpringDashpot) {
    // Different stiffnesses per pair so that a swapped table entry shows.
    const double kn11 = 2.0e4, kn12 = 1.0e4, kn22 = 3.0e4, kn_w1 = 5.0e4, kn_w2 = 6.0e4;
    pairs = {contact::make_lsd(kn11, 2.0 / 7.0, 0.5, e, mu, 0.0), contact::make_lsd(kn12, 2.0 / 7.0, 0.5, e, mu, 0.0),
             contact::make_lsd(kn22, 2.0 / 7.0, 0.5, e, mu, 0.0)};
    walls = {contact::make_lsd(kn_w1, 2.0 / 7.0, 0.5, e, mu, 0.0), contact::make_lsd(kn_w2, 2.0 / 7.0, 0.5, e, mu, 0.0)};
    delta_wall = f_wall / kn_w1;
    delta_pair = f_pair / kn12;
  } else {
    const Material mat1{1.0e7, 0.30}, mat2{2.0e7, 0.25}, wall{5.0e7, 0.20};
    const auto hertz = [&](const Material& a, const Material& b) {
      return contact::make_hertz(a.young, a.poisson, b.young, b.poisson, e, 0.5, mu, 0.0);
    };
    pairs = {hertz(mat1, mat1), hertz(mat1, mat2), hertz(mat2, mat2)};
    walls = {hertz(mat1, wall), hertz(mat2, wall)};
    const auto hertz_overlap = [](double f, double es, double r_eff) {
      return std::pow(f / (4.0 / 3.0 * es * std::sqrt(r_eff)), 2.0 / 3.0);
    };
    delta_wall = hertz_overlap(f_wall, e_star(mat1, wall), c.r1);
    delta_pair = hertz_overlap(f_pair, e_star(mat1, mat2), r_pair);
  }
  const contact::ContactTable table(2, pairs, walls);

  // DTSOLID from the stiffest contact the stack has, walls included (dem_time_step looks at
  // particle pairs only); Hertz at the speed of the settling (~ g t_c, far below 1 m/s).
  DemSettings settings;
  settings.integrator = c.integrator;
  const auto t_coll = [&](const contact::PairContact& p, double m_eff, double r_eff) {
    return contact::collision_time(p, m_eff, r_eff, 0.05);
  };
  settings.collision_time = std::min(
      {t_coll(table.pair(1, 2), m1 * m2 / (m1 + m2), r_pair), t_coll(table.wall(1), m1, c.r1)});
  settings.dtsolid = settings.collision_time / 50.0;
  settings.skin = 0.2 * std::min(c.r1, c.r2);
  DemSolver dem(std::move(store), Domain::box({0, 0, 0}, {0.1, 0.1, 0.1}), table, settings);
  ExtraForce hooks(dem, f_extra);
  dem.prepare(false);

  // Advance in chunks of 100 substeps until at rest: kinetic energy below 1e-14 of the elastic
  // energy scale F δ of the contacts (a 1e-7 relative velocity), with a generous cap.
  const double energy_scale = f_wall * delta_wall;
  const double chunk = 100.0 * settings.dtsolid;
  double t = 0.0;
  long chunks = 0;
  for (; chunks < 2000; ++chunks, t += chunk) {
    ASSERT_TRUE(dem.advance(t, chunk, {0.0, -kG, 0.0}, hooks)) << dem.failure();
    if (chunks > 10 && dem.kinetic_energy() < 1e-14 * energy_scale) break;
  }
  ASSERT_LT(chunks, 2000) << "not at rest: KE = " << dem.kinetic_energy() << " J";

  const ParticleStore& p = dem.particles();
  const std::size_t bottom = p.integer(Int::Id)[0] == 1 ? 0 : 1, top = 1 - bottom;
  const double y1 = p.real(Real::Y)[bottom], y2 = p.real(Real::Y)[top];
  const double wall_overlap = c.r1 - y1;
  const double pair_overlap = c.r1 + c.r2 - (y2 - y1);
  const double err_wall = std::fabs(wall_overlap - delta_wall) / delta_wall;
  const double err_pair = std::fabs(pair_overlap - delta_pair) / delta_pair;
  // MFIX DEM03: the overlaps within 1 % (at rest the balance is exact; what is left is the decay).
  EXPECT_LT(err_wall, 0.01) << "wall overlap " << wall_overlap << " m, analytic " << delta_wall << " m";
  EXPECT_LT(err_pair, 0.01) << "pair overlap " << pair_overlap << " m, analytic " << delta_pair << " m";
  // Still stacked: nothing sideways (no tangential force without tangential motion).
  EXPECT_NEAR(p.real(Real::X)[top], 0.05, 1e-12);
  EXPECT_NEAR(p.real(Real::X)[bottom], 0.05, 1e-12);
  EXPECT_EQ(dem.stats().contacts, 2u);
  std::printf("[ DEM03 %s ] %ld substeps: wall overlap %.6e m (rel. error %.2e), pair %.6e m (rel. error %.2e)\n",
              c.name, dem.stats().substeps, wall_overlap, err_wall, pair_overlap, err_pair);
}

INSTANTIATE_TEST_SUITE_P(
    Dem03, Dem03Stacked,
    ::testing::Values(
        StackCase{"LsdEqual", contact::ContactModel::LinearSpringDashpot, 5e-3, 2500.0, 5e-3, 2500.0, 0.0,
                  Integrator::Euler},
        StackCase{"LsdUnequal", contact::ContactModel::LinearSpringDashpot, 5e-3, 2500.0, 3e-3, 7800.0, 0.0,
                  Integrator::AdamsBashforth},
        StackCase{"LsdUnequalExtraForce", contact::ContactModel::LinearSpringDashpot, 4e-3, 1000.0, 6e-3, 2500.0,
                  10.0, Integrator::VelocityVerlet},
        StackCase{"HertzEqual", contact::ContactModel::Hertz, 5e-3, 2500.0, 5e-3, 2500.0, 0.0,
                  Integrator::VelocityVerlet},
        StackCase{"HertzUnequal", contact::ContactModel::Hertz, 5e-3, 2500.0, 3e-3, 7800.0, 0.0, Integrator::Euler},
        StackCase{"HertzUnequalExtraForce", contact::ContactModel::Hertz, 4e-3, 1000.0, 6e-3, 2500.0, 10.0,
                  Integrator::VelocityVerlet}),
    [](const ::testing::TestParamInfo<StackCase>& param_info) { return std::string(param_info.param.name); });

// Single particle settling in still gas (MFIX DEM06 physics) through a DemSolver run: the
// coupling's drag and pressure-gradient force enter in usr1_des, gravity comes from the DEM and
// buoyancy from the hydrostatic ∇p = ρ_g g. The terminal velocity must match the drag law's own
// analytic value, (ρ_p - ρ_g) g = DgA(v_t) v_t, written out here from the published formulas,
// within 1 % -- for every law, a Stokes case and an intermediate-Re case (PE of physics.md §7).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "des/contact/collision_time.h"
#include "des/coupling/gas_forces.h"
#include "des/dem_solver.h"

using namespace tribofix::des;
using namespace tribofix::des::coupling;
namespace contact = tribofix::des::contact;

namespace {

constexpr double kG = 9.81;

struct Fluid {
  double rho, mu;
};
struct Particle {
  double d, rho;
};

// DgA at ε = 1 from the published formulas (physics.md §7, MFIX drag_gs.f), independent of
// drag_laws.cpp.
double dga_single(DragLaw law, double v, const Fluid& f, const Particle& p) {
  const double re = f.rho * p.d * v / f.mu;
  const double cd_sn = re > 1000 ? 0.44 : 24.0 / re * (1 + 0.15 * std::pow(re, 0.687));
  const double wen_yu = 0.75 * cd_sn * v * f.rho / p.d;
  switch (law) {
    case DragLaw::WenYu:
    case DragLaw::Gidaspow:  // ε > 0.8: Wen-Yu
      return wen_yu;
    case DragLaw::GidaspowBlend: {
      const double psi = std::atan(262.5 * 0.2) / std::numbers::pi + 0.5;
      const double ergun = 1.75 * f.rho * v / p.d;  // 150 φ μ/(ε d^2) vanishes at φ = 0
      return (1 - psi) * ergun + psi * wen_yu;
    }
    case DragLaw::SyamOBrien: {
      // A = B = 1 at ε = 1: V_r = ½(1 - 0.06 Re + sqrt((1 + 0.06 Re)^2)) = 1.
      const double a = 0.63 * std::sqrt(re) + 4.8;
      return 0.75 * f.mu * a * a / (p.d * p.d);
    }
    case DragLaw::Bvk: {
      const double F = 1.0 + 0.413 * re / 24.0 * (1.0 + 8.4 * std::pow(re, -0.343)) / (1.0 + std::pow(re, -0.5));
      return 18.0 * f.mu * F / (p.d * p.d);
    }
    case DragLaw::UserDrag:
      break;
  }
  return 0.0;
}

double analytic_terminal_velocity(DragLaw law, const Fluid& f, const Particle& p) {
  double lo = 1e-9, hi = 100.0;
  for (int i = 0; i < 300; ++i) {
    const double m = std::sqrt(lo * hi);
    (dga_single(law, m, f, p) * m > (p.rho - f.rho) * kG ? hi : lo) = m;
  }
  return std::sqrt(lo * hi);
}

// The lead's wiring in miniature: usr0 -> begin_fluid_step, usr1 -> add_particle_forces,
// usr2 -> end_substep.
class CouplingHooks final : public DesHooks {
 public:
  CouplingHooks(DemSolver& dem, GasParticleCoupling& cpl, GasFields gas, std::vector<double>* vy = nullptr)
      : dem_(dem), cpl_(cpl), gas_(gas), vy_(vy) {}
  bool call(DesCallPoint point, double, double) override {
    if (point == DesCallPoint::Usr0) cpl_.begin_fluid_step(dem_.particles(), gas_);
    if (point == DesCallPoint::Usr1) cpl_.add_particle_forces(dem_.particles(), gas_);
    if (point == DesCallPoint::Usr2) {
      cpl_.end_substep(dem_.particles());
      if (vy_) vy_->push_back(dem_.particles().real(Real::VY)[0]);
    }
    return true;
  }
  bool wants_contact_events() const override { return false; }
  bool contact_events(std::span<const tfx_contact_event>) override { return true; }

 private:
  DemSolver& dem_;
  GasParticleCoupling& cpl_;
  GasFields gas_;
  std::vector<double>* vy_;
};

struct Settled {
  double v_end;       // settling speed at the end, m/s
  double v_before;    // one relaxation time earlier
};

Settled settle(DragLaw law, const Fluid& f, const Particle& p, bool explicitly_coupled, double v_expected) {
  // Relaxation time of the linearised drag: τ ≈ v_t/g (exact in Stokes flow, shorter above).
  const double tau = v_expected / kG;
  const double height = 40.0 * tau * v_expected + 10 * p.d;
  ParticleStore store;
  store.add(0.5 * height, 0.9 * height, 0.5 * height, 0.5 * p.d, p.rho, 1);
  const contact::PairContact lsd = contact::make_lsd(1.0e3, 2.0 / 7.0, 0.5, 0.9, 0.0, 0.0);
  DemSettings ds;
  ds.dtsolid = tau / 40.0;
  ds.collision_time = 1.0;
  ds.skin = 0.2 * p.d;
  DemSolver dem(std::move(store), Domain::box({0, 0, 0}, {height, height, height}), contact::ContactTable(1, {lsd}, {lsd}),
                ds);

  Grid grid;
  grid.cells = {2, 2, 2};
  grid.dx = {0.5 * height, 0.5 * height, 0.5 * height};
  CouplingSettings cs;
  cs.drag.law = law;
  cs.explicitly_coupled = explicitly_coupled;
  GasParticleCoupling cpl(grid, cs);
  cpl.prepare(dem.particles());
  dem.prepare(false);

  const std::size_t n = grid.size();
  // Still gas, ε_g = 1, hydrostatic pressure: ∇p = ρ_g g (g = (0, -9.81, 0)).
  std::vector<double> one, zero, gp_y, rho, mu;
  one.assign(n, 1.0);
  zero.assign(n, 0.0);
  gp_y.assign(n, -f.rho * kG);
  rho.assign(n, f.rho);
  mu.assign(n, f.mu);
  GasFields gas{one, {zero, zero, zero}, {zero, gp_y, zero}, rho, mu};
  CouplingHooks hooks(dem, cpl, gas);
  const std::array<double, 3> g{0.0, -kG, 0.0};
  const double fluid_dt = 10 * ds.dtsolid;  // 10 substeps per fluid step
  const int steps = static_cast<int>(std::ceil(12.0 * tau / fluid_dt));
  Settled out{0.0, 0.0};
  double t = 0.0;
  for (int s = 0; s < steps; ++s, t += fluid_dt) {
    if (s == steps - 4) out.v_before = -dem.particles().real(Real::VY)[0];
    EXPECT_TRUE(dem.advance(t, fluid_dt, g, hooks)) << dem.failure();
  }
  out.v_end = -dem.particles().real(Real::VY)[0];
  return out;
}

}  // namespace

class Settling : public ::testing::TestWithParam<DragLaw> {};

TEST_P(Settling, StokesCaseReachesTheAnalyticTerminalVelocity) {
  // 10 µm, 1000 kg/m^3 in air: Re_t = 0.002.
  const Fluid air{1.2, 1.8e-5};
  const Particle p{10e-6, 1000.0};
  const double vt = analytic_terminal_velocity(GetParam(), air, p);
  const Settled s = settle(GetParam(), air, p, false, vt);
  EXPECT_NEAR(s.v_end, vt, 0.01 * vt) << drag_law_name(GetParam());
  RecordProperty("v_terminal", std::to_string(s.v_end));
  RecordProperty("v_analytic", std::to_string(vt));
  RecordProperty("rel_error", std::to_string(s.v_end / vt - 1.0));
  EXPECT_NEAR(s.v_end, s.v_before, 1e-3 * vt);  // steady
  if (GetParam() == DragLaw::WenYu || GetParam() == DragLaw::Gidaspow || GetParam() == DragLaw::Bvk) {
    const double stokes = (p.rho - air.rho) * kG * p.d * p.d / (18.0 * air.mu);
    EXPECT_NEAR(s.v_end, stokes, 0.01 * stokes);  // Stokes' law itself
  }
}

TEST_P(Settling, IntermediateReynoldsCaseReachesTheAnalyticTerminalVelocity) {
  // The seed's PE (physics.md §7): 276 µm, 960 kg/m^3 in air, Re_t ≈ 19.
  const Fluid air{1.204, 1.81e-5};
  const Particle p{276e-6, 960.0};
  const double vt = analytic_terminal_velocity(GetParam(), air, p);
  const Settled s = settle(GetParam(), air, p, false, vt);
  EXPECT_NEAR(s.v_end, vt, 0.01 * vt) << drag_law_name(GetParam());
  RecordProperty("v_terminal", std::to_string(s.v_end));
  RecordProperty("v_analytic", std::to_string(vt));
  RecordProperty("rel_error", std::to_string(s.v_end / vt - 1.0));
  EXPECT_NEAR(s.v_end, s.v_before, 1e-3 * vt);
  if (GetParam() == DragLaw::WenYu) {
    EXPECT_NEAR(s.v_end, 1.03, 0.01 * 1.03);  // physics.md §7 u_t
  }
}

INSTANTIATE_TEST_SUITE_P(DragTypes, Settling,
                         ::testing::Values(DragLaw::WenYu, DragLaw::Gidaspow, DragLaw::GidaspowBlend,
                                           DragLaw::SyamOBrien, DragLaw::Bvk),
                         [](const ::testing::TestParamInfo<DragLaw>& law) { return std::string(drag_law_name(law.param)); });

TEST(SettlingExplicitCoupling, HoldsTheForceOverTheSubstepsAndReachesTheSameTerminalVelocity) {
  const Fluid air{1.204, 1.81e-5};
  const Particle p{276e-6, 960.0};
  const double vt = analytic_terminal_velocity(DragLaw::WenYu, air, p);
  const Settled s = settle(DragLaw::WenYu, air, p, true, vt);
  EXPECT_NEAR(s.v_end, vt, 0.01 * vt);
}

TEST(SettlingExplicitCoupling, AccelerationIsConstantWithinAFluidStep) {
  // Explicit coupling holds F = F_gp (0 - v0) - V_p ∇p of the step start over the substeps, so v
  // changes by the same amount each substep; the default coupling recomputes the drag with the
  // current v each substep.
  const Fluid air{1.204, 1.81e-5};
  const Particle p{276e-6, 960.0};
  for (bool explicit_coupling : {true, false}) {
    ParticleStore store;
    store.add(0.5, 0.5, 0.5, 0.5 * p.d, p.rho, 1);
    store.real(Real::VY)[0] = -0.5;
    const contact::PairContact lsd = contact::make_lsd(1.0e3, 2.0 / 7.0, 0.5, 0.9, 0.0, 0.0);
    DemSettings ds;
    ds.dtsolid = 2e-3;
    ds.collision_time = 1.0;
    ds.skin = 0.2 * p.d;
    DemSolver dem(std::move(store), Domain::box({0, 0, 0}, {1, 1, 1}), contact::ContactTable(1, {lsd}, {lsd}), ds);
    Grid grid;
    CouplingSettings cs;
    cs.drag.law = DragLaw::WenYu;
    cs.explicitly_coupled = explicit_coupling;
    GasParticleCoupling cpl(grid, cs);
    cpl.prepare(dem.particles());
    dem.prepare(false);
    std::vector<double> one{1.0}, zero{0.0}, gp{-air.rho * kG}, rho{air.rho}, mu{air.mu};
    GasFields gas{one, {zero, zero, zero}, {zero, gp, zero}, rho, mu};
    std::vector<double> v{-0.5};
    CouplingHooks hooks(dem, cpl, gas, &v);
    ASSERT_TRUE(dem.advance(0.0, 3 * ds.dtsolid, {0, -kG, 0}, hooks));  // one fluid step, 3 substeps
    ASSERT_EQ(v.size(), 4u);
    const double d1 = v[1] - v[0], d2 = v[3] - v[2];
    if (explicit_coupling) {
      EXPECT_NEAR(d1, d2, 1e-12) << "held force";
    } else {
      EXPECT_GT(std::abs(d1 - d2), 1e-4) << "recomputed force";
    }
  }
}

TEST(SettlingBuoyancy, PressureGradientForceCancelsGravityForANeutralParticle) {
  // ρ_p = ρ_g: -V_p ∇p = -V_p ρ_g g balances m g exactly; without the pressure force the particle
  // would fall at ~ρ_p g d^2/(18 μ) = 5.4e-3 m/s.
  const Fluid water{1000.0, 1.0e-3};
  const Particle p{100e-6, 1000.0};
  const Settled s = settle(DragLaw::WenYu, water, p, false, 5.4e-3);
  EXPECT_LT(std::abs(s.v_end), 1e-9);
}

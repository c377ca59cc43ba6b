// Issue 3 validation: a pour/settle of 10^4 particles: final packing fraction in the expected
// range, no escapes (label "long").
//
// 10^4 monodisperse spheres (d = 1 mm, 2500 kg/m³) seeded loosely (cubic lattice of pitch 1.2 d,
// randomly displaced, with small random velocities) in a closed box of 20 d x 20 d cross-section
// fall under gravity onto its floor and settle (Hertz-Mindlin, e = 0.5, velocity Verlet,
// DTSOLID = t_c / 50). At rest, the solid fraction is measured in the core of the bed: the middle
// 60 % of the cross-section (4 d from the side walls), from 2 d above the floor to 3 d below the
// bed surface, with the exact volume of the spheres inside that box.
//
// Expected range. Monodisperse spheres deposited under gravity pack between random loose packing
// (~0.55, Onoda & Liniger, PRL 64, 2727 (1990)) and random close packing (~0.64, Scott &
// Kilgour 1969; Bernal); the value falls with the friction coefficient: ~0.63-0.64 without
// friction and ~0.58-0.60 at μ ≈ 0.3 in DEM depositions (Silbert, Ertaş, Grest, Halsey & Levine,
// PRE 65, 031304 (2002); Song, Wang & Makse, Nature 453, 629 (2008), for the μ dependence).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

#include "des/contact/collision_time.h"
#include "des/dem_solver.h"
#include "des/particle_seeding.h"

using namespace tribofix::des;
namespace contact = tribofix::des::contact;

namespace {

constexpr double kD = 1.0e-3;       // m
constexpr double kRho = 2500.0;     // kg/m^3
constexpr double kWidth = 20 * kD;  // box cross-section (x, z), m
constexpr double kG = 9.81;

class NoHooks final : public DesHooks {
 public:
  bool call(DesCallPoint, double, double) override { return true; }
  bool wants_contact_events() const override { return false; }
  bool contact_events(std::span<const tfx_contact_event>) override { return true; }
};

struct Box {
  double lo[3], hi[3];
};

// Volume of the sphere (centre c, radius r) inside the box: exact when it lies wholly inside or
// outside, else counted on a grid of (2r/48)^3 cells (the spheres cut by the faces).
double sphere_volume_in_box(const double c[3], double r, const Box& b) {
  bool inside = true;
  for (int a = 0; a < 3; ++a) {
    if (c[a] + r <= b.lo[a] || c[a] - r >= b.hi[a]) return 0.0;
    inside = inside && c[a] - r >= b.lo[a] && c[a] + r <= b.hi[a];
  }
  if (inside) return 4.0 / 3.0 * std::numbers::pi * r * r * r;
  constexpr int n = 48;
  const double h = 2.0 * r / n;
  long hits = 0;
  for (int i = 0; i < n; ++i) {
    const double x = c[0] - r + (i + 0.5) * h;
    if (x < b.lo[0] || x > b.hi[0]) continue;
    for (int j = 0; j < n; ++j) {
      const double y = c[1] - r + (j + 0.5) * h;
      if (y < b.lo[1] || y > b.hi[1]) continue;
      for (int k = 0; k < n; ++k) {
        const double z = c[2] - r + (k + 0.5) * h;
        if (z < b.lo[2] || z > b.hi[2]) continue;
        const double dx = x - c[0], dy = y - c[1], dz = z - c[2];
        if (dx * dx + dy * dy + dz * dz <= r * r) ++hits;
      }
    }
  }
  return static_cast<double>(hits) * h * h * h;
}

struct PourResult {
  std::size_t seeded = 0, final_count = 0;
  long escapes = 0;
  double packing = 0.0;             // solid fraction of the core of the bed
  double bed_surface = 0.0;         // m
  double max_overlap_over_d = 0.0;  // last fluid step
  double ke_peak = 0.0, ke_final = 0.0;
  double simulated = 0.0, seconds = 0.0;
  long substeps = 0;
};

PourResult pour_and_settle(double mu, double mu_r) {
  PourResult out;
  const auto start = std::chrono::steady_clock::now();
  ParticleStore store;
  SeedRegion region;
  region.box.lo = {0.0, 0.0, 0.0};
  region.box.hi = {kWidth, 50 * kD, kWidth};
  SeedPhase phase;
  phase.diameter = kD;
  phase.density = kRho;
  phase.amount = SeedPhase::Amount::Count;
  phase.count = 10000;
  phase.amount_keyword = "IC_DES_NP";
  phase.lattice = Lattice::Cubic;
  phase.spacing = 0.2;  // pitch 1.2 d: solid fraction 0.30
  phase.rand = 1.0;     // displaced by up to half a gap along each axis
  region.phases.push_back(phase);
  tribofix::input::Diagnostics diagnostics;
  const std::vector<SeedRegion> regions{region};
  out.seeded = seed_regions(regions, store, diagnostics);
  EXPECT_EQ(out.seeded, 10000u) << "seeding failed";
  // Small random velocities so that the lattice does not come down as columns.
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> velocity(-0.1, 0.1);
  for (Real v : {Real::VX, Real::VY, Real::VZ})
    for (std::size_t i = 0; i < store.size(); ++i) store.real(v)[i] = velocity(rng);

  // Soft enough for a few minutes on one core, stiff enough for overlaps below 1 % of d at rest
  // under ~20 d of bed (E/ρ sets both: DTSOLID ∝ (ρ/E)^(2/5), static overlap ∝ (ρ g H/E)^(2/3)).
  const double young = 1.0e7, poisson = 0.3;
  const contact::PairContact pc = contact::make_hertz(young, poisson, young, poisson, 0.5, 0.5, mu, mu_r);
  const contact::ContactTable table(1, {pc}, {pc});
  const double diameters[] = {kD}, densities[] = {kRho};
  const contact::DemTimeStep step = contact::dem_time_step(table, diameters, densities, std::nullopt, 50.0);
  DemSettings settings;
  settings.integrator = Integrator::VelocityVerlet;
  settings.dtsolid = step.dtsolid;
  settings.collision_time = step.collision_time;
  settings.skin = 0.2 * kD;  // DES_NEIGHBOR_SKIN default
  DemSolver dem(std::move(store), Domain::box({0, 0, 0}, {kWidth, 60 * kD, kWidth}), table, settings);
  NoHooks hooks;
  dem.prepare(false);

  // Fluid steps of 1 ms until the kinetic energy is 1e-7 of its peak (at least 0.15 s: the pour
  // takes ~0.1 s), at most 0.3 s. (It falls by ~x3 per 20 ms of settling here: 1e-9 would take
  // minutes more.)
  const double dt = 1.0e-3;
  double t = 0.0;
  for (int k = 0; k < 300; ++k, t += dt) {
    if (!dem.advance(t, dt, {0.0, -kG, 0.0}, hooks)) {
      ADD_FAILURE() << dem.failure();
      break;
    }
    (void)dem.take_warnings();
    const double ke = dem.kinetic_energy();
    out.ke_peak = std::max(out.ke_peak, ke);
    out.ke_final = ke;
    if ((k + 1) % 20 == 0)
      std::fprintf(stderr, "  t = %.3f s: KE %.3e J (peak %.3e), %ld substeps, %.1f s wall\n", t + dt, ke, out.ke_peak,
                   dem.stats().substeps,
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    if (t > 0.15 && ke < 1e-7 * out.ke_peak) break;
  }
  out.simulated = t + dt;
  out.substeps = dem.stats().substeps;
  out.escapes = dem.stats().escapes;
  out.max_overlap_over_d = 0.5 * dem.stats().max_overlap_ratio;  // overlap / radius -> / diameter

  const ParticleStore& p = dem.particles();
  out.final_count = p.size();
  const double* x = p.real(Real::X);
  const double* y = p.real(Real::Y);
  const double* z = p.real(Real::Z);
  const double* r = p.real(Real::Radius);
  // Bed surface: the median over 5 x 5 columns of the cross-section of the highest particle top.
  constexpr int bins = 5;
  std::vector<double> tops(bins * bins, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int bx = std::clamp(static_cast<int>(x[i] / kWidth * bins), 0, bins - 1);
    const int bz = std::clamp(static_cast<int>(z[i] / kWidth * bins), 0, bins - 1);
    double& top = tops[static_cast<std::size_t>(bx * bins + bz)];
    top = std::max(top, y[i] + r[i]);
  }
  std::nth_element(tops.begin(), tops.begin() + tops.size() / 2, tops.end());
  out.bed_surface = tops[tops.size() / 2];
  const Box core{{0.2 * kWidth, 2 * kD, 0.2 * kWidth}, {0.8 * kWidth, out.bed_surface - 3 * kD, 0.8 * kWidth}};
  double solid = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double c[3] = {x[i], y[i], z[i]};
    solid += sphere_volume_in_box(c, r[i], core);
  }
  const double volume = (core.hi[0] - core.lo[0]) * (core.hi[1] - core.lo[1]) * (core.hi[2] - core.lo[2]);
  out.packing = solid / volume;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "[ pour mu=%.2f mu_r=%.3f ] %zu particles, DTSOLID %.3e s, %.3f s simulated in %ld substeps, %.1f s wall; "
      "KE peak %.3e J, final %.3e J; bed surface %.2f d; packing %.4f; max overlap/d %.3e; escapes %ld\n",
      mu, mu_r, out.final_count, settings.dtsolid, out.simulated, out.substeps, out.seconds, out.ke_peak, out.ke_final,
      out.bed_surface / kD, out.packing, out.max_overlap_over_d, out.escapes);
  return out;
}

// rest: the kinetic energy left as a fraction of its peak. A frictionless bed loses energy only
// through normal damping and keeps creeping longer (measured: 3.4e-5 of the peak after 0.3 s,
// against 4e-8 with friction), so it gets a looser bound.
void expect_settled(const PourResult& r, double rest = 1e-6) {
  EXPECT_EQ(r.escapes, 0);
  EXPECT_EQ(r.final_count, r.seeded);
  EXPECT_LT(r.ke_final, rest * r.ke_peak) << "the bed is not at rest";
  EXPECT_LT(r.max_overlap_over_d, 0.01);
  EXPECT_GT(r.bed_surface, 15 * kD);  // ~22 d of bed at φ ~ 0.6
}

}  // namespace

TEST(PourSettle, FrictionalBedPacksBetweenRandomLooseAndRandomClose) {
  const PourResult r = pour_and_settle(0.3, 0.01);
  expect_settled(r);
  EXPECT_GE(r.packing, 0.55);
  EXPECT_LE(r.packing, 0.64);
}

TEST(PourSettle, FrictionlessBedIsDenser) {
  const PourResult r = pour_and_settle(0.0, 0.0);
  expect_settled(r, 1e-4);
  EXPECT_GE(r.packing, 0.62);
  EXPECT_LE(r.packing, 0.655);
}

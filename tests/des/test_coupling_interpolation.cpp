// Particle <-> grid transfers of des/coupling/interpolation.h: weights, conservative deposition,
// GARG_2012 exactness for linear fields, SQUARE_DPVM cap weights and wall folding, ε_g with
// DES_EPG_CLIP and the overpacked-cell report, and the gas momentum exchange of gas_forces.h.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <numeric>
#include <vector>

#include "des/coupling/gas_forces.h"
#include "des/coupling/interpolation.h"

using namespace tribofix::des;
using namespace tribofix::des::coupling;

namespace {

Grid grid3d() {
  Grid g;
  g.lo = {-0.1, 0.0, 0.2};
  g.dx = {0.01, 0.02, 0.015};
  g.cells = {6, 5, 4};
  return g;
}

struct Points {
  std::vector<double> x, y, z;
  std::size_t size() const { return x.size(); }
};

// Deterministic pseudo-random points over the whole grid (walls included).
Points scatter(const Grid& g, std::size_t n, std::uint64_t seed = 12345) {
  Points p;
  auto next = [&] {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(seed >> 11) / 9007199254740992.0;
  };
  for (std::size_t i = 0; i < n; ++i) {
    p.x.push_back(g.lo[0] + next() * g.cells[0] * g.dx[0]);
    p.y.push_back(g.lo[1] + next() * g.cells[1] * g.dx[1]);
    p.z.push_back(g.lo[2] + next() * g.cells[2] * g.dx[2]);
  }
  return p;
}

InterpolationSettings settings(InterpScheme scheme, double width = 0.0) {
  InterpolationSettings s;
  s.scheme = scheme;
  s.interp_on = s.interp_mean_fields = true;
  s.width = width;
  return s;
}

}  // namespace

TEST(CouplingGrid, CellOfClampsAndIndexRoundTrips) {
  const Grid g = grid3d();
  EXPECT_EQ(g.cell_of(-0.1 + 0.035, 0.05, 0.2 + 0.001), (std::array<int, 3>{3, 2, 0}));
  EXPECT_EQ(g.cell_of(-1.0, 5.0, 0.0), (std::array<int, 3>{0, 4, 0}));
  for (std::size_t c = 0; c < g.size(); ++c) {
    const auto ijk = g.ijk(c);
    EXPECT_EQ(g.index(ijk[0], ijk[1], ijk[2]), c);
  }
}

TEST(CouplingInterpolation, WeightsSumToOneAndDepositionConserves) {
  for (const Grid& g : {grid3d(), [] {
         Grid g2 = grid3d();
         g2.cells[2] = 1;  // 2D
         return g2;
       }()}) {
    const Points p = scatter(g, 400);
    std::vector<double> q(p.size());
    for (std::size_t i = 0; i < q.size(); ++i) q[i] = 1e-9 * (1.0 + static_cast<double>(i % 7));
    const double total = std::accumulate(q.begin(), q.end(), 0.0);
    for (const auto& s : {settings(InterpScheme::None), settings(InterpScheme::Garg2012),
                          settings(InterpScheme::SquareDpvm, 0.018)}) {
      ParticleWeights w;
      w.compute(g, s, p.x.data(), p.y.data(), p.z.data(), p.size());
      for (std::size_t i = 0; i < p.size(); ++i) {
        double sum = 0.0;
        for (std::size_t k = 0; k < w.count(i); ++k) {
          EXPECT_GE(w.weights(i)[k], -1e-15);
          EXPECT_LT(w.cells(i)[k], g.size());
          sum += w.weights(i)[k];
        }
        EXPECT_NEAR(sum, 1.0, 1e-14);
      }
      std::vector<double> sums(g.size());
      for (bool stencil : {false, true}) {
        deposit(w, stencil, q.data(), sums);
        EXPECT_NEAR(std::accumulate(sums.begin(), sums.end(), 0.0), total, 1e-14 * total);
      }
    }
  }
}

TEST(CouplingInterpolation, Garg2012ReproducesLinearFieldsAwayFromTheBoundary) {
  const Grid g = grid3d();
  auto f = [](double x, double y, double z) { return 3.0 - 2.0 * x + 5.0 * y + 0.7 * z; };
  std::vector<double> field(g.size());
  for (int k = 0; k < g.cells[2]; ++k)
    for (int j = 0; j < g.cells[1]; ++j)
      for (int i = 0; i < g.cells[0]; ++i) {
        const auto c = g.centre(i, j, k);
        field[g.index(i, j, k)] = f(c[0], c[1], c[2]);
      }
  const Points all = scatter(g, 2000, 7);
  Points inner;
  for (std::size_t i = 0; i < all.size(); ++i) {
    const auto c = g.cell_of(all.x[i], all.y[i], all.z[i]);
    bool interior = true;
    for (int d = 0; d < 3; ++d) interior = interior && c[d] > 0 && c[d] < g.cells[d] - 1;
    if (!interior) continue;
    inner.x.push_back(all.x[i]);
    inner.y.push_back(all.y[i]);
    inner.z.push_back(all.z[i]);
  }
  ASSERT_GT(inner.size(), 50u);
  ParticleWeights garg, none;
  garg.compute(g, settings(InterpScheme::Garg2012), inner.x.data(), inner.y.data(), inner.z.data(), inner.size());
  none.compute(g, settings(InterpScheme::None), inner.x.data(), inner.y.data(), inner.z.data(), inner.size());
  double worst_none = 0.0;
  for (std::size_t i = 0; i < inner.size(); ++i) {
    const double exact = f(inner.x[i], inner.y[i], inner.z[i]);
    EXPECT_NEAR(interpolate(garg, i, true, field.data()), exact, 1e-12);
    worst_none = std::max(worst_none, std::abs(interpolate(none, i, false, field.data()) - exact));
  }
  EXPECT_GT(worst_none, 1e-3);  // the cell value is not exact: the test can tell them apart
}

TEST(CouplingInterpolation, SquareDpvmCapWeightsAndWallFolding) {
  Grid g;
  g.dx = {1.0, 1.0, 1.0};
  g.cells = {3, 3, 3};
  // Width 1 (r = 0.5): a particle 0.1 from the west face of the centre cell puts the cap fraction
  // h^2 (3r - h)/(4 r^3) = 0.16·1.1/0.5 = 0.352 (h = 0.4) into the west cell.
  const double x[2] = {1.1, 0.1}, y[2] = {1.5, 1.5}, z[2] = {1.5, 1.5};
  ParticleWeights w;
  w.compute(g, settings(InterpScheme::SquareDpvm, 1.0), x, y, z, 2);
  std::vector<double> field(g.size(), 0.0);
  field[g.index(0, 1, 1)] = 1.0;
  EXPECT_NEAR(interpolate(w, 0, true, field.data()), 0.352, 1e-12);
  // The same particle next to the domain wall: the west weight folds into its own cell.
  std::vector<double> own(g.size(), 0.0);
  own[g.index(0, 1, 1)] = 1.0;
  EXPECT_NEAR(interpolate(w, 1, true, own.data()), 1.0, 1e-12);
  // At the cell centre with r <= dx/2 everything stays in the cell.
  const double xc = 1.5;
  w.compute(g, settings(InterpScheme::SquareDpvm, 1.0), &xc, y, z, 1);
  EXPECT_EQ(w.count(0), 1u);
}

TEST(CouplingVolumeFraction, ClipAndOverpackedReport) {
  Grid g;
  g.dx = {0.01, 0.01, 0.01};
  g.cells = {4, 4, 4};
  // Three spheres of radius 5 mm in cell (1,2,3): ε_s = 3·(4/3 π r^3)/dx^3 = 1.571.
  const double r = 0.005, vp = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double x[3] = {0.015, 0.015, 0.015}, y[3] = {0.025, 0.025, 0.025}, z[3] = {0.035, 0.035, 0.035};
  const double vol[3] = {vp, vp, vp};
  ParticleWeights w;
  w.compute(g, settings(InterpScheme::None), x, y, z, 3);
  std::vector<double> eps_s(g.size()), eps_g(g.size());
  VolumeFractionReport report;
  volume_fractions(g, w, false, vol, std::nullopt, eps_s, eps_g, report);
  const std::size_t c = g.index(1, 2, 3);
  EXPECT_NEAR(eps_s[c], 3 * vp / 1e-6, 1e-12);
  EXPECT_LE(eps_g[c], 0.0);
  ASSERT_EQ(report.cells.size(), 1u);
  EXPECT_TRUE(report.cells[0].fatal);
  EXPECT_EQ(report.cells[0].cell, c);
  EXPECT_EQ(report.cells[0].ijk, (std::array<int, 3>{1, 2, 3}));
  EXPECT_EQ(report.cells[0].particles, 3u);
  EXPECT_NE(report.message().find("cell (1,2,3)"), std::string::npos) << report.message();
  EXPECT_NE(report.message().find("3 particles"), std::string::npos) << report.message();
  EXPECT_DOUBLE_EQ(eps_g[0], 1.0);
  // DES_EPG_CLIP = 0.4: ε_g floored, reported as clipped, not fatal.
  volume_fractions(g, w, false, vol, 0.4, eps_s, eps_g, report);
  EXPECT_DOUBLE_EQ(eps_g[c], 0.4);
  EXPECT_EQ(report.fatal_count(), 0u);
  EXPECT_EQ(report.clipped_count(), 1u);
  EXPECT_TRUE(report.message().empty());
}

TEST(CouplingGasExchange, ConservesMomentumAndOnewayCutsTheBackReaction) {
  Grid g = grid3d();
  const Points p = scatter(g, 60, 99);
  for (InterpScheme scheme : {InterpScheme::None, InterpScheme::Garg2012, InterpScheme::SquareDpvm}) {
    for (bool oneway : {false, true}) {
      ParticleStore store;
      for (std::size_t i = 0; i < p.size(); ++i) {
        const std::size_t k = store.add(p.x[i], p.y[i], p.z[i], 1e-3, 1000.0, 1);
        store.real(Real::VX)[k] = 0.1 * static_cast<double>(i % 5);
        store.real(Real::VY)[k] = -0.2;
      }
      CouplingSettings s;
      s.interpolation = settings(scheme, 0.018);
      s.drag.law = DragLaw::WenYu;
      s.oneway = oneway;
      GasParticleCoupling cpl(g, s);
      cpl.prepare(store);
      const std::size_t n = g.size();
      std::vector<double> ug(n, 0.3), zero(n, 0.0), rho(n, 1.2), mu(n, 1.8e-5);
      GasFields gas{cpl.eps_g(), {ug, zero, zero}, {zero, zero, zero}, rho, mu};
      GasMomentumExchange ex;
      cpl.gas_exchange(store, gas, ex);
      // Particle forces with the same F_gp.
      cpl.add_particle_forces(store, gas);
      double fp[3] = {0, 0, 0}, fgp_sum = 0.0;
      const double* fgp = store.column(*store.find_column(kFgpColumn));
      for (std::size_t i = 0; i < store.size(); ++i) {
        fp[0] += store.real(Real::FX)[i];
        fp[1] += store.real(Real::FY)[i];
        fgp_sum += fgp[i];
      }
      double gas_force[3] = {0, 0, 0}, fgs_sum = 0.0;
      for (std::size_t c = 0; c < n; ++c) {
        fgs_sum += ex.f_gs[c] * g.cell_volume();
        // force on the gas = (source - f_gs u_g) V
        gas_force[0] += (ex.source[0][c] - ex.f_gs[c] * ug[c]) * g.cell_volume();
        gas_force[1] += (ex.source[1][c] - ex.f_gs[c] * 0.0) * g.cell_volume();
      }
      if (oneway) {
        EXPECT_EQ(fgs_sum, 0.0);
        EXPECT_EQ(gas_force[0], 0.0);
        EXPECT_GT(fgp_sum, 0.0);  // the particles still feel the gas
      } else {
        EXPECT_NEAR(fgs_sum, fgp_sum, 1e-12 * fgp_sum);
        // Uniform gas velocity: action = -reaction.
        EXPECT_NEAR(gas_force[0], -fp[0], 1e-12 * std::abs(fp[0]) + 1e-18);
        EXPECT_NEAR(gas_force[1], -fp[1], 1e-12 * std::abs(fp[1]) + 1e-18);
      }
    }
  }
}

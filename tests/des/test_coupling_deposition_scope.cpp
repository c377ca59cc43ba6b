// The coupling's deposition on several MPI ranks (des::coupling::DepositionScope, docs/parallel.md
// "CFD-DEM on N ranks"), two ranks emulated in one process: each "rank" holds its owned
// particles followed by ghost copies of the other's particles near the cut; only the owned rows
// deposit, and sum_over_ranks adds the other rank's deposit, captured from its own pass. Then
// ε_s, ε_g, f_gs and the drag sources equal the serial deposit over all particles (to round-off:
// the sum order differs) for the three interpolation schemes, and a layout change (a rebuild)
// between the sums re-bins locally without calling the sum.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "des/coupling/gas_forces.h"

using namespace tribofix::des;
using namespace tribofix::des::coupling;

namespace {

struct Seeded {
  double x, y, z, r, vx, vy, vz;
};

// 600 beads of 276 um in a 4 x 6 x 4 mm box, denser at the bottom; the cut is at y = 3 mm.
std::vector<Seeded> seed() {
  std::mt19937_64 random(77);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Seeded> out;
  for (int p = 0; p < 600; ++p) {
    const double y = 0.0002 + 0.0056 * unit(random) * unit(random);
    out.push_back({0.0002 + 0.0036 * unit(random), y, 0.0002 + 0.0036 * unit(random), 138e-6,
                   0.01 * (unit(random) - 0.5), 0.02 * (unit(random) - 0.5), 0.01 * (unit(random) - 0.5)});
  }
  return out;
}

constexpr double kCut = 0.003, kGhostWidth = 0.0012;  // ghosts: within a cell of the cut

void add(ParticleStore& store, const Seeded& s) {
  const std::size_t i = store.add(s.x, s.y, s.z, s.r, 960.0, 1);
  store.real(Real::VX)[i] = s.vx;
  store.real(Real::VY)[i] = s.vy;
  store.real(Real::VZ)[i] = s.vz;
}

// Rank `side` (0: below the cut, 1: above): owned rows first, then ghost copies of the other
// side's particles within kGhostWidth of the cut. owned: the owned count.
ParticleStore rank_store(const std::vector<Seeded>& all, int side, std::size_t& owned) {
  ParticleStore store;
  for (const Seeded& s : all)
    if ((s.y >= kCut) == (side == 1)) add(store, s);
  owned = store.size();
  for (const Seeded& s : all)
    if ((s.y >= kCut) != (side == 1) && std::abs(s.y - kCut) < kGhostWidth) add(store, s);
  return store;
}

Grid bed_grid() {
  Grid g;
  g.lo = {0.0, 0.0, 0.0};
  g.dx = {0.001, 0.001, 0.001};
  g.cells = {4, 6, 4};
  return g;
}

CouplingSettings settings_for(InterpScheme scheme) {
  CouplingSettings s;
  s.drag.law = DragLaw::WenYu;
  s.interpolation.scheme = scheme;
  s.interpolation.interp_on = scheme != InterpScheme::None;
  s.interpolation.interp_mean_fields = scheme != InterpScheme::None;
  s.interpolation.width = 0.0008;
  return s;
}

// Gas at rest with a uniform upward stream: the drag depends on each particle's slip.
struct Gas {
  std::vector<double> zero, up, rho, mu;
  explicit Gas(std::size_t n) : zero(n, 0.0), up(n, 0.1), rho(n, 1.204), mu(n, 1.81e-5) {}
  GasFields fields(std::span<const double> ep_g) const {
    GasFields f;
    f.ep_g = ep_g;
    f.u = {zero, up, zero};
    f.grad_p = {zero, zero, zero};
    f.rho_g = rho;
    f.mu_g = mu;
    return f;
  }
};

struct Deposits {
  std::vector<double> eps_s, eps_g, f_gs;
  std::array<std::vector<double>, 3> source;
};

Deposits serial_deposits(const std::vector<Seeded>& all, InterpScheme scheme) {
  ParticleStore store;
  for (const Seeded& s : all) add(store, s);
  GasParticleCoupling c(bed_grid(), settings_for(scheme));
  c.prepare(store);
  const Gas gas(bed_grid().size());
  GasMomentumExchange ex;
  c.gas_exchange(store, gas.fields(c.eps_g()), ex);
  return {{c.eps_s().begin(), c.eps_s().end()}, {c.eps_g().begin(), c.eps_g().end()}, ex.f_gs, ex.source};
}

class DepositionScopeTest : public ::testing::TestWithParam<InterpScheme> {};

TEST_P(DepositionScopeTest, OwnedRowsSummedOverTheRanksGiveTheSerialDeposit) {
  const std::vector<Seeded> all = seed();
  const Deposits serial = serial_deposits(all, GetParam());
  std::size_t owned[2] = {0, 0};
  ParticleStore stores[2] = {rank_store(all, 0, owned[0]), rank_store(all, 1, owned[1])};
  ASSERT_GT(stores[0].size(), owned[0]);  // both ranks hold ghosts
  ASSERT_GT(stores[1].size(), owned[1]);
  ASSERT_EQ(owned[0] + owned[1], all.size());

  // Rank 1's pass: its sums capture its own deposits (the other rank's part is added in rank 0's).
  std::vector<std::vector<double>> rank1_parts;
  GasParticleCoupling c1(bed_grid(), settings_for(GetParam()));
  c1.set_deposition_scope({[&] { return owned[1]; },
                           [&](std::span<double> v) { rank1_parts.emplace_back(v.begin(), v.end()); }});
  c1.prepare(stores[1]);
  const Gas gas(bed_grid().size());
  GasMomentumExchange ex1;
  c1.gas_exchange(stores[1], gas.fields(serial.eps_g), ex1);
  ASSERT_EQ(rank1_parts.size(), 2u);  // ε_s once, the exchange terms once (4 arrays in one call)
  EXPECT_EQ(rank1_parts[1].size(), 4 * bed_grid().size());

  // Rank 0's pass: its sums add rank 1's captured parts, in rank order (0 + v_0 + v_1).
  std::size_t call = 0;
  GasParticleCoupling c0(bed_grid(), settings_for(GetParam()));
  EXPECT_FALSE(c0.distributed());
  c0.set_deposition_scope({[&] { return owned[0]; }, [&](std::span<double> v) {
                             ASSERT_LT(call, rank1_parts.size());
                             const std::vector<double>& other = rank1_parts[call++];
                             ASSERT_EQ(other.size(), v.size());
                             for (std::size_t c = 0; c < v.size(); ++c) v[c] = (0.0 + v[c]) + other[c];
                           }});
  EXPECT_TRUE(c0.distributed());
  c0.prepare(stores[0]);
  GasMomentumExchange ex0;
  c0.gas_exchange(stores[0], gas.fields(serial.eps_g), ex0);
  EXPECT_EQ(call, 2u);

  const auto near = [](double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(std::abs(a), 1e-300) + 1e-300; };
  int worst = 0;
  for (std::size_t c = 0; c < serial.eps_s.size(); ++c) {
    EXPECT_TRUE(near(serial.eps_s[c], c0.eps_s()[c])) << "eps_s cell " << c << ": " << serial.eps_s[c] << " vs " << c0.eps_s()[c];
    EXPECT_TRUE(near(serial.eps_g[c], c0.eps_g()[c])) << "eps_g cell " << c;
    EXPECT_TRUE(near(serial.f_gs[c], ex0.f_gs[c])) << "f_gs cell " << c;
    for (std::size_t d = 0; d < 3; ++d) EXPECT_TRUE(near(serial.source[d][c], ex0.source[d][c])) << "source " << d << " cell " << c;
    worst += serial.eps_s[c] > 0.0 ? 1 : 0;
  }
  EXPECT_GT(worst, 40);  // most cells hold particles

  // A rebuild permutes the rows (positions unchanged): the forces re-bin locally, no sum.
  // The owned rows stay first (reversed among themselves), the ghosts follow in their order.
  std::vector<std::uint32_t> owned_reversed(stores[0].size());
  for (std::size_t i = 0; i < owned[0]; ++i) owned_reversed[i] = static_cast<std::uint32_t>(owned[0] - 1 - i);
  for (std::size_t i = owned[0]; i < owned_reversed.size(); ++i) owned_reversed[i] = static_cast<std::uint32_t>(i);
  stores[0].permute(owned_reversed);
  double* fz = stores[0].real(Real::FZ);
  std::fill(fz, fz + stores[0].size(), 0.0);
  c0.begin_fluid_step(stores[0], gas.fields(c0.eps_g()));
  c0.add_particle_forces(stores[0], gas.fields(c0.eps_g()));
  EXPECT_EQ(call, 2u);
  // Only the owned rows are coupled: the ghost copies get no gas force (their owners have it).
  EXPECT_EQ(c0.weights().size(), owned[0]);
  std::size_t pushed = 0, ghost_forces = 0;
  for (std::size_t p = 0; p < owned[0]; ++p) pushed += fz[p] != 0.0 ? 1 : 0;
  for (std::size_t p = owned[0]; p < stores[0].size(); ++p) ghost_forces += fz[p] != 0.0 ? 1 : 0;
  EXPECT_EQ(pushed, owned[0]);
  EXPECT_EQ(ghost_forces, 0u);
}

// Without the scope every row deposits: the two ranks' deposits, ghosts included, add up to more
// than the serial deposit in the cells at the cut (what the scope prevents).
TEST(DepositionScope, WithoutItTheGhostRowsWouldDepositToo) {
  const std::vector<Seeded> all = seed();
  const Deposits serial = serial_deposits(all, InterpScheme::None);
  std::vector<double> both(serial.eps_s.size(), 0.0);
  for (int side = 0; side < 2; ++side) {
    std::size_t owned = 0;
    ParticleStore store = rank_store(all, side, owned);
    GasParticleCoupling c(bed_grid(), settings_for(InterpScheme::None));
    c.prepare(store);
    for (std::size_t k = 0; k < both.size(); ++k) both[k] += c.eps_s()[k];
  }
  double excess = 0.0;
  for (std::size_t k = 0; k < both.size(); ++k) excess = std::max(excess, both[k] - serial.eps_s[k]);
  EXPECT_GT(excess, 0.01);
}

INSTANTIATE_TEST_SUITE_P(Schemes, DepositionScopeTest,
                         ::testing::Values(InterpScheme::None, InterpScheme::Garg2012, InterpScheme::SquareDpvm),
                         [](const ::testing::TestParamInfo<InterpScheme>& p) {
                           return std::string(p.param == InterpScheme::None       ? "none"
                                              : p.param == InterpScheme::Garg2012 ? "garg_2012"
                                                                                  : "square_dpvm");
                         });

}  // namespace

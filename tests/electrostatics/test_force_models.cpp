// The DES_ES_MODEL force module against closed forms and the direct sum.
#include <cmath>
#include <random>

#include "electrostatics/effective_dipole.h"
#include "electrostatics/force_models.h"
#include "electrostatics/long_range_field.h"
#include "electrostatics/module_harness.h"

namespace tribofix::testing::es {
namespace {

constexpr double kK = 1.0 / (4.0 * 3.14159265358979323846 * 8.8541878128e-12);
const usr::ModuleEntry& forces() { return electrostatics::force_model_module_entry(); }

// Two particles on the x axis, charges q1, q2, radii r1, r2, centre distance h.
Harness pair_case(const std::string& extra, double q1, double q2, double r1, double r2, double h) {
  Harness harness(extra + "\nDES_CHARGE_INIT(1) = 0.0\n");
  EXPECT_EQ(harness.validate(forces()), "");
  harness.create(forces());
  harness.particles.add(0.003, 0.005, 0.005, r1, 960.0, 1);
  harness.particles.add(0.003 + h, 0.005, 0.005, r2, 960.0, 1);
  harness.module->usr0(&harness.ctx);
  double* q = harness.column("charge");
  q[0] = q1;
  q[1] = q2;
  harness.substep();
  return harness;
}

TEST(EsForces, CoulombPairIsTheClosedFormWithEqualAndOppositeForces) {
  Harness h = pair_case("DES_ES_MODEL = 'COULOMB'", 2e-13, 3e-13, 138e-6, 138e-6, 500e-6);
  const double expected = kK * 2e-13 * 3e-13 / (500e-6 * 500e-6);
  EXPECT_NEAR(h.column("fx")[0], -expected, 1e-12 * expected);  // repulsion pushes 0 to -x
  EXPECT_NEAR(h.column("fx")[1], expected, 1e-12 * expected);
  EXPECT_EQ(h.column("fy")[0], 0.0);
}

TEST(EsForces, CutOffLeavesDistantPairsOut) {
  // h = 3.5 (r1 + r2) > DES_ES_CUTOFF = 3: no force.
  Harness h = pair_case("DES_ES_MODEL = 'COULOMB'", 2e-13, 3e-13, 100e-6, 100e-6, 700e-6);
  EXPECT_EQ(h.column("fx")[0], 0.0);
  Harness all = pair_case("DES_ES_MODEL = 'COULOMB'  DES_ES_PAIRS = 'ALL'", 2e-13, 3e-13, 100e-6, 100e-6, 700e-6);
  EXPECT_NEAR(all.column("fx")[1], kK * 6e-26 / (700e-6 * 700e-6), 1e-12 * kK * 6e-26 / (700e-6 * 700e-6));
}

TEST(EsForces, DipoleSeedFigureOneCaseAttractsBelowTheSignChange) {
  // Seed Fig. 1: r_i = 200 um, r_j = 50 um, 0.5 pC and 5 pC, k = 3; sign change at 224.25 um gap.
  const std::string deck = "DES_ES_MODEL = 'DIPOLE'  DES_ES_DIELECTRIC(1) = 3.0  DES_ES_CUTOFF = 10.0";
  Harness near = pair_case(deck, 0.5e-12, 5e-12, 200e-6, 50e-6, 250e-6 + 200e-6);
  Harness far = pair_case(deck, 0.5e-12, 5e-12, 200e-6, 50e-6, 250e-6 + 250e-6);
  EXPECT_GT(near.column("fx")[0], 0.0);  // attraction: particle 0 pulled toward +x
  EXPECT_LT(far.column("fx")[0], 0.0);   // repulsion
  const double closed = electrostatics::effective_dipole_pair_force(0.5e-12, 5e-12, 200e-6, 50e-6, 3.0, 3.0, 450e-6);
  EXPECT_NEAR(near.column("fx")[1], closed, 1e-12 * std::fabs(closed));
}

TEST(EsForces, NeutralParticleIsAttractedByACharge) {
  Harness h = pair_case("DES_ES_MODEL = 'DIPOLE'  DES_ES_DIELECTRIC(1) = 2.25", 1e-12, 0.0, 138e-6, 138e-6, 300e-6);
  EXPECT_GT(h.column("fx")[0], 0.0);
  EXPECT_LT(h.column("fx")[1], 0.0);
  // Closed form for q_j = 0 (physics.md §2): F = -2 K (1 + 2y) beta_j q_i^2 / (h^2 (1 - 4y)^2).
  const double beta = (1.25 / 3.0) * std::pow(138e-6 / 300e-6, 3);
  const double y = beta * beta;
  const double expected = -2.0 * kK * (1 + 2 * y) * beta * 1e-24 / (300e-6 * 300e-6 * (1 - 4 * y) * (1 - 4 * y));
  EXPECT_NEAR(h.column("fx")[1], expected, 1e-12 * std::fabs(expected));
  EXPECT_NEAR(h.column("fx")[0], -expected, 1e-12 * std::fabs(expected));
  // COULOMB gives nothing for the same pair.
  Harness coulomb = pair_case("DES_ES_MODEL = 'COULOMB'", 1e-12, 0.0, 138e-6, 138e-6, 300e-6);
  EXPECT_EQ(coulomb.column("fx")[1], 0.0);
}

TEST(EsForces, OverlappingParticlesStayFinite) {
  Harness h = pair_case("DES_ES_MODEL = 'DIPOLE'  DES_ES_DIELECTRIC(1) = 12.0", 1e-12, -1e-12, 138e-6, 138e-6, 150e-6);
  EXPECT_TRUE(std::isfinite(h.column("fx")[0]));
  const double contact = electrostatics::effective_dipole_pair_force(1e-12, -1e-12, 138e-6, 138e-6, 12.0, 12.0, 276e-6);
  EXPECT_NEAR(h.column("fx")[1], contact, 1e-12 * std::fabs(contact));  // held at the contact value
}

TEST(EsForces, PoleReachingMaterialIsRefusedAtInput) {
  Harness h("DES_ES_MODEL = 'DIPOLE'  DES_ES_DIELECTRIC(1) = 20.0\n");
  const std::string messages = h.validate(forces());
  EXPECT_NE(messages.find("mfix.dat:6: DES_ES_DIELECTRIC"), std::string::npos) << messages;
  EXPECT_NE(messages.find("pole"), std::string::npos) << messages;
  Harness missing("DES_ES_MODEL = 'DIPOLE'\n");
  EXPECT_NE(missing.validate(forces()).find("DES_ES_DIELECTRIC(1)"), std::string::npos);
}

TEST(EsForces, ShortRangeExclusionNeedsTheOwnCellFarField) {
  Harness cloud("DES_ES_MODEL = 'DIPOLE_LR'  DES_ES_DIELECTRIC(1) = 2.25  DES_ES_LR_EXCLUDE_SR = .T.\n");
  EXPECT_NE(cloud.validate(forces()).find("DES_ES_LR_EXCLUDE_SR"), std::string::npos);
  Harness own("DES_ES_MODEL = 'DIPOLE_LR'  DES_ES_DIELECTRIC(1) = 2.25  DES_ES_LR_EXCLUDE_SR = .T.  "
              "DES_ES_LR_INTERPOLATE = .F.\n");
  EXPECT_EQ(own.validate(forces()), "");
}

TEST(EsForces, ConductingWallImageAttractsWithTheEdmFactor) {
  // One particle 1.1 r above the bottom wall; the other far away and neutral.
  Harness h("DES_ES_MODEL = 'DIPOLE'  DES_ES_DIELECTRIC(1) = 2.25  DES_ES_WALL = 'CONDUCTING'\n");
  ASSERT_EQ(h.validate(forces()), "");
  h.create(forces());
  const double r = 138e-6, s = 1.1 * r, q = 1e-12;
  h.particles.add(0.005, 0.005, s, r, 960.0, 1);
  h.module->usr0(&h.ctx);
  h.column("charge")[0] = q;
  h.substep();
  const double image = electrostatics::effective_dipole_wall_force(q, r, 2.25, s);
  EXPECT_LT(image, -kK * q * q / (4 * s * s));  // stronger than the point image
  EXPECT_NEAR(h.column("fz")[0], image, 1e-12 * std::fabs(image));  // toward the wall (-z)
}

TEST(EsForces, HeldForcesRefreshEveryIntervalAndMonitorsReportThem) {
  Harness h = pair_case("DES_ES_MODEL = 'COULOMB'  DES_ES_INTERVAL = 3", 2e-13, 3e-13, 138e-6, 138e-6, 500e-6);
  const double first = h.column("fx")[0];
  h.column("charge")[1] = 6e-13;  // the partner's charge doubles; the force follows at substep 3
  h.substep();
  EXPECT_EQ(h.column("fx")[0], first);
  h.substep();
  EXPECT_EQ(h.column("fx")[0], first);
  h.substep();
  EXPECT_NEAR(h.column("fx")[0], 2.0 * first, 1e-12 * std::fabs(first));
  h.module->usr3_des(&h.ctx);
  const double weight = h.particles.real(des::Real::Mass)[0] * 9.81;
  EXPECT_NEAR(h.monitor("fes_over_weight_mean"), 2.0 * std::fabs(first) / weight, 1e-9 * std::fabs(first) / weight);
  EXPECT_NEAR(h.monitor("charge_mean"), 4e-13, 1e-25);
}

// Random charged particles in the 10 mm box: the cell field against the direct Coulomb sum.
double cell_field_error(bool centroid, double cutoff, int cells) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 0.01);
  std::normal_distribution<double> charge(1e-13, 5e-14);
  const int n = 2000;
  std::vector<std::array<double, 3>> x(n);
  std::vector<double> q(n);
  electrostatics::CellField field;
  field.configure({{0, 0, 0}, {0.01, 0.01, 0.01}, {cells, cells, cells}}, cutoff, centroid);
  for (int i = 0; i < n; ++i) {
    x[static_cast<std::size_t>(i)] = {u(rng), u(rng), u(rng)};
    q[static_cast<std::size_t>(i)] = charge(rng);
    field.add_charge(x[static_cast<std::size_t>(i)].data(), q[static_cast<std::size_t>(i)]);
    field.mark_target(field.cell_of(x[static_cast<std::size_t>(i)].data()));
  }
  field.compute();
  // Direct sum of the particles outside one's own cell (what the far field stands for).
  double err2 = 0.0, ref2 = 0.0;
  for (int i = 0; i < n; i += 10) {
    const auto& xi = x[static_cast<std::size_t>(i)];
    const std::size_t ci = field.cell_of(xi.data());
    const auto centre = field.cell_centre(ci);
    double e[3] = {0, 0, 0};
    for (int j = 0; j < n; ++j) {
      const auto& xj = x[static_cast<std::size_t>(j)];
      if (field.cell_of(xj.data()) == ci) continue;
      const double d[3] = {centre[0] - xj[0], centre[1] - xj[1], centre[2] - xj[2]};
      const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
      const double s = kK * q[static_cast<std::size_t>(j)] / (r2 * std::sqrt(r2));
      for (int a = 0; a < 3; ++a) e[a] += s * d[a];
    }
    const double* f = field.field(ci);
    for (int a = 0; a < 3; ++a) {
      err2 += (f[a] - e[a]) * (f[a] - e[a]);
      ref2 += e[a] * e[a];
    }
  }
  return std::sqrt(err2 / ref2);
}

TEST(EsCellField, UnitChargeInAFarCellGivesCoulombAtTheCellCentre) {
  electrostatics::CellField field;
  field.configure({{0, 0, 0}, {0.01, 0.01, 0.01}, {10, 10, 10}}, 0.0, false);
  const double source[3] = {0.0085, 0.0055, 0.0045};  // a cell centre
  const double target[3] = {0.0015, 0.0055, 0.0045};
  field.add_charge(source, 1e-12);
  field.mark_target(field.cell_of(target));
  field.compute();
  const double* e = field.field(field.cell_of(target));
  EXPECT_NEAR(e[0], -kK * 1e-12 / (0.007 * 0.007), 1e-12 * kK * 1e-12 / (0.007 * 0.007));
  EXPECT_NEAR(e[1], 0.0, 1e-20);
  // Beyond a 5 mm cut-off it is left out (seed eq. 10).
  field.configure({{0, 0, 0}, {0.01, 0.01, 0.01}, {10, 10, 10}}, 0.005, false);
  field.add_charge(source, 1e-12);
  field.mark_target(field.cell_of(target));
  field.compute();
  EXPECT_EQ(field.field(field.cell_of(target))[0], 0.0);
}

TEST(EsCellField, ErrorAgainstTheDirectSumShrinksWithCentroidsAndFinerCells) {
  const double centre = cell_field_error(false, 0.0, 10);
  const double centroid = cell_field_error(true, 0.0, 10);
  const double truncated = cell_field_error(false, 0.003, 10);
  std::printf("cell field RMS error vs direct sum: centre %.3e, centroid %.3e, centre with 3 mm cut-off %.3e\n", centre,
              centroid, truncated);
  EXPECT_LT(centroid, centre);    // the monopole-at-centroid removes the cell dipole error
  EXPECT_LT(centre, truncated);   // cutting a net-charged bed off is not benign (physics.md §6)
  EXPECT_LT(centroid, 0.2);
}

TEST(EsCellField, CloudInCellHasNoSelfForceAndIsContinuousAcrossCells) {
  electrostatics::CellField field;
  const electrostatics::CellField::Grid grid{{0, 0, 0}, {0.01, 0.01, 0.01}, {10, 10, 10}};
  // A lone charge anywhere: its own field at its position vanishes (odd kernel, same weights).
  for (const double x : {0.0031, 0.0047, 0.00052, 0.0099}) {
    field.configure(grid, 0.0, false, true);
    const double at[3] = {x, 0.0052, 0.0061};
    field.add_charge(at, 1e-12);
    field.mark_all_targets();
    field.compute();
    double e[3];
    field.field_at(at, true, e);
    for (double component : e) EXPECT_NEAR(component, 0.0, 1e-9 * kK * 1e-12 / 1e-6) << "x " << x;
  }
  // A probe moving through a cell boundary next to a fixed far charge: no jump.
  field.configure(grid, 0.0, false, true);
  const double source[3] = {0.0085, 0.0055, 0.0045};
  field.add_charge(source, 1e-12);
  field.mark_all_targets();
  field.compute();
  double before[3], after[3];
  const double left[3] = {0.002 - 1e-9, 0.0055, 0.0045}, right[3] = {0.002 + 1e-9, 0.0055, 0.0045};
  field.field_at(left, true, before);
  field.field_at(right, true, after);
  EXPECT_NEAR(before[0], after[0], 1e-6 * std::fabs(before[0]));
  // The published own-cell field jumps there.
  field.field_at(left, false, before);
  field.field_at(right, false, after);
  EXPECT_GT(std::fabs(before[0] - after[0]), 1e-3 * std::fabs(before[0]));
}

}  // namespace
}  // namespace tribofix::testing::es

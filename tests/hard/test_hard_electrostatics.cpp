// Hard cases of the electrostatics (issue 8 item 3), each with an asserted outcome:
//  - the effective-dipole pole (seed eq. 8): (k_i-1)(k_j-1) >= 144 is refused at input; just
//    below it, at contact and overlapping, the force stays finite, bounded and continuous, and is
//    compared with the exact two-sphere force where the EDM applies;
//  - a neutral particle next to a charged one is attracted with -2K(1+2y) beta_j q_i^2 /
//    (h^2 (1-4y)^2) (physics.md §2), sign and value, in a real run;
//  - an all-neutral bed with the forces on and charging off feels exactly nothing (bit-identical
//    to DES_ES_MODEL = 'NONE'); with charging on, charge grows from zero and particle + wall
//    charge stays zero;
//  - charges so large that F_es/W > 10^3: a warning names the electrostatic force, and the run
//    stops at the substep where a contact passes DES_OVERLAP_ABORT, never continues with
//    particles pressed through the walls.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

#include "electrostatics/effective_dipole.h"
#include "electrostatics/exact/two_sphere.h"
#include "hard/hard_support.h"
#include "support/charging_bed.h"

namespace es = tribofix::electrostatics;
using tribofix::testing::TempDir;
using namespace tribofix::testing::hard;

namespace {

constexpr double kRadius = 200e-6;  // m
constexpr double kK = es::coulomb_constant;

// Two 400 um spheres (phases 1 and 2, same material) in a 5 mm box without gravity, DIPOLE
// evaluated every substep, one fluid step of 1 us unless `more` says otherwise.
std::string pair_case(double k, double q1, double q2, const std::string& more = "") {
  std::ostringstream s;
  s.precision(17);
  s << "RUN_NAME = 'PAIR'\nRUN_TYPE = 'NEW'\nTIME = 0.0  TSTOP = 1.0E-6  DT = 1.0E-6\n"
    << "X_MIN = 0.0  X_MAX = 0.005  Y_MIN = 0.0  Y_MAX = 0.005  Z_MIN = 0.0  Z_MAX = 0.005\n"
    << "RO_G0 = 0.0\nGRAVITY_X = 0.0  GRAVITY_Y = 0.0  GRAVITY_Z = 0.0\n"
    << "MMAX = 2\nSOLIDS_MODEL(1) = 'DEM'  D_P0(1) = 400.0E-6  RO_S0(1) = 960.0\n"
    << "SOLIDS_MODEL(2) = 'DEM'  D_P0(2) = 400.0E-6  RO_S0(2) = 960.0\n"
    << "DES_COLL_MODEL = 'LSD'  KN = 100.0  KN_W = 100.0\n"
    << "DES_EN_INPUT(1:3) = 3*0.9  DES_EN_WALL_INPUT(1:2) = 2*0.9  MEW = 0.0  MEW_W = 0.0\n"
    << "DES_ES_MODEL = 'DIPOLE'  DES_ES_DIELECTRIC(1:2) = 2*" << k << "  DES_ES_INTERVAL = 1  DES_ES_CUTOFF = 6.0\n"
    << "DES_CHARGE_INIT(1) = " << q1 << "  DES_CHARGE_INIT(2) = " << q2 << "\n"
    << more;
  return s.str();
}

// Particle 1 (phase 1) at x1, particle 2 (phase 2) at x2, both at y = z = 2.5 mm.
std::string pair_file(double x1, double x2) {
  std::ostringstream s;
  s.precision(17);
  s << "x,y,z,phase_id,diameter\n"
    << x1 << ",0.0025,0.0025,1,400.0E-6\n"
    << x2 << ",0.0025,0.0025,2,400.0E-6\n";
  return s.str();
}

}  // namespace

// ---- the pole of seed eq. 8 ----

TEST(HardElectrostatics, DielectricTwentyIsRefusedAtInputWithWhatToChange) {
  for (const double k : {20.0, 13.0}) {  // (k-1)^2 = 361 and 144 (the pole exactly at contact)
    const TempDir dir("hard_pole_refused");
    dir.write("mfix.dat", pair_case(k, 1e-12, 1e-12));
    dir.write("particle_input.csv", pair_file(0.002, 0.0025));
    const auto r = run_limited(dir.path(), {"--check"}, 30);
    EXPECT_EQ(r.exit_code, 1) << "k = " << k << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, "DES_ES_DIELECTRIC")) << r.err;
    EXPECT_TRUE(contains(r.err, "reach the pole of the effective dipole force at contact")) << r.err;
    EXPECT_TRUE(contains(r.err, "use COULOMB or lower k")) << r.err;
    EXPECT_TRUE(contains(r.err, "nothing was run")) << r.err;
  }
  // Just below the pole the material is accepted.
  const TempDir dir("hard_pole_accepted");
  dir.write("mfix.dat", pair_case(12.99, 1e-12, 1e-12));
  dir.write("particle_input.csv", pair_file(0.002, 0.0025));
  const auto r = run_limited(dir.path(), {"--check"}, 30);
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST(HardElectrostatics, JustBelowThePoleTheForceIsFiniteBoundedAndHeldInsideOverlaps) {
  // k = 12.99: (k-1)^2 = 143.76 < 144 is accepted, but y reaches 0.2496 at contact, beyond the
  // kernel's guard 0.24: 1/(1-4y)^2 <= 625 instead of ~2e4 (the pole).
  const double k = 12.99, a = kRadius, contact = 2.0 * a, q = 1e-12;
  const double coulomb = kK * q * q / (contact * contact);
  const double bound_factor = 625.0 * (3.0 + 2.0 * (1.0 + 2.0 * 0.24) * 2.0 * 0.49);  // |[..]|/(1-4y)^2, y <= 0.24
  for (const double qj : {q, -q, 0.0, 0.1 * q}) {
    const double at_contact = es::effective_dipole_pair_force(q, qj, a, a, k, k, contact);
    ASSERT_TRUE(std::isfinite(at_contact));
    EXPECT_LE(std::fabs(at_contact), coulomb * bound_factor) << qj;
    // Overlapping spheres (down to coincident centres): held at the contact value.
    for (const double f : {0.999, 0.9, 0.5, 0.1, 0.0})
      EXPECT_EQ(es::effective_dipole_pair_force(q, qj, a, a, k, k, f * contact), at_contact) << f;
    // Continuous through contact and through the guard (y = 0.24 at h = 1.0007 contact).
    for (const double f : {1.0 + 1e-9, 1.0007, 1.00068})
      EXPECT_NEAR(es::effective_dipole_pair_force(q, qj, a, a, k, k, contact * f), at_contact,
                  0.05 * std::fabs(at_contact) + 1e-30)
          << f;
  }
  // Equal like charges: seed eq. 8 is (1+2b^2)/(1+2b)^2 x Coulomb > 0 for every b. The guard
  // scales both betas (y = 0.24, b = 0.49): +0.378 x Coulomb. (Clamping y alone gave -35 x: a
  // strong attraction of the wrong sign, the bug this test found.)
  const double like = es::effective_dipole_pair_force(q, q, a, a, k, k, contact) / coulomb;
  EXPECT_NEAR(like, 1.48 / (1.0 + 2.0 * std::sqrt(0.24)) / (1.0 + 2.0 * std::sqrt(0.24)), 1e-12);
  // Against the exact two-sphere force (physics.md §4), like charges: the EDM approaches it with
  // the gap (measured EDM/exact 0.71 at 1 a, 0.84 at 2 a, 0.945 at 4 a: at this k the dipole
  // model needs a few radii, not the one radius it needs for PE).
  std::printf("k = %.2f, equal like charges, EDM / exact:\n", k);
  const double gaps[] = {0.0, 1.0, 2.0, 4.0}, expected_ratio[] = {0.575, 0.710, 0.841, 0.945};
  for (int g = 0; g < 4; ++g) {
    es::exact::TwoSphereProblem p{a, a, q, q, k, k, contact + gaps[g] * a};
    es::exact::TruncationOptions options;
    options.relative_tolerance = 1e-6;
    const auto exact = es::exact::two_sphere_force(p, options);
    ASSERT_TRUE(exact.converged) << gaps[g];
    const double edm = es::effective_dipole_pair_force(q, q, a, a, k, k, p.h);
    std::printf("  gap %.2f a: EDM %.5e N, exact %.5e N, ratio %.4f\n", gaps[g], edm, exact.force, edm / exact.force);
    EXPECT_GT(exact.force, 0.0);
    EXPECT_NEAR(edm / exact.force, expected_ratio[g], 0.005) << gaps[g];
  }
  // Opposite charges near contact: the EDM stays finite but is far too strong (the input warns
  // for (k-1)^2 > 49): bounded by the guard, and the exact force is finite.
  es::exact::TwoSphereProblem p{a, a, q, -q, k, k, contact * 1.01};
  es::exact::TruncationOptions loose;
  loose.relative_tolerance = 1e-4;
  const auto exact = es::exact::two_sphere_force(p, loose);
  const double edm = es::effective_dipole_pair_force(q, -q, a, a, k, k, p.h);
  std::printf("  gap 0.02 a, opposite: EDM %.5e N, exact %.5e N, ratio %.1f\n", edm, exact.force, edm / exact.force);
  EXPECT_LT(exact.force, 0.0);
  EXPECT_LT(edm, 0.0);
  EXPECT_GT(edm / exact.force, 100.0);
  EXPECT_LT(std::fabs(edm), coulomb * bound_factor);
}

TEST(HardElectrostatics, DielectricsWhereTheEdmIsFarOffTheExactForceWarnAtInput) {
  const TempDir dir("hard_edm_warning");
  dir.write("mfix.dat", pair_case(10.0, 1e-12, 1e-12));
  dir.write("particle_input.csv", pair_file(0.002, 0.0025));
  const auto r = run_limited(dir.path(), {"--check"}, 30);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "(k_i-1)(k_j-1) = 81 > 49")) << r.err;
  EXPECT_TRUE(contains(r.err, "more than twice the exact two-sphere force")) << r.err;
  const TempDir pe("hard_edm_no_warning");
  pe.write("mfix.dat", pair_case(2.25, 1e-12, 1e-12));
  pe.write("particle_input.csv", pair_file(0.002, 0.0025));
  const auto fine = run_limited(pe.path(), {"--check"}, 30);
  EXPECT_EQ(fine.exit_code, 0) << fine.err;
  EXPECT_FALSE(contains(fine.err, "exact two-sphere force")) << fine.err;
}

TEST(HardElectrostatics, OverlappingOppositeChargesJustBelowThePoleStayBounded) {
  // Two oppositely charged spheres with k = 12.99 overlapping by 4 % of the radius (the start
  // allows < 5 %): the guarded EDM pulls them together with ~1.6e4 times their weight (400x the
  // exact force, which the input warns about); the contact law holds them. Outcome: the run
  // goes to its end with every number finite and the overlap bounded below DES_OVERLAP_ABORT.
  const TempDir dir("hard_pole_overlap");
  dir.write("mfix.dat", pair_case(12.99, 5e-12, -5e-12, "TSTOP = 2.0E-3  DT = 1.0E-4\n"));
  dir.write("particle_input.csv", pair_file(0.0025 - 0.5 * (2 * kRadius - 0.04 * kRadius),
                                            0.0025 + 0.5 * (2 * kRadius - 0.04 * kRadius)));
  const auto r = run_limited(dir.path(), {"-l", "WARNING"}, 60);
  ASSERT_NE(r.exit_code, kTimedOut);
  const Columns monitor = read_monitor(dir.path() / "PAIR_monitor.csv");
  ASSERT_FALSE(monitor.empty());
  EXPECT_TRUE(all_finite(monitor));
  double overlap = 0.0, ratio = 0.0;
  for (const double v : monitor.at("max_overlap_over_diameter")) overlap = std::max(overlap, v);
  for (const double v : monitor.at("fes_over_weight_max")) ratio = std::max(ratio, v);
  std::printf("exit %d, max overlap / d %.4f, fes/W max %.4e\n", r.exit_code, overlap, ratio);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(monitor.at("particles").back(), 2.0);
  EXPECT_GT(ratio, 1e3);
  EXPECT_LT(overlap, 0.25);  // < DES_OVERLAP_ABORT = 50 % of the radius
  EXPECT_TRUE(contains(r.err, "more than twice the exact two-sphere force")) << r.err;
  EXPECT_TRUE(contains(r.err, "electrostatic forces reach")) << r.err;
}

// ---- neutral + charged ----

TEST(HardElectrostatics, NeutralParticleIsAttractedByTheChargedOneWithTheZeroChargeSafeForm) {
  const double k = 3.0, q = 1e-12, gap = 50e-6;
  const double x1 = 0.002, x2 = x1 + 2.0 * kRadius + gap;
  const TempDir dir("hard_neutral_pair");
  dir.write("mfix.dat", pair_case(k, q, 0.0));
  dir.write("particle_input.csv", pair_file(x1, x2));
  const auto r = run_limited(dir.path(), {"-l", "WARNING"}, 30);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto fx = read_doubles(dir.path() / "PAIR_RES.h5", "/particles/real/es_sr_fx");
  const auto id = read_doubles(dir.path() / "PAIR_RES.h5", "/particles/real/x");
  ASSERT_EQ(fx.size(), 2u);
  ASSERT_EQ(id.size(), 2u);
  // physics.md §2: F = -2K(1+2y) beta_j q_i^2 / (h^2 (1-4y)^2), beta = ((k-1)/3)(r/h)^3, y = beta^2.
  const double h = x2 - x1, beta = (k - 1.0) / 3.0 * std::pow(kRadius / h, 3), y = beta * beta;
  const double expected = -2.0 * kK * (1.0 + 2.0 * y) * beta * q * q / (h * h * (1.0 - 4.0 * y) * (1.0 - 4.0 * y));
  const std::size_t first = id[0] < id[1] ? 0 : 1, second = 1 - first;
  std::printf("neutral pair: F = %.6e N (expected %.6e N), on the charged %.6e, on the neutral %.6e\n", expected,
              expected, fx[first], fx[second]);
  EXPECT_LT(expected, 0.0);  // attraction
  // The charged particle (lower x) is pulled towards +x, the neutral one towards -x.
  // 1e-8: the held force is that of the last of the step's two substeps, after the pair moved
  // ~1e-13 m closer (F ~ h^-7: 2.5e-9 relative).
  EXPECT_NEAR(fx[first], -expected, 1e-8 * std::fabs(expected));
  EXPECT_NEAR(fx[second], expected, 1e-8 * std::fabs(expected));
  // COULOMB has no polarisation: a neutral particle feels nothing.
  const TempDir coulomb("hard_neutral_coulomb");
  std::string text = pair_case(k, q, 0.0);
  text.replace(text.find("'DIPOLE'"), 8, "'COULOMB'");
  coulomb.write("mfix.dat", text);
  coulomb.write("particle_input.csv", pair_file(x1, x2));
  const auto c = run_limited(coulomb.path(), {"-l", "WARNING"}, 30);
  ASSERT_EQ(c.exit_code, 0) << c.err;
  for (const double f : read_doubles(coulomb.path() / "PAIR_RES.h5", "/particles/real/es_sr_fx")) EXPECT_EQ(f, 0.0);
}

namespace {

// The charging bed without its charging (fixed zero charges) and DIPOLE_LR, or with no model.
std::string neutral_bed(bool forces) {
  std::string text = tribofix::testing::charging_bed("0.006");
  text = text.substr(0, text.find("DES_TRIBOCHARGING"));
  if (forces)
    text += "DES_ES_MODEL = 'DIPOLE_LR'  DES_ES_DIELECTRIC(1) = 2.25  DES_ES_WALL = 'INSULATING'  "
            "DES_ES_WALL_DIELECTRIC = 3.5\nDES_ES_INTERVAL = 1  DES_ES_LR_INTERVAL = 1\n";
  return text + "TSTOP = 0.03\n";
}

}  // namespace

TEST(HardElectrostatics, AllNeutralBedWithChargingOffFeelsExactlyNothing) {
  const TempDir none("hard_neutral_none"), dipole("hard_neutral_dipole");
  none.write("mfix.dat", neutral_bed(false));
  dipole.write("mfix.dat", neutral_bed(true));
  // The runs' own CPU time (children's user + system), not the wall clock of a shared machine.
  const auto children_cpu = [] {
    rusage usage{};
    getrusage(RUSAGE_CHILDREN, &usage);
    return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
           1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  };
  double seconds[2] = {0.0, 0.0};
  int k = 0;
  for (const TempDir* dir : {&none, &dipole}) {
    const double start = children_cpu();
    const auto r = run_limited(dir->path(), {"-l", "WARNING"}, 60);
    seconds[k++] = children_cpu() - start;
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  std::printf("neutral bed: CPU NONE %.2f s, DIPOLE_LR every substep %.2f s\n", seconds[0], seconds[1]);
  // Zero force: the particles move exactly as without the model (bit for bit).
  for (const char* column : {"x", "y", "z", "vx", "vy", "vz"}) {
    const auto a = read_doubles(none.path() / "BED_RES.h5", std::string("/particles/real/") + column);
    const auto b = read_doubles(dipole.path() / "BED_RES.h5", std::string("/particles/real/") + column);
    ASSERT_EQ(a.size(), 286u) << column;
    ASSERT_EQ(a.size(), b.size()) << column;
    for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << column << " of particle " << i;
  }
  for (const char* column : {"es_sr_fx", "es_sr_fy", "es_sr_fz", "es_lr_fx", "es_lr_fy", "es_lr_fz"})
    for (const double f : read_doubles(dipole.path() / "BED_RES.h5", std::string("/particles/real/") + column))
      ASSERT_EQ(f, 0.0) << column;
  const Columns monitor = read_monitor(dipole.path() / "BED_monitor.csv");
  EXPECT_TRUE(all_finite(monitor));
  for (const double v : monitor.at("fes_over_weight_max")) EXPECT_EQ(v, 0.0);
  // It costs next to nothing: a neutral bed skips the pair sweep (measured over 0.3 s of this
  // bed with 525 particles: +4 % user CPU, the DEM's unfused path and one pass adding zeros;
  // here start-up dominates). Generous bound for a shared machine.
  EXPECT_LT(seconds[1], 1.5 * seconds[0] + 0.5);
}

TEST(HardElectrostatics, ChargingFromZeroGrowsAndConservesParticlePlusWallCharge) {
  const TempDir dir("hard_charging_from_zero");
  dir.write("mfix.dat", tribofix::testing::charging_bed("0.006") + "TSTOP = 0.04\n");
  const auto r = run_limited(dir.path(), {"-l", "WARNING"}, 90);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Columns monitor = read_monitor(dir.path() / "BED_monitor.csv");
  EXPECT_TRUE(all_finite(monitor));
  const auto& abs_mean = monitor.at("charge_abs_mean");
  const auto& particles = monitor.at("charge_particles_total");
  const auto& wall = monitor.at("charge_wall_total");
  ASSERT_GT(abs_mean.size(), 10u);
  EXPECT_EQ(abs_mean.front(), 0.0);  // a new run starts neutral
  EXPECT_EQ(particles.front(), 0.0);
  EXPECT_EQ(wall.front(), 0.0);
  EXPECT_GT(abs_mean.back(), 0.0);
  std::printf("charge: |q| mean %.4e C at the end, particles %.4e C, wall %.4e C\n", abs_mean.back(), particles.back(),
              wall.back());
  for (std::size_t row = 0; row < particles.size(); ++row) {
    // Against the walls of lower work function the particles only gain negative charge: the
    // particle total never increases, and the wall holds exactly what the particles lost.
    if (row > 0) {
      EXPECT_LE(particles[row], particles[row - 1] + 1e-12 * std::fabs(particles[row])) << row;
    }
    EXPECT_NEAR(particles[row] + wall[row], 0.0, 1e-12 * std::fabs(particles[row]) + 1e-30) << row;
  }
  EXPECT_LT(particles.back(), 0.0);
}

// ---- F_es / W > 10^3 ----

TEST(HardElectrostatics, ChargesBeyondAThousandTimesTheWeightStopWithAClearMessage) {
  // 1 nC on two 400 um spheres 1 mm apart: Coulomb 9e-3 N against a weight of 3.2e-7 N. The
  // repulsion throws them at the walls at tens of m/s.
  const TempDir dir("hard_flying");
  std::string text = pair_case(2.25, 1e-9, 1e-9, "TSTOP = 0.05  DT = 1.0E-4\nGRAVITY_Y = -9.81\n");
  dir.write("mfix.dat", text);
  dir.write("particle_input.csv", pair_file(0.002, 0.003));
  const auto r = run_limited(dir.path(), {"-l", "WARNING"}, 60);
  ASSERT_NE(r.exit_code, kTimedOut);
  std::printf("exit %d\n%s", r.exit_code, r.err.c_str());
  const Columns monitor = read_monitor(dir.path() / "PAIR_monitor.csv");
  ASSERT_FALSE(monitor.empty());
  EXPECT_TRUE(all_finite(monitor));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_GT(number_after(r.err, "electrostatic forces reach "), 1e3) << r.err;
  // Decided outcome: the run stops at the substep where a particle pressed into a wall passes
  // DES_OVERLAP_ABORT (before, it went on to the end of the fluid step: the centres crossed the
  // walls and the particles were removed as escapes first), after the warning that names the cause.
  EXPECT_TRUE(contains(r.err, "with wall")) << r.err;
  EXPECT_TRUE(contains(r.err, "above the 50% at which the run stops (DES_OVERLAP_ABORT)")) << r.err;
  EXPECT_TRUE(contains(r.err, "too soft for these impact speeds")) << r.err;
  EXPECT_LT(r.err.find("electrostatic forces reach"), r.err.find("DES_OVERLAP_ABORT")) << r.err;
  EXPECT_FALSE(contains(r.err, "left the domain")) << r.err;
}

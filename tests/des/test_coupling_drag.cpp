// Drag laws of des/coupling/drag_laws.h against values computed by hand (independently, from the
// published formulas of physics.md §7 and MFIX model/drag_gs.f) and the PE sanity numbers of
// physics.md §7 (Ar = 727, Re_mf = 0.437, u_mf = 0.024 m/s, u_t = 1.03 m/s).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "des/coupling/drag_laws.h"

using namespace tribofix::des::coupling;

namespace {

// Sippola PE in air (physics.md §7).
constexpr double kRhoG = 1.204, kMuG = 1.81e-5, kD = 276e-6, kRhoP = 960.0, kG = 9.81;

DragInputs pe(double ep_g, double slip) {
  DragInputs in;
  in.ep_g = ep_g;
  in.mu_g = kMuG;
  in.rho_g = kRhoG;
  in.slip = slip;
  in.d_p = kD;
  return in;
}

// Bisection for f(x) = 0 on [lo, hi], f(lo) < 0 < f(hi).
template <class F>
double root(F f, double lo, double hi) {
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (lo + hi);
    (f(m) > 0.0 ? hi : lo) = m;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

TEST(DragLaws, NamesRoundTrip) {
  for (DragLaw law : {DragLaw::SyamOBrien, DragLaw::Gidaspow, DragLaw::GidaspowBlend, DragLaw::WenYu, DragLaw::Bvk,
                      DragLaw::UserDrag})
    EXPECT_EQ(drag_law_from_name(drag_law_name(law)), law);
  EXPECT_FALSE(drag_law_from_name("KOCH_HILL").has_value());
}

// Hand values (Python, the formulas written out: Re = ε ρ d |u|/μ = 8.2617 at ε = 0.9, |u| = 0.5).
TEST(DragLaws, MatchHandComputedValues) {
  struct Case {
    double ep_g, wen_yu, gidaspow, blend, syam, bvk;
  };
  const Case cases[] = {
      {0.9, 9272.779533, 9272.779533, 9254.652237, 11597.43864, 11880.64426},
      {0.5, 38316.12084, 39458.1758, 39453.55983, 27190.00003, 45109.89686},
  };
  for (const Case& c : cases) {
    const DragInputs in = pe(c.ep_g, 0.5);
    EXPECT_NEAR(drag_wen_yu(in), c.wen_yu, 1e-8 * c.wen_yu) << c.ep_g;
    EXPECT_NEAR(drag_gidaspow(in), c.gidaspow, 1e-8 * c.gidaspow) << c.ep_g;
    EXPECT_NEAR(drag_gidaspow_blend(in), c.blend, 1e-8 * c.blend) << c.ep_g;
    EXPECT_NEAR(drag_syam_obrien(in, 0.8, 2.65), c.syam, 1e-8 * c.syam) << c.ep_g;
    EXPECT_NEAR(drag_bvk(in), c.bvk, 1e-8 * c.bvk) << c.ep_g;
  }
  // Selection by DRAG_TYPE and β = ε_s DgA.
  DragSettings s;
  s.law = DragLaw::WenYu;
  EXPECT_DOUBLE_EQ(drag_coefficient(s, pe(0.9, 0.5)), drag_wen_yu(pe(0.9, 0.5)));
  EXPECT_NEAR(drag_beta(s, pe(0.9, 0.5)), 0.1 * 9272.779533, 1e-6);
}

TEST(DragLaws, SyamOBrienCalibrationConstantsAct) {
  // ε = 0.5 <= 0.85: B = C1 ε^1.28; ε = 0.9: B = ε^D1. Changing the other constant changes nothing.
  const DragInputs dense = pe(0.5, 0.5), dilute = pe(0.9, 0.5);
  EXPECT_NE(drag_syam_obrien(dense, 0.6, 2.65), drag_syam_obrien(dense, 0.8, 2.65));
  EXPECT_EQ(drag_syam_obrien(dense, 0.8, 3.0), drag_syam_obrien(dense, 0.8, 2.65));
  EXPECT_NE(drag_syam_obrien(dilute, 0.8, 3.0), drag_syam_obrien(dilute, 0.8, 2.65));
  EXPECT_EQ(drag_syam_obrien(dilute, 0.6, 2.65), drag_syam_obrien(dilute, 0.8, 2.65));
}

TEST(DragLaws, StokesLimit) {
  // F_d = DgA V_p |u| -> 3π μ d ε^-2.65 |u| for Wen-Yu (physics.md §7), 3π μ d for BVK at ε = 1,
  // and 3π μ d·(23.04/24) for Syamlal-O'Brien (Dalla Valle C_d Re -> 4.8^2 at Re -> 0).
  const double vp = std::numbers::pi * kD * kD * kD / 6.0;
  const double stokes = 3.0 * std::numbers::pi * kMuG * kD;
  for (double slip : {1e-9, 0.0}) {
    for (double ep : {1.0, 0.9}) {
      EXPECT_NEAR(drag_wen_yu(pe(ep, slip)) * vp, stokes * std::pow(ep, -2.65), 1e-6 * stokes) << ep;
      EXPECT_NEAR(drag_gidaspow(pe(ep, slip)) * vp, stokes * std::pow(ep, -2.65), 1e-6 * stokes) << ep;
    }
    EXPECT_NEAR(drag_bvk(pe(1.0, slip)) * vp, stokes, 1e-6 * stokes);
    // The Dalla Valle correction goes as √Re: 3.5e-5 at slip = 1e-9 m/s (Re = 1.8e-8).
    EXPECT_NEAR(drag_syam_obrien(pe(1.0, slip)) * vp, stokes * 23.04 / 24.0, 1e-4 * stokes);
  }
}

TEST(DragLaws, GidaspowBlendIsContinuousWhereGidaspowJumps) {
  const double below = 0.8 - 1e-9, above = 0.8 + 1e-9;
  const double jump = drag_gidaspow(pe(above, 0.5)) - drag_gidaspow(pe(below, 0.5));
  EXPECT_GT(std::abs(jump), 0.02 * drag_gidaspow(pe(below, 0.5)));  // Ergun vs Wen-Yu at 0.8: 3.5 % apart
  const double b0 = drag_gidaspow_blend(pe(below, 0.5)), b1 = drag_gidaspow_blend(pe(above, 0.5));
  EXPECT_NEAR(b0, b1, 1e-6 * b0);
  // Far from the switch it follows the two branches.
  EXPECT_NEAR(drag_gidaspow_blend(pe(0.4, 0.5)), drag_gidaspow(pe(0.4, 0.5)), 0.01 * drag_gidaspow(pe(0.4, 0.5)));
  EXPECT_NEAR(drag_gidaspow_blend(pe(0.99, 0.5)), drag_wen_yu(pe(0.99, 0.5)), 0.01 * drag_wen_yu(pe(0.99, 0.5)));
}

TEST(DragLaws, BvkPolydisperseModelAFactor) {
  // MFIX drag_gs.f: DgA·(F_cor/y^2) with F_cor = y (Model A), Re on d_mean.
  DragInputs in = pe(0.6, 0.3);
  in.d_mean = 0.5 * kD;  // y = 2
  DragInputs mono = in;
  mono.d_mean = 0.0;
  const double eps = 0.6, phi = 0.4;
  const double re = eps * kRhoG * 0.5 * kD * 0.3 / kMuG;
  const double f = 10 * phi / (eps * eps) + eps * eps * (1 + 1.5 * std::sqrt(phi)) +
                   0.413 * re / (24 * eps * eps) * (1 / eps + 3 * eps * phi + 8.4 * std::pow(re, -0.343)) /
                       (1 + std::pow(10.0, 3 * phi) * std::pow(re, -(0.5 + 2 * phi)));
  EXPECT_NEAR(drag_bvk(in), 18 * kMuG * eps * f / (kD * kD) / 2.0, 1e-9 * drag_bvk(in));
  EXPECT_NE(drag_bvk(in), drag_bvk(mono));
}

TEST(DragLaws, UserDragCallsTheHook) {
  DragSettings s;
  s.law = DragLaw::UserDrag;
  EXPECT_TRUE(std::isnan(drag_coefficient(s, pe(0.9, 0.5))));  // no hook: NaN, caught by the DEM
  double calls = 0.0;
  s.user = [](const DragInputs& in, void* ctx) {
    *static_cast<double*>(ctx) += 1.0;
    return 42.0 * in.ep_g;
  };
  s.user_context = &calls;
  EXPECT_DOUBLE_EQ(drag_coefficient(s, pe(0.5, 0.5)), 21.0);
  EXPECT_EQ(calls, 1.0);
}

TEST(DragLaws, PolyethyleneMinimumFluidizationAndTerminalVelocity) {
  // physics.md §7: Ar = 727, Re_mf = 0.437, u_mf = 0.024 m/s (Wen-Yu correlation).
  EXPECT_NEAR(archimedes(kRhoG, kRhoP, kG, kD, kMuG), 727.0, 0.5);
  const double umf = wen_yu_umf(kRhoG, kRhoP, kG, kD, kMuG);
  EXPECT_NEAR(umf * kRhoG * kD / kMuG, 0.437, 0.0005);
  EXPECT_NEAR(umf, 0.024, 0.0005);
  // The GIDASPOW (Ergun) law balances the bed weight at the full-Ergun u_mf of physics.md §7:
  // Model A, fixed bed: β (U/ε) = ε φ (ρ_p - ρ_g) g, i.e. DgA (U/ε) = ε (ρ_p - ρ_g) g.
  for (auto [emf, expected] : {std::pair{0.40, 0.028}, std::pair{0.42, 0.033}, std::pair{0.45, 0.043}}) {
    const double u = root(
        [&](double U) { return drag_gidaspow(pe(emf, U / emf)) * (U / emf) - emf * (kRhoP - kRhoG) * kG; }, 1e-6, 1.0);
    EXPECT_NEAR(u, expected, 0.0005) << "eps_mf = " << emf;
  }
  // Single sphere (ε = 1): Wen-Yu is Schiller-Naumann; u_t = 1.03 m/s, Re_t = 18.9.
  const double ut = root([&](double v) { return drag_wen_yu(pe(1.0, v)) * v - (kRhoP - kRhoG) * kG; }, 0.01, 10.0);
  EXPECT_NEAR(ut, 1.03, 0.005);
  EXPECT_NEAR(kRhoG * kD * ut / kMuG, 18.9, 0.05);
  // Cross-check with 3/4 C_d ρ_g u^2/d = Δρ g written out.
  const double re = kRhoG * kD * ut / kMuG;
  EXPECT_NEAR(0.75 * cd_schiller_naumann(re) * kRhoG * ut * ut / kD, (kRhoP - kRhoG) * kG, 1e-6 * kRhoP * kG);
}

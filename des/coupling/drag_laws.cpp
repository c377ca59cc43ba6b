#include "des/coupling/drag_laws.h"

#include <cmath>
#include <limits>
#include <numbers>

namespace tribofix::des::coupling {

std::optional<DragLaw> drag_law_from_name(std::string_view name) {
  if (name == "SYAM_OBRIEN") return DragLaw::SyamOBrien;
  if (name == "GIDASPOW") return DragLaw::Gidaspow;
  if (name == "GIDASPOW_BLEND") return DragLaw::GidaspowBlend;
  if (name == "WEN_YU") return DragLaw::WenYu;
  if (name == "BVK") return DragLaw::Bvk;
  if (name == "USER_DRAG") return DragLaw::UserDrag;
  return std::nullopt;
}

const char* drag_law_name(DragLaw law) {
  switch (law) {
    case DragLaw::SyamOBrien: return "SYAM_OBRIEN";
    case DragLaw::Gidaspow: return "GIDASPOW";
    case DragLaw::GidaspowBlend: return "GIDASPOW_BLEND";
    case DragLaw::WenYu: return "WEN_YU";
    case DragLaw::Bvk: return "BVK";
    case DragLaw::UserDrag: return "USER_DRAG";
  }
  return "?";
}

double reynolds(double ep_g, double rho_g, double slip, double d, double mu_g) {
  return ep_g * rho_g * d * slip / mu_g;
}

double cd_schiller_naumann(double re) {
  // MFIX drag_gs.f DRAG_WEN_YU: 24/Re (1 + 0.15 Re^0.687) for Re <= 1000, 0.44 above.
  if (re > 1000.0) return 0.44;
  return 24.0 / re * (1.0 + 0.15 * std::pow(re, 0.687));
}

double cd_re_dalla_valle(double re) {
  const double a = 0.63 * std::sqrt(re) + 4.8;  // Dalla Valle 1948, MFIX C_DSXRE_DV
  return a * a;
}

namespace {

// 3/4 C_d |u-v| without the 1/Re singularity at zero slip: C_d |u-v| = 24 μ/(ε ρ d)(1 + 0.15 Re^0.687).
double wen_yu_core(const DragInputs& in) {
  const double re = reynolds(in.ep_g, in.rho_g, in.slip, in.d_p, in.mu_g);
  const double cd_slip = re > 1000.0 ? 0.44 * in.slip
                                     : 24.0 * in.mu_g / (in.ep_g * in.rho_g * in.d_p) * (1.0 + 0.15 * std::pow(re, 0.687));
  // Wen & Yu 1966 (physics.md §7): DgA = 3/4 C_d ε ρ_g |u-v| ε^-2.65 / d.
  return 0.75 * cd_slip * in.ep_g * in.rho_g * std::pow(in.ep_g, -2.65) / in.d_p;
}

double ergun_core(const DragInputs& in) {
  // Ergun (Gidaspow dense branch, MFIX DRAG_GIDASPOW): 150 φ μ/(ε d^2) + 1.75 ρ_g |u-v|/d.
  const double phi = 1.0 - in.ep_g;
  return 150.0 * phi * in.mu_g / (in.ep_g * in.d_p * in.d_p) + 1.75 * in.rho_g * in.slip / in.d_p;
}

}  // namespace

double drag_wen_yu(const DragInputs& in) { return wen_yu_core(in); }

double drag_gidaspow(const DragInputs& in) {
  return in.ep_g <= 0.8 ? ergun_core(in) : wen_yu_core(in);
}

double drag_gidaspow_blend(const DragInputs& in) {
  // MFIX DRAG_GIDASPOW_BLEND: ψ = atan(150·1.75 (ε - 0.8))/π + 1/2.
  const double psi = std::atan(150.0 * 1.75 * (in.ep_g - 0.8)) / std::numbers::pi + 0.5;
  return (1.0 - psi) * ergun_core(in) + psi * wen_yu_core(in);
}

double drag_syam_obrien(const DragInputs& in, double c1, double d1) {
  // Syamlal & O'Brien 1988 (MFIX DRAG_SYAM_OBRIEN). Re without ε.
  const double re = in.rho_g * in.d_p * in.slip / in.mu_g;
  const double a = std::pow(in.ep_g, 4.14);
  const double b = in.ep_g <= 0.85 ? c1 * std::pow(in.ep_g, 1.28) : std::pow(in.ep_g, d1);
  // Terminal-velocity ratio V_r (Garside & Al-Dibouni form).
  const double vr = 0.5 * (a - 0.06 * re + std::sqrt(3.6e-3 * re * re + 0.12 * re * (2.0 * b - a) + a * a));
  return 0.75 * in.mu_g * in.ep_g * cd_re_dalla_valle(re / vr) / (vr * in.d_p * in.d_p);
}

double drag_bvk(const DragInputs& in) {
  // Beetstra, van der Hoef & Kuipers 2007 (MFIX DRAG_BVK, physics.md §7):
  //   F = 10φ/ε^2 + ε^2 (1 + 1.5 √φ) + 0.413 Re/(24 ε^2) (1/ε + 3εφ + 8.4 Re^-0.343)
  //       / (1 + 10^(3φ) Re^-(1/2 + 2φ)),   Re = ε ρ_g d_mean |u-v|/μ,
  //   DgA = 18 μ ε F / d_p^2; polydisperse Model A factor F_cor/y^2 = 1/y, y = d_p/d_mean
  //   (MFIX drag_gs.f, erratum of Beetstra et al. 2007).
  const double eps = in.ep_g;
  const double phi = 1.0 - eps;
  const double d_mean = in.d_mean > 0.0 ? in.d_mean : in.d_p;
  const double re = reynolds(eps, in.rho_g, in.slip, d_mean, in.mu_g);
  double f = 10.0 * phi / (eps * eps) + eps * eps * (1.0 + 1.5 * std::sqrt(phi));
  if (re > 0.0)
    f += 0.413 * re / (24.0 * eps * eps) * (1.0 / eps + 3.0 * eps * phi + 8.4 * std::pow(re, -0.343)) /
         (1.0 + std::pow(10.0, 3.0 * phi) * std::pow(re, -(0.5 + 2.0 * phi)));
  const double y = in.d_p / d_mean;
  return 18.0 * in.mu_g * eps * f / (in.d_p * in.d_p) / y;
}

double drag_coefficient(const DragSettings& s, const DragInputs& in) {
  switch (s.law) {
    case DragLaw::SyamOBrien: return drag_syam_obrien(in, s.c1, s.d1);
    case DragLaw::Gidaspow: return drag_gidaspow(in);
    case DragLaw::GidaspowBlend: return drag_gidaspow_blend(in);
    case DragLaw::WenYu: return drag_wen_yu(in);
    case DragLaw::Bvk: return drag_bvk(in);
    case DragLaw::UserDrag:
      return s.user ? s.user(in, s.user_context) : std::numeric_limits<double>::quiet_NaN();
  }
  return std::numeric_limits<double>::quiet_NaN();
}

double archimedes(double rho_g, double rho_p, double g, double d, double mu_g) {
  return rho_g * (rho_p - rho_g) * g * d * d * d / (mu_g * mu_g);
}

double wen_yu_umf(double rho_g, double rho_p, double g, double d, double mu_g) {
  // Wen & Yu 1966: Re_mf = sqrt(33.7^2 + 0.0408 Ar) - 33.7 (physics.md §7).
  const double ar = archimedes(rho_g, rho_p, g, d, mu_g);
  const double re_mf = std::sqrt(33.7 * 33.7 + 0.0408 * ar) - 33.7;
  return re_mf * mu_g / (rho_g * d);
}

}  // namespace tribofix::des::coupling

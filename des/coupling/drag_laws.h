// Gas-particle drag laws of MFIX as pure functions (issue #4 item 3; mfix.md §5.5, physics.md §7).
//
// Conventions (verified against MFIX model/drag_gs.f and des/drag_gp_des.f, des/drag_gs_des1.f):
//   ε = ε_g gas volume fraction at the particle, φ = ε_s = 1 - ε.
//   Every law returns MFIX's "DgA" = β/ε_s, in kg m^-3 s^-1, where β is the classic two-fluid
//   interphase momentum exchange coefficient (the TFM F_gs = DgA·ε_s = β). DgA stays finite at
//   ε_s → 0, which is why MFIX (and we) carry it instead of β.
//   Per particle (Model A, MFIX des_drag_gp): F_gp = DgA·V_p = β V_p/ε_s (kg/s), and the drag
//   force on the particle is F_d = F_gp (u_g@p - v_p). The pressure-gradient force -V_p ∇p is
//   applied separately (gas_forces.h), so the laws below are the "drag part" only.
//   Reynolds numbers: as MFIX, Re = ε ρ_g d |u_g - v_p| / μ_g (superficial slip) for WEN_YU,
//   GIDASPOW(_BLEND) and BVK; Re = ρ_g d |u_g - v_p| / μ_g for SYAM_OBRIEN.
// Deviation: MFIX returns DgA = 0 when the slip is exactly zero (RE == 0); we return the zero-slip
// limit (finite for every law here), which gives the same force (zero) but a meaningful implicit
// coefficient for the gas side.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

namespace tribofix::des::coupling {

enum class DragLaw { SyamOBrien, Gidaspow, GidaspowBlend, WenYu, Bvk, UserDrag };

// DRAG_TYPE value -> law; nullopt for MFIX laws TriboFIX does not implement (KOCH_HILL, ...).
std::optional<DragLaw> drag_law_from_name(std::string_view drag_type);
const char* drag_law_name(DragLaw law);  // "WEN_YU", ...

// What a law sees of one particle (MFIX DES_DRAG_GP arguments).
struct DragInputs {
  double ep_g = 1.0;     // gas volume fraction at the particle, 1
  double mu_g = 0.0;     // gas dynamic viscosity, Pa s
  double rho_g = 0.0;    // gas density, kg/m^3
  double slip = 0.0;     // |u_g@p - v_p|, m/s
  double d_p = 0.0;      // particle diameter, m
  double d_mean = 0.0;   // BVK: mean (Sauter, 1/Σ(φ_m/φ)/d_m) diameter of the cell; <= 0 means d_p
  double rho_p = 0.0;    // particle density, kg/m^3 (USER_DRAG only)
  long phase = 1;        // solids phase, 1-based (USER_DRAG only)
  std::size_t particle = 0;                // index into the particle columns (USER_DRAG only)
  std::array<double, 3> u_g{0.0, 0.0, 0.0};  // gas velocity at the particle, m/s (USER_DRAG only)
};

// Building blocks (MFIX drag_gs.f / des_functions).
double reynolds(double ep_g, double rho_g, double slip, double d, double mu_g);  // ε ρ d |u|/μ
// Schiller & Naumann (1933) with MFIX's Re <= 1000 cut-off: 24/Re (1 + 0.15 Re^0.687), 0.44 above.
double cd_schiller_naumann(double re);
// Dalla Valle (1948): C_d·Re = (0.63 √Re + 4.8)^2 (MFIX C_DSXRE_DV).
double cd_re_dalla_valle(double re);

// The laws: each returns DgA = β/ε_s (kg m^-3 s^-1).
// Wen & Yu (1966), physics.md §7: DgA = 3/4 C_d ε ρ_g |u-v| ε^-2.65 / d, C_d Schiller-Naumann.
double drag_wen_yu(const DragInputs& in);
// Gidaspow (1994) = Ding & Gidaspow (1990): Ergun for ε <= 0.8,
// DgA = 150 φ μ/(ε d^2) + 1.75 ρ_g |u-v|/d; Wen-Yu above.
double drag_gidaspow(const DragInputs& in);
// Gidaspow blended with MFIX's switch ψ = atan(262.5 (ε - 0.8))/π + 1/2 (Lathouwers & Bellan 2000):
// DgA = (1-ψ) Ergun + ψ WenYu (both evaluated at every ε).
double drag_gidaspow_blend(const DragInputs& in);
// Syamlal & O'Brien (1988) with DRAG_C1, DRAG_D1: V_r from A = ε^4.14, B = C1 ε^1.28 (ε <= 0.85)
// or ε^D1; DgA = 3/4 μ ε C_dRe_DV(Re/V_r) / (V_r d^2), Re = ρ_g d |u-v|/μ.
double drag_syam_obrien(const DragInputs& in, double c1 = 0.8, double d1 = 2.65);
// Beetstra, van der Hoef & Kuipers (2007), MFIX DRAG_BVK with Model A polydisperse factor:
// DgA = 18 μ ε F(φ, Re)/d_p^2 · (1/y), y = d_p/d_mean, Re on d_mean, physics.md §7 F.
double drag_bvk(const DragInputs& in);

// USER_DRAG: model/run/cfd_dem_link routes this to the case plugin's tfx_usr_drag (MFIX
// DRAG_USR). Returns DgA = β/ε_s, kg m^-3 s^-1.
using UserDragFn = double (*)(const DragInputs& in, void* context);

struct DragSettings {
  DragLaw law = DragLaw::SyamOBrien;  // MFIX default DRAG_TYPE
  double c1 = 0.8;                    // DRAG_C1
  double d1 = 2.65;                   // DRAG_D1
  UserDragFn user = nullptr;          // USER_DRAG only
  void* user_context = nullptr;
};

// DgA of the selected law. USER_DRAG without a hook returns NaN (the DEM NaN check then stops
// the run naming the particle); validate_coupling reports that case before any run.
double drag_coefficient(const DragSettings& s, const DragInputs& in);
// β = ε_s DgA (TFM convention, kg m^-3 s^-1).
inline double drag_beta(const DragSettings& s, const DragInputs& in) {
  return (1.0 - in.ep_g) * drag_coefficient(s, in);
}

// Wen & Yu (1966) minimum fluidization: Re_mf = sqrt(33.7^2 + 0.0408 Ar) - 33.7,
// Ar = ρ_g (ρ_p - ρ_g) g d^3 / μ^2 (physics.md §7). Returns u_mf in m/s.
double archimedes(double rho_g, double rho_p, double g, double d, double mu_g);
double wen_yu_umf(double rho_g, double rho_p, double g, double d, double mu_g);

}  // namespace tribofix::des::coupling

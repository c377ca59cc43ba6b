// Gas forces on the particles and their reaction on the gas (issue #4 item 3; mfix.md §5.5, §5.6).
//
// Per particle (MFIX des/drag_gs_des1.f DRAG_GS_DES1, Model A; des/calc_pg_grad.f):
//   F_gp = DgA(ε_g@p, |u_g@p - v_p|) · V_p                         (kg/s, column "f_gp")
//   F    = F_gp (u_g@p - v_p)  -  V_p ∇p@p                         (N, added to FX..FZ)
// with DgA = β/ε_s of the DRAG_TYPE law (drag_laws.h) and ∇p the cell-centred gas pressure
// gradient (MFIX P_FORCE = -∇p). As MFIX, an interpolated ε_g below 1e-6 is replaced by the own
// cell's value.
//
// Per gas cell c (MFIX DRAG_GS_GAS1: F_GDS and DRAG_BM), with the deposition weights W_pc:
//   f_gs[c]      = Σ_p F_gp W_pc / V_c            implicit coefficient, kg m^-3 s^-1
//   source[k][c] = Σ_p F_gp v_p,k W_pc / V_c      explicit source, N m^-3 (= kg m^-2 s^-2)
// so that the force per unit volume on the gas is  source - f_gs u_g  = -f_gs (u_g - ū_p),
// ū_p = source/f_gs: the gas solver adds f_gs·V_c to the diagonal of its u_g equation and
// source·V_c to the right-hand side (MFIX gas_drag.f / calc_des_2fluid.f). Σ_c f_gs V_c =
// Σ_p F_gp to round-off. DES_ONEWAY_COUPLED: both are zero (the gas sees the particle volume
// through ε_g but not their drag).
//
// Schedule (mfix.md §5.6; the lead calls these from the fluid loop and the DesHooks):
//   fluid step, each outer iteration   gas_exchange()         (explicit coupling: once per step)
//   usr0_des (DES_TIME_INIT)           begin_fluid_step()     (explicit: DRAG_FC = drag + pressure force, held)
//   usr1_des each substep              add_particle_forces()  (explicit: adds DRAG_FC; else recomputes
//                                                              F_gp with the current v_p)
//   usr2_des each substep              end_substep()          (not explicit: re-bin, weights, ε_s, ε_g
//                                                              each substep as MFIX; explicit: only when
//                                                              the DEM re-sorted the particles)
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "des/coupling/drag_laws.h"
#include "des/coupling/interpolation.h"
#include "des/particle_store.h"

namespace tribofix::des::coupling {

struct CouplingSettings {
  InterpolationSettings interpolation;
  DragSettings drag;
  bool oneway = false;              // DES_ONEWAY_COUPLED
  bool explicitly_coupled = false;  // DES_EXPLICITLY_COUPLED
  std::optional<double> epg_clip;   // DES_EPG_CLIP (ε_g floor); undefined = none
};

// Cell-centred gas fields, each grid.size() long.
struct GasFields {
  std::span<const double> ep_g;                  // gas volume fraction (typically coupling.eps_g())
  std::array<std::span<const double>, 3> u;      // gas velocity at cell centres, m/s
  std::array<std::span<const double>, 3> grad_p; // ∇p at cell centres, Pa/m
  std::span<const double> rho_g;                 // kg/m^3
  std::span<const double> mu_g;                  // Pa s
};

struct GasMomentumExchange {
  std::vector<double> f_gs;                   // kg m^-3 s^-1 (MFIX F_GDS)
  std::array<std::vector<double>, 3> source;  // N m^-3 (MFIX DRAG_BM)
};

// Several MPI ranks (docs/parallel.md "CFD-DEM on N ranks"): every rank holds the whole gas grid
// and a store of its owned particles (rows [0, owned_rows())) followed by ghost copies of foreign
// ones. Only the owned rows deposit (ε_s, f_gs, source), and sum_over_ranks adds every rank's
// deposit in place, with the same bits on every rank, so each rank sees the grid a serial run
// would (to round-off) while interpolation still serves owned and ghost rows alike. sum_over_ranks
// is collective: GasParticleCoupling calls it only in update_particle_fields (and thus prepare)
// and gas_exchange, which the caller must reach at the same points on every rank; a change of
// the store's layout between them (a global rebuild) only recomputes the weights, locally.
struct DepositionScope {
  std::function<std::size_t()> owned_rows;
  std::function<void(std::span<double>)> sum_over_ranks;
  explicit operator bool() const { return owned_rows && sum_over_ranks; }
};

// Column names added by GasParticleCoupling::prepare (they follow the particles through
// re-sorting and restarts).
inline constexpr const char* kFgpColumn = "f_gp";                                           // kg/s
inline constexpr const char* kDragFcColumns[3] = {"drag_fc_x", "drag_fc_y", "drag_fc_z"};  // N

class GasParticleCoupling {
 public:
  GasParticleCoupling(Grid grid, CouplingSettings settings);

  const Grid& grid() const { return grid_; }
  const CouplingSettings& settings() const { return settings_; }
  const StencilUse& use() const { return use_; }

  // Several ranks: before prepare(); see DepositionScope. Without it (one rank) every row deposits.
  void set_deposition_scope(DepositionScope scope) { scope_ = std::move(scope); }
  bool distributed() const { return static_cast<bool>(scope_); }

  // Adds the per-particle columns (f_gp, drag_fc_*) and bins the particles. Call once after the
  // particles are loaded or restored (the DemSolver's store: dem.particles()).
  void prepare(ParticleStore& particles);

  // PARTICLES_IN_CELL + CALC_INTERP_WEIGHTS + COMP_MEAN_FIELDS + CALC_EPG_DES.
  void update_particle_fields(const ParticleStore& particles);
  std::span<const double> eps_s() const { return eps_s_; }
  std::span<const double> eps_g() const { return eps_g_; }
  // Overpacked / clipped cells of the last update; report().fatal_count() > 0 must stop the run
  // (report().message() says where).
  const VolumeFractionReport& report() const { return report_; }
  const ParticleWeights& weights() const { return weights_; }

  // Gas side: F_gp of every particle from the current gas fields (stored in column f_gp) and the
  // per-cell exchange terms (resized to grid.size()).
  void gas_exchange(ParticleStore& particles, const GasFields& gas, GasMomentumExchange& out);

  // DES_TIME_INIT (usr0_des). Explicit coupling: DRAG_FC = F_gp (u_g@p - v_p) - V_p ∇p@p with the
  // F_gp of the last gas_exchange of this fluid step (computed here if there was none).
  void begin_fluid_step(ParticleStore& particles, const GasFields& gas);
  // USR1_DES: adds the gas forces to FX..FZ.
  void add_particle_forces(ParticleStore& particles, const GasFields& gas);
  // USR2_DES: after the particles moved.
  void end_substep(const ParticleStore& particles);

 private:
  void ensure_binned(const ParticleStore& particles);
  // F_gp of each particle into column f_gp; with `add`, adds drag and pressure force to FX..FZ;
  // with `hold`, stores them in drag_fc_* instead.
  void particle_forces(ParticleStore& particles, const GasFields& gas, bool add, bool hold);

  // The weights of the coupled rows (every row; on several ranks the owned ones, coupled_rows)
  // for the current positions, without deposition.
  void compute_weights(const ParticleStore& particles);
  std::size_t coupled_rows(const ParticleStore& particles) const;

  Grid grid_;
  CouplingSettings settings_;
  DepositionScope scope_;
  std::vector<double> scratch_sum_;  // the exchange terms packed for sum_over_ranks
  StencilUse use_;
  ParticleWeights weights_;
  std::vector<double> eps_s_, eps_g_;
  std::vector<double> scratch_volume_;
  VolumeFractionReport report_;
  std::uint64_t binned_generation_ = ~std::uint64_t{0};
  std::size_t binned_size_ = 0;
  std::size_t binned_rows_ = 0;  // rows the weights cover (coupled_rows)
  bool fgp_fresh_ = false;  // gas_exchange ran since the last begin_fluid_step
  std::size_t fgp_col_ = 0;
  std::array<std::size_t, 3> dragfc_col_{};
  bool prepared_ = false;
};

}  // namespace tribofix::des::coupling

// The local-average gas solver of CFD-DEM (seed eqs. 3-4; MFIX's gas phase, mfix.md §6.1):
//
//   d(eps rho)/dt + div(eps rho u) = 0                                         (seed eq. 3)
//   d(eps rho u)/dt + div(eps rho u u) = -eps grad p + div(eps mu grad u)
//                                        + F_gs (v_p - u) + eps rho g          (seed eq. 4)
//
// written in MFIX's "Model A" split (mfix.md §5.5, §6.1): the gas feels -eps grad p and the
// particles -V_p grad p, so that the particle side applies the pressure gradient this solver
// returns. Seed eq. 4 is the undivided form; the drag F_fp of the seed is F_gs (v_p - u) here.
// The viscous term keeps div(eps mu grad u) and drops the transposed part of the stress (zero for
// constant eps mu and a divergence-free u).
//
// Discretisation: finite volumes on the staggered grid (grid::CartesianGrid), implicit Euler in
// time, first-order upwind with a TVD deferred correction (DISCRETIZE), central diffusion.
// SIMPLE outer iterations: momentum predictor (SPBCGS/SPGMR) -> pressure correction (PCG) ->
// correction of p (UR_FAC(1)) and of the face velocities; ideal gas (MW_AVG) adds the
// compressibility to the correction equation. Convergence: the normalised continuity and momentum
// residuals below TOL_RESID.
//
// Index conventions: cells and faces as in grid::CartesianGrid (i fastest).
#pragma once

#include <algorithm>
#include <array>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "model/fluid/gas_boundary.h"
#include "model/fluid/gas_settings.h"
#include "model/fluid/krylov_solver.h"
#include "model/fluid/slab_partition.h"
#include "model/fluid/stencil_matrix.h"
#include "model/grid/cartesian_grid.h"

namespace tribofix::fluid {

enum class OuterStatus { Continue, Converged, Diverged };

struct OuterIterationReport {
  int iteration = 0;
  double mass_residual = 0.0;                 // normalised continuity residual (before the correction)
  std::array<double, 3> momentum_residual{};  // normalised, per component
  std::array<int, 4> linear_iterations{};     // U, V, W, pressure correction
  bool linear_failure = false;
};

class GasSolver {
 public:
  GasSolver(grid::CartesianGrid grid, GasBoundaries boundaries, GasSettings settings);

  const grid::CartesianGrid& grid() const { return grid_; }

  // Several ranks (collective; before the first step): each rank assembles and solves its slab of
  // rows of every equation, and the solved fields are gathered to every rank after each solve, so
  // the fields stay whole and the same bits on every rank (slab_partition.h). The partition's slab
  // axis must be the slowest active axis and its layers that axis' cell count.
  void distribute(std::shared_ptr<const SlabPartition> partition);
  const SlabPartition* partition() const { return partition_.get(); }
  const GasSettings& settings() const { return settings_; }
  const GasBoundaries& boundaries() const { return boundaries_; }

  // =====================================================================================
  // The particle coupling interface (des/coupling calls these; MFIX calc_des_2fluid/gas_drag).
  //
  // Inputs, per cell (id = grid().cell(i,j,k)), written by the coupling:
  //  - volume_fraction(): eps_g in (0, 1], 1 without particles. Write it before a fluid step (after
  //    the DEM loop): the step's continuity uses (eps rho)^{n+1} - (eps rho)^n, with eps^n kept by
  //    the solver from the previous accepted step.
  //  - drag_coefficient(): F_gs = sum of beta over the cell's particles / cell volume, kg m^-3 s^-1,
  //    with beta such that the drag on particle p is beta_p (u_g - v_p) (physics.md §7:
  //    beta_p = F_GP = drag per unit slip velocity, N s/m).
  //  - drag_source(axis): sum of beta_p v_p / cell volume, N/m3 (kg m^-2 s^-2), component axis.
  //  The drag enters the gas momentum as -F_gs u (implicit, on the matrix diagonal) + drag_source
  //  (explicit), both averaged from the two cells next to each staggered face. They may change
  //  between outer iterations: set_before_iteration() registers a callback the solver calls at the
  //  start of every outer iteration (MFIX recomputes the drag in each iteration).
  //  The arrays are not saved in the restart: the coupling sets them again before each step.
  //
  // Outputs, valid after a converged step:
  //  - velocity_at_centre(cell): the gas velocity at the cell centre (mean of the two faces), m/s.
  //  - face_velocity(axis, face) / face_velocities(axis): the staggered face velocities (face ids as
  //    grid().face(axis, i, j, k)), m/s.
  //  - pressure_gradient(cell): grad p at the cell centre, Pa/m (central differences; one-sided
  //    next to walls, the BC pressure beyond PI/PO faces): the particle force is -V_p grad p.
  //  - pressure(cell): P_G, Pa (gauge; absolute = P_G + P_REF).
  // =====================================================================================
  std::span<double> volume_fraction() { return ep_; }
  std::span<double> drag_coefficient() { return drag_coefficient_; }
  std::span<double> drag_source(int axis) { return drag_source_[static_cast<std::size_t>(axis)]; }
  void set_before_iteration(std::function<void(GasSolver&)> callback) { before_iteration_ = std::move(callback); }
  std::array<double, 3> velocity_at_centre(std::size_t cell) const;
  double face_velocity(int axis, std::size_t face) const { return u_[static_cast<std::size_t>(axis)][face]; }
  std::span<const double> face_velocities(int axis) const { return u_[static_cast<std::size_t>(axis)]; }
  std::array<double, 3> pressure_gradient(std::size_t cell) const;
  double pressure(std::size_t cell) const { return p_[cell]; }

  // ---- state (initial conditions, restart, outputs) ----
  std::span<double> pressure_field() { return p_; }
  std::span<const double> pressure_field() const { return p_; }
  std::span<const double> volume_fraction_field() const { return ep_; }
  std::span<double> velocity_field(int axis) { return u_[static_cast<std::size_t>(axis)]; }
  std::span<double> temperature_field() { return temperature_; }  // ideal gas only (K)
  std::span<const double> density_field() const { return rho_; }
  // eps rho of the last accepted step (the transient term's old level).
  std::span<double> previous_mass_field() { return previous_mass_; }
  // After the fields were set (initial conditions or restart without previous_mass): density
  // from the pressure (ideal gas), old level = current.
  void finish_initialisation(bool keep_previous_mass = false);
  // The hydrostatic pressure for the current eps, density, temperature (IC_P_G undefined):
  // P_G = p0 + rho g.(x - x0) from the first PI/PO region's BC_P_G at its ghost cell centre, or
  // 0 at the highest cell centre along -g when there is none. Ideal gas: the isothermal
  // exponential profile.
  void set_hydrostatic_pressure();

  // ---- one time step ----
  void begin_step(double dt);  // saves the time level n
  OuterStatus iterate();       // one SIMPLE outer iteration
  const OuterIterationReport& last_report() const { return report_; }
  void reject_step();          // back to level n (a retry with a smaller DT)
  void accept_step();          // level n+1 becomes the old level

  // ---- monitors ----
  struct FlowRates {
    double inflow = 0.0;   // kg/s into the box through all boundary faces
    double outflow = 0.0;  // kg/s out of it
  };
  FlowRates boundary_mass_flow() const;
  // Mean P_G over the cell layer `layer` normal to axis.
  double layer_mean_pressure(int axis, int layer) const;

 private:
  // A face's "rho eps" in the mass flux, and the mass flux through it (kg/s, along +axis).
  // whole = false: several ranks may update only the faces their own rows read.
  void update_mass_fluxes(bool whole = true);
  double face_mass_density(int axis, const grid::CellIndex& f) const;
  void update_density();
  // field at cell c clamped into the grid (inline: the momentum assembly calls it ~20 times a row).
  double cell_value(const std::vector<double>& field, grid::CellIndex c) const {
    for (int a = 0; a < 3; ++a) c[a] = std::clamp(c[a], 0, grid_.cells(a) - 1);
    return field[grid_.cell(c)];
  }
  OuterStatus solve_momentum(int axis);
  void solve_pressure_correction();
  void assemble_momentum(int axis);
  // Several ranks: every rank's rows of a face field of axis (or of a cell field, axis -1) to every rank.
  void gather_rows(int axis, std::vector<double>& field) const;

  grid::CartesianGrid grid_;
  GasBoundaries boundaries_;
  GasSettings settings_;
  SundialsContext sundials_;

  std::vector<double> p_, ep_, rho_, temperature_, previous_mass_;
  std::array<std::vector<double>, 3> u_, mass_flux_, d_coefficient_;
  std::vector<double> drag_coefficient_;
  std::array<std::vector<double>, 3> drag_source_;
  std::function<void(GasSolver&)> before_iteration_;

  // Level n for a retry.
  std::vector<double> p_old_, rho_old_;
  std::array<std::vector<double>, 3> u_old_;
  double dt_ = 0.0;
  int iteration_ = 0;
  double mass_residual_ = 0.0;
  OuterIterationReport report_;

  // Faces whose velocity is fixed (walls, MI) and the fixed value, per axis.
  std::array<std::vector<char>, 3> fixed_;
  std::array<std::vector<double>, 3> fixed_value_;
  std::array<StencilMatrix, 3> momentum_matrix_;
  std::array<std::vector<double>, 3> momentum_rhs_;
  StencilMatrix pressure_matrix_;
  std::vector<double> pressure_rhs_, pressure_correction_;
  std::array<std::unique_ptr<KrylovSolver>, 3> momentum_solver_;
  std::unique_ptr<KrylovSolver> pressure_solver_;

  // The rows this rank assembles and solves: all of them on one rank.
  std::shared_ptr<const SlabPartition> partition_;
  std::array<std::size_t, 3> face_begin_{}, face_end_{};
  std::size_t cell_begin_ = 0, cell_end_ = 0;
};

}  // namespace tribofix::fluid

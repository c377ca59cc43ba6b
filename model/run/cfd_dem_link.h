// The CFD-DEM coupling between the gas stage and the DEM stage (issue 4 item 3, mfix.md §5.5),
// at the composition root because it joins two layers that do not know each other
// (model/fluid and des/coupling). Order within a fluid step, as MFIX's:
//   gas stage, before its first outer iteration:  particles -> eps_g and the drag exchange terms
//                                                 (implicit coefficient + explicit source)
//   gas stage, once converged:                    cell-centred gas velocity, grad p, rho, mu
//   DEM stage, each fluid step (usr0_des point):  explicit coupling: drag held for the substeps
//   DEM stage, each substep (usr1_des point):     drag + pressure-gradient force on the particles
//   DEM stage, after each substep (usr2_des):     re-binning as particles move
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "des/coupling/gas_forces.h"
#include "des/io/snapshot_writer.h"
#include "des/particle_store.h"
#include "model/fluid/gas_solver.h"
#include "model/input/deck.h"
#include "usr/tribofix_usr.h"

namespace tribofix::run {

// Wall time spent in the coupling, cumulative seconds (steady_clock around each call, never per
// particle or cell): the bench (bench/cfd_dem_split) and RUN_NAME_timing.csv read it.
struct CouplingTimes {
  double volume_fraction = 0.0;  // binning, weights, eps_s / eps_g (before the gas step, each substep)
  double gas_exchange = 0.0;     // drag law per particle + deposition of F_gp, F_gp v_p (gas side)
  double particle_forces = 0.0;  // interpolation to the particles + drag law + force (DEM side)
  double gas_fields = 0.0;       // cell-centred u_g, grad p, rho, mu after the gas step
  // Of these, the part inside the DEM substeps (particle_forces + the substeps' volume_fraction).
  double in_dem = 0.0;
  double total() const { return volume_fraction + gas_exchange + particle_forces + gas_fields; }
};

class CfdDemLink {
 public:
  explicit CfdDemLink(const input::Deck& deck);

  // The gas stage attaches its solver (initialize), the DEM stage its particles. In a new run the
  // particles' volume fraction replaces IC_EP_G before the first step (as MFIX's DEM does), so
  // the first step's old time level holds the gas the particles leave room for.
  void attach_gas(fluid::GasSolver* solver, bool restarted);
  // DRAG_TYPE = 'USER_DRAG': the case plugin's tfx_usr_drag (usr/tribofix_usr.h), called with
  // ctx. Call before attach_gas. False when the deck asks for USER_DRAG and hook is null (the
  // run must stop: why() says so).
  bool set_user_drag(tfx_drag_hook_fn hook, tfx_context* ctx);
  void attach_particles(des::ParticleStore* particles);
  // Several MPI ranks (docs/parallel.md "CFD-DEM on N ranks"): the DEM stage's owned rows deposit
  // and the deposits are summed over the ranks (des::coupling::DepositionScope). Before
  // attach_particles; the sums are collective, so every rank calls before_gas_step and
  // end_substep at the same points.
  void set_deposition_scope(des::coupling::DepositionScope scope);
  bool ready() const { return solver_ && particles_ && coupling_; }

  // Before the gas step: eps_g and the exchange terms into the solver. False (and why()) when a
  // cell is overpacked: the run must stop.
  bool before_gas_step();
  // After the gas step converged: the fields the particles see.
  void after_gas_step();
  // The DEM call points.
  void begin_fluid_step();
  void add_particle_forces();
  void end_substep();

  // The gas fields for the particle snapshots (des::io::SnapshotWriter::set_grid_source): EP_G,
  // P_G, U_G, V_G, W_G at the cell centres and F_GS (the drag coefficient of the last exchange,
  // kg m^-3 s^-1), the solver's values at the snapshot's time; nullopt before the gas exists.
  des::io::GridSource gas_snapshot_source();

  const std::string& why() const { return why_; }
  const CouplingTimes& times() const { return times_; }
  const des::coupling::GasParticleCoupling& coupling() const { return *coupling_; }

 private:
  des::coupling::GasFields fields() const;

  // What the USER_DRAG adapter passes on to the plugin.
  struct UserDrag {
    tfx_drag_hook_fn hook = nullptr;
    tfx_context* ctx = nullptr;
  };
  static double call_user_drag(const des::coupling::DragInputs& in, void* context);

  des::coupling::CouplingSettings settings_;
  UserDrag user_drag_;
  fluid::GasSolver* solver_ = nullptr;
  des::ParticleStore* particles_ = nullptr;
  des::coupling::DepositionScope scope_;
  std::unique_ptr<des::coupling::GasParticleCoupling> coupling_;
  des::coupling::GasMomentumExchange exchange_;
  std::array<std::vector<double>, 3> u_, grad_p_;
  std::vector<double> rho_, mu_;
  bool have_fields_ = false;
  bool initial_fraction_pending_ = false;  // new run: eps_g from the particles before step 1
  std::string why_;
  CouplingTimes times_;
};

}  // namespace tribofix::run

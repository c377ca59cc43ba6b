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
#include "des/particle_store.h"
#include "model/fluid/gas_solver.h"
#include "model/input/deck.h"

namespace tribofix::run {

class CfdDemLink {
 public:
  explicit CfdDemLink(const input::Deck& deck);

  // The gas stage attaches its solver (initialize), the DEM stage its particles. In a new run the
  // particles' volume fraction replaces IC_EP_G before the first step (as MFIX's DEM does), so
  // the first step's old time level holds the gas the particles leave room for.
  void attach_gas(fluid::GasSolver* solver, bool restarted);
  void attach_particles(des::ParticleStore* particles);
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

  const std::string& why() const { return why_; }
  const des::coupling::GasParticleCoupling& coupling() const { return *coupling_; }

 private:
  des::coupling::GasFields fields() const;

  des::coupling::CouplingSettings settings_;
  fluid::GasSolver* solver_ = nullptr;
  des::ParticleStore* particles_ = nullptr;
  std::unique_ptr<des::coupling::GasParticleCoupling> coupling_;
  des::coupling::GasMomentumExchange exchange_;
  std::array<std::vector<double>, 3> u_, grad_p_;
  std::vector<double> rho_, mu_;
  bool have_fields_ = false;
  bool initial_fraction_pending_ = false;  // new run: eps_g from the particles before step 1
  std::string why_;
};

}  // namespace tribofix::run

// The DEM substep loop (issue 3 item 5; mfix.md §5.6 order): per fluid step DT, n = ceil(DT /
// DTSOLID) substeps (the last one shortened to land on t + DT), each: neighbours (if displaced)
// -> contact forces (+ contact events) -> gravity -> usr1_des (modules add forces) -> integrate
// -> escapes and NaN checks -> usr2_des. usr0_des before, usr3_des after the substeps.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <limits>
#include <string>
#include <vector>

#include "des/contact/collision_time.h"
#include "des/contact/contact_parameters.h"
#include "des/domain.h"
#include "des/integrator.h"
#include "des/neighbor_list.h"
#include "des/particle_store.h"
#include "usr/tribofix_usr.h"

namespace tribofix::des {

enum class DesCallPoint { Usr0, Usr1, Usr2, Usr3 };

// What the DEM asks of its caller: the usrN_des hooks of the selected modules and the contact
// events. Calls return false when a hook failed; the DEM then stops.
class DesHooks {
 public:
  virtual ~DesHooks() = default;
  virtual bool call(DesCallPoint point, double des_time, double dtsolid) = 0;
  virtual bool wants_contact_events() const = 0;
  virtual bool contact_events(std::span<const tfx_contact_event> events) = 0;
  // False when call(point) does nothing with the particles (no module hooks there). With
  // usr1_des idle and no contact events wanted, the DEM integrates each block of particles
  // inside its force sweep, before the (still made) usr1_des call.
  virtual bool acts_at(DesCallPoint /*point*/) const { return true; }
  // False when nothing at usr2_des reads the substep's forces (it may still move particles):
  // the fused sweep then clears the accumulators while they are in cache. By default whoever
  // acts at usr2_des may read them.
  virtual bool reads_forces_after_substep() const { return acts_at(DesCallPoint::Usr2); }
  // True when the caller rebuilds the neighbour list itself whenever a particle moved more than
  // skin/2 since the last build (the parallel DEM's global rebuilds, docs/parallel.md): the DEM
  // then skips its own displacement test, which could never fire.
  virtual bool rebuilds_neighbors() const { return false; }
  // Solvers with copy rows (DemSolver::set_copy_rows), every substep: the parallel DEM's
  // reverse message, which sends the copies' accumulated reactions to their owners (every
  // cross-rank pair is computed once), in two halves. start: as soon as the copies'
  // accumulators are complete (after the pairs of the rows that can touch a copy, and the
  // contact events), so the message travels while the fused sweep goes on; failed: this rank
  // stops (its peers learn it from the message). finish: before the receiving rows are
  // integrated and before usr1_des; false stops the run (this rank or a peer failed).
  virtual void start_pair_force_exchange(bool /*failed*/) {}
  // Between start and finish, every few blocks of the fused sweep: lets MPI move the message
  // (Open MPI progresses a non-blocking collective only inside MPI calls).
  virtual void progress_pair_force_exchange() {}
  virtual bool finish_pair_force_exchange() { return true; }
  // Between start and finish when the sweep is not fused (usr1_des acts, e.g. CFD-DEM): forces
  // on the own rows (not the copies) that do not depend on the pair forces (the gas forces), added
  // while the reactions travel. A rank that finished its pairs first then works instead of
  // waiting, and the wait at finish is for the two stages' imbalance together (a rank with more
  // contacts but fewer particles). Whatever it adds is not added again at usr1_des.
  virtual void while_pair_forces_travel() {}
};

struct DemSettings {
  Integrator integrator = Integrator::Euler;
  double dtsolid = 0.0;               // s
  double collision_time = 0.0;        // s, for messages
  double skin = 0.0;                  // m, neighbour skin
  long neighbor_interval = 0;         // NEIGHBOR_SEARCH_N as a maximum interval; 0 = displacement only
  // Re-sort the particles by cell every n neighbour rebuilds (0 = never). Every rebuild: the
  // permutation is a small part of a rebuild, and the sorted build and the sweeps after it are
  // faster (loose 140k bed through DemSolver: +7 % against every 20th).
  long sort_interval = 1;
  double overlap_warn = 0.10;         // fraction of the smaller radius: warning
  double overlap_abort = 0.50;        // fraction of the smaller radius: the run stops
  // Largest move of a particle in one substep, in its radius: beyond it the run stops, as the
  // particle could step over a contact unseen (pass through a particle or a wall) or land in one
  // deeper than overlap_abort. Off (infinite) unless set: a run sets DES_OVERLAP_ABORT here
  // (model/run/dem_step.cpp); tests of free particles with a coarse DTSOLID leave it off.
  double substep_move_limit = std::numeric_limits<double>::infinity();
};

struct DemStats {
  std::size_t contacts = 0;           // particle-particle + wall contacts in the last substep
  double max_overlap_ratio = 0.0;     // largest overlap / smaller radius in the last fluid step
  long escapes = 0;                   // particles that left the box since the start of the run
  double escaped_mass = 0.0;          // kg, of those
  long outflows = 0;                  // particles removed through outlets (PO, MO) since the start
  double outflow_mass = 0.0;          // kg, of those
  std::vector<long> outflows_by_outlet;  // per Domain::outlets entry
  long substeps = 0;                  // substeps since the start of this invocation
};

class DemSolver {
 public:
  DemSolver(ParticleStore particles, Domain domain, contact::ContactTable table, DemSettings settings);

  ParticleStore& particles() { return particles_; }
  const ParticleStore& particles() const { return particles_; }
  NeighborList& neighbors() { return neighbors_; }
  const Domain& domain() const { return domain_; }
  const DemSettings& settings() const { return settings_; }
  void limit_substep_move(double radii) { settings_.substep_move_limit = radii; }
  // Only the rows [0, rows) are checked for escapes, outflows and non-finite values (default:
  // all). The parallel DEM keeps copies of foreign particles after its own rows; their owners
  // check them, and a copy is never removed here (its integration is thrown away).
  void set_checked_rows(std::size_t rows) { checked_rows_ = rows; }
  // Several ranks (model/parallel/dem_parallel.h): rows [copies, n) are copies of other ranks'
  // particles. The list holds each of their pairs with an own particle on one rank only, so
  // their accumulators collect the reactions that the DesHooks pair force exchange sends to
  // the owners. Only the own rows [0, receiving) may touch a copy or receive a reaction: the
  // exchange starts once their pairs are done, and they are integrated after it (the fused
  // sweep integrates the others block by block meanwhile). Copies get no wall contacts and are
  // not integrated (their owners overwrite them after the substep).
  void set_copy_rows(std::size_t receiving, std::size_t copies) {
    receiving_rows_ = std::min(receiving, copies);
    copy_rows_ = copies;
  }
  bool has_copy_rows() const { return copy_rows_ != static_cast<std::size_t>(-1); }
  const DemStats& stats() const { return stats_; }
  DemStats& stats() { return stats_; }
  double kinetic_energy() const;  // translational + rotational, J

  // Adds the columns the loop needs (wall springs, integrator state) and builds the neighbour
  // list; for velocity Verlet on a new run, evaluates the initial forces (a restored run has
  // them in its restart). Call once before advance(), after the particles are loaded or restored.
  void prepare(bool restored);
  // A full neighbour rebuild (with re-sort) at a point both a continuous and a restarted run
  // pass through, so that a restart continues bit-identically. Called before restart writes.
  void rebuild_neighbors();

  // Advances from t to t + dt. False when the run must stop; failure() says why.
  bool advance(double t, double dt, const std::array<double, 3>& gravity, DesHooks& hooks);
  const std::string& failure() const { return failure_; }
  // Warnings raised in the last advance (overlap, escapes), for the log.
  std::vector<std::string> take_warnings();
  // Notes of the last advance that are no problem (outflows through outlets), for the log.
  std::vector<std::string> take_notes();

  // Neighbour pair payload handles: tangential spring (3), contact state (2: in contact, max overlap).
  std::size_t spring_payload() const { return spring_payload_; }
  std::size_t state_payload() const { return state_payload_; }

 private:
  void compute_forces(double dt, bool deliver_events);
  // The particle-pair sweep in blocks of particles; with Fused, also the walls, the integration
  // and the escape/NaN pre-check of each block (see dem_solver.cpp).
  enum class Kernel { Hertz, Lsd, PerPair };  // the contact model, fixed at compile time when uniform
  template <Kernel K, bool Events, bool Fused>
  void sweep(double dt, const PostForceUpdate* update, bool clear_after);
  void pair_sweep(double dt, bool events, const PostForceUpdate* update, bool clear_after);
  void wall_candidates();
  void wall_forces(std::size_t begin, std::size_t end, double dt, bool events);
  // h: the substep just taken; a particle that moved more than substep_move_limit of its radius
  // in it fails the test too (see check_particles).
  bool inside_and_finite(std::size_t begin, std::size_t end, double h) const;
  bool check_particles(double time, double h);
  std::string overlap_abort_message() const;  // the stop at DES_OVERLAP_ABORT, with what to change
  std::string overlap_remedy() const;         // what to change, for the overlap warning and stop
  void refresh_list_cache();
  // Fused sweep with copy rows: the receiving rows' integration and checks after the exchange.
  void finish_receiving(const PostForceUpdate& update, bool clear_after, double h);

  ParticleStore particles_;
  Domain domain_;
  contact::ContactTable table_;
  DemSettings settings_;
  NeighborList neighbors_;
  DemStats stats_;
  std::size_t spring_payload_ = 0;
  std::size_t state_payload_ = 0;
  std::array<std::size_t, 3> wall_spring_col_{};    // first of 3 columns per axis
  std::array<std::size_t, 3> wall_state_col_{};     // max overlap per axis (0 = no contact)
  Kernel kernel_ = Kernel::PerPair;
  bool first_ab2_step_ = true;
  bool prepared_ = false;
  std::vector<tfx_contact_event> events_;
  // Derived from the neighbour list (refreshed after each build and at each advance): the row of
  // each slot, a byte per slot that mirrors "in contact" of the state payload (so the sweep does
  // not read 16 bytes of state for the ~90 % of pairs that do not touch), the touching slots of
  // the current block, and per block the end of the particles its pairs reach.
  long cached_builds_ = -1;
  LargeVector<std::uint32_t> slot_row_;
  LargeVector<std::uint8_t> touched_;
  std::vector<std::uint32_t> hits_;
  std::vector<std::uint32_t> block_reach_;
  std::array<std::vector<std::uint32_t>, 3> wall_candidates_;  // per axis, see wall_candidates()
  bool block_ok_ = true;           // fused sweep: every particle integrated so far is inside and finite
  bool forces_zero_ = false;       // every force and torque accumulator is zero (see advance())
  std::size_t checked_rows_ = static_cast<std::size_t>(-1);  // set_checked_rows
  std::size_t receiving_rows_ = 0;  // set_copy_rows
  std::size_t copy_rows_ = static_cast<std::size_t>(-1);
  DesHooks* exchange_due_ = nullptr;  // fused sweep: start the pair force exchange when it can
  bool block_displaced_ = false;   // fused sweep: one of them moved beyond skin/2 since the last build
  std::vector<std::uint8_t> escape_flags_;
  std::vector<std::string> warnings_;
  std::vector<std::string> notes_;
  std::vector<long> outflows_this_advance_;  // per outlet
  std::string failure_;
  double max_ratio_step_ = 0.0;
  std::int64_t max_ratio_ids_[2] = {0, 0};
};

// Column names of the wall contact history (for output filters and tests).
std::string wall_spring_column(int axis, int component);
std::string wall_state_column(int axis);

}  // namespace tribofix::des

// The benchmark's DEM step: neighbour update -> one sweep that computes the contact forces of
// particle i's half-list row and its wall contacts and then integrates i -> next substep.
//
// Fusing the integration into the force sweep is exact for a half list sorted by i with j > i:
// row i holds the pairs (i, j > i) and the rows k < i hold the pairs (k, i), so once row i is done
// the force on i is complete, and no later row reads i. The forces therefore all use the
// positions and velocities at the start of the substep, as a separate integration pass would,
// with bit-identical results (same accumulation order); the particle's data is integrated while
// it is still in cache, and the forces are zeroed there too.
//
// Contact law: des/contact/contact_force.h (the product kernel, Hertz with Mindlin-type
// tangential spring and Coulomb friction), instantiated for Hertz at compile time, one
// PairContact for the single phase hoisted out of the loop. Integration: semi-implicit Euler
// (MFIX's EULER). Walls: the bottom z = 0 and the four side faces (SearchBox has no periodic
// axes, so the §8 periodic x-y cross-section is replaced by side walls), each a Hertz contact
// with history; the particles that may touch a wall are listed at each neighbour rebuild
// (distance < r + skin), with their springs carried by (id, wall).
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <vector>

#include "des/contact/contact_force.h"
#include "des/contact/contact_parameters.h"
#include "des/neighbor_list.h"
#include "des/particle_store.h"

namespace tribofix::bench {

struct StepTimes {
  double check = 0.0;     // s, NeighborList::update() calls that did not rebuild (displacement check)
  double rebuild = 0.0;   // s, update() calls that rebuilt (+ the wall candidate lists)
  double sweep = 0.0;     // s, forces + integration
  long rebuilds = 0;
};

struct StepCounts {
  std::size_t pair_contacts = 0;   // touching pairs in the last substep
  std::size_t wall_contacts = 0;
  double max_overlap = 0.0;        // m, over the run
};

// Blocked (default) and Rowwise fuse the integration into the force sweep; Separate is the
// plain shape (all forces, then all particles integrated), kept as the reference the fused
// shapes must reproduce bit for bit.
enum class LoopShape { Blocked, Rowwise, Separate };

struct Columns;

// Of x, v, w in id order (ids 1..N): equal for equal trajectories, whatever the storage order.
std::uint64_t state_hash(const des::ParticleStore& store);

class BenchDem {
 public:
  BenchDem(des::ParticleStore& store, const des::SearchBox& box, des::NeighborList::Settings settings,
           des::contact::PairContact pair, des::contact::PairContact wall, double dt,
           std::array<double, 3> gravity);

  void set_loop(LoopShape loop) { loop_ = loop; }
  void prepare();          // first build (+ sort) and wall candidates
  void step(long substep);  // one substep of dt

  const StepTimes& times() const { return times_; }
  void reset_times() { times_ = StepTimes{}; }
  const StepCounts& counts() const { return counts_; }
  const des::NeighborList& list() const { return list_; }
  std::size_t bytes() const;  // held by the stepper beyond the store and the list (wall lists)
  std::size_t wall_candidates() const { return wall_index_.size(); }
  double kinetic_energy() const;
  std::uint64_t state_hash() const;  // of x, v, w in id order: equal for equal trajectories

 private:
  void rebuild_wall_candidates();
  void rebuild_touched();
  void sweep_rows(bool fused);
  void sweep_rowwise();
  void sweep_blocked();
  void sweep_separate();
  void pair_contact(const Columns& c, std::size_t i, std::size_t j, double* spring, const des::contact::ContactGeometry& g);
  void wall_contacts(const Columns& c, std::size_t begin, std::size_t end, std::size_t& contacts, double& max_overlap);

  static constexpr std::size_t kBlock = 256;
  LoopShape loop_ = LoopShape::Blocked;
  des::ParticleStore& store_;
  des::SearchBox box_;
  des::NeighborList list_;
  des::contact::PairContact pair_;
  des::contact::PairContact wall_;
  double dt_;
  std::array<double, 3> gravity_;
  std::size_t spring_ = 0;
  // Per list slot: 1 when the slot's spring may be non-zero (the pair touched at the last
  // substep). Saves reading the 24-byte springs of the non-touching pairs; rebuilt from the
  // springs after each list rebuild.
  std::vector<std::uint8_t> touched_;
  std::vector<std::uint32_t> slot_row_;  // the row (particle i) of each slot, for the blocked sweep
  std::vector<std::uint32_t> hits_;      // touching slots of the current block
  StepTimes times_;
  StepCounts counts_;
  // Wall candidates in increasing particle index: particle, wall (0..4), spring (3 doubles).
  std::vector<std::uint32_t> wall_index_;
  std::vector<std::uint8_t> wall_id_;
  std::vector<std::int64_t> wall_key_id_;  // particle id of each candidate (carrying)
  std::vector<double> wall_spring_;
  // Carrying wall springs across rebuilds: (id << 3 | wall) keys of the non-zero ones, sorted.
  std::vector<std::pair<std::uint64_t, std::array<double, 3>>> wall_carry_;
};

}  // namespace tribofix::bench

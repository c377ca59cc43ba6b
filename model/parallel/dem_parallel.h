// The DEM on several MPI ranks (issue 7 item 3, docs/parallel.md "The DEM on N ranks"): drives
// des::DemSolver with the decomposition layer without changing the serial sweep.
//
// Each rank's solver store holds its owned particles (rows [0, owned)) followed by ghost copies
// of every foreign particle within D = 2 r_max + skin of one of its cells (the neighbour list's
// cut-off). Every pair is computed once: the list holds the owned-owned pairs and an
// owned-ghost pair only on the rank tfx_computes_cross_pair gives it to (a hash of the two ids
// picks the lower or the higher id's owner, so a boundary's pairs split evenly; a partner of an
// owned particle that can touch it before the next rebuild is a ghost here, see below). The
// reactions accumulated on the ghost rows go back to their owners in the reverse message of the substep
// (start/finish_pair_force_exchange, before usr1_des); the owned particles that are ghosts
// elsewhere are the first owned rows: the message starts once their pairs are done, and they are
// integrated after it. DES_CROSS_RANK_PAIRS = 'TWICE' instead computes a cross-rank pair on both
// ranks (each keeps its own half; no reverse message). The ghosts are not integrated: their x, v, omega are
// overwritten from their owners after every substep (refresh).
//
// Two messages per substep with the same counts: the reverse one (forces, MPI_Ialltoallv), and
// the forward one that carries every rank's flags (moved beyond skin/2, lost rows, failed)
// together with the ghost update, so the decision and the refresh cost one collective
// (DemParallel::exchange).
//
// Global rebuilds. After a substep, when any owned particle on any rank moved more than skin/2
// since the last global rebuild (the neighbour list's own rule, so the list never rebuilds on
// its own in between), all ranks: collect the contact history of the pairs with an owned
// particle that changes owner, drop the ghosts, migrate particles to the owner of their cell,
// send each history entry to the new owner of each such particle of the pair, sort the owned
// particles by cell, build the ghosts, rebuild the list (which carries the history of the pairs
// it listed before, by id) and overwrite the history of the pairs from the entries. A pair's
// listing rank follows from its particles' owners, so a pair listed here after the rebuild
// whose particles kept their owners was listed here before it. Between rebuilds every particle moves less than skin/2, so a pair
// (i owned, j) that touches before the next rebuild was closer than r_i + r_j + skin at it, and
// j is within 2 r_max + skin of i's cell: j is held here and the pair is in the list.
//
// History entries carry the tangential spring oriented from the lower id to the higher (the
// sweep's spring is relative to the pair's first row; ranks hold the two rows in either order).
#pragma once

#include <mpi.h>

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "des/dem_solver.h"
#include "model/grid/cartesian_grid.h"
#include "model/input/deck.h"
#include "model/parallel/load_balance.h"
#include "model/parallel/ownership_map.h"
#include "model/parallel/particle_migration.h"

namespace tribofix::parallel {

// Contact history of one pair: ids (lower first), spring (3, oriented lower -> higher), state (2).
struct PairHistory {
  std::int64_t lo = 0, hi = 0;
  std::array<double, 5> values{};
};

struct DemTotals {
  double particles = 0.0;       // owned, summed
  double mass = 0.0;            // kg
  double kinetic_energy = 0.0;  // J, translational + rotational
  double contacts = 0.0;        // pair (each once) + wall contacts of the last substep
  double max_overlap_ratio = 0.0;
  double escapes = 0.0;         // particles that left the domain since the start, summed
  double outflows = 0.0;        // particles that left through outlets since the start, summed
  double particles_max = 0.0;   // owned particles of the fullest rank (load imbalance = max / mean)
  double evaluated = 0.0;       // contacts the ranks evaluated in the last substep, summed (= contacts)
};

class DemParallel {
 public:
  // Collective. The ownership grid is IMAX x JMAX x KMAX when IMAX and JMAX are given, else the
  // DEM box cut into cells of 4 largest diameters (at least 1 per axis). Throws
  // std::runtime_error (same message on every rank) for a bad decomposition.
  DemParallel(MPI_Comm comm, const input::Deck& deck, const std::string& input_file, const des::DemSolver& solver);
  ~DemParallel();
  DemParallel(const DemParallel&) = delete;
  DemParallel& operator=(const DemParallel&) = delete;

  int rank() const { return rank_; }
  int ranks() const { return size_; }
  bool root() const { return rank_ == 0; }
  const OwnershipMap& map() const { return map_; }
  std::string describe() const;

  // Collective, once after solver.prepare() (and the serial restart's history applied): every
  // rank holds the same particles; keeps the owned ones, builds the ghosts and the list, and
  // keeps the contact history of the full list (a restart's) for the owned pairs.
  void start(des::DemSolver& solver);
  // Collective, after every substep (the usr2_des point): refresh or global rebuild. False when
  // the run must stop (all ranks agree); failure() then says why unless a peer failed.
  bool after_substep(des::DemSolver& solver);
  // Collective: the agreement after DemSolver::advance. True when every rank succeeded. Call it
  // unless after_substep already returned false (the peers have agreed then).
  bool agree(bool ok);
  // Collective, in every substep (the DesHooks pair force exchange): every cross-rank pair is in
  // one rank's list only (tfx_computes_cross_pair), so the forces and torques accumulated on
  // the ghost rows, and the reverse columns, are sent to their owners (start: MPI_Ialltoallv)
  // and added there in source-rank order (finish: MPI_Wait). The reverse columns' ghost rows are
  // then zeroed. failed: this rank stops; finish is then false on every rank
  // (collective_failure()).
  void start_pair_force_exchange(des::DemSolver& solver, bool failed);
  bool finish_pair_force_exchange(des::DemSolver& solver);
  void progress_pair_force_exchange();  // MPI_Test between start and finish (not collective)
  // Collective, at usr0_des of every fluid step: a rank whose hooks failed there stops with its
  // peers before the substeps (whose reverse message is non-blocking: it would not meet agree()).
  // False on every rank when one failed (collective_failure()).
  bool agree_before_substeps(bool ok);
  // Collective: the failure text of the lowest failing rank, on every rank.
  std::string failure_text(const std::string& mine);
  // Collective: every rank's lines (the solver's warnings and notes of a fluid step) on rank 0,
  // in rank order, another rank's prefixed "rank r: "; empty on the other ranks. Only rank 0
  // logs, so without it an escape or an outflow on another rank would leave no line.
  std::vector<std::string> gather_lines(const std::vector<std::string>& mine) const;
  bool collective_failure() const { return collective_failure_; }
  const std::string& failure() const { return failure_; }

  // Collective, between fluid steps (the same time on every rank): dynamic load balance. Every
  // DLB_DT of simulated time the particles per rank are counted; when max/mean exceeds
  // DLB_IMBALANCE, a new METIS map is computed from the particles per cell now and every rank
  // rebuilds onto it (migration with contact history, as at a global rebuild). Returns the log
  // line of the check ("" when none was due or DLB_DT is undefined).
  // step_start: the fluid step's start (the first call starts the DLB_DT clock there); time: its end.
  std::string rebalance_if_due(des::DemSolver& solver, double step_start, double time);
  long rebalances() const { return rebalances_; }

  // Collective: particles per rank (imbalance max/mean), ghosts, rebuilds and migrations, one line.
  // The line also compares the contacts the ranks evaluated in the last substep (summed) with
  // the distinct contacts (totals): equal when every cross-rank pair is computed once.
  std::string summary(const des::DemSolver& solver) const;
  // Collective: global sums and maxima for the monitor.
  DemTotals totals(const des::DemSolver& solver) const;
  // Collective: the owned particles of every rank gathered into `into` on rank 0 (others: untouched),
  // with next_id the maximum over the ranks.
  void gather(const des::ParticleStore& store, des::ParticleStore& into) const;
  // The contact history this rank writes into a collective restart (pair_history_io.h): every
  // pair with an owned particle, each pair on one rank only (both owned: here; an owned and a
  // ghost: on the rank tfx_computes_cross_pair gives it to). Not collective.
  std::vector<PairHistory> restart_history(const des::DemSolver& solver) const;
  // Writes entries into the payloads of list (built over the gathered particles, or this rank's
  // after a global rebuild). A listed pair without an entry is zeroed (Zero: the entries are the
  // whole history) or keeps what the list carried across its build (Keep: the entries are the
  // pairs that changed owner).
  enum class MissingHistory { Zero, Keep };
  static void apply_history(des::NeighborList& list, const des::ParticleStore& store, std::size_t spring,
                            std::size_t state, const std::vector<PairHistory>& entries, std::size_t owned,
                            MissingHistory missing = MissingHistory::Zero);

  // Modules (docs/parallel.md "Electrostatics on N ranks"). Collective when called after start():
  // a real column refreshed into the ghosts after every substep (with x, v, omega: "charge"),
  // and a pair range (a module's pair list: pairs within r_i + r_j + gap) the ghosts must cover:
  // the ghost distance becomes at least 2 r_max + gap + skin (a global rebuild when it grows).
  void add_refresh_column(std::size_t column);
  // A real column whose ghost rows a module writes during the contact events of a substep (a
  // charge transfer to a partner held as a ghost): added to the owners' rows in the reverse
  // message of the same substep (finish_pair_force_exchange). Collective when called after start().
  void add_reverse_column(std::size_t column);
  // Collective: every ghost row's values of the real columns are added to the owner's row
  // (GhostParticles::reverse_add, source-rank order), then the ghost rows are zeroed.
  void reverse_add(des::DemSolver& solver, std::span<const std::size_t> columns);
  void cover_range(des::DemSolver& solver, double gap);
  double ghost_distance() const { return distance_; }
  bool pairs_once() const { return pairs_once_; }  // DES_CROSS_RANK_PAIRS

  long rebuilds() const { return rebuilds_; }
  long migrated() const { return migrated_; }  // particles this rank sent away
  std::size_t owned() const { return ghosts_ ? ghosts_->owned() : 0; }

 private:
  // owned: this rank's own rows now (fewer than ghosts_->owned() after particles left through an
  // outlet or escaped in the substep; the ghost rows still follow them).
  void rebuild(des::DemSolver& solver, std::size_t owned);
  void build_ghosts_and_list(des::DemSolver& solver);
  // pair_rows (optional): the store rows (i, j) of each returned pair, for routing it to their owners.
  // owned: the own rows (default: ghosts_->owned()). moving (optional, per own row): only the
  // pairs with a flagged own row.
  std::vector<PairHistory> local_history(des::DemSolver& solver, bool owned_only,
                                         std::vector<std::array<std::size_t, 2>>* pair_rows = nullptr,
                                         std::optional<std::size_t> owned = std::nullopt,
                                         const std::vector<std::uint8_t>* moving = nullptr) const;
  // The per-substep message: to every rank, one flag word followed by the refreshed columns of
  // the rows it holds as ghosts (counts fixed between rebuilds). One MPI_Alltoallv carries both
  // the ghost update and the all-ranks agreement (store null: the flag only, the values stale).
  // Returns the OR of every rank's flags.
  int exchange(const des::ParticleStore* store, int flags);
  void setup_exchange();
  // The per-substep MPI_Alltoallv of send_buffer_ into recv_buffer_ (both messages of a
  // substep); returns the OR of the flag words received.
  int send_and_receive();
  std::size_t reverse_width() const;  // doubles per ghost row in the reverse message
  void remember_rebuild_positions(const des::ParticleStore& store);  // x0_, y0_, z0_ of the owned
  std::vector<double*> reverse_columns(des::ParticleStore& store) const;  // forces, torques, modules'
  void sort_owned(des::ParticleStore& store) const;

  MPI_Comm comm_ = MPI_COMM_NULL;  // a duplicate: the DEM's messages never meet others'
  int rank_ = 0, size_ = 1;
  grid::CartesianGrid grid_;
  OwnershipMap map_;
  std::string method_;
  double distance_ = 0.0;  // ghost distance, m
  double skin_ = 0.0;
  double cutoff_ = 0.0;    // 2 r_max + skin
  std::unique_ptr<GhostParticles> ghosts_;
  ColumnSelection refresh_columns_;
  std::vector<double> x0_, y0_, z0_;  // owned positions at the last global rebuild
  std::vector<std::size_t> reverse_columns_;  // module columns of the reverse message
  MPI_Request reverse_request_ = MPI_REQUEST_NULL;
  bool pairs_once_ = true;  // DES_CROSS_RANK_PAIRS = 'ONCE' (else 'TWICE': no reverse message)
  std::vector<int> sent_, held_;  // rows sent to / ghost rows held from each rank
  std::vector<int> send_counts_, send_offsets_, recv_counts_, recv_offsets_;  // exchange(), doubles
  std::vector<double> send_buffer_, recv_buffer_;
  long rebuilds_ = 0;
  long migrated_ = 0;
  long rebalances_ = 0;
  // Wall time (MPI_Wtime, s, cumulative) in the global rebuilds (history routing, migration,
  // ghosts, list) and in the per-substep messages (the blocking exchange and the reverse
  // message's MPI_Wait, so waiting for a slower rank counts here): summary() reports them.
  double rebuild_seconds_ = 0.0, message_seconds_ = 0.0;
  std::optional<double> rebalance_interval_;  // DLB_DT, s (METIS only)
  double imbalance_threshold_ = 1.2;          // DLB_IMBALANCE
  double contact_weight_ = 0.0;               // PARTITION_CONTACT_WEIGHT (METIS only)
  std::optional<RebalancePolicy> policy_;     // started at the first call (the run's start time)
  bool collective_failure_ = false;
  std::string failure_;
};

}  // namespace tribofix::parallel

// Particle migration and ghost particles (design.md §6): a particle is owned by the owner of its
// cell (grid::CartesianGrid::cell_of, which clamps positions outside the box onto the edge
// cells); ghosts are read-only copies of particles within a search distance of a foreign rank's
// cells, appended after the owned particles.
#pragma once

#include <mpi.h>

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "des/particle_store.h"
#include "model/grid/cartesian_grid.h"
#include "model/parallel/ownership_map.h"
#include "model/parallel/particle_exchange.h"

namespace tribofix::parallel {

// The owner rank of every particle of store (rows [0, count)).
std::vector<int> particle_owners(const OwnershipMap& map, const grid::CartesianGrid& grid,
                                 const des::ParticleStore& store, std::size_t count);

// Collective: the number of particles in every cell of the grid, summed over the ranks (rows
// [0, count) of each rank's store: pass the owned count so ghosts are not counted twice); with
// weights (one per row of [0, count)), the sum of the weights instead. The weights of a METIS
// re-partition (metis_partition.h, partition_weights.h) and of load reports.
std::vector<std::int64_t> global_cell_counts(MPI_Comm comm, const grid::CartesianGrid& grid,
                                             const des::ParticleStore& store, std::size_t count,
                                             std::span<const std::int64_t> weights = {});

struct MigrationCounts {
  std::size_t sent = 0;      // particles that left this rank
  std::size_t received = 0;  // particles that arrived
};

// Collective: every particle of store (which must hold owned particles only, no ghosts) whose
// cell another rank owns is sent there with all its columns and removed here. The kept
// particles keep their order; the arrivals follow them, in source-rank order. Throws on
// different column sets (check_same_columns) or a map whose cells differ from the grid's.
MigrationCounts migrate_particles(MPI_Comm comm, const OwnershipMap& map, const grid::CartesianGrid& grid,
                                  des::ParticleStore& store);
// The same with the owners of the rows already known (particle_owners over every row of store:
// the parallel DEM's rebuild has them for routing the contact history).
MigrationCounts migrate_particles(MPI_Comm comm, const OwnershipMap& map, const grid::CartesianGrid& grid,
                                  des::ParticleStore& store, std::span<const int> owners);

// Point-to-box distance test: is the point within distance of the box [lo, hi] (closed)?
bool within_distance(const std::array<double, 3>& x, const std::array<double, 3>& lo,
                     const std::array<double, 3>& hi, double distance);

// The ghost copies on this rank: which owned rows went to which rank, and how many arrived.
class GhostParticles {
 public:
  // Collective: store holds owned particles only; afterwards it holds them followed by the
  // ghost copies of every foreign particle whose centre is within distance of a cell this rank
  // owns (in source-rank order). Block maps test the owner's block box (one box per rank: the
  // slabs, edges and corners near its faces); general maps test each cell within distance of
  // the particle. The grid is not periodic.
  GhostParticles(MPI_Comm comm, const OwnershipMap& map, const grid::CartesianGrid& grid,
                 des::ParticleStore& store, double distance);

  std::size_t owned() const { return owned_; }
  std::size_t ghosts() const { return ghosts_; }
  // Ranks each owned row was sent to as a ghost.
  const std::vector<std::vector<std::size_t>>& sent_rows() const { return sent_rows_; }

  // Collective: re-sends the current values of the selected columns of the same particles into
  // the ghost rows (the per-substep ghost update: positions, velocities, charge).
  void refresh(MPI_Comm comm, des::ParticleStore& store, const ColumnSelection& columns) const;
  // Collective, the reverse direction: the selected real columns of every ghost row are sent
  // back to the particle's owner and added to the owned row (forces and torques a rank computed
  // on its ghosts, deposited quantities). Contributions are added in source-rank order, so the
  // sum is the same in every run. The ghost rows keep their values.
  void reverse_add(MPI_Comm comm, des::ParticleStore& store, std::span<const std::size_t> real_columns) const;
  // Reorders the owned rows (row k becomes row order[k] of now, as ParticleStore::permute;
  // order covers [0, owned)); the ghost rows stay, and the rows sent to each rank are renamed,
  // so the ghosts elsewhere keep their order. Not collective.
  void permute_owned(des::ParticleStore& store, std::span<const std::uint32_t> order);
  // Removes the ghost rows (before migration or re-building).
  void drop(des::ParticleStore& store) const;

 private:
  std::size_t owned_ = 0;
  std::size_t ghosts_ = 0;
  std::vector<std::vector<std::size_t>> sent_rows_;  // per destination rank
  std::vector<std::size_t> received_from_;           // ghost rows per source rank
};

}  // namespace tribofix::parallel

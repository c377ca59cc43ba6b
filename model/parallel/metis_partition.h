// METIS k-way partition of the cell graph (design.md §6, style.md §D.3): vertices are the cells,
// edges the 6-neighbour faces (symmetric CSR, no self-loops, 0-based as METIS wants), and every
// vertex carries two weights, the fluid cost of the cell and the number of particles in it, so
// that METIS_PartGraphKway with ncon = 2 balances the gas solve and the DEM at once.
//
// Debian 12's METIS 5.1.0 dies with SIGFPE for nparts = 1 (KarypisLab/METIS #67): one part is
// answered here without calling METIS. idx_t is 32-bit there: graphs past 2^31 entries are refused.
// A constraint whose weights are all zero (no particles yet) is dropped, ncon = 1.
#pragma once

#include <mpi.h>

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "model/parallel/ownership_map.h"

namespace tribofix::parallel {

// The owner of every cell, in [0, nparts). fluid_cost and particles have one entry per cell
// (particles may be empty: no particle constraint). Throws std::invalid_argument for bad sizes
// or nparts outside [1, cells], std::runtime_error when METIS fails (its code in the message).
// seed fixes METIS's random choices so every run gives the same map.
std::vector<int> metis_partition(std::array<int, 3> cells, std::span<const std::int64_t> fluid_cost,
                                 std::span<const std::int64_t> particles, int nparts, int seed = 1);

// Collective: partitions on rank 0 of comm with rank 0's weights into comm-size parts and
// broadcasts the owners, so every rank holds the same map. An exception on rank 0 is re-thrown
// on every rank (same message), so no rank is left waiting.
OwnershipMap metis_map(MPI_Comm comm, std::array<int, 3> cells, std::span<const std::int64_t> fluid_cost,
                       std::span<const std::int64_t> particles, int seed = 1);

}  // namespace tribofix::parallel

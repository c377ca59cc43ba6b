// What a run on several MPI ranks supports today (docs/parallel.md "The DEM on N ranks"), and
// the few collective decisions of the run loop. A plain `tribofix` (or a test calling the run in
// process without MPI_Init) is one rank.
#pragma once

#include <string>
#include <vector>

#include "model/input/deck.h"

namespace tribofix::run {

struct WorldRanks {
  int rank = 0;
  int size = 1;
};
WorldRanks world_ranks();

// Why this deck cannot run on several ranks yet (empty: it can): the parallel path is the DEM
// (SOLIDS_MODEL(1) = 'DEM'), pure granular or CFD-DEM with the gas replicated on every rank; a
// gas without particles is refused. The modules that act on particles (the electrostatics,
// tribocharging, case plugins) are refused by the run loop by name.
std::vector<std::string> parallel_blockers(const input::Deck& deck);

// Collective over MPI_COMM_WORLD when there are several ranks: rank 0's value on every rank.
int value_of_rank0(int value);

}  // namespace tribofix::run

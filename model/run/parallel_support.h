// What a run on several MPI ranks supports today (docs/parallel.md "The DEM on N ranks"), and
// the few collective decisions of the run loop. A plain `tribofix` (or a test calling the run in
// process without MPI_Init) is one rank.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "model/input/deck.h"

namespace tribofix::run {

struct WorldRanks {
  int rank = 0;
  int size = 1;
};
WorldRanks world_ranks();

// Why this deck cannot run on several ranks yet (empty: it can): the parallel paths are the DEM
// (SOLIDS_MODEL(1) = 'DEM'), pure granular or CFD-DEM, with or without the electrostatics
// modules, and the gas alone (solved in slabs); case plugins are refused by the run loop by name
// (parallel_module).
std::vector<std::string> parallel_blockers(const input::Deck& deck);

// The built-in modules that run on several ranks (the electrostatics: TRIBOCHARGING, ES_FORCES,
// written against owned + ghost rows); every other module (case plugins) is refused there.
bool parallel_module(std::string_view name);

// Collective over MPI_COMM_WORLD when there are several ranks: rank 0's value on every rank.
int value_of_rank0(int value);

// Collective over MPI_COMM_WORLD when there are several ranks (a no-op on one): each value
// replaced by its sum / maximum over the ranks, reduced on rank 0 and broadcast so that every
// rank holds the same bits (the maximum, exact, by one MPI_Allreduce); the modules' tfx_allreduce_sum /
// _max. False on an MPI error.
bool sum_over_world(std::span<double> values);
bool max_over_world(std::span<double> values);

}  // namespace tribofix::run

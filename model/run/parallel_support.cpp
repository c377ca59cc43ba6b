#include "model/run/parallel_support.h"

#include <mpi.h>

#include <algorithm>

#include "des/dem_setup.h"
#include "model/fluid/gas_settings.h"

namespace tribofix::run {

WorldRanks world_ranks() {
  WorldRanks w;
  int initialized = 0, finalized = 0;
  MPI_Initialized(&initialized);
  MPI_Finalized(&finalized);
  if (!initialized || finalized) return w;
  MPI_Comm_rank(MPI_COMM_WORLD, &w.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &w.size);
  return w;
}

std::vector<std::string> parallel_blockers(const input::Deck& deck) {
  std::vector<std::string> out;
  // The DEM, CFD-DEM and the gas alone (solved in slabs, docs/parallel.md "The gas solve on N
  // ranks") run on N ranks.
  if (!des::dem_requested(deck) && !fluid::gas_requested(deck))
    out.emplace_back("only the DEM (SOLIDS_MODEL(1) = 'DEM'), with or without the gas, and the gas alone run in "
                     "parallel");
  return out;
}

int value_of_rank0(int value) {
  if (world_ranks().size <= 1) return value;
  MPI_Bcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return value;
}

namespace {
bool reduce_over_world(std::span<double> values, MPI_Op op) {
  if (world_ranks().size <= 1 || values.empty()) return true;
  std::vector<double> result(values.size());
  const int n = static_cast<int>(values.size());
  if (MPI_Reduce(values.data(), result.data(), n, MPI_DOUBLE, op, 0, MPI_COMM_WORLD) != MPI_SUCCESS) return false;
  if (world_ranks().rank == 0) std::copy(result.begin(), result.end(), values.begin());
  return MPI_Bcast(values.data(), n, MPI_DOUBLE, 0, MPI_COMM_WORLD) == MPI_SUCCESS;
}
}  // namespace

bool parallel_module(std::string_view name) { return name == "TRIBOCHARGING" || name == "ES_FORCES"; }

bool sum_over_world(std::span<double> values) { return reduce_over_world(values, MPI_SUM); }
// A maximum is exact, so MPI_Allreduce gives every rank the same bits in one collective.
bool max_over_world(std::span<double> values) {
  if (world_ranks().size <= 1 || values.empty()) return true;
  return MPI_Allreduce(MPI_IN_PLACE, values.data(), static_cast<int>(values.size()), MPI_DOUBLE, MPI_MAX,
                       MPI_COMM_WORLD) == MPI_SUCCESS;
}

}  // namespace tribofix::run

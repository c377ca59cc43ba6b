#include "model/parallel/metis_partition.h"

#include <metis.h>

#include <limits>
#include <stdexcept>
#include <string>

#include "model/parallel/mpi_util.h"

namespace tribofix::parallel {
namespace {

const char* metis_status(int code) {
  switch (code) {
    case METIS_ERROR_INPUT: return "METIS_ERROR_INPUT (bad graph or options)";
    case METIS_ERROR_MEMORY: return "METIS_ERROR_MEMORY (out of memory)";
    default: return "METIS_ERROR";
  }
}

idx_t to_idx(std::int64_t value, const char* what) {
  if (value < 0 || value > std::numeric_limits<idx_t>::max())
    throw std::invalid_argument(std::string("METIS partition: ") + what + " " + std::to_string(value) +
                                " does not fit METIS's 32-bit idx_t");
  return static_cast<idx_t>(value);
}

}  // namespace

std::vector<int> metis_partition(std::array<int, 3> cells, std::span<const std::int64_t> fluid_cost,
                                 std::span<const std::int64_t> particles, int nparts, int seed) {
  const std::int64_t n = static_cast<std::int64_t>(cells[0]) * cells[1] * cells[2];
  if (cells[0] < 1 || cells[1] < 1 || cells[2] < 1) throw std::invalid_argument("METIS partition: a grid axis has no cells");
  if (static_cast<std::int64_t>(fluid_cost.size()) != n)
    throw std::invalid_argument("METIS partition: " + std::to_string(fluid_cost.size()) + " fluid weights for " +
                                std::to_string(n) + " cells");
  if (!particles.empty() && static_cast<std::int64_t>(particles.size()) != n)
    throw std::invalid_argument("METIS partition: " + std::to_string(particles.size()) + " particle counts for " +
                                std::to_string(n) + " cells");
  if (nparts < 1 || nparts > n)
    throw std::invalid_argument("METIS partition: " + std::to_string(nparts) + " parts of " + std::to_string(n) +
                                " cells (expected 1 to the cell count)");
  if (nparts == 1) return std::vector<int>(static_cast<std::size_t>(n), 0);  // METIS 5.1 SIGFPE guard

  // CSR of the 6-neighbour graph; each internal face appears twice (once from each side).
  const std::int64_t faces2 = 2 * (static_cast<std::int64_t>(cells[0] - 1) * cells[1] * cells[2] +
                                   static_cast<std::int64_t>(cells[0]) * (cells[1] - 1) * cells[2] +
                                   static_cast<std::int64_t>(cells[0]) * cells[1] * (cells[2] - 1));
  to_idx(n, "cell count");
  to_idx(faces2, "adjacency size");
  std::vector<idx_t> xadj, adjncy;
  xadj.reserve(static_cast<std::size_t>(n) + 1);
  adjncy.reserve(static_cast<std::size_t>(faces2));
  xadj.push_back(0);
  const auto id = [&](int i, int j, int k) { return static_cast<idx_t>(i + cells[0] * (j + cells[1] * k)); };
  for (int k = 0; k < cells[2]; ++k)
    for (int j = 0; j < cells[1]; ++j)
      for (int i = 0; i < cells[0]; ++i) {
        if (k > 0) adjncy.push_back(id(i, j, k - 1));
        if (j > 0) adjncy.push_back(id(i, j - 1, k));
        if (i > 0) adjncy.push_back(id(i - 1, j, k));
        if (i + 1 < cells[0]) adjncy.push_back(id(i + 1, j, k));
        if (j + 1 < cells[1]) adjncy.push_back(id(i, j + 1, k));
        if (k + 1 < cells[2]) adjncy.push_back(id(i, j, k + 1));
        xadj.push_back(static_cast<idx_t>(adjncy.size()));
      }

  std::int64_t particle_total = 0;
  for (std::int64_t p : particles) particle_total += p;
  idx_t ncon = particle_total > 0 ? 2 : 1;
  std::vector<idx_t> vwgt(static_cast<std::size_t>(n) * static_cast<std::size_t>(ncon));
  std::int64_t fluid_total = 0;
  for (std::int64_t c = 0; c < n; ++c) {
    const auto s = static_cast<std::size_t>(c);
    vwgt[s * static_cast<std::size_t>(ncon)] = to_idx(fluid_cost[s], "fluid weight");
    fluid_total += fluid_cost[s];
    if (ncon == 2) vwgt[s * 2 + 1] = to_idx(particles[s], "particle count");
  }
  to_idx(fluid_total, "total fluid weight");
  to_idx(particle_total, "total particle count");
  if (fluid_total == 0) throw std::invalid_argument("METIS partition: every fluid weight is zero");

  idx_t options[METIS_NOPTIONS];
  METIS_SetDefaultOptions(options);
  options[METIS_OPTION_NUMBERING] = 0;
  options[METIS_OPTION_SEED] = seed;
  idx_t nvtxs = static_cast<idx_t>(n), parts = nparts, edgecut = 0;
  std::vector<idx_t> part(static_cast<std::size_t>(n), 0);
  const int status = METIS_PartGraphKway(&nvtxs, &ncon, xadj.data(), adjncy.data(), vwgt.data(), nullptr, nullptr,
                                         &parts, nullptr, nullptr, options, &edgecut, part.data());
  if (status != METIS_OK)
    throw std::runtime_error(std::string("METIS_PartGraphKway failed: ") + metis_status(status));
  return std::vector<int>(part.begin(), part.end());
}

OwnershipMap metis_map(MPI_Comm comm, std::array<int, 3> cells, std::span<const std::int64_t> fluid_cost,
                       std::span<const std::int64_t> particles, int seed) {
  const int rank = comm_rank(comm), size = comm_size(comm);
  const std::size_t n = static_cast<std::size_t>(cells[0]) * cells[1] * cells[2];
  std::vector<int> owners(n, 0);
  std::string error;
  if (rank == 0) {
    try {
      owners = metis_partition(cells, fluid_cost, particles, size, seed);
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  // The error (if any) first, so that a failed rank 0 does not leave the others in the broadcast.
  int length = static_cast<int>(error.size());
  mpi_check(MPI_Bcast(&length, 1, MPI_INT, 0, comm), "MPI_Bcast");
  if (length > 0) {
    error.resize(static_cast<std::size_t>(length));
    mpi_check(MPI_Bcast(error.data(), length, MPI_CHAR, 0, comm), "MPI_Bcast");
    throw std::runtime_error(error);
  }
  if (n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::invalid_argument("METIS map: too many cells to broadcast");
  mpi_check(MPI_Bcast(owners.data(), static_cast<int>(n), MPI_INT, 0, comm), "MPI_Bcast");
  return OwnershipMap::from_owners(cells, size, std::move(owners));
}

}  // namespace tribofix::parallel

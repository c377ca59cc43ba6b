#include "model/parallel/particle_migration.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "model/parallel/mpi_util.h"

namespace tribofix::parallel {
namespace {

void check_map_matches(const OwnershipMap& map, const grid::CartesianGrid& grid, MPI_Comm comm) {
  if (map.cells() != grid.cells())
    throw std::invalid_argument("particle migration: the ownership map's cells differ from the grid's");
  if (map.ranks() != comm_size(comm))
    throw std::invalid_argument("particle migration: a map of " + std::to_string(map.ranks()) +
                                " ranks on a communicator of " + std::to_string(comm_size(comm)));
}

std::array<double, 3> position(const des::ParticleStore& store, std::size_t p) {
  return {store.real(des::Real::X)[p], store.real(des::Real::Y)[p], store.real(des::Real::Z)[p]};
}

}  // namespace

bool within_distance(const std::array<double, 3>& x, const std::array<double, 3>& lo,
                     const std::array<double, 3>& hi, double distance) {
  double d2 = 0.0;
  for (std::size_t a = 0; a < 3; ++a) {
    const double out = std::max({lo[a] - x[a], 0.0, x[a] - hi[a]});
    d2 += out * out;
  }
  return d2 <= distance * distance;
}

std::vector<int> particle_owners(const OwnershipMap& map, const grid::CartesianGrid& grid,
                                 const des::ParticleStore& store, std::size_t count) {
  std::vector<int> owners(count);
  for (std::size_t p = 0; p < count; ++p) owners[p] = map.owner(grid.cell(grid.cell_of(position(store, p))));
  return owners;
}

std::vector<std::int64_t> global_cell_counts(MPI_Comm comm, const grid::CartesianGrid& grid,
                                             const des::ParticleStore& store, std::size_t count,
                                             std::span<const std::int64_t> weights) {
  if (count > store.size()) throw std::invalid_argument("cell counts: more rows than the store has");
  if (!weights.empty() && weights.size() != count)
    throw std::invalid_argument("cell counts: " + std::to_string(weights.size()) + " weights for " +
                                std::to_string(count) + " rows");
  std::vector<std::int64_t> local(grid.cell_count(), 0), global(grid.cell_count(), 0);
  for (std::size_t p = 0; p < count; ++p)
    local[grid.cell(grid.cell_of(position(store, p)))] += weights.empty() ? 1 : weights[p];
  // In pieces, so that a large grid never exceeds an int count.
  constexpr std::size_t kPiece = std::size_t{1} << 30;
  for (std::size_t at = 0; at < local.size(); at += kPiece) {
    const int n = static_cast<int>(std::min(kPiece, local.size() - at));
    mpi_check(MPI_Allreduce(local.data() + at, global.data() + at, n, MPI_INT64_T, MPI_SUM, comm), "MPI_Allreduce");
  }
  return global;
}

MigrationCounts migrate_particles(MPI_Comm comm, const OwnershipMap& map, const grid::CartesianGrid& grid,
                                  des::ParticleStore& store) {
  return migrate_particles(comm, map, grid, store, particle_owners(map, grid, store, store.size()));
}

MigrationCounts migrate_particles(MPI_Comm comm, const OwnershipMap& map, const grid::CartesianGrid& grid,
                                  des::ParticleStore& store, std::span<const int> owners) {
  check_map_matches(map, grid, comm);
  check_same_columns(comm, store);
  if (owners.size() != store.size())
    throw std::invalid_argument("particle migration: " + std::to_string(owners.size()) + " owners for " +
                                std::to_string(store.size()) + " rows");
  const int rank = comm_rank(comm), size = comm_size(comm);
  std::vector<std::vector<std::size_t>> rows_to(static_cast<std::size_t>(size));
  std::vector<std::uint8_t> leaving(store.size(), 0);
  MigrationCounts counts;
  for (std::size_t p = 0; p < owners.size(); ++p)
    if (owners[p] != rank) {
      rows_to[static_cast<std::size_t>(owners[p])].push_back(p);
      leaving[p] = 1;
      ++counts.sent;
    }
  const ColumnSelection all = ColumnSelection::all(store);
  const ReceivedRows received = exchange_rows(comm, store, all, rows_to);
  store.remove_flagged(leaving);
  const std::size_t first = store.size();
  store.resize(first + received.rows);
  write_rows(store, all, received, first);
  counts.received = received.rows;
  return counts;
}

GhostParticles::GhostParticles(MPI_Comm comm, const OwnershipMap& map, const grid::CartesianGrid& grid,
                               des::ParticleStore& store, double distance) {
  check_map_matches(map, grid, comm);
  check_same_columns(comm, store);
  if (!(distance >= 0.0)) throw std::invalid_argument("ghost particles: the search distance must be >= 0");
  const int rank = comm_rank(comm), size = comm_size(comm);
  owned_ = store.size();
  sent_rows_.assign(static_cast<std::size_t>(size), {});

  // Each rank's block as a box of coordinates (block maps).
  std::vector<std::array<double, 3>> block_lo, block_hi;
  if (map.is_block()) {
    for (int r = 0; r < size; ++r) {
      const std::array<int, 3> lo = map.block_lo(r), hi = map.block_hi(r);
      std::array<double, 3> xlo{}, xhi{};
      for (int a = 0; a < 3; ++a) {
        xlo[static_cast<std::size_t>(a)] = grid.face_position(a, lo[static_cast<std::size_t>(a)]);
        xhi[static_cast<std::size_t>(a)] = grid.face_position(a, hi[static_cast<std::size_t>(a)]);
      }
      block_lo.push_back(xlo);
      block_hi.push_back(xhi);
    }
  }
  const std::array<int, 3> n = grid.cells();
  // The index range along axis a of the cells within distance of [lo, hi] on that axis, walked
  // out from cell `start` with the per-axis term of within_distance (the same expression), so
  // every cell within_distance accepts is in it.
  const double d2 = distance * distance;
  auto reach = [&](int a, int start, double lo, double hi) {
    auto in_reach = [&](int m) {
      const double out = std::max({grid.face_position(a, m) - hi, 0.0, lo - grid.face_position(a, m + 1)});
      return out * out <= d2;
    };
    int first = start, last = start;
    while (first > 0 && in_reach(first - 1)) --first;
    while (last + 1 < n[static_cast<std::size_t>(a)] && in_reach(last + 1)) ++last;
    return std::array<int, 2>{first, last};
  };
  // Per cell, once (METIS maps): whether every cell within reach of any point of it is this
  // rank's. A particle inside such a cell has a sub-range of the cell's, so no target: most
  // particles skip the per-cell search below (-1: not decided yet).
  std::vector<std::int8_t> interior(map.is_block() ? 0 : map.cell_count(), -1);
  auto interior_cell = [&](const grid::CellIndex& c) {
    std::int8_t& known = interior[grid.cell(c)];
    if (known < 0) {
      const int at[3] = {c.i, c.j, c.k};
      std::array<std::array<int, 2>, 3> range{};
      for (int a = 0; a < 3; ++a)
        range[static_cast<std::size_t>(a)] = reach(a, at[a], grid.face_position(a, at[a]), grid.face_position(a, at[a] + 1));
      known = 1;
      for (int k = range[2][0]; k <= range[2][1] && known; ++k)
        for (int j = range[1][0]; j <= range[1][1] && known; ++j)
          for (int i = range[0][0]; i <= range[0][1]; ++i)
            if (map.owner(i, j, k) != rank) {
              known = 0;
              break;
            }
    }
    return known == 1;
  };
  std::vector<int> targets;
  for (std::size_t p = 0; p < owned_; ++p) {
    const std::array<double, 3> x = position(store, p);
    targets.clear();
    grid::CellIndex c{};
    if (!map.is_block()) {
      c = grid.cell_of(x);
      const bool inside = x[0] >= grid.face_position(0, c.i) && x[0] <= grid.face_position(0, c.i + 1) &&
                          x[1] >= grid.face_position(1, c.j) && x[1] <= grid.face_position(1, c.j + 1) &&
                          x[2] >= grid.face_position(2, c.k) && x[2] <= grid.face_position(2, c.k + 1);
      if (inside && interior_cell(c)) continue;  // outside the grid: the full search
    }
    if (map.is_block()) {
      for (int r = 0; r < size; ++r)
        if (r != rank && within_distance(x, block_lo[static_cast<std::size_t>(r)], block_hi[static_cast<std::size_t>(r)], distance))
          targets.push_back(r);
    } else {
      std::array<int, 3> lo{}, hi{};
      for (int a = 0; a < 3; ++a) {
        const auto s = static_cast<std::size_t>(a);
        const std::array<int, 2> r = reach(a, c[a], x[s], x[s]);
        lo[s] = r[0];
        hi[s] = r[1];
      }
      for (int k = lo[2]; k <= hi[2]; ++k)
        for (int j = lo[1]; j <= hi[1]; ++j)
          for (int i = lo[0]; i <= hi[0]; ++i) {
            const int r = map.owner(i, j, k);
            if (r == rank || std::find(targets.begin(), targets.end(), r) != targets.end()) continue;
            const std::array<double, 3> clo{grid.face_position(0, i), grid.face_position(1, j), grid.face_position(2, k)};
            const std::array<double, 3> chi{grid.face_position(0, i + 1), grid.face_position(1, j + 1),
                                            grid.face_position(2, k + 1)};
            if (within_distance(x, clo, chi, distance)) targets.push_back(r);
          }
    }
    for (int r : targets) sent_rows_[static_cast<std::size_t>(r)].push_back(p);
  }
  const ColumnSelection all = ColumnSelection::all(store);
  const ReceivedRows received = exchange_rows(comm, store, all, sent_rows_);
  store.resize(owned_ + received.rows);
  write_rows(store, all, received, owned_);
  ghosts_ = received.rows;
  received_from_ = received.per_source;
}

void GhostParticles::reverse_add(MPI_Comm comm, des::ParticleStore& store,
                                 std::span<const std::size_t> real_columns) const {
  if (store.size() != owned_ + ghosts_)
    throw std::logic_error("ghost reverse_add: the store was resized since the ghosts were built");
  // Ghost rows go back to their source rank, in the order that rank sent them.
  std::vector<std::vector<std::size_t>> back(received_from_.size());
  std::size_t row = owned_;
  for (std::size_t r = 0; r < received_from_.size(); ++r)
    for (std::size_t k = 0; k < received_from_[r]; ++k) back[r].push_back(row++);
  ColumnSelection columns;
  columns.reals.assign(real_columns.begin(), real_columns.end());
  const ReceivedRows received = exchange_rows(comm, store, columns, back);
  const std::size_t nr = columns.reals.size();
  std::size_t at = 0;
  for (std::size_t r = 0; r < sent_rows_.size(); ++r) {
    if (received.per_source[r] != sent_rows_[r].size())
      throw std::logic_error("ghost reverse_add: rank " + std::to_string(r) + " returned " +
                             std::to_string(received.per_source[r]) + " rows for " +
                             std::to_string(sent_rows_[r].size()) + " ghosts");
    for (std::size_t p : sent_rows_[r]) {
      for (std::size_t c = 0; c < nr; ++c) store.column(columns.reals[c])[p] += received.reals[at * nr + c];
      ++at;
    }
  }
}

void GhostParticles::refresh(MPI_Comm comm, des::ParticleStore& store, const ColumnSelection& columns) const {
  if (store.size() != owned_ + ghosts_)
    throw std::logic_error("ghost refresh: the store was resized since the ghosts were built");
  const ReceivedRows received = exchange_rows(comm, store, columns, sent_rows_);
  if (received.rows != ghosts_) throw std::logic_error("ghost refresh: the ghost count changed");
  write_rows(store, columns, received, owned_);
}

void GhostParticles::permute_owned(des::ParticleStore& store, std::span<const std::uint32_t> order) {
  if (store.size() != owned_ + ghosts_ || order.size() != owned_)
    throw std::logic_error("ghost permute_owned: the order does not cover the owned rows");
  std::vector<std::uint32_t> full(store.size());
  std::vector<std::size_t> new_row(owned_);
  for (std::size_t k = 0; k < owned_; ++k) {
    full[k] = order[k];
    new_row[order[k]] = k;
  }
  for (std::size_t k = owned_; k < full.size(); ++k) full[k] = static_cast<std::uint32_t>(k);
  store.permute(full);
  for (std::vector<std::size_t>& rows : sent_rows_)
    for (std::size_t& row : rows) row = new_row[row];
}

void GhostParticles::drop(des::ParticleStore& store) const {
  if (store.size() != owned_ + ghosts_) throw std::logic_error("ghost drop: the store was resized since the ghosts were built");
  store.resize(owned_);
}

}  // namespace tribofix::parallel

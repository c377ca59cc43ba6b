// Helpers shared by the MPI tests: the rank and size of MPI_COMM_WORLD, the block layouts to try
// at a rank count, a seeded random particle set that every rank generates identically (so a
// rank can check any particle it holds against the reference without messages), and a helper
// that makes a failure on any rank visible on all ranks.
#pragma once

#include <gtest/gtest.h>
#include <mpi.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "des/particle_store.h"
#include "model/grid/cartesian_grid.h"

namespace tribofix::testing {

// Arguments left after GoogleTest removed its own (set by mpi_test_main.cpp).
std::vector<std::string>& mpi_test_arguments();

inline int world_rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}
inline int world_size() {
  int n = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}
// True on every rank when cond holds on every rank (use before a collective-dependent ASSERT).
inline bool everywhere(bool cond) {
  int local = cond ? 1 : 0, global = 0;
  MPI_Allreduce(&local, &global, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  return global == 1;
}

// NODESI x NODESJ x NODESK layouts with product n (n <= 4 in these tests, plus a few 3-D ones).
inline std::vector<std::array<int, 3>> block_layouts(int n) {
  std::vector<std::array<int, 3>> out;
  for (int i = 1; i <= n; ++i)
    for (int j = 1; j <= n; ++j)
      for (int k = 1; k <= n; ++k)
        if (i * j * k == n) out.push_back({i, j, k});
  return out;
}

// The test grid: 12 x 10 x 6 cells over [0,1.2] x [0,1] x [0,0.6] (cells of 0.1 m).
inline grid::CartesianGrid test_grid() {
  geometry::Box box;
  box.lo = {0.0, 0.0, 0.0};
  box.hi = {1.2, 1.0, 0.6};
  return grid::CartesianGrid(box, {12, 10, 6}, false);
}

// count particles, ids 1..count, dense near y = 0 (a settled bed) and with a runtime column
// "charge"; every value of every column is set. Generated the same on every rank.
inline des::ParticleStore reference_particles(std::size_t count, std::uint32_t seed = 2024) {
  des::ParticleStore store;
  const std::size_t charge = store.add_column("charge");
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t p = 0; p < count; ++p) {
    const double y = 1.0 * u(rng) * u(rng);  // denser at the bottom
    const std::size_t i = store.add(1.2 * u(rng), y, 0.6 * u(rng), 0.002 + 0.003 * u(rng), 2500.0 + 100 * u(rng),
                                    1 + static_cast<int>(u(rng) * 2.0));
    for (des::Real c : {des::Real::VX, des::Real::VY, des::Real::VZ, des::Real::WX, des::Real::WY, des::Real::WZ,
                        des::Real::FX, des::Real::TY})
      store.real(c)[i] = u(rng) - 0.5;
    store.column(charge)[i] = 1e-12 * (u(rng) - 0.5);
  }
  return store;
}

// Appends reference particle `row` (all columns) to store.
inline void append_particle(des::ParticleStore& store, const des::ParticleStore& reference, std::size_t row) {
  const std::size_t at = store.size();
  store.resize(at + 1);
  for (std::size_t c = 0; c < reference.real_column_count(); ++c) store.column(c)[at] = reference.column(c)[row];
  for (std::size_t c = 0; c < reference.int_column_count(); ++c)
    store.integer(static_cast<des::Int>(c))[at] = reference.integer(static_cast<des::Int>(c))[row];
}

// Bit-identical comparison of row a of store with row b of reference, every column.
inline bool same_particle(const des::ParticleStore& store, std::size_t a, const des::ParticleStore& reference,
                          std::size_t b) {
  if (store.real_column_count() != reference.real_column_count()) return false;
  for (std::size_t c = 0; c < reference.real_column_count(); ++c)
    if (std::memcmp(&store.column(c)[a], &reference.column(c)[b], sizeof(double)) != 0) return false;
  for (std::size_t c = 0; c < reference.int_column_count(); ++c)
    if (store.integer(static_cast<des::Int>(c))[a] != reference.integer(static_cast<des::Int>(c))[b]) return false;
  return true;
}

}  // namespace tribofix::testing

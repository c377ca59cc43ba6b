// Moving rows of a ParticleStore between ranks, generically over every column (des/
// particle_store.h: fixed and named runtime columns), for migration, ghosts and N->M restarts.
//
// A row travels as its real columns (float64) and its integer columns (int64), each packed
// row-major: row r of a message is values [r nreal, (r+1) nreal) of the real buffer and
// [r nint, (r+1) nint) of the integer buffer. Values are copied bit for bit. Every rank must
// have the same columns in the same order (check_same_columns).
#pragma once

#include <mpi.h>

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "des/particle_store.h"

namespace tribofix::parallel {

// Which columns travel: by default all of them.
struct ColumnSelection {
  std::vector<std::size_t> reals;
  std::vector<std::size_t> ints;
  static ColumnSelection all(const des::ParticleStore& store);
};

// Rows received from the other ranks, in source-rank order (and within a source in the order
// it listed them).
struct ReceivedRows {
  std::vector<double> reals;
  std::vector<std::int64_t> ints;
  std::vector<std::size_t> per_source;  // rows from each rank
  std::size_t rows = 0;
};

// Collective: throws std::runtime_error on every rank when some rank's column names (real and
// integer, in order) differ from rank 0's, naming the rank and the first difference.
void check_same_columns(MPI_Comm comm, const des::ParticleStore& store);

// Collective: sends rows_to[r] (row indices of store) to rank r for every r (rows_to has one
// entry per rank; rows_to[own rank] is sent to itself like the others, and may be empty).
ReceivedRows exchange_rows(MPI_Comm comm, const des::ParticleStore& store, const ColumnSelection& columns,
                           const std::vector<std::vector<std::size_t>>& rows_to);

// Writes received rows into store rows [first, first + received.rows) (which must exist).
void write_rows(des::ParticleStore& store, const ColumnSelection& columns, const ReceivedRows& received,
                std::size_t first);

}  // namespace tribofix::parallel

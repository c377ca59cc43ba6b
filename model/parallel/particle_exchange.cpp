#include "model/parallel/particle_exchange.h"

#include <limits>
#include <stdexcept>
#include <string>

#include "model/parallel/mpi_util.h"

namespace tribofix::parallel {
namespace {

int to_int(std::size_t value, const char* what) {
  if (value > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::runtime_error(std::string("particle exchange: ") + what + " exceeds an MPI count (2^31 - 1)");
  return static_cast<int>(value);
}

std::string column_signature(const des::ParticleStore& store) {
  std::string s = "real:";
  for (std::size_t c = 0; c < store.real_column_count(); ++c) s += store.real_column_name(c) + ",";
  s += " integer:";
  for (std::size_t c = 0; c < store.int_column_count(); ++c) s += store.int_column_name(c) + ",";
  return s;
}

// displacements of counts
std::vector<int> displacements(const std::vector<int>& counts) {
  std::vector<int> d(counts.size(), 0);
  long long at = 0;
  for (std::size_t r = 0; r < counts.size(); ++r) {
    if (at > std::numeric_limits<int>::max()) throw std::runtime_error("particle exchange: message exceeds 2^31 - 1 values");
    d[r] = static_cast<int>(at);
    at += counts[r];
  }
  if (at > std::numeric_limits<int>::max()) throw std::runtime_error("particle exchange: message exceeds 2^31 - 1 values");
  return d;
}

}  // namespace

ColumnSelection ColumnSelection::all(const des::ParticleStore& store) {
  ColumnSelection s;
  for (std::size_t c = 0; c < store.real_column_count(); ++c) s.reals.push_back(c);
  for (std::size_t c = 0; c < store.int_column_count(); ++c) s.ints.push_back(c);
  return s;
}

void check_same_columns(MPI_Comm comm, const des::ParticleStore& store) {
  const std::string mine = column_signature(store);
  std::string root = mine;
  int length = static_cast<int>(root.size());
  mpi_check(MPI_Bcast(&length, 1, MPI_INT, 0, comm), "MPI_Bcast");
  root.resize(static_cast<std::size_t>(length));
  mpi_check(MPI_Bcast(root.data(), length, MPI_CHAR, 0, comm), "MPI_Bcast");
  const int bad = root == mine ? comm_size(comm) : comm_rank(comm);
  int first_bad = 0;
  mpi_check(MPI_Allreduce(&bad, &first_bad, 1, MPI_INT, MPI_MIN, comm), "MPI_Allreduce");
  if (first_bad == comm_size(comm)) return;
  // The offending rank's signature, for the message.
  std::string theirs = mine;
  int their_length = static_cast<int>(theirs.size());
  mpi_check(MPI_Bcast(&their_length, 1, MPI_INT, first_bad, comm), "MPI_Bcast");
  theirs.resize(static_cast<std::size_t>(their_length));
  mpi_check(MPI_Bcast(theirs.data(), their_length, MPI_CHAR, first_bad, comm), "MPI_Bcast");
  throw std::runtime_error("particle columns differ between ranks: rank 0 has " + root + " rank " +
                           std::to_string(first_bad) + " has " + theirs +
                           " (every rank must add the same runtime columns in the same order)");
}

ReceivedRows exchange_rows(MPI_Comm comm, const des::ParticleStore& store, const ColumnSelection& columns,
                           const std::vector<std::vector<std::size_t>>& rows_to) {
  const int size = comm_size(comm);
  if (rows_to.size() != static_cast<std::size_t>(size))
    throw std::invalid_argument("particle exchange: " + std::to_string(rows_to.size()) + " destination lists for " +
                                std::to_string(size) + " ranks");
  const std::size_t nr = columns.reals.size(), ni = columns.ints.size();
  std::vector<int> send_rows(static_cast<std::size_t>(size)), recv_rows(static_cast<std::size_t>(size));
  std::size_t total = 0;
  for (int r = 0; r < size; ++r) {
    send_rows[static_cast<std::size_t>(r)] = to_int(rows_to[static_cast<std::size_t>(r)].size(), "rows to one rank");
    total += rows_to[static_cast<std::size_t>(r)].size();
  }
  mpi_check(MPI_Alltoall(send_rows.data(), 1, MPI_INT, recv_rows.data(), 1, MPI_INT, comm), "MPI_Alltoall");

  std::vector<double> send_reals(total * nr);
  std::vector<std::int64_t> send_ints(total * ni);
  std::size_t row = 0;
  for (const std::vector<std::size_t>& rows : rows_to)
    for (std::size_t p : rows) {
      if (p >= store.size()) throw std::out_of_range("particle exchange: row " + std::to_string(p) + " of " +
                                                     std::to_string(store.size()));
      for (std::size_t c = 0; c < nr; ++c) send_reals[row * nr + c] = store.column(columns.reals[c])[p];
      for (std::size_t c = 0; c < ni; ++c)
        send_ints[row * ni + c] = store.integer(static_cast<des::Int>(columns.ints[c]))[p];
      ++row;
    }

  ReceivedRows out;
  out.per_source.resize(static_cast<std::size_t>(size));
  for (int r = 0; r < size; ++r) {
    out.per_source[static_cast<std::size_t>(r)] = static_cast<std::size_t>(recv_rows[static_cast<std::size_t>(r)]);
    out.rows += out.per_source[static_cast<std::size_t>(r)];
  }
  out.reals.resize(out.rows * nr);
  out.ints.resize(out.rows * ni);

  const auto scaled = [&](const std::vector<int>& rows, std::size_t width) {
    std::vector<int> counts(rows.size());
    for (std::size_t r = 0; r < rows.size(); ++r) counts[r] = to_int(static_cast<std::size_t>(rows[r]) * width, "values to one rank");
    return counts;
  };
  if (nr > 0) {
    const std::vector<int> sc = scaled(send_rows, nr), rc = scaled(recv_rows, nr);
    const std::vector<int> sd = displacements(sc), rd = displacements(rc);
    mpi_check(MPI_Alltoallv(send_reals.data(), sc.data(), sd.data(), MPI_DOUBLE, out.reals.data(), rc.data(),
                            rd.data(), MPI_DOUBLE, comm),
              "MPI_Alltoallv");
  }
  if (ni > 0) {
    const std::vector<int> sc = scaled(send_rows, ni), rc = scaled(recv_rows, ni);
    const std::vector<int> sd = displacements(sc), rd = displacements(rc);
    mpi_check(MPI_Alltoallv(send_ints.data(), sc.data(), sd.data(), MPI_INT64_T, out.ints.data(), rc.data(),
                            rd.data(), MPI_INT64_T, comm),
              "MPI_Alltoallv");
  }
  return out;
}

void write_rows(des::ParticleStore& store, const ColumnSelection& columns, const ReceivedRows& received,
                std::size_t first) {
  if (first + received.rows > store.size())
    throw std::out_of_range("particle exchange: rows " + std::to_string(first) + ".." +
                            std::to_string(first + received.rows) + " outside a store of " + std::to_string(store.size()));
  const std::size_t nr = columns.reals.size(), ni = columns.ints.size();
  for (std::size_t c = 0; c < nr; ++c) {
    double* column = store.column(columns.reals[c]);
    for (std::size_t r = 0; r < received.rows; ++r) column[first + r] = received.reals[r * nr + c];
  }
  for (std::size_t c = 0; c < ni; ++c) {
    std::int64_t* column = store.integer(static_cast<des::Int>(columns.ints[c]));
    for (std::size_t r = 0; r < received.rows; ++r) column[first + r] = received.ints[r * ni + c];
  }
}

}  // namespace tribofix::parallel

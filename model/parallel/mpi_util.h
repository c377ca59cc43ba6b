// Small helpers over the MPI C API used by the decomposition layer (design.md §6): the rank and
// size of a communicator, an all-ranks-agree reduction, and a checked call that turns an MPI
// error code into an exception naming the call.
#pragma once

#include <mpi.h>

#include <cstdint>
#include <stdexcept>
#include <string>

namespace tribofix::parallel {

class MpiError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline void mpi_check(int code, const char* call) {
  if (code == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(code, text, &length);
  throw MpiError(std::string(call) + " failed: " + std::string(text, static_cast<std::size_t>(length)));
}

inline int comm_rank(MPI_Comm comm) {
  int r = 0;
  mpi_check(MPI_Comm_rank(comm, &r), "MPI_Comm_rank");
  return r;
}

inline int comm_size(MPI_Comm comm) {
  int n = 1;
  mpi_check(MPI_Comm_size(comm, &n), "MPI_Comm_size");
  return n;
}

// True on every rank when ok is true on every rank.
inline bool all_ranks(MPI_Comm comm, bool ok) {
  int local = ok ? 1 : 0, global = 0;
  mpi_check(MPI_Allreduce(&local, &global, 1, MPI_INT, MPI_MIN, comm), "MPI_Allreduce");
  return global == 1;
}

inline std::int64_t sum_over_ranks(MPI_Comm comm, std::int64_t value) {
  std::int64_t total = 0;
  mpi_check(MPI_Allreduce(&value, &total, 1, MPI_INT64_T, MPI_SUM, comm), "MPI_Allreduce");
  return total;
}

}  // namespace tribofix::parallel

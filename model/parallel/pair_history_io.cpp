#include "model/parallel/pair_history_io.h"

#include <algorithm>
#include <cstdint>
#include <string>

#include "des/io/h5_util.h"
#include "des/io/particle_restart.h"
#include "model/io/restart_section.h"
#include "model/parallel/mpi_util.h"
#include "model/parallel/parallel_particle_io.h"

namespace tribofix::parallel {
namespace h5 = des::io::h5;
using tribofix::io::RestartError;

void write_pair_history_collective(MPI_Comm comm, hid_t group, const std::vector<PairHistory>& mine) {
  const auto local = static_cast<std::int64_t>(mine.size());
  std::int64_t offset = 0, total = 0;
  mpi_check(MPI_Exscan(&local, &offset, 1, MPI_INT64_T, MPI_SUM, comm), "MPI_Exscan");
  if (comm_rank(comm) == 0) offset = 0;  // MPI_Exscan leaves rank 0's result undefined
  mpi_check(MPI_Allreduce(&local, &total, 1, MPI_INT64_T, MPI_SUM, comm), "MPI_Allreduce");
  std::vector<std::int64_t> ids(2 * mine.size());
  std::vector<double> spring(3 * mine.size()), state(2 * mine.size());
  for (std::size_t e = 0; e < mine.size(); ++e) {
    ids[2 * e] = mine[e].lo;
    ids[2 * e + 1] = mine[e].hi;
    std::copy(mine[e].values.begin(), mine[e].values.begin() + 3, spring.begin() + static_cast<std::ptrdiff_t>(3 * e));
    std::copy(mine[e].values.begin() + 3, mine[e].values.end(), state.begin() + static_cast<std::ptrdiff_t>(2 * e));
  }
  h5::Handle dxpl(H5Pcreate(H5P_DATASET_XFER), H5Pclose);
  if (!dxpl.ok() || H5Pset_dxpl_mpio(dxpl.get(), H5FD_MPIO_COLLECTIVE) < 0)
    throw RestartError("cannot set up a collective HDF5 transfer");
  const auto t = static_cast<hsize_t>(total), s = static_cast<hsize_t>(offset), n = static_cast<hsize_t>(local);
  try {
    h5::write_attribute(group, "layout", std::string(kPairHistoryLayout));
    h5::write_attribute(group, "entries", total);
    write_rows_collective(group, "ids", H5T_NATIVE_INT64, ids.data(), t, s, n, 2, dxpl.get());
    write_rows_collective(group, "spring", H5T_NATIVE_DOUBLE, spring.data(), t, s, n, 3, dxpl.get());
    write_rows_collective(group, "state", H5T_NATIVE_DOUBLE, state.data(), t, s, n, 2, dxpl.get());
  } catch (const std::exception& e) {  // h5::Error and the row writer's std::runtime_error
    throw RestartError(std::string("parallel contact history write: ") + e.what());
  }
}

bool is_pair_history(hid_t group) {
  try {
    return h5::has_attribute(group, "layout") && h5::read_string_attribute(group, "layout") == kPairHistoryLayout;
  } catch (const h5::Error&) {
    return false;
  }
}

std::vector<PairHistory> read_pair_history(hid_t group) {
  const std::string where = h5::file_name(group) + ": restart contact history";
  std::int64_t entries = 0;
  try {
    entries = h5::read_int64_attribute(group, "entries");
  } catch (const h5::Error& e) {
    throw RestartError(where + ": " + e.what());
  }
  if (entries < 0) throw RestartError(where + ": negative entries");
  const std::vector<std::int64_t> ids = des::io::read_restart_int64s(group, "ids", 2);
  const std::vector<double> spring = des::io::read_restart_doubles(group, "spring", 3);
  const std::vector<double> state = des::io::read_restart_doubles(group, "state", 2);
  const auto n = static_cast<std::size_t>(entries);
  if (ids.size() != 2 * n || spring.size() != 3 * n || state.size() != 2 * n)
    throw RestartError(where + ": ids, spring and state do not all hold " + std::to_string(n) +
                       " rows (the attribute entries): a damaged file");
  std::vector<PairHistory> out(n);
  for (std::size_t e = 0; e < n; ++e) {
    out[e].lo = ids[2 * e];
    out[e].hi = ids[2 * e + 1];
    out[e].values = {spring[3 * e], spring[3 * e + 1], spring[3 * e + 2], state[2 * e], state[2 * e + 1]};
  }
  return out;
}

}  // namespace tribofix::parallel

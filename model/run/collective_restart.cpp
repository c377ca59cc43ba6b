#include "model/run/collective_restart.h"

#include <hdf5.h>

#include <system_error>
#include <utility>

#include "des/io/atomic_file.h"
#include "des/io/h5_util.h"
#include "model/parallel/mpi_util.h"
#include "model/parallel/parallel_particle_io.h"

namespace tribofix::run {
namespace {

// The reopened file, closed on scope exit unless closed (and checked) by hand.
struct FileGuard {
  explicit FileGuard(hid_t opened) : id(opened) {}
  ~FileGuard() {
    if (id >= 0) H5Fclose(id);
  }
  FileGuard(const FileGuard&) = delete;
  FileGuard& operator=(const FileGuard&) = delete;
  hid_t id;
};

// Rank 0's text on every rank.
std::string from_rank0(MPI_Comm comm, const std::string& text) {
  int length = static_cast<int>(text.size());
  parallel::mpi_check(MPI_Bcast(&length, 1, MPI_INT, 0, comm), "MPI_Bcast");
  std::string out = parallel::comm_rank(comm) == 0 ? text : std::string(static_cast<std::size_t>(length), '\0');
  if (length > 0) parallel::mpi_check(MPI_Bcast(out.data(), length, MPI_CHAR, 0, comm), "MPI_Bcast");
  return out;
}

// Collective: throws RestartError with the first failing rank's text (rank 0's if it failed)
// on every rank when any rank failed.
void agree(MPI_Comm comm, const std::string& error) {
  const int rank = parallel::comm_rank(comm);
  int mine = error.empty() ? parallel::comm_size(comm) : rank, first = 0;
  parallel::mpi_check(MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, comm), "MPI_Allreduce");
  if (first == parallel::comm_size(comm)) return;
  std::string text = rank == first ? error : std::string();
  int length = static_cast<int>(text.size());
  parallel::mpi_check(MPI_Bcast(&length, 1, MPI_INT, first, comm), "MPI_Bcast");
  text.resize(static_cast<std::size_t>(length));
  if (length > 0) parallel::mpi_check(MPI_Bcast(text.data(), length, MPI_CHAR, first, comm), "MPI_Bcast");
  if (first != 0) text = "rank " + std::to_string(first) + ": " + text;
  throw RestartError(text);
}

}  // namespace

void write_restart_collective(MPI_Comm comm, const std::filesystem::path& file, const RunState& state,
                              const std::string& run_name, const std::vector<const RestartSection*>& sections) {
  const bool root = parallel::comm_rank(comm) == 0;
  // Rank 0's temporary name (it carries rank 0's pid, which the stale-temporary sweep knows).
  const std::filesystem::path temporary = from_rank0(comm, des::io::temporary_path(file).string());
  const auto discard = [&] {
    if (!root) return;
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
  };

  // Pass 1: rank 0, serial HDF5, every section's serial part.
  std::string error;
  if (root) {
    try {
      write_restart_contents(temporary, state, run_name, sections);
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  try {
    agree(comm, error);
  } catch (...) {
    discard();
    throw;
  }

  // Pass 2: every rank, MPI-IO, the distributed parts. A failure of a collective HDF5 call is
  // seen by every rank alike (disk full, quota), so the ranks stay in step up to the agreement.
  try {
    des::io::h5::silence_errors();
    const des::io::h5::Handle fapl = parallel::collective_file_access(comm);
    FileGuard h5(H5Fopen(temporary.c_str(), H5F_ACC_RDWR, fapl.get()));
    if (h5.id < 0) throw RestartError("cannot reopen " + temporary.string() + " with MPI-IO");
    for (const RestartSection* section : sections) {
      const auto* collective = dynamic_cast<const CollectiveRestartSection*>(section);
      if (!collective) continue;
      des::io::h5::Handle group = des::io::h5::open_group(h5.id, section->name());
      collective->write_collective(comm, group.get());
    }
    if (H5Fflush(h5.id, H5F_SCOPE_GLOBAL) < 0) throw RestartError("cannot flush " + temporary.string());
    // Collective close: it writes the last metadata; its failure means a broken file.
    const hid_t id = std::exchange(h5.id, H5I_INVALID_HID);
    if (H5Fclose(id) < 0) throw RestartError("cannot close " + temporary.string() + " (disk full?)");
  } catch (const std::exception& e) {
    error = std::string("the collective restart write of ") + temporary.string() + ": " + e.what();
  }
  try {
    agree(comm, error);
  } catch (...) {
    discard();
    throw;
  }

  // Every rank has closed the file: rank 0 syncs it and renames it over the previous restart.
  if (root) {
    try {
      des::io::commit_file(temporary, file);
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  agree(comm, error);
}

}  // namespace tribofix::run

// RUN_NAME_RES.h5 written by N > 1 ranks (issue 7 item 5; docs/parallel.md "The DEM on N ranks",
// Restart). Two passes into one temporary file, renamed only after both:
//   1. rank 0 writes the file as write_restart_contents does (/run and every section's write(),
//      serial HDF5): the replicated state (gas, module counters, wall charge) exactly as a serial
//      run writes it, rank 0's values, in the serial format;
//   2. every rank reopens the file with MPI-IO (parallel_particle_io.h) and each
//      CollectiveRestartSection adds its distributed part into its group with collective calls:
//      the DEM's particles (write_particles_collective, every rank its owned rows) and contact
//      history (write_pair_history_collective). No rank gathers the particles.
// Why not every section from every rank in one pass: a replicated section must then be written
// with the same values on every rank, and some are not (a module's checkpoint counts this
// rank's events); pass 1 keeps them rank 0's, as before.
// Crash safety as write_restart: the previous restart is replaced only by rename (rank 0, after
// every rank closed the file); on any failure the temporary goes and the old file stays.
#pragma once

#include <mpi.h>

#include <filesystem>
#include <string>
#include <vector>

#include "model/run/restart_file.h"

namespace tribofix::run {

// A section with a part written by every rank (pass 2). write(group) is its serial part (rank 0,
// pass 1: may be empty); write_collective(group) is called on every rank with the same group.
class CollectiveRestartSection : public RestartSection {
 public:
  virtual void write_collective(MPI_Comm comm, hid_t group) const = 0;
};

// Collective over comm (every rank passes the same file, state, run_name and the same list of
// sections, in the same order). Throws RestartError on every rank (rank 0's text) when the
// restart could not be written; the previous restart file is then untouched.
void write_restart_collective(MPI_Comm comm, const std::filesystem::path& file, const RunState& state,
                              const std::string& run_name, const std::vector<const RestartSection*>& sections);

}  // namespace tribofix::run

// Particle snapshots of a parallel run written collectively with parallel HDF5 (issue 7 item 5):
// the file format of des/io/snapshot_writer.h (the same datasets, attributes, xdmf/vertices and
// /gas group), so the XDMF index, ParaView and the readers see no difference from a serial run.
// Each rank writes its owned rows (ghosts excluded) at offset = MPI_Exscan of the owned counts:
// the file holds rank 0's particles, then rank 1's, ... (the serial order is the store's, so
// readers that compare runs sort by id, as the tests do). No rank gathers the particles.
#pragma once

#include <mpi.h>

#include <cstddef>
#include <filesystem>
#include <string>

#include "des/io/snapshot_writer.h"
#include "des/particle_store.h"

namespace tribofix::parallel {

// Collective: writes the snapshot file at `path` (every rank passes the same path, which is the
// temporary name rank 0's SnapshotWriter gives; rank 0 renames it by commit_written after this
// returns, when every rank has closed the file). grid: the gas fields (the same on every rank:
// the gas is replicated), or null. Returns the record (count, datasets, grid) for the index.
// Throws std::runtime_error naming the file on an HDF5 failure (on every rank that failed; the
// caller agrees across ranks).
des::io::SnapshotRecord write_snapshot_collective(MPI_Comm comm, const std::filesystem::path& path,
                                                  const des::ParticleStore& store, std::size_t owned, double time,
                                                  long nstep, const std::string& run_name,
                                                  const des::io::GridSource& grid);

}  // namespace tribofix::parallel

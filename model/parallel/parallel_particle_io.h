// Collective parallel HDF5 writing and reading of the particles (design.md §5-6, style.md §D.2),
// in the layout of the serial restart group (des/io/particle_restart.h), so a file written here
// by N ranks is a restart the serial reader accepts, and the other way round:
//   <group>/           attributes format_version (1), count (global), next_id (max over ranks)
//   <group>/real/<c>   one float64 dataset of count values per real column, attributes dtype, index
//   <group>/int/<c>    one int64 dataset per integer column
// Writing: each rank's first `owned` rows (ghosts excluded) go to rows [offset, offset + owned)
// with offset = MPI_Exscan of the owned counts, so the file holds rank 0's particles, then rank
// 1's, ... Every dataset is created collectively with identical arguments; each rank selects its
// hyperslab (H5Sselect_none with no particles, still taking part) and writes with
// H5FD_MPIO_COLLECTIVE. Values are written as native double / int64, bit for bit.
// Reading onto M ranks (any M, whatever N wrote the file): rank r reads the contiguous share
// [count r / M, count (r+1) / M) collectively; read_particle_file_to_owners then migrates every
// particle to the owner of its cell (particle_migration.h).
#pragma once

#include <hdf5.h>
#include <mpi.h>

#include <cstddef>
#include <filesystem>
#include <string>

#include "des/io/h5_util.h"
#include "des/particle_store.h"
#include "model/grid/cartesian_grid.h"
#include "model/parallel/ownership_map.h"

namespace tribofix::parallel {

// Collective: a file opened for MPI-IO on every rank of comm (collective metadata), for a
// restart whose other sections are written next to the particles (every rank then makes the
// same calls with the same values for scalars and serial arrays). Throw RestartError.
des::io::h5::Handle create_collective_file(MPI_Comm comm, const std::filesystem::path& path);  // truncates
des::io::h5::Handle open_collective_file(MPI_Comm comm, const std::filesystem::path& path);    // read-only
// The file access list those two use (MPI-IO on comm, collective metadata reads and writes), for
// a caller that opens a file itself (model/run/collective_restart.cpp reopens rank 0's file).
des::io::h5::Handle collective_file_access(MPI_Comm comm);

// One dataset `name` of total x width values under `parent` (width 1: a 1-D column; else 2-D
// rows), this rank's rows [start, start + n) from data (n x width, row-major), written with the
// transfer list dxpl (collective: a rank without rows selects none and still takes part).
// Throws std::runtime_error naming the dataset.
void write_rows_collective(hid_t parent, const std::string& name, hid_t type, const void* data, hsize_t total,
                           hsize_t start, hsize_t n, hsize_t width, hid_t dxpl);

// Collective, into an open group of a file opened with an MPI-IO file access list. Throws
// tribofix::io::RestartError naming the dataset on an HDF5 failure.
void write_particles_collective(MPI_Comm comm, hid_t group, const des::ParticleStore& store, std::size_t owned);
// Collective: fills store (which is cleared) with this rank's share of the group's particles,
// adding the runtime columns the file has and the store lacks; throws RestartError when the
// file's columns differ from the store's (names the column).
void read_particles_collective(MPI_Comm comm, hid_t group, des::ParticleStore& store);

// Whole files: the group `group` in a new file path (written as path + ".tmp" and renamed by
// rank 0 once every rank has closed it, so a crash never leaves a half-written file), or read
// from path.
void write_particle_file(MPI_Comm comm, const std::filesystem::path& path, const des::ParticleStore& store,
                         std::size_t owned, const std::string& group = "particles");
void read_particle_file(MPI_Comm comm, const std::filesystem::path& path, des::ParticleStore& store,
                        const std::string& group = "particles");
// read_particle_file, then migrate_particles to the owners of map: the N -> M restart.
void read_particle_file_to_owners(MPI_Comm comm, const std::filesystem::path& path, const OwnershipMap& map,
                                  const grid::CartesianGrid& grid, des::ParticleStore& store,
                                  const std::string& group = "particles");

}  // namespace tribofix::parallel

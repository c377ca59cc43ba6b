// Collective HDF5 particle files at 1, 2 and 4 ranks: round trips, ranks with no particles,
// the serial restart layout both ways, and (with --write=FILE / --read=FILE, separate mpirun
// runs registered as one ctest fixture) a file written by 2 ranks read onto 1 and 4 ranks: the
// same particles, every column bit for bit, each on the owner of its cell.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <set>

#include "des/io/h5_util.h"
#include "des/io/particle_restart.h"
#include "model/parallel/metis_partition.h"
#include "model/parallel/mpi_util.h"
#include "model/parallel/parallel_particle_io.h"
#include "model/parallel/particle_migration.h"
#include "parallel/mpi_test_support.h"

namespace tribofix::parallel {
namespace {

using testing::world_rank;
using testing::world_size;
namespace h5 = des::io::h5;

constexpr std::size_t kParticles = 2500;

std::string argument(const std::string& prefix) {
  for (const std::string& a : testing::mpi_test_arguments())
    if (a.rfind(prefix, 0) == 0) return a.substr(prefix.size());
  return "";
}

// A file name every rank agrees on (rank 0's pid), removed at the end of the test.
struct SharedPath {
  std::filesystem::path path;
  explicit SharedPath(const char* tag) {
    long pid = static_cast<long>(getpid());
    MPI_Bcast(&pid, 1, MPI_LONG, 0, MPI_COMM_WORLD);
    path = std::filesystem::temp_directory_path() / ("tribofix_pio_" + std::to_string(pid) + "_" + tag + ".h5");
  }
  ~SharedPath() {
    MPI_Barrier(MPI_COMM_WORLD);
    if (world_rank() == 0) std::filesystem::remove(path);
  }
};

des::ParticleStore dealt_out(const des::ParticleStore& reference) {
  des::ParticleStore store;
  store.add_column("charge");
  for (std::size_t p = 0; p < reference.size(); ++p)
    if (reference.integer(des::Int::Id)[p] % world_size() == world_rank()) testing::append_particle(store, reference, p);
  store.set_next_id(static_cast<std::int64_t>(reference.size()) + 1);
  return store;
}

// Checks the particles of store against the reference: every one unchanged, the global set
// exactly `expected` ids. Returns the number of local problems (0 = fine).
void expect_particles(const des::ParticleStore& store, const des::ParticleStore& reference,
                      const std::set<std::int64_t>& expected) {
  std::size_t changed = 0, unexpected = 0;
  std::int64_t id_sum = 0;
  for (std::size_t p = 0; p < store.size(); ++p) {
    const std::int64_t id = store.integer(des::Int::Id)[p];
    id_sum += id;
    if (!expected.count(id)) {
      ++unexpected;
      continue;
    }
    if (!testing::same_particle(store, p, reference, static_cast<std::size_t>(id - 1))) ++changed;
  }
  EXPECT_EQ(changed, 0u);
  EXPECT_EQ(unexpected, 0u);
  std::int64_t expected_sum = 0;
  for (std::int64_t id : expected) expected_sum += id;
  EXPECT_EQ(sum_over_ranks(MPI_COMM_WORLD, static_cast<std::int64_t>(store.size())),
            static_cast<std::int64_t>(expected.size()));
  EXPECT_EQ(sum_over_ranks(MPI_COMM_WORLD, id_sum), expected_sum);
}

std::set<std::int64_t> all_ids(std::size_t n) {
  std::set<std::int64_t> ids;
  for (std::size_t i = 1; i <= n; ++i) ids.insert(static_cast<std::int64_t>(i));
  return ids;
}

TEST(ParallelParticleIo, RoundTripOntoOwnersWithGhostsExcluded) {
  const grid::CartesianGrid grid = testing::test_grid();
  const des::ParticleStore reference = testing::reference_particles(kParticles);
  const OwnershipMap map = OwnershipMap::cartesian(grid.cells(), {1, world_size(), 1});
  des::ParticleStore store = dealt_out(reference);
  migrate_particles(MPI_COMM_WORLD, map, grid, store);
  const GhostParticles ghosts(MPI_COMM_WORLD, map, grid, store, 0.15);  // ghosts must not be written
  SharedPath file("roundtrip");
  write_particle_file(MPI_COMM_WORLD, file.path, store, ghosts.owned());
  EXPECT_FALSE(std::filesystem::exists(file.path.string() + ".tmp"));
  des::ParticleStore back;
  read_particle_file_to_owners(MPI_COMM_WORLD, file.path, map, grid, back);
  expect_particles(back, reference, all_ids(kParticles));
  EXPECT_EQ(back.next_id(), static_cast<std::int64_t>(kParticles) + 1);
  EXPECT_TRUE(back.find_column("charge").has_value());
  for (int p : particle_owners(map, grid, back, back.size())) EXPECT_EQ(p, world_rank());
}

TEST(ParallelParticleIo, RanksWithoutParticlesTakePart) {
  const des::ParticleStore reference = testing::reference_particles(kParticles);
  des::ParticleStore store = dealt_out(reference);
  // The last rank writes nothing (H5Sselect_none); at 1 rank the file is empty.
  const bool silent = world_rank() == world_size() - 1;
  std::set<std::int64_t> written;
  for (std::int64_t id = 1; id <= static_cast<std::int64_t>(kParticles); ++id)
    if (id % world_size() != world_size() - 1) written.insert(id);
  SharedPath file("empty_rank");
  write_particle_file(MPI_COMM_WORLD, file.path, store, silent ? 0 : store.size());
  des::ParticleStore back;
  read_particle_file(MPI_COMM_WORLD, file.path, back);
  expect_particles(back, reference, written);
  // Contiguous shares in file order: rank r holds rows [N r / P, N (r+1) / P).
  const std::int64_t n = static_cast<std::int64_t>(written.size());
  EXPECT_EQ(static_cast<std::int64_t>(back.size()),
            n * (world_rank() + 1) / world_size() - n * world_rank() / world_size());
}

TEST(ParallelParticleIo, SameLayoutAsTheSerialRestart) {
  const des::ParticleStore reference = testing::reference_particles(kParticles);
  // Parallel write, serial read on rank 0 with the restart reader.
  {
    des::ParticleStore store = dealt_out(reference);
    SharedPath file("to_serial");
    write_particle_file(MPI_COMM_WORLD, file.path, store, store.size());
    if (world_rank() == 0) {
      h5::Handle f = h5::open_file_read_only(file.path.string());
      h5::Handle g = h5::open_group(f.get(), "particles");
      des::ParticleStore serial;
      serial.add_column("charge");
      des::io::ParticleRestartSection section(serial);
      EXPECT_NO_THROW(section.read(g.get()));
      ASSERT_EQ(serial.size(), kParticles);
      std::size_t changed = 0;
      for (std::size_t p = 0; p < serial.size(); ++p)
        if (!testing::same_particle(serial, p, reference,
                                    static_cast<std::size_t>(serial.integer(des::Int::Id)[p] - 1)))
          ++changed;
      EXPECT_EQ(changed, 0u);
    }
  }
  // Serial restart write on rank 0, parallel read.
  {
    SharedPath file("from_serial");
    if (world_rank() == 0) {
      h5::Handle f = h5::create_file(file.path.string());
      h5::Handle g = h5::create_group(f.get(), "particles");
      des::ParticleStore copy = testing::reference_particles(kParticles);
      des::io::ParticleRestartSection(copy).write(g.get());
    }
    MPI_Barrier(MPI_COMM_WORLD);
    des::ParticleStore back;
    read_particle_file(MPI_COMM_WORLD, file.path, back);
    expect_particles(back, reference, all_ids(kParticles));
  }
}

TEST(ParallelParticleIo, MissingFileIsAnError) {
  des::ParticleStore store;
  EXPECT_THROW(read_particle_file(MPI_COMM_WORLD, "/nonexistent/particles.h5", store), tribofix::io::RestartError);
}

// The N -> M pair: --write=FILE writes the reference set (with ghosts built, and excluded);
// --read=FILE reads it at this rank count onto a METIS map and checks it.
TEST(ParallelParticleIoAcrossRuns, Write) {
  const std::string path = argument("--write=");
  if (path.empty()) GTEST_SKIP() << "needs --write=FILE";
  const grid::CartesianGrid grid = testing::test_grid();
  const des::ParticleStore reference = testing::reference_particles(kParticles);
  const OwnershipMap map = OwnershipMap::cartesian(grid.cells(), {world_size(), 1, 1});
  des::ParticleStore store = dealt_out(reference);
  migrate_particles(MPI_COMM_WORLD, map, grid, store);
  const GhostParticles ghosts(MPI_COMM_WORLD, map, grid, store, 0.2);
  write_particle_file(MPI_COMM_WORLD, path, store, ghosts.owned());
  EXPECT_TRUE(std::filesystem::exists(path));
}

TEST(ParallelParticleIoAcrossRuns, Read) {
  const std::string path = argument("--read=");
  if (path.empty()) GTEST_SKIP() << "needs --read=FILE";
  const grid::CartesianGrid grid = testing::test_grid();
  const des::ParticleStore reference = testing::reference_particles(kParticles);
  std::vector<std::int64_t> fluid(grid.cell_count(), 1), per_cell(grid.cell_count(), 0);
  for (std::size_t p = 0; p < reference.size(); ++p)
    ++per_cell[grid.cell(grid.cell_of({reference.real(des::Real::X)[p], reference.real(des::Real::Y)[p],
                                       reference.real(des::Real::Z)[p]}))];
  const OwnershipMap map = metis_map(MPI_COMM_WORLD, grid.cells(), fluid, per_cell);
  des::ParticleStore back;
  read_particle_file_to_owners(MPI_COMM_WORLD, path, map, grid, back);
  expect_particles(back, reference, all_ids(kParticles));
  for (int p : particle_owners(map, grid, back, back.size())) EXPECT_EQ(p, world_rank());
  EXPECT_EQ(back.next_id(), static_cast<std::int64_t>(kParticles) + 1);
}

}  // namespace
}  // namespace tribofix::parallel

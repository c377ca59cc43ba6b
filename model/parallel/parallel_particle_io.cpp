#include "model/parallel/parallel_particle_io.h"

#include <algorithm>
#include <set>
#include <stdexcept>
#include <vector>

#include "des/io/h5_util.h"
#include "des/io/particle_restart.h"
#include "model/io/restart_section.h"
#include "model/parallel/mpi_util.h"
#include "model/parallel/particle_migration.h"

namespace tribofix::parallel {
namespace h5 = des::io::h5;
using tribofix::io::RestartError;

namespace {

constexpr const char* kRealGroup = "real";
constexpr const char* kIntGroup = "int";

// An MPI-IO file access list with collective metadata (HDF5 1.10+).
h5::Handle mpio_access(MPI_Comm comm) {
  h5::Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  if (!fapl.ok() || H5Pset_fapl_mpio(fapl.get(), comm, MPI_INFO_NULL) < 0)
    throw RestartError("cannot set up MPI-IO file access (is HDF5 parallel?)");
  H5Pset_all_coll_metadata_ops(fapl.get(), true);
  H5Pset_coll_metadata_write(fapl.get(), true);
  return fapl;
}

h5::Handle collective_transfer() {
  h5::Handle dxpl(H5Pcreate(H5P_DATASET_XFER), H5Pclose);
  if (!dxpl.ok() || H5Pset_dxpl_mpio(dxpl.get(), H5FD_MPIO_COLLECTIVE) < 0)
    throw RestartError("cannot set up a collective HDF5 transfer");
  return dxpl;
}

// This rank's rows [start, start + n) of a dataset of total rows: the file and memory
// selections (none at all when n = 0; the rank still takes part in the collective call).
struct Selection {
  h5::Handle file;
  h5::Handle memory;
};

Selection select_rows(hsize_t total, hsize_t start, hsize_t n) {
  Selection s;
  const hsize_t dims[1] = {total};
  s.file = h5::Handle(H5Screate_simple(1, dims, nullptr), H5Sclose);
  const hsize_t mdims[1] = {std::max<hsize_t>(n, 1)};
  s.memory = h5::Handle(H5Screate_simple(1, mdims, nullptr), H5Sclose);
  if (!s.file.ok() || !s.memory.ok()) throw RestartError("cannot create an HDF5 dataspace");
  if (n == 0) {
    H5Sselect_none(s.file.get());
    H5Sselect_none(s.memory.get());
  } else {
    const hsize_t offset[1] = {start}, count[1] = {n};
    if (H5Sselect_hyperslab(s.file.get(), H5S_SELECT_SET, offset, nullptr, count, nullptr) < 0)
      throw RestartError("cannot select a hyperslab");
  }
  return s;
}

void write_column(hid_t where, const std::string& name, hid_t type, const void* data, hsize_t total, hsize_t start,
                  hsize_t n, std::int64_t index, const char* dtype, hid_t dxpl) {
  const hsize_t dims[1] = {total};
  h5::Handle space(H5Screate_simple(1, dims, nullptr), H5Sclose);
  h5::Handle dataset(H5Dcreate2(where, name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  if (!dataset.ok()) throw RestartError("cannot create the particle dataset '" + name + "'");
  if (total > 0) {
    const Selection sel = select_rows(total, start, n);
    static const double dummy = 0.0;  // a valid pointer for ranks with nothing to write
    if (H5Dwrite(dataset.get(), type, sel.memory.get(), sel.file.get(), dxpl, n > 0 ? data : &dummy) < 0)
      throw RestartError("cannot write the particle dataset '" + name + "' (disk full?)");
  }
  h5::write_attribute(dataset.get(), "dtype", std::string(dtype));
  h5::write_attribute(dataset.get(), "index", index);
}

void read_column(hid_t where, const std::string& name, hid_t type, void* data, hsize_t total, hsize_t start,
                 hsize_t n, hid_t dxpl) {
  h5::Handle dataset(H5Dopen2(where, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!dataset.ok()) throw RestartError("cannot open the particle dataset '" + name + "'");
  if (total == 0) return;
  const Selection sel = select_rows(total, start, n);
  double dummy = 0.0;
  if (H5Dread(dataset.get(), type, sel.memory.get(), sel.file.get(), dxpl, n > 0 ? data : &dummy) < 0)
    throw RestartError("cannot read the particle dataset '" + name + "'");
}

void check_names(hid_t columns, const std::vector<std::string>& expected, const std::string& kind,
                 const char* dtype, hsize_t count, const std::string& where) {
  const std::vector<std::string> stored = h5::child_names(columns);
  const std::set<std::string> stored_set(stored.begin(), stored.end()), expected_set(expected.begin(), expected.end());
  for (const std::string& name : expected)
    if (!stored_set.count(name))
      throw RestartError(where + " has no " + kind + " column '" + name + "', which this run has");
  for (const std::string& name : stored) {
    if (!expected_set.count(name))
      throw RestartError(where + " has the " + kind + " column '" + name + "', which this run does not have");
    const h5::DatasetShape shape = h5::dataset_shape(columns, name);
    if (shape.type_text() != dtype)
      throw RestartError(where + "/" + name + " is stored as " + shape.type_text() + ", expected " + dtype);
    if (shape.dims.size() != 1 || shape.dims[0] != count)
      throw RestartError(where + "/" + name + " holds " + std::to_string(shape.elements()) + " values, but count says " +
                         std::to_string(count));
  }
}

}  // namespace

void write_particles_collective(MPI_Comm comm, hid_t group, const des::ParticleStore& store, std::size_t owned) {
  if (owned > store.size()) throw std::invalid_argument("parallel particle write: more owned rows than the store has");
  auto mine = static_cast<std::int64_t>(owned);
  std::int64_t offset = 0, total = 0;
  mpi_check(MPI_Exscan(&mine, &offset, 1, MPI_INT64_T, MPI_SUM, comm), "MPI_Exscan");
  if (comm_rank(comm) == 0) offset = 0;  // MPI_Exscan leaves rank 0's result undefined
  mpi_check(MPI_Allreduce(&mine, &total, 1, MPI_INT64_T, MPI_SUM, comm), "MPI_Allreduce");
  std::int64_t next_id = store.next_id(), global_next = 0;
  mpi_check(MPI_Allreduce(&next_id, &global_next, 1, MPI_INT64_T, MPI_MAX, comm), "MPI_Allreduce");
  check_same_columns(comm, store);

  const h5::Handle dxpl = collective_transfer();
  const auto t = static_cast<hsize_t>(total), s = static_cast<hsize_t>(offset), n = static_cast<hsize_t>(owned);
  try {
    h5::write_attribute(group, "format_version", static_cast<std::int64_t>(des::io::kParticleRestartVersion));
    h5::write_attribute(group, "count", total);
    h5::write_attribute(group, "next_id", global_next);
    h5::Handle reals = h5::create_group(group, kRealGroup);
    for (std::size_t c = 0; c < store.real_column_count(); ++c)
      write_column(reals.get(), store.real_column_name(c), H5T_NATIVE_DOUBLE, store.column(c), t, s, n,
                   static_cast<std::int64_t>(c), "float64", dxpl.get());
    h5::Handle ints = h5::create_group(group, kIntGroup);
    for (std::size_t c = 0; c < store.int_column_count(); ++c)
      write_column(ints.get(), store.int_column_name(c), H5T_NATIVE_INT64, store.integer(static_cast<des::Int>(c)), t,
                   s, n, static_cast<std::int64_t>(c), "int64", dxpl.get());
  } catch (const h5::Error& e) {
    throw RestartError(std::string("parallel particle write: ") + e.what());
  }
}

void read_particles_collective(MPI_Comm comm, hid_t group, des::ParticleStore& store) {
  const std::string where = h5::file_name(group) + ": particle group";
  try {
    if (!h5::has_attribute(group, "format_version") ||
        h5::read_int64_attribute(group, "format_version") != des::io::kParticleRestartVersion)
      throw RestartError(where + " has no format_version " + std::to_string(des::io::kParticleRestartVersion));
    const std::int64_t count = h5::read_int64_attribute(group, "count");
    if (count < 0) throw RestartError(where + ": negative count");
    for (const char* sub : {kRealGroup, kIntGroup})
      if (!h5::has_link(group, sub)) throw RestartError(where + " has no '" + std::string(sub) + "' columns group");
    h5::Handle reals = h5::open_group(group, kRealGroup);
    h5::Handle ints = h5::open_group(group, kIntGroup);
    for (const std::string& stored : h5::child_names(reals.get()))
      if (!store.find_column(stored)) store.add_column(stored);
    std::vector<std::string> real_names, int_names;
    for (std::size_t c = 0; c < store.real_column_count(); ++c) real_names.push_back(store.real_column_name(c));
    for (std::size_t c = 0; c < store.int_column_count(); ++c) int_names.push_back(store.int_column_name(c));
    const auto total = static_cast<hsize_t>(count);
    check_names(reals.get(), real_names, "real", "float64", total, where + "/real");
    check_names(ints.get(), int_names, "integer", "int64", total, where + "/int");

    const auto rank = static_cast<hsize_t>(comm_rank(comm)), size = static_cast<hsize_t>(comm_size(comm));
    const hsize_t start = total * rank / size, end = total * (rank + 1) / size;
    store.resize(0);
    store.resize(end - start);
    const h5::Handle dxpl = collective_transfer();
    for (std::size_t c = 0; c < store.real_column_count(); ++c)
      read_column(reals.get(), store.real_column_name(c), H5T_NATIVE_DOUBLE, store.column(c), total, start,
                  end - start, dxpl.get());
    for (std::size_t c = 0; c < store.int_column_count(); ++c)
      read_column(ints.get(), store.int_column_name(c), H5T_NATIVE_INT64, store.integer(static_cast<des::Int>(c)),
                  total, start, end - start, dxpl.get());
    store.set_next_id(h5::read_int64_attribute(group, "next_id"));
  } catch (const h5::Error& e) {
    throw RestartError(where + ": " + e.what());
  }
}

h5::Handle collective_file_access(MPI_Comm comm) { return mpio_access(comm); }

h5::Handle create_collective_file(MPI_Comm comm, const std::filesystem::path& path) {
  h5::silence_errors();
  const h5::Handle fapl = mpio_access(comm);
  h5::Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), H5Fclose);
  if (!file.ok()) throw RestartError("cannot create " + path.string());
  return file;
}

h5::Handle open_collective_file(MPI_Comm comm, const std::filesystem::path& path) {
  h5::silence_errors();
  const h5::Handle fapl = mpio_access(comm);
  h5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get()), H5Fclose);
  if (!file.ok()) throw RestartError("cannot open " + path.string() + " (missing or not HDF5)");
  return file;
}

void write_particle_file(MPI_Comm comm, const std::filesystem::path& path, const des::ParticleStore& store,
                         std::size_t owned, const std::string& group) {
  const std::filesystem::path temporary = path.string() + ".tmp";
  {
    h5::Handle file = create_collective_file(comm, temporary);
    h5::Handle g = h5::create_group(file.get(), group);
    write_particles_collective(comm, g.get(), store, owned);
  }  // closed collectively on every rank
  mpi_check(MPI_Barrier(comm), "MPI_Barrier");
  std::string error;
  if (comm_rank(comm) == 0) {
    std::error_code ec;
    std::filesystem::rename(temporary, path, ec);
    if (ec) error = "cannot rename " + temporary.string() + " to " + path.string() + ": " + ec.message();
  }
  if (!all_ranks(comm, error.empty())) throw RestartError(error.empty() ? "rank 0 could not rename " + temporary.string() : error);
}

void read_particle_file(MPI_Comm comm, const std::filesystem::path& path, des::ParticleStore& store,
                        const std::string& group) {
  h5::Handle file = open_collective_file(comm, path);
  if (!h5::has_link(file.get(), group)) throw RestartError(path.string() + " has no group /" + group);
  h5::Handle g = h5::open_group(file.get(), group);
  read_particles_collective(comm, g.get(), store);
}

void read_particle_file_to_owners(MPI_Comm comm, const std::filesystem::path& path, const OwnershipMap& map,
                                  const grid::CartesianGrid& grid, des::ParticleStore& store,
                                  const std::string& group) {
  read_particle_file(comm, path, store, group);
  migrate_particles(comm, map, grid, store);
}

void write_rows_collective(hid_t parent, const std::string& name, hid_t type, const void* data, hsize_t total,
                           hsize_t start, hsize_t n, hsize_t width, hid_t dxpl) {
  const int rank = width == 1 ? 1 : 2;
  const hsize_t dims[2] = {total, width};
  h5::Handle space(H5Screate_simple(rank, dims, nullptr), H5Sclose);
  h5::Handle dataset(H5Dcreate2(parent, name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                     H5Dclose);
  if (!space.ok() || !dataset.ok()) throw std::runtime_error("cannot create the dataset '" + name + "'");
  if (total == 0) return;
  const hsize_t mdims[2] = {std::max<hsize_t>(n, 1), width};
  h5::Handle memory(H5Screate_simple(rank, mdims, nullptr), H5Sclose);
  if (n == 0) {
    H5Sselect_none(space.get());
    H5Sselect_none(memory.get());
  } else {
    const hsize_t offset[2] = {start, 0}, count[2] = {n, width};
    if (H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, offset, nullptr, count, nullptr) < 0)
      throw std::runtime_error("cannot select the rows of '" + name + "'");
  }
  static const double dummy[3] = {0.0, 0.0, 0.0};  // a valid pointer for a rank with no rows
  if (H5Dwrite(dataset.get(), type, memory.get(), space.get(), dxpl, n > 0 ? data : dummy) < 0)
    throw std::runtime_error("cannot write the dataset '" + name + "' (disk full?)");
}

}  // namespace tribofix::parallel

#include "model/parallel/parallel_snapshot.h"

#include <hdf5.h>

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "des/io/h5_util.h"
#include "model/parallel/mpi_util.h"
#include "model/parallel/parallel_particle_io.h"

namespace tribofix::parallel {
namespace h5 = des::io::h5;

des::io::SnapshotRecord write_snapshot_collective(MPI_Comm comm, const std::filesystem::path& path,
                                                  const des::ParticleStore& store, std::size_t owned, double time,
                                                  long nstep, const std::string& run_name,
                                                  const des::io::GridSource& grid) {
  if (owned > store.size()) throw std::invalid_argument("parallel snapshot: more owned rows than the store has");
  const auto mine = static_cast<std::int64_t>(owned);
  std::int64_t offset = 0, total = 0;
  mpi_check(MPI_Exscan(&mine, &offset, 1, MPI_INT64_T, MPI_SUM, comm), "MPI_Exscan");
  if (comm_rank(comm) == 0) offset = 0;  // MPI_Exscan leaves rank 0's result undefined
  mpi_check(MPI_Allreduce(&mine, &total, 1, MPI_INT64_T, MPI_SUM, comm), "MPI_Allreduce");
  const auto n = static_cast<hsize_t>(owned), start = static_cast<hsize_t>(offset),
             count = static_cast<hsize_t>(total);

  // The layout from the store's columns: every rank has the same columns (migration checks it).
  const std::vector<des::io::SnapshotColumns> planned = des::io::snapshot_columns(store);
  des::io::SnapshotRecord record;
  record.time = time;
  record.nstep = nstep;
  record.count = static_cast<std::size_t>(total);
  try {
    h5::Handle file = create_collective_file(comm, path);
    h5::Handle dxpl(H5Pcreate(H5P_DATASET_XFER), H5Pclose);
    if (!dxpl.ok() || H5Pset_dxpl_mpio(dxpl.get(), H5FD_MPIO_COLLECTIVE) < 0)
      throw std::runtime_error("cannot set up a collective HDF5 transfer");
    const hid_t root = file.get();
    // Attributes: the same values on every rank (collective metadata).
    h5::write_attribute(root, "format_version", static_cast<std::int64_t>(des::io::kSnapshotFormatVersion));
    h5::write_attribute(root, "time", time);
    h5::write_attribute(root, "nstep", static_cast<std::int64_t>(nstep));
    h5::write_attribute(root, "count", total);
    h5::write_attribute(root, "run_name", run_name);
    std::vector<std::string> names;
    std::vector<double> scratch;
    for (const des::io::SnapshotColumns& p : planned) {
      const std::string& name = p.dataset.name;
      if (p.dataset.integer) {
        write_rows_collective(root, name, H5T_NATIVE_INT64, store.integer(static_cast<des::Int>(p.indices[0])), count,
                              start, n, 1, dxpl.get());
      } else if (p.indices.size() == 1) {
        write_rows_collective(root, name, H5T_NATIVE_DOUBLE, store.column(p.indices[0]), count, start, n, 1, dxpl.get());
      } else {
        scratch.resize(3 * owned);
        for (std::size_t k = 0; k < 3; ++k) {
          const double* column = store.column(p.indices[k]);
          for (std::size_t i = 0; i < owned; ++i) scratch[3 * i + k] = column[i];
        }
        write_rows_collective(root, name, H5T_NATIVE_DOUBLE, scratch.data(), count, start, n, 3, dxpl.get());
      }
      h5::Handle dataset(H5Dopen2(root, name.c_str(), H5P_DEFAULT), H5Dclose);
      h5::write_attribute(dataset.get(), "columns", des::io::join_snapshot_lines(p.dataset.columns));
      names.push_back(name);
      record.datasets.push_back(p.dataset);
    }
    h5::write_attribute(root, "datasets", des::io::join_snapshot_lines(names));
    h5::Handle xdmf = h5::create_group(root, des::io::kSnapshotXdmfGroup);
    std::vector<std::int64_t> vertices(owned);
    for (std::size_t i = 0; i < owned; ++i) vertices[i] = offset + static_cast<std::int64_t>(i);
    write_rows_collective(xdmf.get(), des::io::kSnapshotVertices, H5T_NATIVE_INT64, vertices.data(), count, start, n,
                          1, dxpl.get());
    // The gas is the same on every rank: every rank makes the same calls with the same values.
    if (grid)
      if (const std::optional<des::io::GridSnapshot> g = grid()) des::io::write_snapshot_grid(root, *g, record);
    if (H5Fflush(root, H5F_SCOPE_GLOBAL) < 0) throw std::runtime_error("cannot flush");
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot write the particle snapshot " + path.string() + ": " + e.what());
  }
  return record;
}

}  // namespace tribofix::parallel

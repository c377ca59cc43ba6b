// HDF5 particle snapshots and their XDMF index (issue 3 item 6; design.md §5).
//
// RUN_NAME_particles_NNNNNN.h5 (NNNNNN = snapshot number from 000000):
//   attributes  time (s), nstep, count, run_name, format_version, datasets (names, one a line)
//   position, velocity, angular_velocity, force, torque   (count, 3) float64, from the fixed
//               column triples x y z, vx vy vz, wx wy wz, fx fy fz, tx ty tz
//   <name>      (count, 3) float64 for runtime columns <name>_x, <name>_y, <name>_z
//   <column>    (count) float64 for every other real column (fixed or runtime), int64 for id, phase
//   xdmf/vertices  (count) int64 0..count-1, the Polyvertex connectivity
//   every dataset has an attribute "columns" naming the store columns it holds.
//   /gas        in CFD-DEM runs (GridSnapshot): the gas fields at the snapshot's time.
// RUN_NAME_particles.xmf: XDMF 2 with one temporal collection listing every snapshot as a
// Polyvertex grid: Geometry XYZ from /position, vectors as Vector attributes, the rest as Scalar
// attributes. ParaView 5.11 opens it with its "XDMF Reader" and both "Xdmf3 Reader" variants.
// Every snapshot is written to a temporary name and renamed; the index is rewritten atomically
// after each one, so a crash never leaves either half-written.
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <utility>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <hdf5.h>

#include "des/io/output_clock.h"
#include "des/particle_store.h"
#include "model/input/deck.h"

namespace tribofix::des::io {

inline constexpr int kSnapshotFormatVersion = 1;

struct SnapshotDataset {
  std::string name;                  // dataset and XDMF attribute name
  std::vector<std::string> columns;  // store columns (3 for a vector)
  bool integer = false;
};

// Cell-centred fields of a rectilinear grid written into each particle snapshot as the group
// /<group> (CFD-DEM: /gas with EP_G, P_G, U_G, V_G, W_G, F_GS), so that one file and one XDMF
// entry hold both phases. Datasets: x, y, z node coordinates, each field (KMAX, JMAX, IMAX),
// i fastest; the XDMF entry of the snapshot becomes a spatial collection of the particles'
// Polyvertex grid and a 3DRectMesh with cell attributes.
struct GridSnapshot {
  std::string group = "gas";
  std::array<std::vector<double>, 3> nodes;                          // node coordinates, m
  std::vector<std::pair<std::string, std::vector<double>>> fields;  // name, cell values
};
using GridSource = std::function<std::optional<GridSnapshot>()>;

struct SnapshotRecord {
  std::size_t number = 0;
  double time = 0.0;
  long nstep = 0;
  std::size_t count = 0;
  std::string file;                  // file name, in the run folder
  std::vector<SnapshotDataset> datasets;
  // The grid group (GridSnapshot); empty group: none.
  std::string grid_group;
  std::array<std::size_t, 3> grid_cells{0, 0, 0};
  std::vector<std::string> grid_fields;
};

// How the store's columns map onto snapshot datasets (throws std::runtime_error when two
// columns would make datasets of the same name).
std::vector<SnapshotDataset> snapshot_layout(const ParticleStore& store);

// A dataset with the store column indices it takes its values from (real columns; for an
// integer dataset the one integer column): what a writer of the format needs.
struct SnapshotColumns {
  SnapshotDataset dataset;
  std::vector<std::size_t> indices;
};
std::vector<SnapshotColumns> snapshot_columns(const ParticleStore& store);

// Pieces of the file format shared with the parallel writer (model/parallel/parallel_snapshot.h).
inline constexpr const char* kSnapshotXdmfGroup = "xdmf";
inline constexpr const char* kSnapshotVertices = "vertices";
std::string join_snapshot_lines(const std::vector<std::string>& items);  // attribute lists
// Writes grid as the group grid.group of root and fills record's grid fields.
void write_snapshot_grid(hid_t root, const GridSnapshot& grid, SnapshotRecord& record);

// PART_SNAPSHOT_DT, when defined.
std::optional<double> snapshot_interval(const input::Deck& deck);

class SnapshotWriter {
 public:
  // interval: simulated time between snapshots (PART_SNAPSHOT_DT); 0 = only explicit write().
  SnapshotWriter(std::filesystem::path run_dir, std::string run_name, double interval = 0.0);

  // Before the first output. A new run refuses (std::runtime_error) when snapshots or the index
  // of this run name exist. A continued run (RESTART_1, time = the restart's time) takes the
  // snapshots up to time back into the index; later ones (written after that restart by a run
  // that then stopped) leave the index and move to superseded_folder(run_dir, run_name), so the
  // continued run writes those numbers anew without overwriting them.
  void start(double time, double dt, bool restart);

  // Writes a snapshot when the interval says so; true when it wrote.
  bool maybe_write(const ParticleStore& store, double time, double dt, long nstep);
  // Writes a snapshot now and rewrites the index; returns the snapshot's path.
  std::filesystem::path write(const ParticleStore& store, double time, long nstep);

  // A grid written with every snapshot from now on (CFD-DEM: the gas fields at that time).
  void set_grid_source(GridSource source) { grid_source_ = std::move(source); }

  // For a snapshot file written elsewhere (the parallel runs' collective writer): the temporary
  // path to write the next snapshot to, then commit_written with its record (number and file
  // are filled in here), which renames it into place, adds it to the index and advances the
  // clock as maybe_write does.
  std::filesystem::path next_temporary_path() const;
  void commit_written(SnapshotRecord record, double time, double dt);

  const std::vector<SnapshotRecord>& snapshots() const { return records_; }
  std::filesystem::path index_path() const;
  std::filesystem::path snapshot_path(std::size_t number) const;
  const OutputClock& clock() const { return clock_; }

 private:
  void write_index() const;

  std::filesystem::path run_dir_;
  std::string run_name_;
  double interval_;
  OutputClock clock_;
  std::vector<SnapshotRecord> records_;
  std::vector<std::string> entries_;  // XDMF text of each record
  std::size_t next_number_ = 0;
  std::vector<double> scratch_;
  GridSource grid_source_;
};

// The XDMF <Grid> of one snapshot (exposed for tests).
std::string xdmf_grid(const SnapshotRecord& record);
// Reads the record of a snapshot file back (its attributes and dataset list).
SnapshotRecord read_snapshot_record(const std::filesystem::path& file);

}  // namespace tribofix::des::io

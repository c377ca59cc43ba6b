// Gas field snapshots for ParaView: RUN_NAME_gas_NNNNN.h5 (datasets EP_G, P_G, U_G, V_G, W_G at
// the cell centres, shape (KMAX, JMAX, IMAX), i fastest; the grid's node coordinates x, y, z;
// attribute time) and one RUN_NAME_gas.xmf (XDMF 3 temporal collection over every snapshot, a
// 3DRectMesh with cell-centred attributes). Written at the SPX_DT interval (MFIX writes the SP1
// EP_G, SP2 P_G and SP3 gas velocity files at SPX_DT(1..3); the smallest of the three is used),
// at the start of a new run and never twice at the same time. Files go to a temporary name and
// are renamed. In CFD-DEM runs the particle snapshots carry the gas fields too (group /gas,
// des::io::GridSnapshot, from model/run/cfd_dem_link), so ParaView shows both phases from one
// RUN_NAME_particles.xmf.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "model/fluid/gas_solver.h"

namespace tribofix::fluid {

class GasSnapshots {
 public:
  GasSnapshots(std::filesystem::path run_dir, std::string run_name, double interval);

  struct Entry {
    long index = 0;
    double time = 0.0;
  };
  // The snapshots written so far (a continued run gets them from the restart).
  const std::vector<Entry>& written() const { return written_; }
  void restore(std::vector<Entry> written, double next_time);
  double next_time() const { return next_time_; }

  // Writes a snapshot when time reached the next output time (force: always). Throws
  // std::runtime_error naming the file.
  void maybe_write(const GasSolver& solver, double time, bool force = false);

 private:
  void write_snapshot(const GasSolver& solver, const std::filesystem::path& file, double time) const;
  void write_xdmf(const GasSolver& solver) const;

  std::filesystem::path run_dir_;
  std::string run_name_;
  double interval_;
  double next_time_ = 0.0;
  std::vector<Entry> written_;
};

}  // namespace tribofix::fluid

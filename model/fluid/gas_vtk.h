// MFIX-style VTK cell output of the gas (mfix.md §6, cartesian_grid's VTK regions): with
// WRITE_VTK_FILES = .T., every VTK region l with VTK_DATA(l) = 'C' writes, every VTK_DT(l)
// (within VTK_T_START/VTK_T_END), the gas cells whose centres lie in the box VTK_X_W..VTK_Z_T(l)
// (undefined faces: the domain) as a VTK XML UnstructuredGrid of voxels, with the cell fields
// asked for: VTK_EP_G -> EP_G, VTK_P_G -> P_G (gauge Pa), VTK_VEL_G -> Gas_Velocity (vector),
// VTK_U_G/V_G/W_G -> U_G/V_G/W_G, VTK_RO_G -> RO_G, VTK_MU_G -> MU_G, all at the cell centres.
// Files: VTU_DIR/VTK_FILEBASE_NNNN.vtu (frames from FRAME(l) + 1; VTK_FILEBASE.vtu rewritten when
// TIME_DEPENDENT_FILENAME = .F.) and VTK_FILEBASE.pvd, each written to a temporary name and
// renamed. Differences from MFIX: ASCII Float64 data (MFIX: binary Float32); no slices
// (VTK_NXS..); a continued run keeps the .pvd entries up to its restart time and rewrites later
// frames as it reaches them.
#pragma once

#include <array>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "des/io/output_clock.h"
#include "model/fluid/gas_solver.h"
#include "model/input/deck.h"

namespace tribofix::fluid {

struct GasVtkRegion {
  int region = 0;
  std::string filebase;
  double interval = 0.0;
  std::optional<double> t_start, t_end;
  std::array<double, 6> bounds{-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                               -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                               -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  bool ep_g = false, p_g = false, vel_g = false, u_g = false, v_g = false, w_g = false, ro_g = false, mu_g = false;
  int first_frame = 0;
  bool time_dependent_filename = true;
  std::filesystem::path folder;  // VTU_DIR, relative to the run folder
};

// The cell regions of the deck (WRITE_VTK_FILES and VTK_DATA(l) = 'C'); assumes the output
// validation passed.
std::vector<GasVtkRegion> gas_vtk_regions_from_deck(const input::Deck& deck);

// The cells of one region: the index box [lo, hi) per axis; empty when no centre is inside.
std::array<std::array<int, 2>, 3> gas_vtk_cells(const grid::CartesianGrid& grid, const GasVtkRegion& region);

// Writes one .vtu of the region's cells (exposed for tests).
void write_gas_vtu(const std::filesystem::path& file, const GasSolver& solver, const GasVtkRegion& region, double time);

class GasVtkOutput {
 public:
  // superseded: where a continued run moves the frames written after its restart time
  // (des::io::superseded_folder), so that none is overwritten.
  GasVtkOutput(std::vector<GasVtkRegion> regions, std::filesystem::path run_dir, std::filesystem::path superseded);
  // Before the first output; a NEW run refuses (std::runtime_error) to overwrite a series' .pvd.
  void start(double time, double dt, bool restart);
  // Writes the regions that are due; the number written.
  int maybe_write(const GasSolver& solver, double time, double dt);

 private:
  struct Entry {
    double time = 0.0;
    std::string file;
  };
  struct Series {
    GasVtkRegion region;
    des::io::OutputClock clock;
    std::vector<Entry> entries;
    int next_frame = 0;
  };
  std::filesystem::path pvd_path(const Series& s) const;
  void write_pvd(const Series& s) const;
  static std::string pvd_text(const std::vector<Entry>& entries);

  std::vector<Series> series_;
  std::filesystem::path run_dir_;
  std::filesystem::path superseded_;
};

}  // namespace tribofix::fluid

// MFIX-style particle files for ParaView (issue 3 item 6; mfix.md §4.9): VTK XML PolyData .vtp
// (binary, appended raw data) and a .pvd collection per series.
//
// Two sources of series, as in MFIX:
//  - VTK regions: WRITE_VTK_FILES = .T. and VTK_DATA(l) = 'P': every VTK_DT(l) (within
//    VTK_T_START/VTK_T_END), the particles of phases VTK_PART_PHASE(l,m) inside the box
//    VTK_X_W..VTK_Z_T(l) (undefined faces = unbounded; VTK_SELECT_MODE C centre inside, P whole
//    particle inside, I particle box touching) with the fields VTK_PART_DIAMETER, _VEL,
//    _ANGULAR_VEL, _USR_VAR(l,i), _DENSITY, _MASS, _VOLUME, _ID, _PHASE_ID; files
//    VTU_DIR/VTK_FILEBASE_NNNN.vtp (frames from FRAME(l)+1; VTK_FILEBASE.vtp rewritten when
//    TIME_DEPENDENT_FILENAME = .F.) and VTK_FILEBASE.pvd.
//  - legacy PRINT_DES_DATA = .T. (DES_OUTPUT_TYPE = 'PARAVIEW'): every SPX_DT(1), all particles,
//    VTP_DIR/RUN_NAME_DES_NNNNN.vtp and RUN_NAME_DES.pvd, with Diameter, Velocity,
//    Angular_velocity, Particle_ID, Particle_Phase_ID and every runtime column.
// Array names are MFIX's (Diameter, Velocity, Angular_velocity, "User Defined Var i", Density,
// Mass, Volume, Particle_ID, Particle_Phase_ID). Differences from MFIX: values are Float64/Int64
// (MFIX writes Float32), the legacy files are binary (MFIX: ASCII), vertex cells are written (so
// ParaView's Surface view, Clip and Threshold work), and a region with no particles still gets
// its (empty) file and .pvd entry, so ParaView shows no stale particles at that time.
// Every .vtp and .pvd is written to a temporary name and renamed.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "des/io/output_clock.h"
#include "des/particle_store.h"
#include "model/input/deck.h"

namespace tribofix::des::io {

// One point-data array of a .vtp file.
struct VtpField {
  enum class Kind {
    Real,     // one real column
    Vector,   // three real columns
    Integer,  // one integer column
    Diameter, // 2 radius
    Volume,   // 4/3 pi radius^3
    Density,  // mass / volume
  };
  std::string vtk_name;
  Kind kind = Kind::Real;
  std::vector<std::string> columns;  // store columns for Real, Vector, Integer
};

// Column of DES_USR_VAR(i) in the particle store.
std::string des_usr_var_column(int i);

struct VtpSeriesSettings {
  int region = 0;                      // l of the VTK_* keywords; 0 for the legacy files
  std::string filebase;                // VTK_FILEBASE(l), or RUN_NAME_DES
  double interval = 0.0;               // VTK_DT(l) or SPX_DT(1)
  std::optional<double> t_start, t_end;
  // x west, east, y south, north, z bottom, top.
  std::array<double, 6> bounds{-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                               -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                               -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  char select_mode = 'C';
  std::vector<bool> phases;            // phases[m-1]: include phase m; empty or beyond = include
  std::vector<VtpField> fields;
  bool all_runtime_columns = false;    // also every runtime real column, under its own name
  int first_frame = 0;
  int frame_digits = 4;
  bool time_dependent_filename = true;
  std::filesystem::path folder;        // of the .vtp files, relative to the run folder; empty = it
  std::string run_name;                // names the superseded folder; empty = the file base
};

// The series the deck asks for: VTK particle regions (WRITE_VTK_FILES) and the legacy files
// (PRINT_DES_DATA). Assumes validate_particle_output passed.
std::vector<VtpSeriesSettings> vtp_series_from_deck(const input::Deck& deck, const std::string& run_name);

// Indices of the particles a series writes (region box, select mode, phases).
std::vector<std::uint32_t> select_particles(const ParticleStore& store, const VtpSeriesSettings& series);

// Writes one .vtp (temporary name + rename). Throws std::runtime_error (also when a field names
// a column the store lacks).
void write_vtp_file(const std::filesystem::path& file, const ParticleStore& store,
                    std::span<const std::uint32_t> selected, std::span<const VtpField> fields, double time);

struct PvdEntry {
  double time = 0.0;
  std::string file;  // relative to the .pvd
  int frame = 0;
};

class VtpSeries {
 public:
  VtpSeries(VtpSeriesSettings settings, std::filesystem::path run_dir);

  // A new run refuses (std::runtime_error) when the series' .pvd or .vtp files exist; a continued
  // run keeps the .pvd entries up to time and numbers on from them (as MFIX's RESTART_1, which
  // then overwrites the later frames: here the frames after time move to the superseded folder,
  // with a .pvd of their own, before anything is written).
  void start(double time, double dt, bool restart);
  // Writes when the interval (and the region's time window) says so; true when it wrote.
  bool maybe_write(const ParticleStore& store, double time, double dt);
  std::filesystem::path write(const ParticleStore& store, double time);

  const VtpSeriesSettings& settings() const { return settings_; }
  VtpSeriesSettings& settings() { return settings_; }
  // When the interval says a file is due (the region's time window may still skip it).
  const OutputClock& clock() const { return clock_; }
  std::filesystem::path pvd_path() const;
  std::filesystem::path vtp_path(int frame) const;
  std::filesystem::path superseded() const;  // superseded_folder(run folder, run_name)
  const std::vector<PvdEntry>& entries() const { return entries_; }
  // Files of this series that exist now (the .pvd and its .vtp files).
  std::vector<std::filesystem::path> existing_outputs() const;

 private:
  std::string vtp_name(int frame) const;
  void write_pvd() const;

  VtpSeriesSettings settings_;
  std::filesystem::path run_dir_;
  OutputClock clock_;
  std::vector<PvdEntry> entries_;
  int next_frame_ = 0;
};

// All series of a run.
class VtpOutput {
 public:
  VtpOutput(std::vector<VtpSeriesSettings> settings, const std::filesystem::path& run_dir);
  // A module's column (e.g. "charge") in every series, as a Real field named vtk_name.
  void add_field(const std::string& column, const std::string& vtk_name);
  void start(double time, double dt, bool restart);
  int maybe_write(const ParticleStore& store, double time, double dt);  // files written
  std::vector<VtpSeries>& series() { return series_; }
  bool empty() const { return series_.empty(); }
  std::vector<std::filesystem::path> existing_outputs() const;

 private:
  std::vector<VtpSeries> series_;
};

}  // namespace tribofix::des::io

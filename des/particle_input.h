// Reading MFIX particle files into a ParticleStore (issue 3 item 1, mfix.md §3 "Other inputs").
//
// Formats, as MFiX 25.2 reads them (model/des/read_particle_input.f; FAQ "particle_input.dat"):
//  particle_input.csv        header row naming the columns (case-insensitive): x, y[, z], phase_id,
//                            diameter, density, u, v[, w], t_s/temperature, species<n>,
//                            usr_var<n>. Only x, y (and z in 3-D) are required; a missing
//                            phase_id is 1 (only allowed with MMAX = 1), a missing diameter or
//                            density is D_P0 / RO_S0 of the particle's phase, a missing velocity is
//                            0 and missing user variables are 1.0 (MFIX's rule). Read first.
//  particle_input.dat 1.0    (before MFIX 20.3) one particle per line, list-directed:
//                            x y [z] radius density u v [w] (z and w only in 3-D). There is no
//                            phase column: the phase is the one whose D_P0 and RO_S0 match the
//                            particle's diameter and density (MFIX des/set_phase_index.f).
//  particle_input.dat 2.0    line 1 "Version 2.0", lines 2-18 instructions, line 19
//                            "Dimension: 2|3", line 20 "Particles: N", lines 24-31 one line per
//                            variable (Coordinates, Phase_ID, Diameter, Density, Velocity,
//                            Temperature, Species, User_Scalar) with T (a column is read) or F
//                            and the default for every particle, data from line 35.
// TriboFIX is isothermal and has no species, so files are read as MFIX reads them with
// ENERGY_EQ = SPECIES_EQ = .F.: a Version 2.0 file has no temperature or species columns (their T
// is ignored), and t_s / species columns of a csv are ignored with a warning.
//
// Stricter than MFIX, on purpose: every row must have exactly the expected number of values (MFIX
// checks the first one), and a particle centre outside the domain box is an error (MFIX drops such
// particles of a csv silently). Wider: PARTICLES undefined reads every row of a Version 1.0 file too.
//
// Every problem is reported as "file:line: what is wrong" through input::Diagnostics (the first 25
// of a file, then a count); a file with errors adds no particle.
#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "des/particle_store.h"
#include "model/input/diagnostics.h"
#include "model/input/source_location.h"

namespace tribofix::des {

// An axis-aligned box (the domain, an IC region), m.
struct BoxRegion {
  std::array<double, 3> lo{0.0, 0.0, 0.0};
  std::array<double, 3> hi{0.0, 0.0, 0.0};
  double volume() const { return (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]); }
};

// What reading a particle file needs from the deck (load_particles fills it from mfix.dat).
struct ParticleFileSetup {
  int dimension = 3;                            // 2 when NO_K = .T.: no z and w columns, z = z_2d
  double z_2d = 0.0;                            // z of every particle of a 2-D file (MFIX leaves it 0)
  std::optional<long> particles;                // PARTICLES: rows to read; nullopt = all rows
  input::SourceLocation particles_where;        // where PARTICLES was set (messages)
  int phase_count = 1;                          // MMAX: phase ids must be 1..phase_count
  std::vector<std::optional<double>> diameter;  // D_P0(m) at [m-1], nullopt = undefined
  std::vector<std::optional<double>> density;   // RO_S0(m) at [m-1]
  int usr_var_count = 0;                        // DES_USR_VAR_SIZE: columns "des_usr_var(i)" of the store
  bool energy_eq = false;                       // Version 2.0: a Temperature column exists only then
  int species_count = 0;                        // Version 2.0: Species columns (0 = not solved)
  std::optional<BoxRegion> domain;              // centres outside are refused (when the box is known)
};

enum class ParticleFileFormat { Csv, DatVersion1, DatVersion2 };
const char* format_name(ParticleFileFormat format);  // "particle_input.csv", "Version 1.0", ...

// Name of the store column of user variable i (1-based): "des_usr_var(1)".
std::string usr_var_column(int i);

// The particle file of a case folder, as MFIX looks for it: particle_input.csv first, then
// particle_input.dat. nullopt when neither exists.
std::optional<std::filesystem::path> find_particle_file(const std::filesystem::path& case_dir);

// Reads one file and appends its particles to `store` (which must already have the
// usr_var_count columns usr_var_column(1..n), see load_particles). The format is chosen by the
// file name (.csv) and, for .dat, by its first line. `label` is how messages name the file.
// Returns the number of particles added (0 on any error).
std::size_t read_particle_file(const std::filesystem::path& path, const std::string& label,
                               const ParticleFileSetup& setup, ParticleStore& store, input::Diagnostics& diagnostics);

// Writers (MFIX layouts, full precision): particle_output.csv as MFIX writes it (X,Y[,Z],
// phase_id,diameter,density,U,V[,W],usr_var1..), and a Version 2.0 particle_input.dat with every
// variable read from the file. Densities come from mass and radius. Throw std::runtime_error when
// the file cannot be written.
void write_particle_csv(const std::filesystem::path& path, const ParticleStore& store, int dimension,
                        int usr_var_count);
void write_particle_dat(const std::filesystem::path& path, const ParticleStore& store, int dimension,
                        int usr_var_count);

}  // namespace tribofix::des

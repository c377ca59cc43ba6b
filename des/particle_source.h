// Where the initial particles come from (issue 3 item 1), with MFIX's rules (mfix.md §4.5):
//  GENER_PART_CONFIG = .T.  seed the IC regions (des/particle_seeding.h); a particle file in the
//                           case folder and PARTICLES are ignored (with a warning);
//  otherwise                read particle_input.csv, else particle_input.dat, from the case
//                           folder (des/particle_input.h): PARTICLES rows, all when undefined;
//                           PARTICLES = 0 starts without particles (mass inflow fills the box).
// DES_USR_VAR_SIZE = n adds the user columns "des_usr_var(1)".."des_usr_var(n)" to the store.
//
// A deck says nothing about solids (no MMAX, SOLIDS_MODEL, D_P0, RO_S0, IC solids, PARTICLES,
// GENER_PART_CONFIG and no particle file) when it runs no particles at all, e.g. a usr-hook
// tutorial: then there is no particle source and no solids check.
#pragma once

#include <filesystem>
#include <string>

#include "des/particle_input.h"
#include "des/particle_store.h"
#include "model/input/deck.h"
#include "model/input/diagnostics.h"

namespace tribofix::des {

// The deck (or its case folder) has solids: see above. MMAX = 0 never has.
bool solids_in_use(const input::Deck& deck, const std::filesystem::path& case_dir);

// The reading parameters of particle files from the deck (NO_K, PARTICLES, MMAX, D_P0, RO_S0,
// DES_USR_VAR_SIZE, ENERGY_EQ, SPECIES_EQ/NMAX_S, the domain box).
ParticleFileSetup particle_file_setup(const input::Deck& deck);

// The initial particles of the run. Every problem goes to diagnostics (file:line for particle
// files, mfix.dat:line for keywords); the store is empty when there are errors.
ParticleStore load_particles(const input::Deck& deck, const std::filesystem::path& case_dir,
                             const std::string& input_file, input::Diagnostics& diagnostics);

// Input checks of the particle sources, run with the other validators before any work:
// SOLIDS_MODEL(1..MMAX) must be 'DEM' (MFIX's default 'TFM' and 'CGP', 'SQP', 'GSP', 'PIC' are
// refused), phase keywords above MMAX, a particle source that exists (IC regions with solids when
// GENER_PART_CONFIG = .T., else a particle file unless PARTICLES = 0), and every IC seeding rule of
// seed_regions_from_deck. The case folder is the folder of input_file.
void validate_particle_sources(const input::Deck& deck, const std::string& input_file, input::Diagnostics& diagnostics);

}  // namespace tribofix::des

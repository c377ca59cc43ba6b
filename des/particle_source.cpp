#include "des/particle_source.h"

#include <system_error>

#include "des/particle_seeding.h"
#include "model/input/validation.h"

namespace tribofix::des {

namespace fs = std::filesystem;

namespace {

bool known(const input::Deck& deck, const char* name) { return deck.registry().find(name) != nullptr; }

bool generate(const input::Deck& deck) { return known(deck, "GENER_PART_CONFIG") && deck.logical("GENER_PART_CONFIG"); }

fs::path case_folder_of(const std::string& input_file) {
  const fs::path folder = fs::path(input_file).parent_path();
  return folder.empty() ? fs::path(".") : folder;
}

// How messages name a file of the case folder: as the folder was given, without "./".
std::string file_label(const fs::path& case_dir, const fs::path& file) {
  if (case_dir.empty() || case_dir == ".") return file.filename().string();
  return file.lexically_normal().string();
}

std::string no_source_message(const fs::path& case_dir) {
  return "no particle source: with GENER_PART_CONFIG = .F. (the default) the particles are read from "
         "particle_input.csv or particle_input.dat in the case folder " +
         case_dir.string() +
         ", and neither is there; add one, set GENER_PART_CONFIG = .T. to seed the IC regions, or PARTICLES = 0 "
         "to start without particles";
}

}  // namespace

bool solids_in_use(const input::Deck& deck, const fs::path& case_dir) {
  if (deck.find("MMAX")) return deck.integer("MMAX") > 0;
  if (deck.integer("MMAX") <= 0) return false;
  static const char* const solids_keywords[] = {"SOLIDS_MODEL", "D_P0",      "RO_S0",
                                                "IC_EP_S",      "IC_ROP_S",  "IC_DES_SM",
                                                "IC_DES_NP",    "PARTICLES", "GENER_PART_CONFIG"};
  for (const auto& [key, entry] : deck.entries())
    for (const char* name : solids_keywords)
      if (key.first == name) return true;
  return find_particle_file(case_dir).has_value();
}

ParticleFileSetup particle_file_setup(const input::Deck& deck) {
  ParticleFileSetup setup;
  setup.dimension = known(deck, "NO_K") && deck.logical("NO_K") ? 2 : 3;
  if (deck.defined("PARTICLES")) setup.particles = deck.integer("PARTICLES");
  setup.particles_where = deck.where("PARTICLES");
  setup.phase_count = static_cast<int>(deck.integer("MMAX"));
  for (int m = 1; m <= setup.phase_count; ++m) {
    setup.diameter.push_back(deck.real_if_defined("D_P0", m));
    setup.density.push_back(deck.real_if_defined("RO_S0", m));
  }
  setup.usr_var_count = static_cast<int>(deck.integer("DES_USR_VAR_SIZE"));
  // TriboFIX runs as with ENERGY_EQ = .F. and SPECIES_EQ = .F. whatever the deck says (their only
  // accepted values), so Version 2.0 files have no temperature or species columns.
  setup.energy_eq = false;
  setup.species_count = 0;
  const DomainExtent extent = domain_extent(deck);
  bool all_known = true;
  for (int a = 0; a < setup.dimension; ++a) all_known = all_known && extent.known[static_cast<std::size_t>(a)];
  if (all_known) setup.domain = extent.box;
  return setup;
}

ParticleStore load_particles(const input::Deck& deck, const fs::path& case_dir, const std::string& input_file,
                             input::Diagnostics& diagnostics) {
  ParticleStore store;
  const long usr_vars = deck.integer("DES_USR_VAR_SIZE");
  for (int i = 1; i <= usr_vars; ++i) store.add_column(usr_var_column(i), 0.0);
  if (!solids_in_use(deck, case_dir)) return store;
  const int errors_before = diagnostics.error_count();

  if (generate(deck)) {
    const std::vector<SeedRegion> regions = seed_regions_from_deck(deck, input_file, diagnostics);
    if (diagnostics.error_count() == errors_before) seed_regions(regions, store, diagnostics);
  } else if (!(deck.defined("PARTICLES") && deck.integer("PARTICLES") == 0)) {
    if (const auto file = find_particle_file(case_dir)) {
      read_particle_file(*file, file_label(case_dir, *file), particle_file_setup(deck), store, diagnostics);
    } else {
      diagnostics.error(input::location_of(deck, "GENER_PART_CONFIG", input_file), "GENER_PART_CONFIG",
                        no_source_message(case_dir));
    }
  }
  if (diagnostics.error_count() != errors_before) {
    ParticleStore empty;
    for (int i = 1; i <= usr_vars; ++i) empty.add_column(usr_var_column(i), 0.0);
    return empty;
  }
  return store;
}

void validate_particle_sources(const input::Deck& deck, const std::string& input_file,
                               input::Diagnostics& diagnostics) {
  using input::Index;
  using input::location_of;
  const fs::path case_dir = case_folder_of(input_file);
  if (!solids_in_use(deck, case_dir)) return;
  const long mmax = deck.integer("MMAX");

  // TriboFIX's solids are discrete elements only.
  for (int m = 1; m <= mmax; ++m) {
    const std::string model = deck.string("SOLIDS_MODEL", m);
    if (model == "DEM") continue;
    const std::string name = "SOLIDS_MODEL(" + std::to_string(m) + ")";
    std::string message;
    if (!deck.find("SOLIDS_MODEL", m)) {
      message = name +
                " is not given, and MFIX's default for it is 'TFM' (two-fluid continuum solids), which "
                "TriboFIX does not have; TriboFIX's solids are DEM particles: set " +
                name + " = 'DEM'";
    } else {
      const char* what = model == "TFM"   ? "the two-fluid model (continuum solids) is"
                         : model == "CGP" ? "coarse-grained DEM parcels are"
                         : model == "SQP" ? "superquadric (non-spherical) particles are"
                         : model == "GSP" ? "glued-sphere (non-spherical) particles are"
                         : model == "PIC" ? "MP-PIC parcels are"
                                          : "this solids model is";
      message = name + " = '" + model + "': " + what +
                " not implemented; TriboFIX's solids are DEM particles "
                "(spheres): set " +
                name + " = 'DEM'";
    }
    diagnostics.error(location_of(deck, "SOLIDS_MODEL", input_file, Index(m)), "SOLIDS_MODEL", message);
  }
  // Phase keywords past MMAX describe a phase the run does not have.
  for (const auto& [key, entry] : deck.entries()) {
    if (key.first != "SOLIDS_MODEL" && key.first != "D_P0" && key.first != "RO_S0") continue;
    const int m = key.second.at[0];
    if (m <= mmax) continue;
    diagnostics.error(entry.where, key.first,
                      key.first + "(" + std::to_string(m) + ") is given but MMAX = " + std::to_string(mmax) +
                          " (phases 1.." + std::to_string(mmax) + "); raise MMAX or remove " + key.first + "(" +
                          std::to_string(m) + ")");
  }

  const std::optional<fs::path> file = find_particle_file(case_dir);
  if (generate(deck)) {
    const int errors_before = diagnostics.error_count();
    const std::vector<SeedRegion> regions = seed_regions_from_deck(deck, input_file, diagnostics);
    if (diagnostics.error_count() == errors_before && regions.empty())
      diagnostics.error(location_of(deck, "GENER_PART_CONFIG", input_file), "GENER_PART_CONFIG",
                        "GENER_PART_CONFIG = .T. but no IC region has solids to seed: give an IC region (IC_X_W .. "
                        "IC_Z_T) with IC_EP_S(ic,m), IC_DES_NP(ic,m) or IC_DES_SM(ic,m) > 0 for a DEM phase");
    if (diagnostics.error_count() == errors_before) {
      // Only the errors: the warnings of seeding what fits come when the particles are seeded.
      input::Diagnostics capacity;
      check_seeding(regions, capacity);
      for (const input::Diagnostic& d : capacity.all())
        if (d.severity == input::Severity::Error) diagnostics.error(d.where, d.keyword, d.message);
    }
    if (file)
      diagnostics.warning(location_of(deck, "GENER_PART_CONFIG", input_file), "GENER_PART_CONFIG",
                          file_label(case_dir, *file) +
                              " is not read: GENER_PART_CONFIG = .T. seeds the IC regions "
                              "instead (MFIX's rule)");
    if (deck.find("PARTICLES"))
      diagnostics.warning(location_of(deck, "PARTICLES", input_file), "PARTICLES",
                          "PARTICLES has no effect with GENER_PART_CONFIG = .T.: the IC regions say how many "
                          "particles to seed");
    return;
  }

  if (deck.defined("PARTICLES") && deck.integer("PARTICLES") == 0) return;  // mass inflow fills the box
  if (!file)
    diagnostics.error(location_of(deck, "GENER_PART_CONFIG", input_file), "GENER_PART_CONFIG",
                      no_source_message(case_dir));
  for (const auto& [key, entry] : deck.entries()) {
    if (key.first != "IC_DES_NP" && key.first != "IC_DES_SM") continue;
    const bool asks = std::holds_alternative<long>(entry.value) ? std::get<long>(entry.value) > 0
                                                                : std::get<double>(entry.value) > 0.0;
    if (!asks) continue;
    diagnostics.warning(entry.where, key.first,
                        key.first + key.second.to_string(2) +
                            " has no effect: with GENER_PART_CONFIG = .F. the particles come from the particle file");
  }
}

}  // namespace tribofix::des

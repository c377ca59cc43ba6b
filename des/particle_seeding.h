// Seeding the IC regions with particles, GENER_PART_CONFIG = .T. (issue 3 item 1; mfix.md §4.6;
// MFIX des/generate_particles_mod.f for the keyword meanings).
//
// Each IC region with solids is filled phase after phase from its bottom (y_s) up, as MFIX does:
// phase m starts just above the top layer of the phase seeded before it. The number of particles
// of phase m is floor(IC_EP_S V / v_p) (or IC_ROP_S / RO_S0, or 1 - IC_EP_G with one phase),
// floor(IC_DES_SM / (RO_S0 v_p)), or IC_DES_NP, in MFIX's order of precedence.
//
// Lattices (gap g = IC_DES_SPACING d, times IC_DES_SPACE_FACTOR_X/Y/Z along each axis):
//  CUBIC  pitch d + g along each axis, the first centre d/2 + g/2 from the region's faces; a
//         region too thin in z for that (a pseudo-2-D slab) gets one row at mid z.
//  HEXA   hexagonal close packing with neighbour distance d + g: triangular x-z layers stacked
//         in y (ABAB); a region too thin in z for that packs a triangular x-y layer at mid z.
// IC_DES_RAND displaces every particle by up to IC_DES_RAND (times IC_DES_RAND_FACTOR_X/Y/Z) half a
// gap (CUBIC) or a quarter of the smallest gap (HEXA) along each axis, which keeps particles apart
// and inside the region; the random numbers come from a fixed seed, so a run repeats exactly.
// After seeding every particle is checked: inside its region and overlapping no other.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "des/particle_input.h"
#include "des/particle_store.h"
#include "model/input/deck.h"
#include "model/input/diagnostics.h"

namespace tribofix::des {

enum class Lattice { Cubic, Hexa };
const char* lattice_name(Lattice lattice);  // "CUBIC", "HEXA"

// One solids phase of one IC region.
struct SeedPhase {
  enum class Amount { VolumeFraction, Mass, Count };

  int phase = 1;
  double diameter = 0.0;  // D_P0(m), m
  double density = 0.0;   // RO_S0(m), kg/m^3
  Amount amount = Amount::Count;
  double volume_fraction = 0.0;  // Amount::VolumeFraction
  double mass = 0.0;             // Amount::Mass, kg
  long count = 0;                // Amount::Count
  std::string amount_keyword;    // which keyword asked ("IC_EP_S", "IC_DES_NP", ...), for messages
  input::SourceLocation amount_where;
  Lattice lattice = Lattice::Hexa;
  double spacing = 0.05;                              // IC_DES_SPACING: gap / diameter
  std::array<double, 3> space_factor{1.0, 1.0, 1.0};  // IC_DES_SPACE_FACTOR_X/Y/Z
  double rand = 0.0;                                  // IC_DES_RAND
  std::array<double, 3> rand_factor{1.0, 1.0, 1.0};   // IC_DES_RAND_FACTOR_X/Y/Z
  std::array<double, 3> velocity{0.0, 0.0, 0.0};      // IC_U_S, IC_V_S, IC_W_S
  bool abort_on_failure = true;                       // IC_DES_ABORT_ON_FAILED_SEEDING
};

struct SeedRegion {
  int ic = 1;
  BoxRegion box;
  std::vector<SeedPhase> phases;  // seeded in this order, bottom up
};

// Particles the phase asks for in the region.
long requested_count(const SeedRegion& region, const SeedPhase& phase);
// Lattice sites of the phase in the region above y = y_floor (every site keeps its particle
// inside the region, random displacement included).
std::size_t lattice_capacity(const BoxRegion& box, double y_floor, const SeedPhase& phase);

inline constexpr std::uint64_t kSeedingSeed = 20240611;

// The capacity check of seed_regions without seeding (input validation): false, with the
// errors, when a region cannot hold what it asks for.
bool check_seeding(std::span<const SeedRegion> regions, input::Diagnostics& diagnostics);

// Appends the particles of every region to the store; returns how many were added. A region that
// cannot hold what it asks for is an error naming the IC, the phase, what was asked and what fits
// (with IC_DES_ABORT_ON_FAILED_SEEDING = .F.: seeds what fits, with a warning).
std::size_t seed_regions(std::span<const SeedRegion> regions, ParticleStore& store, input::Diagnostics& diagnostics,
                         std::uint64_t seed = kSeedingSeed);

// The IC regions with solids of the deck, with every problem of their keywords reported
// (incomplete or empty regions, regions outside the domain, conflicting amounts, undefined
// D_P0 / RO_S0, phases above MMAX, size distributions, overlapping regions).
std::vector<SeedRegion> seed_regions_from_deck(const input::Deck& deck, const std::string& input_file,
                                               input::Diagnostics& diagnostics);

// Pairs among particles [first, size) closer than the sum of their radii (beyond round-off).
struct Overlap {
  std::size_t a = 0;
  std::size_t b = 0;
  double distance = 0.0;
};
std::vector<Overlap> find_overlaps(const ParticleStore& store, std::size_t first = 0, std::size_t max_reports = 10);

// The domain box along each axis when the deck gives it (X_MIN..X_MAX, or XLENGTH from X_MIN or
// 0); nullopt for an axis it does not give.
struct DomainExtent {
  std::array<bool, 3> known{false, false, false};
  BoxRegion box;
};
DomainExtent domain_extent(const input::Deck& deck);

}  // namespace tribofix::des

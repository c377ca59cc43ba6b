// Input limits (issue 8 item 5): a case whose grid or particles cannot fit in this machine's
// memory is refused before anything is allocated, with what it would need.
//
// The estimate is a lower bound from the solver's own arrays:
//   gas cell  kBytesPerGasCell: 31 cell fields of GasSolver (p, ep, rho, T, 3 velocities, fluxes,
//             d coefficients, drag, old values, right-hand sides, corrections), four 7-point
//             matrices (7 doubles a row) and four BiCGSTAB workspaces (9 vectors), ~95 doubles;
//   particle  kBytesPerParticle: the store's 19 fixed real and 2 integer columns (168 B), the
//             DEM's runtime columns (wall springs, integrator state, ~15 doubles), the half
//             neighbour list with its contact-history payload (~6 pairs of ~36 B) and the linked
//             cells (~16 B).
// Particles counted: every IC region's seeded count (IC_EP_S / IC_ROP_S / 1 - IC_EP_G, IC_DES_SM,
// IC_DES_NP, as seeding counts them) with GENER_PART_CONFIG = .T., else the particle file's rows
// (PARTICLES when smaller). Particles that enter later through mass inflows are not counted.
// The machine's memory: physical memory (sysconf), or the cgroup's memory limit when lower.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "model/input/deck.h"
#include "model/input/diagnostics.h"

namespace tribofix::run {

inline constexpr double kBytesPerGasCell = 800.0;
inline constexpr double kBytesPerParticle = 512.0;

// Bytes this process may use: physical memory, or the cgroup (v2 memory.max, v1
// memory.limit_in_bytes) limit when lower. nullopt when unknown (the check is then skipped).
std::optional<double> machine_memory_bytes();

// Refuses (file:line: KEYWORD: would need N GiB (M GiB on this machine) ...) a grid, particle
// set, or both together, that need more than machine_bytes (machine_memory_bytes() when not given).
void validate_resource_limits(const input::Deck& deck, const std::string& input_file, input::Diagnostics& diagnostics,
                              std::optional<double> machine_bytes = std::nullopt);

// False when the gas grid alone needs more than the machine has (the gas checks, which build the
// solver, are then skipped).
bool grid_fits_in_memory(const input::Deck& deck);

}  // namespace tribofix::run

// Keyword rows of the electrostatics modules. TriboFIX's own (MFIX has no electrostatics):
// status TFX_KW_TRIBOFIX, category "electrostatics". Per-phase keywords are indexed by the
// solids phase M as MFIX's are (DES_ES_DIELECTRIC(1) = 2.25).
#include "electrostatics/es_keywords.h"

namespace tribofix::electrostatics {
namespace {

constexpr const char* kEs = "electrostatics";

const tfx_keyword_spec kForceTable[] = {
    {.name = "DES_ES_MODEL", .type = TFX_KW_STRING, .shape = "", .unit = "", .default_value = "'NONE'",
     .range = "", .allowed = "NONE|COULOMB|DIPOLE|DIPOLE_LR|DIPOLE_POISSON", .category = kEs,
     .doc = "Electrostatic force between charged particles: none, point-charge Coulomb, effective dipole (seed eq. 8), "
            "effective dipole + long-range cell field (seed eqs. 9-11), effective dipole + Poisson mesh far field (P3M split)",
     .status = TFX_KW_TRIBOFIX, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DES_ES_CUTOFF", .type = TFX_KW_REAL, .shape = "", .unit = "1", .default_value = "3.0",
     .range = "[1,1000]", .allowed = "", .category = kEs,
     .doc = "Short-range cut-off of the pair force: centre distance in units of r_i + r_j (particle diameters for "
            "equal spheres)",
     .status = TFX_KW_TRIBOFIX, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DES_ES_PAIRS", .type = TFX_KW_STRING, .shape = "", .unit = "", .default_value = "'CUTOFF'",
     .range = "", .allowed = "CUTOFF|ALL", .category = kEs,
     .doc = "Pairs of the short-range force: within DES_ES_CUTOFF, or ALL pairs (O(N^2), for validation)",
     .status = TFX_KW_TRIBOFIX, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DES_ES_INTERVAL", .type = TFX_KW_INTEGER, .shape = "", .unit = "", .default_value = "100",
     .range = "[1,1000000]", .allowed = "", .category = kEs,
     .doc = "Most DEM substeps between evaluations of the electrostatic forces (held in between); 1 = every substep",
     .status = TFX_KW_TRIBOFIX, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DES_ES_REFRESH_DISPLACEMENT", .type = TFX_KW_REAL, .shape = "", .unit = "1", .default_value = "0.02",
     .range = "(0,100]", .allowed = "", .category = kEs,
     .doc = "The forces are evaluated again as soon as a particle moved this fraction of the smallest diameter "
            "since the last evaluation (bench/es_throughput: DIPOLE_LR 0.1 % RMS holding error at 1.24x the DEM cost)",
     .status = TFX_KW_TRIBOFIX, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DES_ES_DIELECTRIC", .type = TFX_KW_REAL, .shape = "1:10", .unit = "1", .default_value = nullptr,
     .range = "[1,)", .allowed = "", .category = kEs,
     .doc = "Relative dielectric constant k of solids phase m (DIPOLE models; polyethylene 2.25)",
     .status = TFX_KW_TRIBOFIX, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DES_ES_WALL", .type = TFX_KW_STRING, .shape = "", .unit = "", .default_value = "'NONE'",
     .range = "", .allowed = "NONE|CONDUCTING|INSULATING", .category = kEs,
     .doc = "Image force of the walls on a charged particle: none, grounded conductor (mirror sphere), insulating "
            "dielectric (point image -q (k_w-1)/(k_w+1))",
     .status = TFX_KW_TRIBOFIX, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DES_ES_WALL_DIELECTRIC", .type = TFX_KW_REAL, .shape = "", .unit = "1", .default_value = nullptr,
     .range = "[1,)", .allowed = "", .category = kEs,
     .doc = "Relative dielectric constant of insulating walls (DES_ES_WALL = 'INSULATING'; acrylic ~3.5)",
     .status = TFX_KW_TRIBOFIX, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DES_ES_LR_CUTOFF", .type = TFX_KW_REAL, .shape = "", .unit = "m", .default_value = nullptr,
     .range = "(0,)", .allowed = "", .category = kEs,
     .doc = "DIPOLE_LR: cells farther than this from the reference cell are left out of the far field (seed eq. 10); "
            "undefined = all cells",
     .status = TFX_KW_TRIBOFIX, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DES_ES_LR_INTERVAL", .type = TFX_KW_INTEGER, .shape = "", .unit = "", .default_value = "1000",
     .range = "[1,100000000]", .allowed = "", .category = kEs,
     .doc = "DIPOLE_LR: most DEM substeps between refreshes of the cell charges and fields (the field is applied to "
            "the particles at every force evaluation)",
     .status = TFX_KW_TRIBOFIX, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DES_ES_LR_REFRESH_DISPLACEMENT", .type = TFX_KW_REAL, .shape = "", .unit = "1", .default_value = "0.05",
     .range = "(0,100]", .allowed = "", .category = kEs,
     .doc = "DIPOLE_LR: the cell field is refreshed as soon as a particle moved this fraction of the smallest cell "
            "width since the last refresh",
     .status = TFX_KW_TRIBOFIX, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DES_ES_LR_PLACEMENT", .type = TFX_KW_STRING, .shape = "", .unit = "", .default_value = "'CENTRE'",
     .range = "", .allowed = "CENTRE|CENTROID", .category = kEs,
     .doc = "DIPOLE_LR: a cell's charge sits at the cell centre (as published) or at its charge centroid "
            "(removes the cell-dipole error, physics.md 6)",
     .status = TFX_KW_TRIBOFIX, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DES_ES_LR_EXCLUDE_SR", .type = TFX_KW_LOGICAL, .shape = "", .unit = "", .default_value = ".FALSE.",
     .range = "", .allowed = "", .category = kEs,
     .doc = "DIPOLE_LR with DES_ES_LR_INTERPOLATE = .F.: remove from the far field the pairs the short-range force "
            "already counts (as published: not removed)",
     .status = TFX_KW_TRIBOFIX, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DES_ES_LR_INTERPOLATE", .type = TFX_KW_LOGICAL, .shape = "", .unit = "", .default_value = ".TRUE.",
     .range = "", .allowed = "", .category = kEs,
     .doc = "DIPOLE_LR: charges shared among the 8 nearest cell centres and the field read back with the same "
            "trilinear weights (P3M assignment: smooth, no self-force); .F. = as published, each particle in its own "
            "cell (bench/es_throughput: 9.6 % RMS error against all pairs, cloud in cell 2.1 %)",
     .status = TFX_KW_TRIBOFIX, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DES_ES_POISSON_REFINE", .type = TFX_KW_INTEGER, .shape = "", .unit = "", .default_value = "0",
     .range = "[0,64]", .allowed = "", .category = kEs,
     .doc = "DIPOLE_POISSON: mesh nodes per IMAX/JMAX/KMAX cell; 0 = a spacing of half the cloud width (from DES_ES_CUTOFF)",
     .status = TFX_KW_TRIBOFIX, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DES_ES_POISSON_TOL", .type = TFX_KW_REAL, .shape = "", .unit = "1", .default_value = "1.0E-8",
     .range = "(0,1)", .allowed = "", .category = kEs,
     .doc = "DIPOLE_POISSON: relative residual at which SUNDIALS PCG stops",
     .status = TFX_KW_TRIBOFIX, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DES_CHARGE_INIT", .type = TFX_KW_REAL, .shape = "1:10", .unit = "C", .default_value = "0.0",
     .range = "", .allowed = "", .category = kEs,
     .doc = "Initial charge of every particle of solids phase m in a new run (fixed-charge runs: without "
            "DES_TRIBOCHARGING it stays)",
     .status = TFX_KW_TRIBOFIX, .note = "", .flags = 0, .accepted = nullptr},
};

const tfx_keyword_spec kChargingTable[] = {
    {.name = "DES_TRIBOCHARGING", .type = TFX_KW_LOGICAL, .shape = "", .unit = "", .default_value = ".FALSE.",
     .range = "", .allowed = "", .category = kEs,
     .doc = "Condenser-model charge transfer at particle-particle and particle-wall contacts (seed eqs. 5-6)",
     .status = TFX_KW_TRIBOFIX, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DES_TC_WORK_FUNCTION", .type = TFX_KW_REAL, .shape = "1:10", .unit = "eV", .default_value = nullptr,
     .range = "", .allowed = "", .category = kEs,
     .doc = "Work function of solids phase m (Phi_i of seed eqs. 5-6)",
     .status = TFX_KW_TRIBOFIX, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DES_TC_WALL_WORK_FUNCTION", .type = TFX_KW_REAL, .shape = "", .unit = "eV", .default_value = nullptr,
     .range = "", .allowed = "", .category = kEs,
     .doc = "Work function of the walls (Phi_s of seed eq. 6); DES_TC_FACE_WORK_FUNCTION overrides it per box face",
     .status = TFX_KW_TRIBOFIX, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DES_TC_FACE_WORK_FUNCTION", .type = TFX_KW_REAL, .shape = "1:6", .unit = "eV", .default_value = nullptr,
     .range = "", .allowed = "", .category = kEs,
     .doc = "Work function of box face n (1..6 = x-, x+, y-, y+, z-, z+) where it differs from "
            "DES_TC_WALL_WORK_FUNCTION",
     .status = TFX_KW_TRIBOFIX, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DES_TC_EFFICIENCY", .type = TFX_KW_REAL, .shape = "", .unit = "1", .default_value = "1.0",
     .range = "(0,)", .allowed = "", .category = kEs,
     .doc = "Charging efficiency eta: the seed's k = eta eps0 / z (z = DES_TC_Z_PP or DES_TC_Z_PW), in F/m^2",
     .status = TFX_KW_TRIBOFIX, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DES_TC_Z_PP", .type = TFX_KW_REAL, .shape = "", .unit = "m", .default_value = "4.0E-7",
     .range = "(0,)", .allowed = "", .category = kEs,
     .doc = "Cut-off (critical gap) distance z of particle-particle charge transfer (seed eq. 5; 400 nm, Matsusaka)",
     .status = TFX_KW_TRIBOFIX, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DES_TC_Z_PW", .type = TFX_KW_REAL, .shape = "", .unit = "m", .default_value = "4.0E-7",
     .range = "(0,)", .allowed = "", .category = kEs,
     .doc = "Cut-off (critical gap) distance z of particle-wall charge transfer (seed eq. 6)",
     .status = TFX_KW_TRIBOFIX, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DES_TC_XI_PP", .type = TFX_KW_REAL, .shape = "", .unit = "1", .default_value = "1.0",
     .range = "[0,)", .allowed = "", .category = kEs,
     .doc = "Image correction factor xi of particle-particle transfer (seed eq. 5)",
     .status = TFX_KW_TRIBOFIX, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DES_TC_XI_PW", .type = TFX_KW_REAL, .shape = "", .unit = "1", .default_value = "2.0",
     .range = "[0,)", .allowed = "", .category = kEs,
     .doc = "Image correction factor xi of particle-wall transfer (seed eq. 6; 2 = mirror image of a conducting wall)",
     .status = TFX_KW_TRIBOFIX, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DES_TC_ACCELERATION", .type = TFX_KW_REAL, .shape = "", .unit = "1", .default_value = "1.0",
     .range = "(0,)", .allowed = "", .category = kEs,
     .doc = "Charging acceleration: multiplies every transferred charge (as Sippola et al. 2018) so that saturation "
            "is reached in affordable time; the saturation charge does not change",
     .status = TFX_KW_TRIBOFIX, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DES_TC_TRANSFER", .type = TFX_KW_STRING, .shape = "", .unit = "", .default_value = "'INCREMENTAL'",
     .range = "", .allowed = "INCREMENTAL|IMPACT", .category = kEs,
     .doc = "When charge moves: on every increase of the contact area (INCREMENTAL) or once per impact with its "
            "maximum area S_m at the contact's end (IMPACT, the seed's wording)",
     .status = TFX_KW_TRIBOFIX, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DES_TC_BREAKDOWN_FIELD", .type = TFX_KW_REAL, .shape = "", .unit = "V/m", .default_value = nullptr,
     .range = "(0,)", .allowed = "", .category = kEs,
     .doc = "Optional gas breakdown limit: a particle's surface field q/(4 pi eps0 r^2) is clipped to it (air ~3E6); "
            "undefined = no limit",
     .status = TFX_KW_TRIBOFIX, .note = "", .flags = 0, .accepted = nullptr},
};

}  // namespace

std::span<const tfx_keyword_spec> force_model_keywords() { return kForceTable; }
std::span<const tfx_keyword_spec> tribocharging_keywords() { return kChargingTable; }

}  // namespace tribofix::electrostatics

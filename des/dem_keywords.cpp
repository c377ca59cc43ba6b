// TriboFIX's own DEM keywords (MFIX has no equivalent). The MFIX DEM keywords are in
// model/input/keywords/des.cpp.
#include "des/dem_setup.h"

namespace tribofix::des {
namespace {

constexpr const char* kDem = "discrete element";

const tfx_keyword_spec kTable[] = {
    {.name = "DES_NEIGHBOR_SKIN", .type = TFX_KW_REAL, .shape = "", .unit = "1", .default_value = "0.2",
     .range = "(0,5]", .allowed = "", .category = kDem,
     .doc = "Verlet skin as a fraction of the largest particle diameter; the list is rebuilt when a particle moved half of it",
     .status = TFX_KW_TRIBOFIX, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DES_OVERLAP_WARN", .type = TFX_KW_REAL, .shape = "", .unit = "1", .default_value = "0.1",
     .range = "(0,1]", .allowed = "", .category = kDem,
     .doc = "Overlap / smaller radius above which a step warns, with the recommended DTSOLID",
     .status = TFX_KW_TRIBOFIX, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DES_OVERLAP_ABORT", .type = TFX_KW_REAL, .shape = "", .unit = "1", .default_value = "0.5",
     .range = "(0,2]", .allowed = "", .category = kDem,
     .doc = "Overlap / smaller radius above which the run stops (the last output and restart are kept)",
     .status = TFX_KW_TRIBOFIX, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DES_GRANULAR_CHUNK", .type = TFX_KW_INTEGER, .shape = "", .unit = "", .default_value = "1000",
     .range = "[1,)", .allowed = "", .category = kDem,
     .doc = "Pure granular runs without DT: DEM substeps per time step of the run loop (hooks, log, stop checks)",
     .status = TFX_KW_TRIBOFIX, .note = "", .flags = 0, .accepted = nullptr},
};

}  // namespace

std::span<const tfx_keyword_spec> dem_keywords() { return kTable; }

}  // namespace tribofix::des

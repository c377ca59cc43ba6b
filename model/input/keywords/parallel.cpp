// Domain decomposition and parallel diagnostics (mfix.md §4.10; MFIX init_namelist.f
// "Parallelization control", cartesian_grid_init_namelist.f partition options).
#include "model/input/core_keywords.h"

namespace tribofix::input {
namespace {

constexpr const char* kPar = "parallel";

// Why an accepted MFIX keyword has no effect here (shown with the warning).
// NODESI/J/K, DOMAIN_DECOMPOSITION and the load balance (DLB_DT, DLB_IMBALANCE) decompose the
// parallel DEM (model/parallel/dem_parallel.h; a 1-rank run ignores them).
constexpr const char* kPartition =
    "TriboFIX partitions with NODESI/NODESJ/NODESK (or METIS); this MFIX tuning option has no "
    "effect";

const tfx_keyword_spec kTable[] = {
    // ---- parallel ----
    {.name = "NODESI", .type = TFX_KW_INTEGER, .shape = "", .unit = "",
     .default_value = nullptr, .range = "[1,)", .allowed = "", .category = kPar,
     .doc = "MPI blocks in x (DOMAIN_DECOMPOSITION = 'CARTESIAN'); undefined = 1 (all three "
            "undefined: NODESJ = ranks); NODESI x NODESJ x NODESK must equal the number of ranks",
     .status = TFX_KW_IMPLEMENTED, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "NODESJ", .type = TFX_KW_INTEGER, .shape = "", .unit = "",
     .default_value = nullptr, .range = "[1,)", .allowed = "", .category = kPar,
     .doc = "MPI blocks in y (DOMAIN_DECOMPOSITION = 'CARTESIAN'); undefined = 1 (all three "
            "undefined: NODESJ = ranks); NODESI x NODESJ x NODESK must equal the number of ranks",
     .status = TFX_KW_IMPLEMENTED, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "NODESK", .type = TFX_KW_INTEGER, .shape = "", .unit = "",
     .default_value = nullptr, .range = "[1,)", .allowed = "", .category = kPar,
     .doc = "MPI blocks in z (DOMAIN_DECOMPOSITION = 'CARTESIAN'); undefined = 1 (all three "
            "undefined: NODESJ = ranks); NODESI x NODESJ x NODESK must equal the number of ranks",
     .status = TFX_KW_IMPLEMENTED, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DOMAIN_DECOMPOSITION", .type = TFX_KW_STRING, .shape = "", .unit = "",
     .default_value = "'CARTESIAN'", .range = "", .allowed = "CARTESIAN|METIS", .category = kPar,
     .doc = "How cells are split among MPI ranks: CARTESIAN = NODESI x NODESJ x NODESK blocks, "
            "METIS = k-way on the cell graph balancing fluid cells and particles (TriboFIX)",
     .status = TFX_KW_IMPLEMENTED, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DLB_IMBALANCE", .type = TFX_KW_REAL, .shape = "", .unit = "1",
     .default_value = "1.2", .range = "[1,)", .allowed = "", .category = kPar,
     .doc = "Re-partition (METIS) at a DLB_DT check when max/mean work per rank (particles, and "
            "contacts weighed by PARTITION_CONTACT_WEIGHT) exceeds this (TriboFIX)",
     .status = TFX_KW_IMPLEMENTED, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "PARTITION_CONTACT_WEIGHT", .type = TFX_KW_REAL, .shape = "", .unit = "1",
     .default_value = "1.0", .range = "[0,1000]", .allowed = "", .category = kPar,
     .doc = "METIS partition and DLB re-partitions: the DEM cost of a contact (touching pair or "
            "wall contact) as a multiple of a particle's; 0 = balance particle counts only "
            "(TriboFIX; LAMMPS fix balance weight neigh)",
     .status = TFX_KW_IMPLEMENTED, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "GAS_DECOMPOSITION", .type = TFX_KW_STRING, .shape = "", .unit = "",
     .default_value = "'SLABS'", .range = "", .allowed = "SLABS|REPLICATED", .category = kPar,
     .doc = "CFD-DEM on N ranks: SLABS = each rank solves a slab of the gas cells' slowest axis "
            "(k; j in 2-D), REPLICATED = every rank solves the whole gas (TriboFIX)",
     .status = TFX_KW_IMPLEMENTED, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DES_CROSS_RANK_PAIRS", .type = TFX_KW_STRING, .shape = "", .unit = "",
     .default_value = "'ONCE'", .range = "", .allowed = "ONCE|TWICE", .category = kPar,
     .doc = "DEM on N ranks: ONCE = a pair across a rank boundary (contact, tribocharging, "
            "electrostatic) is computed on one of its two ranks (a hash of the ids picks which) and "
            "its reaction sent back "
            "(a second message per substep; LAMMPS newton on), TWICE = both ranks compute it, "
            "each keeping its own half (LAMMPS newton off; faster when messages cost more than "
            "the pairs) (TriboFIX)",
     .status = TFX_KW_IMPLEMENTED, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DLB_NODESI", .type = TFX_KW_INTEGER, .shape = "1:100", .unit = "",
     .default_value = "0", .range = "[0,)", .allowed = "", .category = kPar,
     .doc = "Blocks in x of candidate layout n tried by dynamic load balancing (see DLB_DT)",
     .status = TFX_KW_NOT_IMPLEMENTED, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DLB_NODESJ", .type = TFX_KW_INTEGER, .shape = "1:100", .unit = "",
     .default_value = "0", .range = "[0,)", .allowed = "", .category = kPar,
     .doc = "Blocks in y of candidate layout n tried by dynamic load balancing (see DLB_DT)",
     .status = TFX_KW_NOT_IMPLEMENTED, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DLB_NODESK", .type = TFX_KW_INTEGER, .shape = "1:100", .unit = "",
     .default_value = "0", .range = "[0,)", .allowed = "", .category = kPar,
     .doc = "Blocks in z of candidate layout n tried by dynamic load balancing (see DLB_DT)",
     .status = TFX_KW_NOT_IMPLEMENTED, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "SOLVER_STATISTICS", .type = TFX_KW_LOGICAL, .shape = "", .unit = "",
     .default_value = ".FALSE.", .range = "", .allowed = "", .category = kPar,
     .doc = "Print additional statistics of parallel runs",
     .status = TFX_KW_NOT_IMPLEMENTED, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DEBUG_RESID", .type = TFX_KW_LOGICAL, .shape = "", .unit = "",
     .default_value = ".TRUE.", .range = "", .allowed = "", .category = kPar,
     .doc = "Group the residual reductions to reduce global collectives",
     .status = TFX_KW_NOT_IMPLEMENTED, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DBGPRN_LAYOUT", .type = TFX_KW_LOGICAL, .shape = "", .unit = "",
     .default_value = ".FALSE.", .range = "", .allowed = "", .category = kPar,
     .doc = "Print the index layout of the decomposition (debugging)",
     .status = TFX_KW_NOT_IMPLEMENTED, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "ADJUST_PROC_DOMAIN_SIZE", .type = TFX_KW_LOGICAL, .shape = "", .unit = "",
     .default_value = ".FALSE.", .range = "", .allowed = "", .category = kPar,
     .doc = "Adjust the block sizes to reduce load imbalance",
     .status = TFX_KW_IGNORED, .note = kPartition, .flags = 0, .accepted = nullptr},
    {.name = "REPORT_BEST_DOMAIN_SIZE", .type = TFX_KW_LOGICAL, .shape = "", .unit = "",
     .default_value = ".FALSE.", .range = "", .allowed = "", .category = kPar,
     .doc = "Report the best block sizes for NODESI/J/K_REPORT and stop",
     .status = TFX_KW_IGNORED, .note = kPartition, .flags = 0, .accepted = nullptr},
    {.name = "NODESI_REPORT", .type = TFX_KW_INTEGER, .shape = "", .unit = "",
     .default_value = "1", .range = "[1,)", .allowed = "", .category = kPar,
     .doc = "Blocks in x assumed by REPORT_BEST_DOMAIN_SIZE",
     .status = TFX_KW_IGNORED, .note = kPartition, .flags = 0, .accepted = nullptr},
    {.name = "NODESJ_REPORT", .type = TFX_KW_INTEGER, .shape = "", .unit = "",
     .default_value = "1", .range = "[1,)", .allowed = "", .category = kPar,
     .doc = "Blocks in y assumed by REPORT_BEST_DOMAIN_SIZE",
     .status = TFX_KW_IGNORED, .note = kPartition, .flags = 0, .accepted = nullptr},
    {.name = "NODESK_REPORT", .type = TFX_KW_INTEGER, .shape = "", .unit = "",
     .default_value = "1", .range = "[1,)", .allowed = "", .category = kPar,
     .doc = "Blocks in z assumed by REPORT_BEST_DOMAIN_SIZE",
     .status = TFX_KW_IGNORED, .note = kPartition, .flags = 0, .accepted = nullptr},
    {.name = "MINIMIZE_SEND_RECV", .type = TFX_KW_LOGICAL, .shape = "", .unit = "",
     .default_value = ".TRUE.", .range = "", .allowed = "", .category = kPar,
     .doc = "Minimize the size of the send/receive layers",
     .status = TFX_KW_IGNORED, .note = kPartition, .flags = 0, .accepted = nullptr},
};

}  // namespace

std::span<const tfx_keyword_spec> parallel_keywords() { return kTable; }

}  // namespace tribofix::input

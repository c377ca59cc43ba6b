// The keyword registry: every table loads, and every MFIX keyword a DEM/CFD-DEM case uses is known.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "model/input/keyword_docs.h"
#include "model/run/module_table.h"
#include "test_support.h"

using namespace tribofix;

TEST(Registry, AllTablesLoad) {
  // build_registry throws std::logic_error naming a malformed row (bad shape, range, default).
  const input::KeywordRegistry registry = run::build_registry();
  EXPECT_GT(registry.size(), 400u);
}

// Names of mfix.md §4 (and §2.3: usr constants, deprecated C/C_NAME), taken from the reference
// text: a ported MFIX case must never meet "unknown keyword" for any of them.
TEST(Registry, KnowsEveryMfixKeywordOfTheReference) {
  const input::KeywordRegistry registry = run::build_registry();
  const char* names[] = {
    "ASPERITIES", "AUTO_RESTART", "BATCH_WALLCLOCK", "BC_DEFAULT_WALLS", "BC_EP_G", "BC_EP_S",
    "BC_HW_G", "BC_JET_G0", "BC_JJ_PS", "BC_MASSFLOW_G", "BC_MASSFLOW_S", "BC_MI_APPLY_TO_DES",
    "BC_PO_APPLY_TO_DES", "BC_P_G", "BC_TYPE", "BC_T_G", "BC_T_S", "BC_UW_G", "BC_U_G", "BC_U_S",
    "BC_VOLFLOW_G", "BC_VOLFLOW_S", "BC_V_G", "BC_V_S", "BC_WALL_VEL", "BC_W_G", "BC_W_S", "BC_X_E",
    "BC_X_G", "BC_X_W", "BC_Y_N", "BC_Y_S", "BC_Z_B", "BC_Z_T", "BDIST_IO", "BSTART_WITH_ONE_RES",
    "C", "CALL_USR", "CARTESIAN_GRID", "CGP_D_P0", "CGP_STAT_WT", "CHK_BATCHQ_END", "CN_ON",
    "COORDINATES", "CYCLIC_X", "CYCLIC_X_PD", "CYCLIC_Y", "CYCLIC_Y_PD", "CYCLIC_Z", "CYCLIC_Z_PD",
    "C_NAME", "C_PG0", "C_PS0", "DBGPRN_LAYOUT", "DEBUG_RESID", "DEF_COR", "DELP_X", "DELP_Y",
    "DELP_Z", "DESCRIPTION", "DESGRIDSEARCH_IMAX", "DESGRIDSEARCH_JMAX", "DESGRIDSEARCH_KMAX",
    "DES_BUFF_RESIZE_FACTOR", "DES_COLL_MODEL", "DES_CONTINUUM_COUPLED", "DES_CONV_CORR",
    "DES_DIFFUSE_WIDTH", "DES_EN_INPUT", "DES_EN_WALL_INPUT", "DES_EPG_CLIP", "DES_ETAT_FAC",
    "DES_ETAT_W_FAC", "DES_ET_INPUT", "DES_ET_WALL_INPUT", "DES_EXPLICITLY_COUPLED",
    "DES_INTERP_MEAN_FIELDS", "DES_INTERP_ON", "DES_INTERP_SCHEME", "DES_INTERP_WIDTH",
    "DES_INTG_METHOD", "DES_NEIGHBOR_SEARCH", "DES_ONEWAY_COUPLED", "DES_OUTPUT_TYPE",
    "DES_RIGID_MOTION", "DES_USR_VAR_SIZE", "DETECT_STALL", "DIF_G0", "DIL_EP_S", "DISCRETIZE",
    "DLB_DT", "DLB_EGW", "DRAG_C1", "DRAG_D1", "DRAG_TYPE", "DT", "DTSOLID", "DTSOLID_FACTOR",
    "DTSOLID_UPDATE_DT", "DT_FAC", "DT_MAX", "DT_MIN", "DX", "DY", "DZ", "D_P0", "ENABLE_DMP_LOG",
    "ENERGY_EQ", "EW_YOUNG", "E_YOUNG", "FACTOR_RLM", "FLUX_G", "FULL_LOG", "GENER_PART_CONFIG",
    "GRAVITY", "GRAVITY_X", "GRAVITY_Y", "GRAVITY_Z", "GROUP_RESID", "HAMAKER_CONSTANT",
    "IC_DES_ABORT_ON_FAILED_SEEDING", "IC_DES_FIT_TO_REGION", "IC_DES_LATTICE", "IC_DES_NP",
    "IC_DES_RAND", "IC_DES_RAND_FACTOR_X", "IC_DES_SM", "IC_DES_SPACE_FACTOR_X", "IC_DES_SPACING",
    "IC_EP_G", "IC_EP_S", "IC_I_E", "IC_I_W", "IC_J_N", "IC_J_S", "IC_K_B", "IC_K_T",
    "IC_OVERRIDE_PART_INPUT", "IC_PIC_CONST_STATWT", "IC_PSD_MAX_DP", "IC_PSD_MEAN_DP",
    "IC_PSD_MIN_DP", "IC_PSD_STDEV", "IC_PSD_TYPE", "IC_P_G", "IC_ROP_S", "IC_THETA_M", "IC_TYPE",
    "IC_T_G", "IC_T_S", "IC_U_G", "IC_U_S", "IC_V_G", "IC_V_S", "IC_W_G", "IC_W_S", "IC_X_E",
    "IC_X_G", "IC_X_W", "IC_Y_N", "IC_Y_S", "IC_Z_B", "IC_Z_T", "IMAX", "JMAX", "KMAX", "KN",
    "KN_W", "KS_MODEL", "KT_FAC", "KT_W_FAC", "K_G0", "K_S0", "LAM_HYS", "LEQ_IT", "LEQ_METHOD",
    "LEQ_PC", "LEQ_SWEEP", "LEQ_TOL", "MAX_NIT", "MEW", "MEW_R", "MEW_RW", "MEW_W",
    "MINIMIZE_DES_FACET_LIST", "MMAX", "MOMENTUM_X_EQ", "MOMENTUM_Y_EQ", "MOMENTUM_Z_EQ",
    "MONITOR_TYPE", "MU_G0", "MU_GMAX", "MW_AVG", "NEIGHBOR_SEARCH_N", "NEIGHBOR_SEARCH_RAD_RATIO",
    "NFACTOR", "NICE_DT", "NLOG", "NMAX_G", "NMAX_S", "NODESI", "NODESJ", "NODESK", "NO_K",
    "OUT_DT", "PARTICLES", "PERSISTENT_MODE", "PRINT_DES_DATA", "PROJECT_VERSION", "P_REF",
    "P_SCALE", "REF_LENGTH_DG", "REMOVE_ROGUE_PARTICLES", "REPEATABLE", "REPORT_SOLID_INVENTORY",
    "RESID_STRING", "RES_BACKUPS", "RES_BACKUP_DT", "RES_DT", "RO_G0", "RO_S0", "RUN_NAME",
    "RUN_TYPE", "SHEAR", "SOLIDS_MODEL", "SOLVER_STATISTICS", "SPECIES_EQ", "SPECIES_G",
    "SPHERICITY_DG", "SPX_DT", "TERM_BUFFER", "TIME", "TIME_DEPENDENT_FILENAME", "TOL_DIVERGE",
    "TOL_RESID", "TOL_RESID_T", "TSTOP", "TURBULENCE_MODEL", "UNITS", "UR_FAC", "UR_F_GS",
    "USE_COHESION", "USE_STL", "USE_VDH_DEM_MODEL", "USR_C", "USR_C_NAME", "VAN_DER_WAALS",
    "VTK_DATA", "VTK_DT", "VTK_EP_G", "VTK_FCMAX_ONLY", "VTK_FILEBASE", "VTK_PART_DIAMETER",
    "VTK_PART_USR_VAR", "VTK_PART_VEL", "VTK_P_G", "VTK_SELECT_MODE", "VTK_VEL_G", "VTK_X_E",
    "VTK_X_W", "VTK_Y_N", "VTK_Y_S", "VTK_Z_B", "VTK_Z_T", "VTP_DIR", "VW_POISSON", "V_POISSON",
    "V_SH", "WALL_HAMAKER_CONSTANT", "WRITE_PART_OUT", "WRITE_VTK_FILES", "XLENGTH", "XMIN",
    "X_MAX", "X_MIN", "YLENGTH", "Y_MAX", "Y_MIN", "ZERO_EP_S", "ZLENGTH", "Z_MAX", "Z_MIN",
  };
  for (const char* name : names) EXPECT_NE(registry.find(name), nullptr) << name << " is not in the registry";
}

TEST(Registry, EveryRowHasDocAndCategoryAndDeprecatedRowsNameAReplacement) {
  const input::KeywordRegistry registry = run::build_registry();
  for (const input::Keyword* kw : registry.sorted()) {
    EXPECT_GT(std::string(kw->spec->doc).size(), 5u) << kw->name;
    if (kw->status() == TFX_KW_DEPRECATED) {
      EXPECT_GT(std::string(kw->spec->note).size(), 3u) << kw->name;
    }
  }
}

TEST(Registry, MalformedRowsAreRejected) {
  const tfx_keyword_spec bad_default[] = {{.name = "X", .type = TFX_KW_REAL, .shape = "", .unit = "",
                                           .default_value = "2.0", .range = "[0,1]", .allowed = "", .category = "c",
                                           .doc = "d", .status = TFX_KW_IMPLEMENTED, .note = "", .flags = 0, .accepted = nullptr}};
  input::KeywordRegistry r1;
  EXPECT_THROW(r1.add(bad_default, "t"), std::logic_error);
  const tfx_keyword_spec lower_case[] = {{.name = "x", .type = TFX_KW_REAL, .shape = "", .unit = "",
                                          .default_value = nullptr, .range = "", .allowed = "", .category = "c",
                                          .doc = "d", .status = TFX_KW_IMPLEMENTED, .note = "", .flags = 0, .accepted = nullptr}};
  input::KeywordRegistry r2;
  EXPECT_THROW(r2.add(lower_case, "t"), std::logic_error);
  input::KeywordRegistry r3;
  r3.add(tribofix::testing::kTestKeywords, "t");
  EXPECT_THROW(r3.add(tribofix::testing::kTestKeywords, "again"), std::logic_error);  // duplicates
}

TEST(Registry, SuggestionsForTypos) {
  const input::KeywordRegistry registry = run::build_registry();
  const auto close = registry.suggestions("TSOTP");
  ASSERT_FALSE(close.empty());
  EXPECT_EQ(close.front(), "TSTOP");
  EXPECT_EQ(registry.suggestions("RUN_NAM").front(), "RUN_NAME");
  EXPECT_TRUE(registry.suggestions("QQQQQQQQQQQQQQ").empty());
}

// suggestions() skips keywords whose length alone is out of reach (an optimisation found by the
// input fuzzer); a short prefix of a long keyword must still be suggested, a very long garbage
// name must give nothing (and quickly).
TEST(Registry, SuggestionsForPrefixesAndLongNames) {
  const input::KeywordRegistry registry = run::build_registry();
  const auto prefix = registry.suggestions("DES_INTG");  // 8 of DES_INTG_METHOD's 15 letters
  EXPECT_NE(std::find(prefix.begin(), prefix.end(), "DES_INTG_METHOD"), prefix.end());
  EXPECT_EQ(registry.suggestions("DES_INTG_METHO").front(), "DES_INTG_METHOD");
  EXPECT_EQ(registry.suggestions("XDES_INTG_METHOD").front(), "DES_INTG_METHOD");
  EXPECT_TRUE(registry.suggestions(std::string(300, 'Q')).empty());
}

TEST(Registry, MarkdownDocsListEveryKeyword) {
  const input::KeywordRegistry registry = run::build_registry();
  std::ostringstream out;
  input::write_keyword_docs(registry, input::DocFormat::Markdown, out);
  for (const input::Keyword* kw : registry.sorted())
    EXPECT_NE(out.str().find("| `" + kw->name + "` |"), std::string::npos) << kw->name;
}

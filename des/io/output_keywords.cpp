// TriboFIX's own DEM output keywords (MFIX has no HDF5 particle snapshots).
#include "des/io/output_keywords.h"

namespace tribofix::des::io {
namespace {

const tfx_keyword_spec kTable[] = {
    {.name = "PART_SNAPSHOT_DT", .type = TFX_KW_REAL, .shape = "", .unit = "s",
     .default_value = nullptr, .range = "(0,)", .allowed = "", .category = "dem output",
     .doc = "Simulated time between HDF5 particle snapshots (RUN_NAME_particles_NNNNNN.h5, "
            "listed in RUN_NAME_particles.xmf for ParaView); undefined = no snapshots",
     .status = TFX_KW_TRIBOFIX, .note = "", .flags = 0, .accepted = nullptr},
};

}  // namespace

std::span<const tfx_keyword_spec> des_output_keywords() { return kTable; }

}  // namespace tribofix::des::io

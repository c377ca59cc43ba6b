// The switchable electrostatic force models (DES_ES_MODEL): one module written only against the
// usr API, adding each particle's electrostatic force in usr1_des.
//   COULOMB    point charges, pairs within DES_ES_CUTOFF (or all pairs), wall images
//   DIPOLE     effective dipole pair force (seed eq. 8) instead of Coulomb, EDM wall image
//   DIPOLE_LR  DIPOLE + the long-range cell field of seed eqs. 9-11 (long_range_field.h)
// Forces are held between evaluations (DES_ES_INTERVAL, DES_ES_LR_INTERVAL substeps) in the
// particle columns es_sr_f{x,y,z} and es_lr_f{x,y,z}, which snapshots and restarts carry.
#pragma once

#include "usr/tribofix_module.h"

namespace tribofix::electrostatics {

const usr::ModuleEntry& force_model_module_entry();

}  // namespace tribofix::electrostatics

// TriboFIX keywords of the DEM output (des/io); the registry adds this table.
#pragma once

#include <span>

#include "usr/tribofix_usr.h"

namespace tribofix::des::io {

std::span<const tfx_keyword_spec> des_output_keywords();

}  // namespace tribofix::des::io

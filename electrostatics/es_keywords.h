// The electrostatics modules' keywords (registered through their module entries).
#pragma once

#include <span>

#include "usr/tribofix_usr.h"

namespace tribofix::electrostatics {

std::span<const tfx_keyword_spec> force_model_keywords();   // DES_ES_*, DES_CHARGE_INIT
std::span<const tfx_keyword_spec> tribocharging_keywords();  // DES_TRIBOCHARGING, DES_TC_*

}  // namespace tribofix::electrostatics

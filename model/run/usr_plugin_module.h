// The built-in module USR_PLUGIN: the case's own hooks (usr_*.cpp / usr_*.f90, or USR_LIBRARY),
// built and loaded when CALL_USR = .T.
#pragma once

#include "usr/tribofix_module.h"

namespace tribofix::run {

const usr::ModuleEntry& usr_plugin_module_entry();

}  // namespace tribofix::run

// Built-in modules: a named set of hooks + its keywords, selected by keyword (design.md §3).
// Modules are written only against the usr API (this header and tribofix_usr.h). The table of
// built-in modules lives at the composition root, model/run/module_table.cpp.
//
// Hooks are virtual and called once per call point (per step, substep or iteration), never per
// particle or pair: inner loops belong inside the module as monomorphic kernels.
#pragma once

#include <memory>
#include <span>

#include "usr/tribofix_usr.h"

namespace tribofix::usr {

class Module {
 public:
  virtual ~Module() = default;
  Module() = default;
  Module(const Module&) = delete;
  Module& operator=(const Module&) = delete;

  // MFIX call points (mfix.md §2.1, §5.6). Default: nothing.
  virtual void usr0(tfx_context*) {}
  virtual void usr1(tfx_context*) {}
  virtual void usr2(tfx_context*) {}
  virtual void usr3(tfx_context*) {}
  virtual void usr0_des(tfx_context*) {}
  virtual void usr1_des(tfx_context*) {}
  virtual void usr2_des(tfx_context*) {}
  virtual void usr3_des(tfx_context*) {}

  // Contact events of one DEM substep (begin / ongoing / end), delivered as one array. Only
  // modules that return true from wants_contact_events() make the DEM collect them.
  virtual bool wants_contact_events() const { return false; }
  virtual void contact_events(tfx_context*, const tfx_contact_event*, std::size_t) {}
};

struct ModuleEntry {
  const char* name;  // upper case, e.g. "USR_PLUGIN", "TRIBOCHARGING"
  const char* doc;   // one line
  std::span<const tfx_keyword_spec> keywords;  // the module's own keywords (may be empty)
  // Whether the resolved keywords select this module. Unselected modules cost nothing.
  bool (*selected)(const tfx_context* ctx);
  // Creates the module for a run; on failure calls tfx_fail and returns nullptr.
  std::unique_ptr<Module> (*create)(tfx_context* ctx);
};

}  // namespace tribofix::usr

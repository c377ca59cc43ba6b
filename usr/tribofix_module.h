// Built-in modules: a named set of hooks + its keywords, selected by keyword (design.md §3).
// Modules are written only against the usr API (this header and tribofix_usr.h). The table of
// built-in modules lives at the composition root, model/run/module_table.cpp.
//
// Hooks are virtual and called once per call point (per step, substep or iteration), never per
// particle or pair: inner loops belong inside the module as monomorphic kernels.
#pragma once

#include <memory>
#include <span>
#include <vector>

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

  // State that is not a particle column but must survive a restart (e.g. the charge that
  // tribocharging put on the walls), as numbers. checkpoint() is called at every restart write;
  // restore() once, right after the module is created by a RESTART_1 run, with what the last
  // checkpoint() returned (empty if the restart file has none). restore returns false (after
  // tfx_fail) when the data cannot be used.
  virtual std::vector<double> checkpoint() const { return {}; }
  virtual bool restore(tfx_context*, std::span<const double>) { return true; }
};

struct ModuleEntry {
  const char* name;  // upper case, e.g. "USR_PLUGIN", "TRIBOCHARGING"
  const char* doc;   // one line
  std::span<const tfx_keyword_spec> keywords;  // the module's own keywords (may be empty)
  // Whether the resolved keywords select this module. Unselected modules cost nothing.
  bool (*selected)(const tfx_context* ctx);
  // Creates the module for a run; on failure calls tfx_fail and returns nullptr.
  std::unique_ptr<Module> (*create)(tfx_context* ctx);
  // Checks the module's keywords when it is selected (input validation, also by --check):
  // problems go to tfx_input_error / tfx_input_warning, which name the file and line. May be null.
  void (*validate)(tfx_context* ctx);
};

}  // namespace tribofix::usr

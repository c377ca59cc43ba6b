// Loading a case plugin (libtribofix_usr.so) and resolving its hooks.
//
// A plugin is a shared object exporting any subset of the hooks of usr/tribofix_usr.h plus the
// ABI stamp tfx_plugin_abi_version() (usr/plugin_stamp.c, added by the plugin builder). It does
// not link libtribofix.so: its tfx_* accessor references resolve at load time against the solver
// already in the process.
#pragma once

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "usr/tribofix_usr.h"

namespace tribofix::run {

// Any failure to build or load a case plugin. The message is meant for the user as is: it names
// the file at fault and what to do.
class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The hooks a plugin provides; a null pointer means "not provided" (a no-op for the caller).
struct PluginHooks {
  tfx_hook_fn usr0{}, usr1{}, usr2{}, usr3{}, usr0_des{}, usr1_des{}, usr2_des{}, usr3_des{};
  tfx_contact_hook_fn contact_des{};  // tfx_usr_contact_des: the DEM's contact events
  tfx_drag_hook_fn drag{};            // tfx_usr_drag: DRAG_TYPE = 'USER_DRAG' (MFIX usr_drag.f)
};

class Plugin {
 public:
  // dlopen(RTLD_NOW | RTLD_LOCAL): every undefined symbol (e.g. a misspelled tfx_* accessor) is
  // reported here rather than as a crash in the middle of a run, and the plugin's own symbols do
  // not leak into other plugins. Refuses a library without the ABI stamp, with another
  // TFX_ABI_VERSION, or exporting no hook at all (typically C++ hooks missing extern "C").
  // Note: the dynamic loader keeps one copy per path per process; loading a path again while an
  // earlier Plugin of it is alive returns that earlier copy even if the file was rebuilt.
  static Plugin load(const std::filesystem::path& library);

  Plugin(Plugin&&) noexcept = default;
  Plugin& operator=(Plugin&&) noexcept = default;
  Plugin(const Plugin&) = delete;
  Plugin& operator=(const Plugin&) = delete;
  ~Plugin() = default;  // dlclose through the handle's deleter

  const PluginHooks& hooks() const { return hooks_; }
  const std::filesystem::path& path() const { return path_; }
  // The MFIX names of the hooks provided ("usr0", "usr1", ..., "usr3_des"), in call-point order.
  std::vector<std::string> hook_names() const;

 private:
  struct Closer {
    void operator()(void* handle) const noexcept;
  };

  Plugin(std::filesystem::path path, std::unique_ptr<void, Closer> handle, PluginHooks hooks)
      : path_(std::move(path)), handle_(std::move(handle)), hooks_(hooks) {}

  std::filesystem::path path_;
  std::unique_ptr<void, Closer> handle_;
  PluginHooks hooks_;
};

}  // namespace tribofix::run

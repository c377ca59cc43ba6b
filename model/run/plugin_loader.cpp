#include "model/run/plugin_loader.h"

#include <dlfcn.h>

#include <array>
#include <cstring>
#include <utility>

namespace tribofix::run {
namespace {

struct HookSlot {
  const char* symbol;    // exported C name
  const char* mfix_name; // for the log
  tfx_hook_fn PluginHooks::*member;
};

// In call-point order, so hook_names() reads like a run.
constexpr std::array<HookSlot, 8> kHookSlots{{
    {"tfx_usr0", "usr0", &PluginHooks::usr0},
    {"tfx_usr1", "usr1", &PluginHooks::usr1},
    {"tfx_usr2", "usr2", &PluginHooks::usr2},
    {"tfx_usr3", "usr3", &PluginHooks::usr3},
    {"tfx_usr0_des", "usr0_des", &PluginHooks::usr0_des},
    {"tfx_usr1_des", "usr1_des", &PluginHooks::usr1_des},
    {"tfx_usr2_des", "usr2_des", &PluginHooks::usr2_des},
    {"tfx_usr3_des", "usr3_des", &PluginHooks::usr3_des},
}};

std::string dl_error_text() {
  const char* e = dlerror();
  return e != nullptr ? std::string(e) : std::string("unknown dynamic loader error");
}

// dlsym returns void*; POSIX guarantees the conversion to a function pointer works.
template <typename Fn>
Fn symbol_as(void* handle, const char* name) {
  void* p = dlsym(handle, name);
  if (p == nullptr) return nullptr;
  Fn fn{};
  static_assert(sizeof(fn) == sizeof(p));
  std::memcpy(&fn, &p, sizeof(fn));  // avoids the object-to-function cast -Wpedantic flags
  return fn;
}

}  // namespace

void Plugin::Closer::operator()(void* handle) const noexcept {
  if (handle != nullptr) dlclose(handle);
}

Plugin Plugin::load(const std::filesystem::path& library) {
  namespace fs = std::filesystem;
  std::error_code ec;
  // Absolute, because dlopen searches LD_LIBRARY_PATH for a name without a slash.
  fs::path path = fs::absolute(library, ec);
  if (ec) path = library;
  if (!fs::exists(path, ec)) {
    throw PluginError("usr library " + path.string() + " does not exist");
  }

  dlerror();  // clear a stale error
  std::unique_ptr<void, Closer> handle(dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL));
  if (!handle) {
    const std::string why = dl_error_text();
    std::string hint;
    if (why.find("undefined symbol") != std::string::npos) {
      hint = " (the plugin calls a function the solver does not provide: check the spelling of "
             "tfx_* accessors against usr/tribofix_usr.h)";
    }
    throw PluginError("cannot load usr library " + path.string() + ": " + why + hint);
  }

  using AbiFn = int (*)();
  dlerror();
  const auto abi = symbol_as<AbiFn>(handle.get(), "tfx_plugin_abi_version");
  if (abi == nullptr) {
    throw PluginError("usr library " + path.string() +
                      " has no ABI stamp (tfx_plugin_abi_version: " + dl_error_text() +
                      "); it was not built by TriboFIX's plugin builder. Rebuild it with "
                      "`tribofix build-usr` in its case folder, or link usr/plugin_stamp.c into it");
  }
  const int version = abi();
  if (version != TFX_ABI_VERSION) {
    throw PluginError("usr library " + path.string() + " was built for usr ABI version " +
                      std::to_string(version) + ", this solver has version " +
                      std::to_string(TFX_ABI_VERSION) +
                      "; rebuild it (`tribofix build-usr` in its case folder)");
  }

  PluginHooks hooks;
  bool any = false;
  for (const HookSlot& slot : kHookSlots) {
    hooks.*slot.member = symbol_as<tfx_hook_fn>(handle.get(), slot.symbol);
    any = any || hooks.*slot.member != nullptr;
  }
  hooks.contact_des = symbol_as<tfx_contact_hook_fn>(handle.get(), "tfx_usr_contact_des");
  any = any || hooks.contact_des != nullptr;
  hooks.drag = symbol_as<tfx_drag_hook_fn>(handle.get(), "tfx_usr_drag");
  any = any || hooks.drag != nullptr;
  if (!any) {
    throw PluginError("usr library " + path.string() +
                      " exports none of the hooks tfx_usr0..tfx_usr3, tfx_usr0_des..tfx_usr3_des, tfx_usr_contact_des, "
                      "tfx_usr_drag "
                      "(C++ hooks must be declared extern \"C\"; Fortran hooks need "
                      "bind(C, name=\"tfx_usr1\") and the like)");
  }
  return Plugin(std::move(path), std::move(handle), hooks);
}

std::vector<std::string> Plugin::hook_names() const {
  std::vector<std::string> names;
  for (const HookSlot& slot : kHookSlots) {
    if (hooks_.*slot.member != nullptr) names.emplace_back(slot.mfix_name);
  }
  if (hooks_.contact_des) names.emplace_back("usr_contact_des");
  if (hooks_.drag) names.emplace_back("usr_drag");
  return names;
}

}  // namespace tribofix::run

#include "model/run/usr_plugin_module.h"

#include <filesystem>
#include <string>

#include "model/run/plugin_builder.h"
#include "model/run/plugin_loader.h"
#include "model/run/usr_context.h"

namespace tribofix::run {
namespace {

class UsrPluginModule final : public usr::Module {
 public:
  explicit UsrPluginModule(Plugin plugin) : plugin_(std::move(plugin)) {}

  void usr0(tfx_context* ctx) override { call(plugin_.hooks().usr0, ctx); }
  void usr1(tfx_context* ctx) override { call(plugin_.hooks().usr1, ctx); }
  void usr2(tfx_context* ctx) override { call(plugin_.hooks().usr2, ctx); }
  void usr3(tfx_context* ctx) override { call(plugin_.hooks().usr3, ctx); }
  void usr0_des(tfx_context* ctx) override { call(plugin_.hooks().usr0_des, ctx); }
  void usr1_des(tfx_context* ctx) override { call(plugin_.hooks().usr1_des, ctx); }
  void usr2_des(tfx_context* ctx) override { call(plugin_.hooks().usr2_des, ctx); }
  void usr3_des(tfx_context* ctx) override { call(plugin_.hooks().usr3_des, ctx); }
  bool wants_contact_events() const override { return plugin_.hooks().contact_des != nullptr; }
  void contact_events(tfx_context* ctx, const tfx_contact_event* events, std::size_t count) override {
    plugin_.hooks().contact_des(ctx, events, count);
  }

 private:
  static void call(tfx_hook_fn hook, tfx_context* ctx) {
    if (hook) hook(ctx);
  }
  Plugin plugin_;
};

bool selected(const tfx_context* ctx) {
  int call_usr = 0;
  tfx_keyword_logical(ctx, "CALL_USR", 0, 0, 0, &call_usr);
  return call_usr != 0;
}

std::unique_ptr<usr::Module> create(tfx_context* ctx) {
  try {
    const std::filesystem::path case_dir = tfx_case_dir(ctx);
    std::filesystem::path library;
    char given[4096];
    if (tfx_keyword_string(ctx, "USR_LIBRARY", 0, 0, 0, given, sizeof given) == TFX_OK) {
      library = case_dir / given;
    } else {
      const PluginBuild build = build_case_plugin(case_dir, tfx_run_dir(ctx));
      library = build.library;
      std::string message = std::string(build.rebuilt ? "built " : "up to date, not rebuilt: ") + library.string() + " from";
      for (const auto& source : build.sources) message += " " + source.filename().string();
      tfx_log(ctx, 2, message.c_str());
    }
    Plugin plugin = Plugin::load(library);
    std::string hooks;
    for (const std::string& name : plugin.hook_names()) hooks += " " + name;
    const std::string message = "user hooks loaded from " + library.string() + ":" + (hooks.empty() ? " none" : hooks);
    tfx_log(ctx, 2, message.c_str());
    ctx->user_drag = plugin.hooks().drag;  // the library stays loaded as long as the module lives
    return std::make_unique<UsrPluginModule>(std::move(plugin));
  } catch (const std::exception& e) {
    tfx_fail(ctx, e.what());
    return nullptr;
  }
}

}  // namespace

const usr::ModuleEntry& usr_plugin_module_entry() {
  static const usr::ModuleEntry entry{
      .name = "USR_PLUGIN",
      .doc = "The case's user hooks: usr_*.cpp / usr_*.f90 built into a library, or USR_LIBRARY (CALL_USR = .T.)",
      .keywords = {},
      .selected = selected,
      .create = create,
      .validate = nullptr,
  };
  return entry;
}

}  // namespace tribofix::run

/* The ABI stamp of a case plugin.
 *
 * The plugin builder (model/run/plugin_builder.cpp) compiles this file into every
 * libtribofix_usr.so, so the value is the TFX_ABI_VERSION of the header the plugin was compiled
 * against. The loader compares it with its own TFX_ABI_VERSION and refuses a stale plugin instead
 * of calling hooks through a changed ABI. Users never write this function themselves.
 */
#include "usr/tribofix_usr.h"

/* Exported explicitly so that a -fvisibility=hidden build of the plugin still carries it. */
#if defined(__GNUC__)
__attribute__((visibility("default")))
#endif
int tfx_plugin_abi_version(void) {
  return TFX_ABI_VERSION;
}

// Test plugin (tests/usr/test_usr.cpp): records what each hook sees in probe.txt in the run
// folder, one line per call, so the test can check call points, counts and accessor values.
// tests/usr/fortran_plugin/ writes the same lines from Fortran.
#include <cstdio>
#include <string>

#include "usr/tribofix_usr.h"

namespace {

long g_usr1_calls = 0;

std::string probe_path(const tfx_context* ctx) { return std::string(tfx_run_dir(ctx)) + "/probe.txt"; }

// Append (or truncate with mode "w") one formatted line; a failure is reported through tfx_fail.
template <typename... Args>
void put(tfx_context* ctx, const char* mode, const char* format, Args... args) {
  std::FILE* f = std::fopen(probe_path(ctx).c_str(), mode);
  if (f == nullptr) {
    tfx_fail(ctx, "usr_probe: cannot open probe.txt");
    return;
  }
  std::fprintf(f, format, args...);
  std::fclose(f);
}

}  // namespace

extern "C" void tfx_usr0(tfx_context* ctx) {
  double c1 = 0.0, kw = 0.0, c2 = 0.0, c501 = 0.0;
  const int s1 = tfx_usr_c(ctx, 1, &c1);
  const int sk = tfx_keyword_real(ctx, "usr_c", 1, 0, 0, &kw);  // case-insensitive name
  const int s2 = tfx_usr_c(ctx, 2, &c2);
  const int s501 = tfx_usr_c(ctx, 501, &c501);
  put(ctx, "w", "usr0 %.17g %.17g %d %d %d %d\n", c1, kw, s1, sk, s2, s501);
  put(ctx, "a", "abi %d\n", TFX_ABI_VERSION);
  put(ctx, "a", "run %s\n", tfx_run_name(ctx));
  char name[64];
  const int sn = tfx_keyword_string(ctx, "USR_C_NAME", 1, 0, 0, name, sizeof name);
  put(ctx, "a", "name %s %d\n", sn == TFX_OK ? name : "?", sn);
  int call_usr = 0;
  long nlog = 0;
  const int sc = tfx_keyword_logical(ctx, "CALL_USR", 0, 0, 0, &call_usr);
  const int sl = tfx_keyword_integer(ctx, "NLOG", 0, 0, 0, &nlog);
  put(ctx, "a", "keys %d %ld %d %d\n", call_usr != 0 ? 1 : 0, nlog, sc, sl);
}

extern "C" void tfx_usr1(tfx_context* ctx) {
  ++g_usr1_calls;
  put(ctx, "a", "usr1 %ld %ld %.17g %.17g\n", g_usr1_calls, tfx_nstep(ctx), tfx_time(ctx), tfx_dt(ctx));
}

extern "C" void tfx_usr3(tfx_context* ctx) {
  put(ctx, "a", "usr3 %ld %ld %.17g\n", g_usr1_calls, tfx_nstep(ctx), tfx_time(ctx));
}

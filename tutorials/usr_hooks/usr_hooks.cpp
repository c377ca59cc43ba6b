// Tutorial usr_hooks (README.md): three MFIX call points at work.
//   usr0  reads the amplitude A = USR_C(1) and opens usr_trace.csv
//   usr1  at the start of every fluid step advances x over that step, dx/dt = A cos(t)
//   usr3  compares x at the end with the exact A (sin(t) - sin(t0)) and logs the error
// Hooks are plain C functions (extern "C") taking the run context; everything they learn about
// the run comes through the tfx_* accessors of usr/tribofix_usr.h.
#include <cmath>
#include <cstdio>
#include <string>

#include "usr/tribofix_usr.h"

namespace {

// State shared between hooks: a plugin serves one run per process, so file-scope is fine.
struct Trace {
  double amplitude = 0.0;  // USR_C(1)
  double t0 = 0.0;         // TIME at usr0
  double x = 0.0;          // x(t0) = 0
  std::FILE* csv = nullptr;
};
Trace g_trace;

double rate(double t) { return g_trace.amplitude * std::cos(t); }

void log_status(const tfx_context* ctx, const std::string& message) { tfx_log(ctx, 2, message.c_str()); }

}  // namespace

extern "C" void tfx_usr0(tfx_context* ctx) {
  if (tfx_usr_c(ctx, 1, &g_trace.amplitude) != TFX_OK) {
    tfx_fail(ctx, "usr_hooks: set USR_C(1), the amplitude, in mfix.dat");  // the run stops cleanly
    return;
  }
  g_trace.t0 = tfx_time(ctx);
  g_trace.x = 0.0;
  const std::string path = std::string(tfx_run_dir(ctx)) + "/usr_trace.csv";
  g_trace.csv = std::fopen(path.c_str(), "w");
  if (g_trace.csv == nullptr) {
    tfx_fail(ctx, ("usr_hooks: cannot write " + path).c_str());
    return;
  }
  std::fprintf(g_trace.csv, "time,x\n%.17g,%.17g\n", g_trace.t0, g_trace.x);
  log_status(ctx, "usr0: amplitude USR_C(1) = " + std::to_string(g_trace.amplitude) + ", trace in " + path);
}

extern "C" void tfx_usr1(tfx_context* ctx) {
  // usr1 runs at the START of a step: tfx_time is the step's begin, tfx_dt its length.
  const double t = tfx_time(ctx);
  const double dt = tfx_dt(ctx);
  // Classical RK4 on a right-hand side that depends on t only (= Simpson's rule): 4th order.
  g_trace.x += dt / 6.0 * (rate(t) + 4.0 * rate(t + 0.5 * dt) + rate(t + dt));
  std::fprintf(g_trace.csv, "%.17g,%.17g\n", t + dt, g_trace.x);
  std::fflush(g_trace.csv);  // complete even if the run is stopped early
}

extern "C" void tfx_usr3(tfx_context* ctx) {
  if (g_trace.csv != nullptr) std::fclose(g_trace.csv);
  g_trace.csv = nullptr;
  const double t = tfx_time(ctx);
  const double exact = g_trace.amplitude * (std::sin(t) - std::sin(g_trace.t0));
  const double error = std::fabs(g_trace.x - exact);
  char line[160];
  std::snprintf(line, sizeof line, "usr3: x(%.6g) = %.12f, analytic USR_C(1) sin(t) = %.12f, error %.2e",
                t, g_trace.x, exact, error);
  log_status(ctx, line);
  if (error > 1e-6) tfx_fail(ctx, "usr_hooks: the integration error is larger than expected");
}

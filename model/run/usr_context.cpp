// The accessors of the usr ABI. No exception may cross into user code: every entry point
// catches and turns problems into status codes.
#include "model/run/usr_context.h"

#include <cstring>

namespace {

using tribofix::input::Deck;
using tribofix::input::Index;
using tribofix::input::Value;

template <class T>
int read_keyword(const tfx_context* ctx, const char* name, int i, int j, int k, T& out) {
  if (!ctx || !ctx->deck || !name) return TFX_UNKNOWN;
  try {
    const tribofix::input::Keyword* kw = ctx->deck->registry().find(name);
    if (!kw) return TFX_UNKNOWN;
    Index index;
    const int given[3] = {i, j, k};
    for (std::size_t d = 0; d < kw->dims.size(); ++d) index.at[d] = given[d];
    if (!Deck::in_range(*kw, index)) return TFX_UNKNOWN;
    const std::optional<Value> v = ctx->deck->value(kw->name, index);
    if (!v) return TFX_UNDEFINED;
    const T* typed = std::get_if<T>(&*v);
    if (!typed) return TFX_WRONG_TYPE;
    out = *typed;
    return TFX_OK;
  } catch (...) {
    return TFX_UNKNOWN;
  }
}

}  // namespace

extern "C" {

double tfx_time(const tfx_context* ctx) { return ctx ? ctx->time : 0.0; }
double tfx_dt(const tfx_context* ctx) { return ctx ? ctx->dt : 0.0; }
double tfx_tstop(const tfx_context* ctx) { return ctx ? ctx->tstop : 0.0; }
long tfx_nstep(const tfx_context* ctx) { return ctx ? ctx->nstep : 0; }
int tfx_outer_iteration(const tfx_context* ctx) { return ctx ? ctx->outer_iteration : 0; }

void tfx_gravity(const tfx_context* ctx, double g[3]) {
  for (int d = 0; d < 3; ++d) g[d] = ctx ? ctx->gravity[static_cast<std::size_t>(d)] : 0.0;
}

const char* tfx_run_name(const tfx_context* ctx) { return ctx ? ctx->run_name.c_str() : ""; }
const char* tfx_run_dir(const tfx_context* ctx) { return ctx ? ctx->run_dir.c_str() : ""; }
const char* tfx_case_dir(const tfx_context* ctx) { return ctx ? ctx->case_dir.c_str() : ""; }

int tfx_keyword_real(const tfx_context* ctx, const char* name, int i, int j, int k, double* value) {
  double v = 0.0;
  const int status = read_keyword(ctx, name, i, j, k, v);
  if (status == TFX_OK && value) *value = v;
  return status;
}

int tfx_keyword_integer(const tfx_context* ctx, const char* name, int i, int j, int k, long* value) {
  long v = 0;
  const int status = read_keyword(ctx, name, i, j, k, v);
  if (status == TFX_OK && value) *value = v;
  return status;
}

int tfx_keyword_logical(const tfx_context* ctx, const char* name, int i, int j, int k, int* value) {
  bool v = false;
  const int status = read_keyword(ctx, name, i, j, k, v);
  if (status == TFX_OK && value) *value = v ? 1 : 0;
  return status;
}

int tfx_keyword_string(const tfx_context* ctx, const char* name, int i, int j, int k, char* buffer,
                       size_t buffer_size) {
  std::string v;
  const int status = read_keyword(ctx, name, i, j, k, v);
  if (status != TFX_OK || !buffer || buffer_size == 0) return status;
  const std::size_t n = std::min(v.size(), buffer_size - 1);
  std::memcpy(buffer, v.data(), n);
  buffer[n] = '\0';
  return n < v.size() ? TFX_TRUNCATED : TFX_OK;
}

int tfx_usr_c(const tfx_context* ctx, int i, double* value) {
  return tfx_keyword_real(ctx, "USR_C", i, 0, 0, value);
}

void tfx_log(const tfx_context* ctx, int level, const char* message) {
  if (!ctx || !ctx->log || !message) return;
  try {
    const int clamped = level < 0 ? 0 : level > 3 ? 3 : level;
    ctx->log->write(static_cast<tribofix::run::LogLevel>(clamped), message);
  } catch (...) {
  }
}

void tfx_fail(tfx_context* ctx, const char* message) {
  if (!ctx) return;
  if (!ctx->failed) ctx->failure = message ? message : "a user hook failed";
  ctx->failed = true;
}

size_t tfx_particle_count(const tfx_context* ctx) {
  return ctx && ctx->particles ? ctx->particles->size() : 0;
}

double* tfx_particle_column(tfx_context* ctx, const char* name) {
  if (!ctx || !ctx->particles || !name) return nullptr;
  const std::optional<std::size_t> column = ctx->particles->find_column(name);
  return column ? ctx->particles->column(*column) : nullptr;
}

const int64_t* tfx_particle_ids(const tfx_context* ctx) {
  return ctx && ctx->particles ? ctx->particles->integer(tribofix::des::Int::Id) : nullptr;
}

const int64_t* tfx_particle_phases(const tfx_context* ctx) {
  return ctx && ctx->particles ? ctx->particles->integer(tribofix::des::Int::Phase) : nullptr;
}

int tfx_particle_add_column(tfx_context* ctx, const char* name, double initial_value) {
  if (!ctx || !ctx->particles || !name || !*name) return TFX_UNKNOWN;
  try {
    ctx->particles->add_column(name, initial_value);
    return TFX_OK;
  } catch (...) {
    return TFX_UNKNOWN;
  }
}

double tfx_dtsolid(const tfx_context* ctx) { return ctx ? ctx->dtsolid : 0.0; }
double tfx_des_time(const tfx_context* ctx) { return ctx ? ctx->des_time : 0.0; }

void tfx_request_stop(tfx_context* ctx, const char* reason) {
  if (!ctx) return;
  ctx->stop_requested = true;
  ctx->stop_reason = reason ? reason : "requested by a hook";
}

}  // extern "C"

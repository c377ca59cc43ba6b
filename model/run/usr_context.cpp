// The accessors of the usr ABI. No exception may cross into user code: every entry point
// catches and turns problems into status codes.
#include "model/run/usr_context.h"

#include <mpi.h>

#include <cstring>
#include <span>

#include "electrostatics/exact/two_sphere.h"
#include "model/input/validation.h"
#include "model/run/parallel_support.h"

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
  if (!ctx || !name || !*name) return TFX_UNKNOWN;
  try {
    if (!ctx->particles) {
      if (!ctx->dem_enabled) return TFX_UNKNOWN;
      ctx->pending_columns.emplace_back(name, initial_value);
      return TFX_OK;
    }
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

namespace {
int report_input(tfx_context* ctx, const char* keyword, int index, const char* message, bool error) {
  if (!ctx || !ctx->diagnostics || !ctx->deck || !keyword || !message) return TFX_UNKNOWN;
  try {
    const std::string name = tribofix::input::to_upper(keyword);
    Index element;
    if (index > 0) element.at[0] = index;
    const tribofix::input::SourceLocation where = tribofix::input::location_of(*ctx->deck, name, ctx->input_file, element);
    if (error) ctx->diagnostics->error(where, name, message);
    else ctx->diagnostics->warning(where, name, message);
    return TFX_OK;
  } catch (...) {
    return TFX_UNKNOWN;
  }
}
}  // namespace

int tfx_input_error(tfx_context* ctx, const char* keyword, int index, const char* message) {
  return report_input(ctx, keyword, index, message, true);
}
int tfx_input_warning(tfx_context* ctx, const char* keyword, int index, const char* message) {
  return report_input(ctx, keyword, index, message, false);
}

int tfx_restarted(const tfx_context* ctx) { return ctx && ctx->restarted ? 1 : 0; }

void tfx_domain_box(const tfx_context* ctx, double lo[3], double hi[3]) {
  for (std::size_t d = 0; d < 3; ++d) {
    lo[d] = ctx && ctx->domain ? ctx->domain->lo[d] : 0.0;
    hi[d] = ctx && ctx->domain ? ctx->domain->hi[d] : 0.0;
  }
}

size_t tfx_wall_count(const tfx_context* ctx) { return ctx && ctx->domain ? ctx->domain->walls.size() : 0; }

int tfx_wall_info(const tfx_context* ctx, size_t index, tfx_wall* wall) {
  if (!ctx || !ctx->domain || !wall || index >= ctx->domain->walls.size()) return TFX_UNKNOWN;
  const tribofix::des::Wall& w = ctx->domain->walls[index];
  wall->number = w.number;
  wall->axis = w.axis;
  wall->position = w.position;
  wall->inward = w.inward;
  return TFX_OK;
}

int tfx_pair_list_open(tfx_context* ctx, double range) {
  if (!ctx || !(range >= 0.0) || !(range < 1e300)) return -1;
  try {
    if (ctx->pair_lists) {
      // Several ranks: the ghosts must hold every partner of an owned particle within range.
      if (ctx->cover_pair_range) ctx->cover_pair_range(range);
      return ctx->pair_lists->open(range);
    }
    if (!ctx->dem_enabled) return -1;
    // Before the DEM exists: the handle is the position among the ranges asked for so far
    // (PairLists::open merges equal ranges the same way).
    for (std::size_t h = 0; h < ctx->pending_pair_ranges.size(); ++h)
      if (ctx->pending_pair_ranges[h] == range) return static_cast<int>(h);
    ctx->pending_pair_ranges.push_back(range);
    return static_cast<int>(ctx->pending_pair_ranges.size() - 1);
  } catch (...) {
    return -1;
  }
}

size_t tfx_pair_list_get(tfx_context* ctx, int handle, const uint32_t** offsets, const uint32_t** partners) {
  if (!ctx || !ctx->pair_lists || !ctx->particles || !ctx->domain) return 0;
  try {
    const tribofix::des::NeighborList& list = ctx->pair_lists->get(handle, *ctx->particles, ctx->domain->search_box());
    if (offsets) *offsets = list.offsets().data();
    if (partners) *partners = list.partners().data();
    return list.pair_count();
  } catch (...) {
    return 0;
  }
}

int tfx_wall_charge_add(tfx_context* ctx, int wall_number, const double point[3], double charge) {
  if (!ctx || !ctx->wall_charges || !point) return TFX_UNKNOWN;
  return ctx->wall_charges->deposit(wall_number, point, charge) ? TFX_OK : TFX_UNKNOWN;
}

namespace {
// Several ranks: every rank's deposits since the last call added into the field (collective).
void merge_wall_charges(const tfx_context* ctx) {
  if (tribofix::run::world_ranks().size <= 1 || !ctx->wall_charges) return;
  ctx->wall_charges->merge([](std::span<double> values) { tribofix::run::sum_over_world(values); });
}
}  // namespace

size_t tfx_wall_charge_cells(const tfx_context* ctx, const double** centres_xyz, const double** charges) {
  if (!ctx || !ctx->wall_charges) return 0;
  merge_wall_charges(ctx);
  if (centres_xyz) *centres_xyz = ctx->wall_charges->centres().data();
  if (charges) *charges = ctx->wall_charges->charges().data();
  return ctx->wall_charges->cell_count();
}

double tfx_wall_charge_total(const tfx_context* ctx) {
  if (!ctx || !ctx->wall_charges) return 0.0;
  merge_wall_charges(ctx);
  return ctx->wall_charges->total();
}

int tfx_rank(const tfx_context*) { return tribofix::run::world_ranks().rank; }
int tfx_rank_count(const tfx_context*) { return tribofix::run::world_ranks().size; }

size_t tfx_owned_particle_count(const tfx_context* ctx) {
  if (!ctx || !ctx->particles) return 0;
  return ctx->owned_particles ? ctx->owned_particles() : ctx->particles->size();
}

int tfx_allreduce_sum(tfx_context* ctx, double* values, size_t n) {
  if (!ctx || (!values && n > 0)) return TFX_UNKNOWN;
  return tribofix::run::sum_over_world(std::span<double>(values, n)) ? TFX_OK : TFX_UNKNOWN;
}

int tfx_allreduce_max(tfx_context* ctx, double* values, size_t n) {
  if (!ctx || (!values && n > 0)) return TFX_UNKNOWN;
  return tribofix::run::max_over_world(std::span<double>(values, n)) ? TFX_OK : TFX_UNKNOWN;
}

namespace {
// A column the parallel DEM carries in one of its per-substep messages: asked for before the
// particles exist (modules being created), it waits in `pending` for the DEM's start.
int carry_column(tfx_context* ctx, const char* name, std::vector<std::string> tfx_context::*pending,
                 std::function<void(std::size_t)> tfx_context::*apply) {
  if (!ctx || !name || !*name) return TFX_UNKNOWN;
  try {
    if (!ctx->particles) {
      if (!ctx->dem_enabled) return TFX_UNKNOWN;
      (ctx->*pending).emplace_back(name);
      return TFX_OK;
    }
    const std::optional<std::size_t> column = ctx->particles->find_column(name);
    if (!column) return TFX_UNKNOWN;
    if (ctx->*apply) (ctx->*apply)(*column);
    return TFX_OK;
  } catch (...) {
    return TFX_UNKNOWN;
  }
}
}  // namespace

int tfx_particle_refresh_column(tfx_context* ctx, const char* name) {
  return carry_column(ctx, name, &tfx_context::pending_refresh_columns, &tfx_context::refresh_column);
}

int tfx_particle_reverse_column(tfx_context* ctx, const char* name) {
  return carry_column(ctx, name, &tfx_context::pending_reverse_columns, &tfx_context::reverse_column);
}

int tfx_particle_reverse_add(tfx_context* ctx, const char* const* names, size_t count) {
  if (!ctx || (!names && count > 0) || !ctx->particles) return TFX_UNKNOWN;
  try {
    std::vector<std::size_t> columns;
    for (size_t k = 0; k < count; ++k) {
      const std::optional<std::size_t> column = names[k] ? ctx->particles->find_column(names[k]) : std::nullopt;
      if (!column) return TFX_UNKNOWN;  // the same answer on every rank: the same columns everywhere
      columns.push_back(*column);
    }
    if (ctx->reverse_add) ctx->reverse_add(columns);
    return TFX_OK;
  } catch (...) {
    return TFX_UNKNOWN;
  }
}

int tfx_exact_two_sphere_force(double a1, double a2, double q1, double q2, double k1, double k2, double h,
                               double* force, int* converged) {
  try {
    const tribofix::electrostatics::exact::TwoSphereResult result =
        tribofix::electrostatics::exact::two_sphere_force({a1, a2, q1, q2, k1, k2, h});
    if (force) *force = result.force;
    if (converged) *converged = result.converged ? 1 : 0;
    return TFX_OK;
  } catch (...) {
    return TFX_UNKNOWN;
  }
}

int tfx_monitor_add(tfx_context* ctx, const char* name) {
  if (!ctx || !name || !*name || ctx->monitor_started) return TFX_UNKNOWN;
  const std::string text(name);
  if (text.find_first_of(",\"\r\n") != std::string::npos) return TFX_UNKNOWN;
  for (const std::string& existing : ctx->monitor_columns)
    if (existing == text) return TFX_OK;
  ctx->monitor_columns.push_back(text);
  return TFX_OK;
}

int tfx_monitor_set(tfx_context* ctx, const char* name, double value) {
  if (!ctx || !name) return TFX_UNKNOWN;
  const auto it = ctx->monitor_values.find(std::string_view(name));
  if (it != ctx->monitor_values.end()) {
    it->second = value;
    return TFX_OK;
  }
  for (const std::string& existing : ctx->monitor_columns)
    if (existing == name) {
      ctx->monitor_values.emplace(existing, value);
      return TFX_OK;
    }
  return TFX_UNKNOWN;
}

}  // extern "C"

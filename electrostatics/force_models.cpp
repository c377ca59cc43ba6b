#include "electrostatics/force_models.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "electrostatics/charge_column.h"
#include "electrostatics/effective_dipole.h"
#include "electrostatics/es_keywords.h"
#include "electrostatics/keyword_access.h"
#include "electrostatics/long_range_field.h"

namespace tribofix::electrostatics {
namespace {

enum class Model { Coulomb, Dipole, DipoleLongRange };
enum class WallImage { None, Conducting, Insulating };
constexpr int kMaxPhases = 10;
constexpr double kStandardGravity = 9.80665;  // for F/(m g) when the case has no gravity

struct Settings {
  Model model = Model::Coulomb;
  double cutoff = 3.0;        // in r_i + r_j
  bool all_pairs = false;
  long interval = 1;
  std::array<double, kMaxPhases + 1> dielectric{};
  WallImage wall = WallImage::None;
  double wall_dielectric = 1.0;
  double lr_cutoff = 0.0;     // m, 0 = all cells
  long lr_interval = 100;
  bool lr_centroid = false;
  bool lr_exclude_sr = false;
  std::array<int, 3> cells{1, 1, 1};
};

Settings read_settings(const tfx_context* ctx) {
  Settings s;
  const std::string model = string_keyword(ctx, "DES_ES_MODEL");
  s.model = model == "DIPOLE" ? Model::Dipole : model == "DIPOLE_LR" ? Model::DipoleLongRange : Model::Coulomb;
  s.cutoff = real_keyword(ctx, "DES_ES_CUTOFF").value_or(3.0);
  s.all_pairs = string_keyword(ctx, "DES_ES_PAIRS") == "ALL";
  s.interval = integer_keyword(ctx, "DES_ES_INTERVAL", 1);
  for (int m = 1; m <= kMaxPhases; ++m)
    s.dielectric[static_cast<std::size_t>(m)] = real_keyword(ctx, "DES_ES_DIELECTRIC", m).value_or(1.0);
  const std::string wall = string_keyword(ctx, "DES_ES_WALL");
  s.wall = wall == "CONDUCTING" ? WallImage::Conducting : wall == "INSULATING" ? WallImage::Insulating : WallImage::None;
  s.wall_dielectric = real_keyword(ctx, "DES_ES_WALL_DIELECTRIC").value_or(1.0);
  s.lr_cutoff = real_keyword(ctx, "DES_ES_LR_CUTOFF").value_or(0.0);
  s.lr_interval = integer_keyword(ctx, "DES_ES_LR_INTERVAL", 100);
  s.lr_centroid = string_keyword(ctx, "DES_ES_LR_PLACEMENT") == "CENTROID";
  s.lr_exclude_sr = logical_keyword(ctx, "DES_ES_LR_EXCLUDE_SR");
  const char* names[3] = {"IMAX", "JMAX", "KMAX"};
  for (std::size_t a = 0; a < 3; ++a) s.cells[a] = static_cast<int>(std::max(1L, integer_keyword(ctx, names[a], 1)));
  if (logical_keyword(ctx, "NO_K")) s.cells[2] = 1;
  return s;
}

const char* const kShortRangeColumns[3] = {"es_sr_fx", "es_sr_fy", "es_sr_fz"};
const char* const kLongRangeColumns[3] = {"es_lr_fx", "es_lr_fy", "es_lr_fz"};

// Column pointers of one hook call (fetched again every call: a neighbour rebuild may re-sort).
struct View {
  const double* x[3];
  const double* r;
  const double* mass;
  const double* q;
  const int64_t* phase;
  double* sr[3];
  double* lr[3];
  double* f[3];
  std::size_t n;
  bool ok() const {
    return x[0] && x[1] && x[2] && r && mass && q && phase && sr[0] && sr[1] && sr[2] && f[0] && f[1] && f[2];
  }
};

View view_of(tfx_context* ctx) {
  View v{};
  v.x[0] = tfx_particle_column(ctx, "x");
  v.x[1] = tfx_particle_column(ctx, "y");
  v.x[2] = tfx_particle_column(ctx, "z");
  v.r = tfx_particle_column(ctx, "radius");
  v.mass = tfx_particle_column(ctx, "mass");
  v.q = tfx_particle_column(ctx, kChargeColumn);
  v.phase = tfx_particle_phases(ctx);
  v.f[0] = tfx_particle_column(ctx, "fx");
  v.f[1] = tfx_particle_column(ctx, "fy");
  v.f[2] = tfx_particle_column(ctx, "fz");
  for (std::size_t a = 0; a < 3; ++a) {
    v.sr[a] = tfx_particle_column(ctx, kShortRangeColumns[a]);
    v.lr[a] = tfx_particle_column(ctx, kLongRangeColumns[a]);
  }
  v.n = tfx_particle_count(ctx);
  return v;
}

class ElectrostaticForces final : public usr::Module {
 public:
  explicit ElectrostaticForces(const Settings& settings) : s_(settings) {}

  void usr0(tfx_context* ctx) override {
    initialize_charges(ctx);
    const View v = view_of(ctx);
    double r_max = 0.0;
    for (std::size_t i = 0; i < v.n; ++i) r_max = std::max(r_max, v.r[i]);
    if (!s_.all_pairs && v.n > 0) {
      // Every pair with h < cutoff (r_i + r_j) has a gap below (cutoff - 1) 2 r_max.
      pair_list_ = tfx_pair_list_open(ctx, (s_.cutoff - 1.0) * 2.0 * r_max);
      if (pair_list_ < 0) tfx_fail(ctx, "DES_ES_MODEL: the DEM could not provide a pair list for DES_ES_CUTOFF");
    }
    if (s_.model == Model::DipoleLongRange) {
      CellField::Grid grid;
      tfx_domain_box(ctx, grid.lo.data(), grid.hi.data());
      grid.cells = s_.cells;
      field_.configure(grid, s_.lr_cutoff, s_.lr_centroid);
    }
    publish(ctx);
  }

  void usr1_des(tfx_context* ctx) override {
    View v = view_of(ctx);
    if (!v.ok()) return;
    if (substep_ % s_.interval == 0) short_range(ctx, v);
    const bool far = s_.model == Model::DipoleLongRange;
    if (far && substep_ % s_.lr_interval == 0) long_range(ctx, v);
    ++substep_;
    for (std::size_t a = 0; a < 3; ++a) {
      double* f = v.f[a];
      const double* sr = v.sr[a];
      for (std::size_t i = 0; i < v.n; ++i) f[i] += sr[i];
      if (far) {
        const double* lr = v.lr[a];
        for (std::size_t i = 0; i < v.n; ++i) f[i] += lr[i];
      }
    }
  }

  void usr3_des(tfx_context* ctx) override { publish(ctx); }

  std::vector<double> checkpoint() const override { return {static_cast<double>(substep_)}; }
  bool restore(tfx_context* ctx, std::span<const double> state) override {
    if (state.size() != 1) {
      if (state.empty()) return true;  // the previous run had no electrostatic forces: start the clock
      tfx_fail(ctx, "the restart file's electrostatic force state has an unexpected size (another TriboFIX version?)");
      return false;
    }
    substep_ = static_cast<long>(state[0]);
    return true;
  }

 private:
  double pair_force(const View& v, std::size_t i, std::size_t j, double h) const {
    if (s_.model == Model::Coulomb) return coulomb_pair_force(v.q[i], v.q[j], h);
    return effective_dipole_pair_force(v.q[i], v.q[j], v.r[i], v.r[j], dielectric(v, i), dielectric(v, j), h);  // seed eq. 8
  }
  double dielectric(const View& v, std::size_t i) const {
    return s_.dielectric[static_cast<std::size_t>(std::clamp<int64_t>(v.phase[i], 1, kMaxPhases))];
  }

  // Adds the pair force to both particles' short-range columns; returns false beyond the cut-off.
  void add_pair(View& v, std::size_t i, std::size_t j) {
    if (v.q[i] == 0.0 && v.q[j] == 0.0) return;  // neutral pairs feel nothing in either model
    const double d[3] = {v.x[0][j] - v.x[0][i], v.x[1][j] - v.x[1][i], v.x[2][j] - v.x[2][i]};
    const double h2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    const double reach = s_.cutoff * (v.r[i] + v.r[j]);
    if (!s_.all_pairs && h2 >= reach * reach) return;
    if (!(h2 > 0.0)) return;  // coincident centres: no direction (the DEM stops such a run)
    const double h = std::sqrt(h2);
    const double along = pair_force(v, i, j, h) / h;  // > 0: repulsion, pushes i away from j
    for (std::size_t a = 0; a < 3; ++a) {
      v.sr[a][i] -= along * d[a];
      v.sr[a][j] += along * d[a];
    }
  }

  void short_range(tfx_context* ctx, View& v) {
    for (std::size_t a = 0; a < 3; ++a) std::fill_n(v.sr[a], v.n, 0.0);
    if (s_.all_pairs) {
      for (std::size_t i = 0; i < v.n; ++i)
        for (std::size_t j = i + 1; j < v.n; ++j) add_pair(v, i, j);
    } else if (pair_list_ >= 0) {
      const uint32_t* offsets = nullptr;
      const uint32_t* partners = nullptr;
      tfx_pair_list_get(ctx, pair_list_, &offsets, &partners);
      if (!offsets) return;
      for (std::size_t i = 0; i < v.n; ++i)
        for (uint32_t slot = offsets[i]; slot < offsets[i + 1]; ++slot) add_pair(v, i, partners[slot]);
    }
    if (s_.wall != WallImage::None) wall_images(ctx, v);
  }

  // Image forces of the walls within the cut-off: the mirror particle at distance 2s.
  void wall_images(tfx_context* ctx, View& v) {
    const std::size_t walls = tfx_wall_count(ctx);
    for (std::size_t w = 0; w < walls; ++w) {
      tfx_wall wall{};
      if (tfx_wall_info(ctx, w, &wall) != TFX_OK) continue;
      const std::size_t a = static_cast<std::size_t>(wall.axis);
      for (std::size_t i = 0; i < v.n; ++i) {
        if (v.q[i] == 0.0) continue;
        const double s = std::max(wall.inward * (v.x[a][i] - wall.position), v.r[i]);  // pressed in: at contact
        if (s >= s_.cutoff * v.r[i]) continue;  // mirror distance 2s beyond cutoff (r + r)
        double f = 0.0;  // < 0: toward the wall
        if (s_.wall == WallImage::Insulating) f = point_image_wall_force(v.q[i], s, s_.wall_dielectric);
        else if (s_.model == Model::Coulomb) f = point_image_wall_force(v.q[i], s, conductor_permittivity);
        else f = effective_dipole_wall_force(v.q[i], v.r[i], dielectric(v, i), s);
        v.sr[a][i] += f * wall.inward;
      }
    }
  }

  // Seed eqs. 9-11: cell charges, cell fields, q E on each particle.
  void long_range(tfx_context* ctx, View& v) {
    field_.clear();
    for (std::size_t i = 0; i < v.n; ++i) {
      const double xi[3] = {v.x[0][i], v.x[1][i], v.x[2][i]};
      if (v.q[i] != 0.0) field_.add_charge(xi, v.q[i]);
      field_.mark_target(field_.cell_of(xi));
    }
    const double* centres = nullptr;
    const double* charges = nullptr;
    const std::size_t wall_cells = tfx_wall_charge_cells(ctx, &centres, &charges);
    for (std::size_t c = 0; c < wall_cells; ++c)
      if (charges[c] != 0.0) field_.add_charge(centres + 3 * c, charges[c]);
    field_.compute();
    for (std::size_t i = 0; i < v.n; ++i) {
      const double xi[3] = {v.x[0][i], v.x[1][i], v.x[2][i]};
      const double* e = field_.field(field_.cell_of(xi));
      for (std::size_t a = 0; a < 3; ++a) v.lr[a][i] = v.q[i] * e[a];  // seed eq. 11 (F = q E)
    }
    if (s_.lr_exclude_sr) remove_short_range_pairs(ctx, v);
  }

  // Pairs the short-range force counts are taken out of the far field (physics.md §6 item 3):
  // j's charge entered the field at i's cell as part of its cell's monopole; that part goes.
  void remove_short_range_pairs(tfx_context* ctx, View& v) {
    const double cut2 = field_.cutoff() * field_.cutoff();
    const auto remove = [&](std::size_t i, std::size_t j) {
      const double reach = s_.cutoff * (v.r[i] + v.r[j]);
      const double d[3] = {v.x[0][j] - v.x[0][i], v.x[1][j] - v.x[1][i], v.x[2][j] - v.x[2][i]};
      if (!s_.all_pairs && d[0] * d[0] + d[1] * d[1] + d[2] * d[2] >= reach * reach) return;
      const double xi[3] = {v.x[0][i], v.x[1][i], v.x[2][i]};
      const double xj[3] = {v.x[0][j], v.x[1][j], v.x[2][j]};
      const std::size_t ci = field_.cell_of(xi), cj = field_.cell_of(xj);
      if (ci == cj) return;  // own cell: never in the far field
      const auto centre_i = field_.cell_centre(ci), centre_j = field_.cell_centre(cj);
      double c2 = 0.0;
      for (std::size_t a = 0; a < 3; ++a) c2 += (centre_i[a] - centre_j[a]) * (centre_i[a] - centre_j[a]);
      if (c2 > cut2) return;
      // The field of one cell at another, per unit charge, as the far field evaluated it.
      const auto field_at = [&](std::size_t target, std::size_t source, double q_source, double out[3]) {
        const auto xt = field_.cell_centre(target);
        const auto xs = field_.source_position(source);
        const double dd[3] = {xt[0] - xs[0], xt[1] - xs[1], xt[2] - xs[2]};
        const double dist2 = dd[0] * dd[0] + dd[1] * dd[1] + dd[2] * dd[2];
        const double scale = dist2 > 0.0 ? coulomb_constant * q_source / (dist2 * std::sqrt(dist2)) : 0.0;
        for (std::size_t a = 0; a < 3; ++a) out[a] = scale * dd[a];
      };
      double e_i[3], e_j[3];
      field_at(ci, cj, v.q[j], e_i);
      field_at(cj, ci, v.q[i], e_j);
      for (std::size_t a = 0; a < 3; ++a) {
        v.lr[a][i] -= v.q[i] * e_i[a];
        v.lr[a][j] -= v.q[j] * e_j[a];
      }
    };
    if (s_.all_pairs) {
      for (std::size_t i = 0; i < v.n; ++i)
        for (std::size_t j = i + 1; j < v.n; ++j) remove(i, j);
      return;
    }
    const uint32_t* offsets = nullptr;
    const uint32_t* partners = nullptr;
    tfx_pair_list_get(ctx, pair_list_, &offsets, &partners);
    if (!offsets) return;
    for (std::size_t i = 0; i < v.n; ++i)
      for (uint32_t slot = offsets[i]; slot < offsets[i + 1]; ++slot) remove(i, partners[slot]);
  }

  void publish(tfx_context* ctx) {
    const View v = view_of(ctx);
    if (!v.ok()) return;
    double g[3];
    tfx_gravity(ctx, g);
    double g_norm = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    if (g_norm == 0.0) g_norm = kStandardGravity;
    const bool far = s_.model == Model::DipoleLongRange && v.lr[0] && v.lr[1] && v.lr[2];
    double ratio = 0.0, ratio_max = 0.0, sr_sum = 0.0, lr_sum = 0.0;
    for (std::size_t i = 0; i < v.n; ++i) {
      double total[3], sr2 = 0.0, lr2 = 0.0;
      for (std::size_t a = 0; a < 3; ++a) {
        const double lr = far ? v.lr[a][i] : 0.0;
        total[a] = v.sr[a][i] + lr;
        sr2 += v.sr[a][i] * v.sr[a][i];
        lr2 += lr * lr;
      }
      const double r = std::sqrt(total[0] * total[0] + total[1] * total[1] + total[2] * total[2]) / (v.mass[i] * g_norm);
      ratio += r;
      ratio_max = std::max(ratio_max, r);
      sr_sum += std::sqrt(sr2);
      lr_sum += std::sqrt(lr2);
    }
    const double n = v.n ? static_cast<double>(v.n) : 1.0;
    tfx_monitor_set(ctx, "fes_over_weight_mean", ratio / n);
    tfx_monitor_set(ctx, "fes_over_weight_max", ratio_max);
    tfx_monitor_set(ctx, "fes_sr_mean", sr_sum / n);
    tfx_monitor_set(ctx, "fes_lr_mean", lr_sum / n);
    if (!charging_) publish_charge_monitors(ctx);
  }

 public:
  bool charging_ = false;  // the tribocharging module publishes the charge columns

 private:
  Settings s_;
  int pair_list_ = -1;
  long substep_ = 0;  // substeps since the start of the run (restart keeps it: same refresh phase)
  CellField field_;
};

bool selected(const tfx_context* ctx) {
  const std::string model = string_keyword(ctx, "DES_ES_MODEL");
  return !model.empty() && model != "NONE";
}

std::unique_ptr<usr::Module> create(tfx_context* ctx) {
  const Settings settings = read_settings(ctx);
  bool ok = tfx_particle_add_column(ctx, kChargeColumn, 0.0) == TFX_OK;
  for (const char* column : kShortRangeColumns) ok = ok && tfx_particle_add_column(ctx, column, 0.0) == TFX_OK;
  if (settings.model == Model::DipoleLongRange)
    for (const char* column : kLongRangeColumns) ok = ok && tfx_particle_add_column(ctx, column, 0.0) == TFX_OK;
  if (!ok) {
    tfx_fail(ctx, "DES_ES_MODEL needs DEM particles (SOLIDS_MODEL(1) = 'DEM')");
    return nullptr;
  }
  auto module = std::make_unique<ElectrostaticForces>(settings);
  module->charging_ = logical_keyword(ctx, "DES_TRIBOCHARGING");
  if (!module->charging_) declare_charge_monitors(ctx);
  for (const char* name : {"fes_over_weight_mean", "fes_over_weight_max", "fes_sr_mean", "fes_lr_mean"})
    tfx_monitor_add(ctx, name);
  return module;
}

void validate(tfx_context* ctx) {
  const Settings s = read_settings(ctx);
  char message[300];
  std::string solids_model(32, '\0');
  if (tfx_keyword_string(ctx, "SOLIDS_MODEL", 1, 0, 0, solids_model.data(), solids_model.size()) != TFX_OK ||
      std::string(solids_model.c_str()) != "DEM")
    tfx_input_error(ctx, "DES_ES_MODEL", 0, "electrostatic forces need DEM particles: set SOLIDS_MODEL(1) = 'DEM'");
  if (s.model != Model::Coulomb) {
    const int phases = solids_phase_count(ctx);
    for (int m = 1; m <= phases; ++m) {
      if (!real_keyword(ctx, "DES_ES_DIELECTRIC", m)) {
        std::snprintf(message, sizeof message,
                      "the effective dipole model needs the dielectric constant of solids phase %d: DES_ES_DIELECTRIC(%d) "
                      "(>= 1; polyethylene 2.25)",
                      m, m);
        tfx_input_error(ctx, "DES_ES_DIELECTRIC", m, message);
        continue;
      }
      for (int n = m; n <= phases; ++n) {
        const double k_m = s.dielectric[static_cast<std::size_t>(m)], k_n = s.dielectric[static_cast<std::size_t>(n)];
        if (real_keyword(ctx, "DES_ES_DIELECTRIC", n) && effective_dipole_pole_reachable(k_m, k_n)) {
          std::snprintf(message, sizeof message,
                        "phases %d and %d (k = %g, %g) reach the pole of the effective dipole force at contact "
                        "((k_i-1)(k_j-1) >= 144, physics.md 3): the model is invalid there; use COULOMB or lower k",
                        m, n, k_m, k_n);
          tfx_input_error(ctx, "DES_ES_DIELECTRIC", m, message);
        }
      }
    }
  }
  if (s.wall == WallImage::Insulating && !real_keyword(ctx, "DES_ES_WALL_DIELECTRIC"))
    tfx_input_error(ctx, "DES_ES_WALL_DIELECTRIC", 0,
                    "DES_ES_WALL = 'INSULATING' needs the walls' dielectric constant DES_ES_WALL_DIELECTRIC (>= 1)");
  if (s.model == Model::DipoleLongRange) {
    long cells = 0;
    if (tfx_keyword_integer(ctx, "IMAX", 0, 0, 0, &cells) != TFX_OK || tfx_keyword_integer(ctx, "JMAX", 0, 0, 0, &cells) != TFX_OK)
      tfx_input_error(ctx, "DES_ES_MODEL", 0,
                      "DIPOLE_LR sums the charge per grid cell (seed eqs. 9-10): give the grid IMAX, JMAX (and KMAX "
                      "unless NO_K = .T.)");
  }
  if (s.all_pairs)
    tfx_input_warning(ctx, "DES_ES_PAIRS", 0, "DES_ES_PAIRS = 'ALL' evaluates every pair (O(N^2)): for validation runs");
}

}  // namespace

const usr::ModuleEntry& force_model_module_entry() {
  static const usr::ModuleEntry entry{
      .name = "ES_FORCES",
      .doc = "Electrostatic forces: COULOMB, DIPOLE (seed eq. 8) or DIPOLE_LR (seed eqs. 8-11), with wall images",
      .keywords = force_model_keywords(),
      .selected = selected,
      .create = create,
      .validate = validate,
  };
  return entry;
}

}  // namespace tribofix::electrostatics

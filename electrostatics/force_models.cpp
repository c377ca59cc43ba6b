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
#include "electrostatics/poisson_field.h"

namespace tribofix::electrostatics {
namespace {

enum class Model { Coulomb, Dipole, DipoleLongRange, DipolePoisson };
enum class WallImage { None, Conducting, Insulating };
constexpr int kMaxPhases = 10;
constexpr double kStandardGravity = 9.80665;  // for F/(m g) when the case has no gravity
// F_es / W above which particles fly (issue 8 item 3): a warning, once.
constexpr double kFlyingRatio = 1.0e3;
// (k_i-1)(k_j-1) above which the EDM at contact is more than 2x the exact force (k = 8 pairs).
constexpr double kEdmAccurateLimit = 49.0;

struct Settings {
  Model model = Model::Coulomb;
  double cutoff = 3.0;        // in r_i + r_j
  bool all_pairs = false;
  long interval = 1;
  std::array<double, kMaxPhases + 1> dielectric{};
  WallImage wall = WallImage::None;
  double wall_dielectric = 1.0;
  double lr_cutoff = 0.0;     // m, 0 = all cells
  long lr_interval = 1000;
  double refresh_displacement = 0.02;     // of the smallest diameter
  double lr_refresh_displacement = 0.05;  // of the smallest cell width
  bool lr_centroid = false;
  bool lr_exclude_sr = false;
  bool lr_interpolate = false;
  long poisson_refine = 0;          // mesh nodes per grid cell; 0 = from the cloud width
  double poisson_tolerance = 1e-8;
  std::array<int, 3> cells{1, 1, 1};
};

Settings read_settings(const tfx_context* ctx) {
  Settings s;
  const std::string model = string_keyword(ctx, "DES_ES_MODEL");
  s.model = model == "DIPOLE"           ? Model::Dipole
            : model == "DIPOLE_LR"      ? Model::DipoleLongRange
            : model == "DIPOLE_POISSON" ? Model::DipolePoisson
                                        : Model::Coulomb;
  s.poisson_refine = integer_keyword(ctx, "DES_ES_POISSON_REFINE", 0);
  s.poisson_tolerance = real_keyword(ctx, "DES_ES_POISSON_TOL").value_or(1e-8);
  s.cutoff = real_keyword(ctx, "DES_ES_CUTOFF").value_or(3.0);
  s.all_pairs = string_keyword(ctx, "DES_ES_PAIRS") == "ALL";
  s.interval = integer_keyword(ctx, "DES_ES_INTERVAL", 100);
  s.refresh_displacement = real_keyword(ctx, "DES_ES_REFRESH_DISPLACEMENT").value_or(0.02);
  s.lr_refresh_displacement = real_keyword(ctx, "DES_ES_LR_REFRESH_DISPLACEMENT").value_or(0.05);
  for (int m = 1; m <= kMaxPhases; ++m)
    s.dielectric[static_cast<std::size_t>(m)] = real_keyword(ctx, "DES_ES_DIELECTRIC", m).value_or(1.0);
  const std::string wall = string_keyword(ctx, "DES_ES_WALL");
  s.wall = wall == "CONDUCTING" ? WallImage::Conducting : wall == "INSULATING" ? WallImage::Insulating : WallImage::None;
  s.wall_dielectric = real_keyword(ctx, "DES_ES_WALL_DIELECTRIC").value_or(1.0);
  s.lr_cutoff = real_keyword(ctx, "DES_ES_LR_CUTOFF").value_or(0.0);
  s.lr_interval = integer_keyword(ctx, "DES_ES_LR_INTERVAL", 1000);
  s.lr_centroid = string_keyword(ctx, "DES_ES_LR_PLACEMENT") == "CENTROID";
  s.lr_exclude_sr = logical_keyword(ctx, "DES_ES_LR_EXCLUDE_SR");
  s.lr_interpolate = logical_keyword(ctx, "DES_ES_LR_INTERPOLATE");
  const char* names[3] = {"IMAX", "JMAX", "KMAX"};
  for (std::size_t a = 0; a < 3; ++a) s.cells[a] = static_cast<int>(std::max(1L, integer_keyword(ctx, names[a], 1)));
  if (logical_keyword(ctx, "NO_K")) s.cells[2] = 1;
  return s;
}

const char* const kShortRangeColumns[3] = {"es_sr_fx", "es_sr_fy", "es_sr_fz"};
const char* const kLongRangeColumns[3] = {"es_lr_fx", "es_lr_fy", "es_lr_fz"};
// Positions at the last force evaluation and at the last far-field refresh (the displacement
// tests); columns, so that they follow re-sorting and restarts.
const char* const kEvaluatedAtColumns[3] = {"es_eval_x", "es_eval_y", "es_eval_z"};
const char* const kRefreshedAtColumns[3] = {"es_lr_eval_x", "es_lr_eval_y", "es_lr_eval_z"};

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
    // Several ranks: a pair of an owned particle and a ghost once (on the rank
    // tfx_computes_cross_pair gives it to, the reactions sent back) or on both ranks
    // (DES_CROSS_RANK_PAIRS = 'TWICE').
    pairs_once_ = tfx_rank_count(ctx) > 1 && string_keyword(ctx, "DES_CROSS_RANK_PAIRS") != "TWICE";
    const View v = view_of(ctx);
    double r_max = 0.0, r_min = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < v.n; ++i) {
      r_max = std::max(r_max, v.r[i]);
      r_min = std::min(r_min, v.r[i]);
    }
    // Several ranks: the radii and the count of the whole run, so every rank decides alike.
    double global[3] = {r_max, -r_min, static_cast<double>(v.n)};
    if (tfx_rank_count(ctx) > 1) {
      global[2] = static_cast<double>(tfx_owned_particle_count(ctx));
      tfx_allreduce_max(ctx, global, 3);
      r_max = global[0];
      r_min = -global[1];
    }
    const bool any = global[2] > 0.0;
    const double moved = s_.refresh_displacement * 2.0 * r_min;
    evaluate_beyond2_ = any ? moved * moved : 0.0;
    if (!s_.all_pairs && any) {
      // Every pair with h < cutoff (r_i + r_j) has a gap below (cutoff - 1) 2 r_max.
      pair_list_ = tfx_pair_list_open(ctx, (s_.cutoff - 1.0) * 2.0 * r_max);
      if (pair_list_ < 0) tfx_fail(ctx, "DES_ES_MODEL: the DEM could not provide a pair list for DES_ES_CUTOFF");
    }
    if (s_.model == Model::DipoleLongRange) {
      CellField::Grid grid;
      tfx_domain_box(ctx, grid.lo.data(), grid.hi.data());
      grid.cells = s_.cells;
      double width = std::numeric_limits<double>::infinity();
      for (std::size_t a = 0; a < 3; ++a) width = std::min(width, (grid.hi[a] - grid.lo[a]) / grid.cells[a]);
      const double lr_moved = s_.lr_refresh_displacement * width;
      refresh_beyond2_ = lr_moved * lr_moved;
      field_.configure(grid, s_.lr_cutoff, s_.lr_centroid, s_.lr_interpolate);
      if (!restored_field_.empty() && !field_.restore_state(restored_field_)) {
        tfx_fail(ctx, "DIPOLE_LR: the cell field in the restart file does not fit this grid (IMAX/JMAX/KMAX changed?)");
        return;
      }
      if (tfx_restarted(ctx) && restored_field_.empty()) lr_done_ = false;  // another model before: refresh
    }
    if (s_.model == Model::DipolePoisson && !configure_poisson(ctx, r_max)) return;
    publish(ctx);
  }

  void usr1_des(tfx_context* ctx) override {
    View v = view_of(ctx);
    if (!v.ok()) return;
    const bool far = has_far_field();
    // The far field's cell charges and fields first, so that the evaluation in the same substep
    // applies the new field. Each is redone after its interval or as soon as a particle moved
    // its displacement limit, whichever comes first.
    bool refreshed = false;
    // Several ranks: both displacement tests over the owned particles, decided for all ranks by
    // one reduction (the far-field refresh is collective, and a pair's forces must be fresh on
    // both of its ranks at once).
    bool parallel = tfx_rank_count(ctx) > 1, lr_moved = false, sr_moved = false;
    bool charged = true;  // some particle of the run carries a charge (one rank: evaluate() looks)
    if (parallel) {
      const std::size_t owned = tfx_owned_particle_count(ctx);
      // The third: whether any owned particle is charged, so that every rank skips a neutral
      // bed's evaluation alike (the evaluation is collective: tfx_particle_reverse_add).
      double moved[3] = {far && lr_done_ && since_refresh_ < s_.lr_interval &&
                                 moved_beyond(column_set(ctx, kRefreshedAtColumns), v, refresh_beyond2_, owned)
                             ? 1.0 : 0.0,
                         sr_done_ && since_evaluation_ < s_.interval &&
                                 moved_beyond(column_set(ctx, kEvaluatedAtColumns), v, evaluate_beyond2_, owned)
                             ? 1.0 : 0.0,
                         std::any_of(v.q, v.q + owned, [](double q) { return q != 0.0; }) ? 1.0 : 0.0};
      tfx_allreduce_max(ctx, moved, 3);
      lr_moved = moved[0] != 0.0;
      sr_moved = moved[1] != 0.0;
      charged = moved[2] != 0.0;
    }
    if (far && (!lr_done_ || since_refresh_ >= s_.lr_interval ||
                (parallel ? lr_moved : moved_beyond(column_set(ctx, kRefreshedAtColumns), v, refresh_beyond2_, v.n)))) {
      if (s_.model == Model::DipolePoisson) refresh_poisson(ctx, v);
      else refresh_cell_field(ctx, v);
      remember_positions(ctx, kRefreshedAtColumns, v);
      lr_done_ = true;
      since_refresh_ = 0;
      refreshed = true;
    }
    if (!sr_done_ || refreshed || since_evaluation_ >= s_.interval ||
        (parallel ? sr_moved : moved_beyond(column_set(ctx, kEvaluatedAtColumns), v, evaluate_beyond2_, v.n))) {
      evaluate(ctx, v, charged);
      if (!warned_flying_) warn_if_flying(ctx, v);
      remember_positions(ctx, kEvaluatedAtColumns, v);
      sr_done_ = true;
      since_evaluation_ = 0;
    }
    ++since_evaluation_;
    ++since_refresh_;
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

  // The substep clock (same refresh phase after a restart) and, for DIPOLE_LR, the cell field
  // of the last refresh, which is applied until the next one.
  std::vector<double> checkpoint() const override {
    std::vector<double> state{static_cast<double>(since_evaluation_), static_cast<double>(since_refresh_),
                              sr_done_ ? 1.0 : 0.0, lr_done_ ? 1.0 : 0.0};
    if (s_.model == Model::DipoleLongRange) field_.append_state(state);
    if (s_.model == Model::DipolePoisson) poisson_.append_state(state);
    return state;
  }
  bool restore(tfx_context* ctx, std::span<const double> state) override {
    if (state.empty()) return true;  // the previous run had no electrostatic forces: start afresh
    if (state.size() < 4) {
      tfx_fail(ctx, "the restart file's electrostatic force state has an unexpected size (another TriboFIX version?)");
      return false;
    }
    since_evaluation_ = static_cast<long>(state[0]);
    since_refresh_ = static_cast<long>(state[1]);
    sr_done_ = state[2] != 0.0;
    lr_done_ = state[3] != 0.0;
    restored_field_.assign(state.begin() + 4, state.end());
    return true;
  }

 private:
  struct ColumnSet {
    double* c[3];
  };
  static ColumnSet column_set(tfx_context* ctx, const char* const names[3]) {
    return {{tfx_particle_column(ctx, names[0]), tfx_particle_column(ctx, names[1]), tfx_particle_column(ctx, names[2])}};
  }
  // Whether any of the first n particles moved more than sqrt(beyond2) since the positions in `at`.
  static bool moved_beyond(const ColumnSet& at, const View& v, double beyond2, std::size_t n) {
    if (!at.c[0] || !at.c[1] || !at.c[2]) return true;
    for (std::size_t i = 0; i < n; ++i) {
      const double dx = v.x[0][i] - at.c[0][i], dy = v.x[1][i] - at.c[1][i], dz = v.x[2][i] - at.c[2][i];
      if (dx * dx + dy * dy + dz * dz > beyond2) return true;
    }
    return false;
  }
  static void remember_positions(tfx_context* ctx, const char* const names[3], const View& v) {
    const ColumnSet at = column_set(ctx, names);
    for (std::size_t a = 0; a < 3; ++a)
      if (at.c[a]) std::copy_n(v.x[a], v.n, at.c[a]);
  }

  // Per-particle constant of the pair kernel: alpha_i = (k_i - 1)/3 r_i^3 (seed eq. 7's
  // polarisability), so that beta_i = alpha_i / h^3.
  void prepare_particles(const View& v) {
    alpha_.resize(v.n);
    for (std::size_t i = 0; i < v.n; ++i) alpha_[i] = (dielectric(v, i) - 1.0) / 3.0 * v.r[i] * v.r[i] * v.r[i];
  }
  double dielectric(const View& v, std::size_t i) const {
    return s_.dielectric[static_cast<std::size_t>(std::clamp<int64_t>(v.phase[i], 1, kMaxPhases))];
  }

  // Short-range pair forces (+ wall images) into the es_sr columns, and for DIPOLE_LR the far
  // field applied at the particles' current positions into es_lr. Several ranks: collective
  // (the reactions on the ghosts go to their owners); charged: whether any particle of the run
  // is (the same answer on every rank).
  void evaluate(tfx_context* ctx, View& v, bool charged) {
    for (std::size_t a = 0; a < 3; ++a) std::fill_n(v.sr[a], v.n, 0.0);
    // A neutral bed (a charging run's start) feels nothing: no pair list, no sweep.
    if (!charged || std::none_of(v.q, v.q + v.n, [](double q) { return q != 0.0; })) {
      if (has_far_field())
        for (std::size_t a = 0; a < 3; ++a) std::fill_n(v.lr[a], v.n, 0.0);
      // A neutral rank still meets the charged ones' message (with the same columns).
      if (charged) reverse_add(ctx, s_.model == Model::DipoleLongRange && s_.lr_exclude_sr);
      return;
    }
    prepare_particles(v);
    const bool far = s_.model == Model::DipoleLongRange;
    const bool correct = far && s_.lr_exclude_sr;
    // Several ranks: rows [owned, n) are ghosts. Their far field is their owners' business
    // (0 here: only the pair corrections below are collected on them).
    const std::size_t owned = tfx_owned_particle_count(ctx);
    if (far) {
      cell_.resize(v.n);
      for (std::size_t i = 0; i < v.n; ++i) {
        const double xi[3] = {v.x[0][i], v.x[1][i], v.x[2][i]};
        cell_[i] = field_.cell_of(xi);
        if (i >= owned) {
          for (std::size_t a = 0; a < 3; ++a) v.lr[a][i] = 0.0;
          continue;
        }
        double e[3];
        field_.field_at(xi, s_.lr_interpolate, e);
        for (std::size_t a = 0; a < 3; ++a) v.lr[a][i] = v.q[i] * e[a];  // seed eq. 11 (F = q E)
      }
    }
    if (s_.all_pairs) {
      for (std::size_t i = 0; i < v.n; ++i) sweep_row(v, i, nullptr, i + 1, v.n, correct, v.n, v.n, nullptr);
    } else if (pair_list_ >= 0) {
      const uint32_t* offsets = nullptr;
      const uint32_t* partners = nullptr;
      tfx_pair_list_get(ctx, pair_list_, &offsets, &partners);
      // Several ranks: the pairs with an owned particle (rows [0, owned)), each cross-rank pair
      // once: on the rank tfx_computes_cross_pair gives it to (as the DEM's contacts);
      // ghost-ghost pairs are their owners' business.
      const int64_t* id = pairs_once_ ? tfx_particle_ids(ctx) : nullptr;
      if (offsets)
        for (std::size_t i = 0; i < v.n; ++i)
          sweep_row(v, i, partners, offsets[i], offsets[i + 1], correct, i < owned ? v.n : owned, owned, id);
    }
    reverse_add(ctx, correct);
    if (s_.wall != WallImage::None) wall_images(ctx, v, owned);
  }

  // Several ranks: the pair forces (and far-field corrections) the sweep put on ghost rows, to
  // their owners. Collective; a no-op on one rank.
  void reverse_add(tfx_context* ctx, bool far_corrections) {
    if (!pairs_once_) return;
    const char* names[6] = {kShortRangeColumns[0], kShortRangeColumns[1], kShortRangeColumns[2],
                            kLongRangeColumns[0],  kLongRangeColumns[1],  kLongRangeColumns[2]};
    if (tfx_particle_reverse_add(ctx, names, far_corrections ? 6 : 3) != TFX_OK)
      tfx_fail(ctx, "DES_ES_MODEL: the electrostatic forces on ghost particles could not be sent to their owners");
  }

  // Particle i against partners[first..last) (or the indices first..last when partners is null).
  // The scalar force is > 0 for repulsion; i's share is summed in registers, j's written directly.
  // Partners j >= partner_limit are skipped (a ghost row's ghost partners), and ghost partners
  // (j >= ghosts) whose pair with i the rule gives to the ghost's owner.
  void sweep_row(View& v, std::size_t i, const uint32_t* partners, std::size_t first, std::size_t last, bool correct,
                 std::size_t partner_limit, std::size_t ghosts, const int64_t* id) {
    const int64_t id_i = id && i < ghosts ? id[i] : 0;
    const double xi = v.x[0][i], yi = v.x[1][i], zi = v.x[2][i], qi = v.q[i], ri = v.r[i], ai = alpha_[i];
    const double cutoff = s_.cutoff;
    const bool coulomb = s_.model == Model::Coulomb;
    const bool all = s_.all_pairs;
    const bool split = s_.model == Model::DipolePoisson;
    const double sigma = poisson_.sigma();
    double fx = 0.0, fy = 0.0, fz = 0.0;
    double* srx = v.sr[0];
    double* sry = v.sr[1];
    double* srz = v.sr[2];
    for (std::size_t slot = first; slot < last; ++slot) {
      const std::size_t j = partners ? partners[slot] : slot;
      if (j >= partner_limit) continue;
      if (j >= ghosts && id && i < ghosts && !tfx_computes_cross_pair(id_i, id[j])) continue;
      const double qj = v.q[j];
      if (qi == 0.0 && qj == 0.0) continue;  // neutral pairs feel nothing in either model
      const double dx = v.x[0][j] - xi, dy = v.x[1][j] - yi, dz = v.x[2][j] - zi;
      const double h2 = dx * dx + dy * dy + dz * dz;
      const double contact = ri + v.r[j];
      const double reach = cutoff * contact;
      if (!all && h2 >= reach * reach) continue;
      if (!(h2 > 0.0)) continue;  // coincident centres: no direction (the DEM stops such a run)
      const double inv_h = 1.0 / std::sqrt(h2);
      double force;
      if (coulomb) {
        force = coulomb_constant * qi * qj * inv_h * inv_h;
      } else {
        // Seed eq. 8 in the zero-charge-safe form (physics.md §2) with effective_dipole.h's guards:
        // an overlap is evaluated at contact, y is clamped below the pole.
        const double inv_e = h2 < contact * contact ? 1.0 / contact : inv_h;  // overlaps are rare: a branch, no divide
        const double inv_e3 = inv_e * inv_e * inv_e;
        double bi = ai * inv_e3, bj = alpha_[j] * inv_e3;
        const double y = effective_dipole_pole_guard(bi, bj);
        const double den = 1.0 - 4.0 * y;
        force = coulomb_constant * inv_e * inv_e *
                (qi * qj * (1.0 + 6.0 * y + 8.0 * y * y) - 2.0 * (1.0 + 2.0 * y) * (bi * qj * qj + bj * qi * qi)) /
                (den * den);
      }
      // DIPOLE_POISSON: the mesh already gave the pair the force of two Gaussian clouds.
      if (split) force -= cloud_pair_force(qi, qj, std::sqrt(h2), sigma);
      const double along = force * inv_h;
      fx -= along * dx;
      fy -= along * dy;
      fz -= along * dz;
      srx[j] += along * dx;
      sry[j] += along * dy;
      srz[j] += along * dz;
      if (correct && cell_[i] != cell_[j]) remove_from_far_field(v, i, j);
    }
    srx[i] += fx;
    sry[i] += fy;
    srz[i] += fz;
  }

  // The pair (i, j) is counted by the short range: take out what the far field had of it, j's
  // charge as part of its cell's monopole at i's cell and the reverse (physics.md §6 item 3).
  void remove_from_far_field(View& v, std::size_t i, std::size_t j) {
    double e_i[3], e_j[3];
    field_.unit_field(cell_[i], cell_[j], e_i);
    field_.unit_field(cell_[j], cell_[i], e_j);
    for (std::size_t a = 0; a < 3; ++a) {
      v.lr[a][i] -= v.q[i] * v.q[j] * e_i[a];
      v.lr[a][j] -= v.q[j] * v.q[i] * e_j[a];
    }
  }

  // Image forces of the walls within the cut-off: the mirror particle at distance 2s.
  // Rows [0, rows): a ghost's images are its owner's.
  void wall_images(tfx_context* ctx, View& v, std::size_t rows) {
    const std::size_t walls = tfx_wall_count(ctx);
    for (std::size_t w = 0; w < walls; ++w) {
      tfx_wall wall{};
      if (tfx_wall_info(ctx, w, &wall) != TFX_OK) continue;
      const std::size_t a = static_cast<std::size_t>(wall.axis);
      for (std::size_t i = 0; i < std::min(rows, v.n); ++i) {
        if (v.q[i] == 0.0) continue;
        const double s = std::max(wall.inward * (v.x[a][i] - wall.position), v.r[i]);  // pressed in: at contact
        if (s >= s_.cutoff * v.r[i]) continue;  // mirror distance 2s beyond cutoff (r + r)
        double f = 0.0;  // < 0: toward the wall
        if (s_.wall == WallImage::Insulating) f = point_image_wall_force(v.q[i], s, s_.wall_dielectric);
        else if (s_.model == Model::Coulomb) f = point_image_wall_force(v.q[i], s, conductor_permittivity);
        else f = effective_dipole_wall_force(v.q[i], v.r[i], dielectric(v, i), s);
        // A grounded Poisson mesh carries the cloud's image already.
        if (s_.model == Model::DipolePoisson && s_.wall == WallImage::Conducting)
          f -= cloud_pair_force(v.q[i], -v.q[i], 2.0 * s, poisson_.sigma());
        v.sr[a][i] += f * wall.inward;
      }
    }
  }

  bool has_far_field() const { return s_.model == Model::DipoleLongRange || s_.model == Model::DipolePoisson; }

  // The cloud width from the short-range reach (erfc(h_c / 2 sigma) = 1e-3 at the cut-off
  // h_c = DES_ES_CUTOFF x 2 r_max, so the mesh part left beyond it is 0.1 %) and a mesh with a
  // node spacing at most sigma (or DES_ES_POISSON_REFINE nodes per IMAX/JMAX/KMAX cell).
  bool configure_poisson(tfx_context* ctx, double r_max) {
    PoissonField::Grid grid;
    tfx_domain_box(ctx, grid.lo.data(), grid.hi.data());
    const double sigma = s_.cutoff * 2.0 * r_max / (2.0 * 2.326);
    // Two nodes per cloud width resolve the clouds to about 1 % (tests/electrostatics/test_poisson_field).
    double spacing = std::numeric_limits<double>::infinity();
    double nodes_total = 1.0;
    for (std::size_t a = 0; a < 3; ++a) {
      const double length = grid.hi[a] - grid.lo[a];
      const double nodes = s_.poisson_refine > 0 ? static_cast<double>(s_.cells[a] * s_.poisson_refine)
                                                 : std::ceil(2.0 * length / sigma);
      grid.nodes[a] = static_cast<int>(std::clamp(nodes, 2.0, 1e5));
      nodes_total *= grid.nodes[a];
      spacing = std::min(spacing, length / grid.nodes[a]);
    }
    if (nodes_total > 3.0e7) {
      tfx_fail(ctx, "DIPOLE_POISSON: the mesh would have more than 3e7 nodes (cloud width from DES_ES_CUTOFF and the "
                    "particle size); set DES_ES_POISSON_REFINE for a coarser mesh");
      return false;
    }
    poisson_.configure(grid, sigma,
                       s_.wall == WallImage::Conducting ? PoissonField::Boundary::Grounded : PoissonField::Boundary::Open,
                       s_.poisson_tolerance);
    const double moved = s_.lr_refresh_displacement * spacing;
    refresh_beyond2_ = moved * moved;
    if (!restored_field_.empty() && !poisson_.restore_state(restored_field_.data(), restored_field_.size())) {
      tfx_fail(ctx, "DIPOLE_POISSON: the mesh field in the restart file does not fit this case");
      return false;
    }
    if (tfx_restarted(ctx) && restored_field_.empty()) lr_done_ = false;
    char line[200];
    std::snprintf(line, sizeof line, "DIPOLE_POISSON: mesh %d x %d x %d, cloud width %.3E m", grid.nodes[0], grid.nodes[1],
                  grid.nodes[2], sigma);
    tfx_log(ctx, 2, line);
    return true;
  }

  // The mesh far field: every particle's and wall cell's charge as a Gaussian cloud, Poisson.
  void refresh_poisson(tfx_context* ctx, View& v) {
    poisson_.clear();
    for (std::size_t i = 0; i < v.n; ++i) {
      if (v.q[i] == 0.0) continue;
      const double xi[3] = {v.x[0][i], v.x[1][i], v.x[2][i]};
      poisson_.add_charge(xi, v.q[i]);
    }
    const double* centres = nullptr;
    const double* charges = nullptr;
    const std::size_t wall_cells = tfx_wall_charge_cells(ctx, &centres, &charges);
    for (std::size_t c = 0; c < wall_cells; ++c)
      if (charges[c] != 0.0) poisson_.add_charge(centres + 3 * c, charges[c]);
    if (!poisson_.solve() && !warned_) {
      tfx_log(ctx, 1, "DIPOLE_POISSON: PCG did not reach DES_ES_POISSON_TOL (the last iterate is used)");
      warned_ = true;
    }
    // Each particle's cloud in the mesh field, held until the next refresh (the cloud average
    // costs ~(6 sigma / h)^3 nodes: done once per refresh, not per evaluation).
    for (std::size_t i = 0; i < v.n; ++i) {
      double e[3] = {0.0, 0.0, 0.0};
      if (v.q[i] != 0.0) {
        const double xi[3] = {v.x[0][i], v.x[1][i], v.x[2][i]};
        poisson_.cloud_field(xi, e);
      }
      for (std::size_t a = 0; a < 3; ++a) v.lr[a][i] = v.q[i] * e[a];
    }
  }

  // Seed eqs. 9-10: the cell charges of particles and walls, and the field of the cells.
  // Several ranks (COLLECTIVE): every rank adds its owned particles, the cell sums are summed
  // over the ranks (the same bits everywhere) and every rank computes the whole field
  // redundantly: a replicated far field (the grid is small); a distributed one is a later step.
  void refresh_cell_field(tfx_context* ctx, View& v) {
    field_.clear();
    const std::size_t owned = tfx_owned_particle_count(ctx);
    for (std::size_t i = 0; i < owned; ++i) {
      const double xi[3] = {v.x[0][i], v.x[1][i], v.x[2][i]};
      if (v.q[i] != 0.0) field_.add_charge(xi, v.q[i]);
      field_.mark_target(field_.cell_of(xi));
    }
    if (tfx_rank_count(ctx) > 1) {
      std::vector<double> sources = field_.sources();
      tfx_allreduce_sum(ctx, sources.data(), sources.size());
      field_.set_sources(sources);
    }
    const double* centres = nullptr;
    const double* charges = nullptr;
    const std::size_t wall_cells = tfx_wall_charge_cells(ctx, &centres, &charges);
    for (std::size_t c = 0; c < wall_cells; ++c)
      if (charges[c] != 0.0) field_.add_charge(centres + 3 * c, charges[c]);
    // Interpolation reads the neighbours of occupied cells, and particles may move into a cell
    // empty at this refresh before the next: every cell's field.
    if (s_.lr_interpolate) field_.mark_all_targets();
    field_.compute();
  }

  // F_es / W of the forces just evaluated, warned about once when above kFlyingRatio: right at
  // the evaluation, so that the warning comes before a stop of the DEM within the same step.
  void warn_if_flying(tfx_context* ctx, const View& v) {
    double g[3];
    tfx_gravity(ctx, g);
    double g_norm = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    if (g_norm == 0.0) g_norm = kStandardGravity;
    const bool far = has_far_field() && v.lr[0] && v.lr[1] && v.lr[2];
    double ratio_max = 0.0;
    const std::size_t owned = tfx_owned_particle_count(ctx);  // a ghost row holds a partial force
    for (std::size_t i = 0; i < owned; ++i) {
      double f2 = 0.0;
      for (std::size_t a = 0; a < 3; ++a) {
        const double f = v.sr[a][i] + (far ? v.lr[a][i] : 0.0);
        f2 += f * f;
      }
      ratio_max = std::max(ratio_max, std::sqrt(f2) / (v.mass[i] * g_norm));
    }
    if (ratio_max > kFlyingRatio) warn_flying(ctx, ratio_max);
  }

  // Not an error (fine powders on a charged wall can hold that much), but the contacts were sized
  // for gravity-driven impacts: said once, so that a stop of the DEM that follows (overlap or
  // substep speed limit) points at its cause.
  void warn_flying(tfx_context* ctx, double ratio_max) {
    char line[480];
    std::snprintf(line, sizeof line,
                  "electrostatic forces reach %.3E times the particle weight (fes_over_weight_max, warned above "
                  "%.0E): particles are thrown at speeds the contact stiffness and DTSOLID were not chosen for; "
                  "if the DEM stops, lower the charges (DES_CHARGE_INIT, DES_TC_ACCELERATION) or stiffen the contact "
                  "(KN / E_YOUNG, which also lowers DTSOLID)",
                  ratio_max, kFlyingRatio);
    tfx_log(ctx, 1, line);
    warned_flying_ = true;
  }

  void publish(tfx_context* ctx) {
    const View v = view_of(ctx);
    if (!v.ok()) return;
    double g[3];
    tfx_gravity(ctx, g);
    double g_norm = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    if (g_norm == 0.0) g_norm = kStandardGravity;
    const bool far = has_far_field() && v.lr[0] && v.lr[1] && v.lr[2];
    double ratio = 0.0, ratio_max = 0.0, sr_sum = 0.0, lr_sum = 0.0;
    const std::size_t owned = tfx_owned_particle_count(ctx);
    for (std::size_t i = 0; i < owned; ++i) {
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
    // Several ranks: global sums and the maximum (COLLECTIVE; no-ops on one rank).
    double sums[4] = {static_cast<double>(owned), ratio, sr_sum, lr_sum};
    tfx_allreduce_sum(ctx, sums, 4);
    tfx_allreduce_max(ctx, &ratio_max, 1);
    ratio = sums[1];
    sr_sum = sums[2];
    lr_sum = sums[3];
    const double n = sums[0] > 0.0 ? sums[0] : 1.0;
    tfx_monitor_set(ctx, "fes_over_weight_mean", ratio / n);
    tfx_monitor_set(ctx, "fes_over_weight_max", ratio_max);
    if (ratio_max > kFlyingRatio && !warned_flying_) warn_flying(ctx, ratio_max);
    tfx_monitor_set(ctx, "fes_sr_mean", sr_sum / n);
    tfx_monitor_set(ctx, "fes_lr_mean", lr_sum / n);
    if (!charging_) publish_charge_monitors(ctx);
  }

 public:
  bool charging_ = false;  // the tribocharging module publishes the charge columns

 private:
  Settings s_;
  int pair_list_ = -1;
  // Refresh state (kept by the restart so that a continued run refreshes at the same substeps).
  long since_evaluation_ = 0, since_refresh_ = 0;
  bool sr_done_ = false, lr_done_ = false;
  double evaluate_beyond2_ = 0.0, refresh_beyond2_ = 0.0;  // squared displacement limits, m^2
  CellField field_;
  PoissonField poisson_;
  bool warned_ = false;
  bool pairs_once_ = false;  // several ranks, DES_CROSS_RANK_PAIRS = 'ONCE' (usr0)
  bool warned_flying_ = false;  // fes_over_weight_max passed kFlyingRatio (warned once per run)
  std::vector<double> restored_field_;
  std::vector<double> alpha_;       // per particle, see prepare_particles
  std::vector<std::size_t> cell_;   // per particle: its cell at the last evaluation (DIPOLE_LR)
};

bool selected(const tfx_context* ctx) {
  const std::string model = string_keyword(ctx, "DES_ES_MODEL");
  return !model.empty() && model != "NONE";
}

std::unique_ptr<usr::Module> create(tfx_context* ctx) {
  const Settings settings = read_settings(ctx);
  bool ok = tfx_particle_add_column(ctx, kChargeColumn, 0.0) == TFX_OK;
  for (const char* column : kShortRangeColumns) ok = ok && tfx_particle_add_column(ctx, column, 0.0) == TFX_OK;
  for (const char* column : kEvaluatedAtColumns) ok = ok && tfx_particle_add_column(ctx, column, 0.0) == TFX_OK;
  if (settings.model == Model::DipoleLongRange || settings.model == Model::DipolePoisson) {
    for (const char* column : kLongRangeColumns) ok = ok && tfx_particle_add_column(ctx, column, 0.0) == TFX_OK;
    for (const char* column : kRefreshedAtColumns) ok = ok && tfx_particle_add_column(ctx, column, 0.0) == TFX_OK;
  }
  if (!ok) {
    tfx_fail(ctx, "DES_ES_MODEL needs DEM particles (SOLIDS_MODEL(1) = 'DEM')");
    return nullptr;
  }
  // Several ranks: the models whose far part needs every particle on every rank are not parallel.
  if (tfx_rank_count(ctx) > 1 && (settings.all_pairs || settings.model == Model::DipolePoisson)) {
    tfx_fail(ctx, settings.all_pairs ? "DES_ES_PAIRS = 'ALL' is not parallel (every pair needs every particle on every "
                                       "rank): use 'CUTOFF' or run on 1 rank"
                                     : "DES_ES_MODEL = 'DIPOLE_POISSON' is not parallel yet (its mesh is not summed "
                                       "over the ranks): use DIPOLE_LR or run on 1 rank");
    return nullptr;
  }
  tfx_particle_refresh_column(ctx, kChargeColumn);  // partners read it: the ghosts follow their owners
  auto module = std::make_unique<ElectrostaticForces>(settings);
  module->charging_ = logical_keyword(ctx, "DES_TRIBOCHARGING");
  if (!module->charging_) declare_charge_monitors(ctx);
  for (const char* name : {"fes_over_weight_mean", "fes_over_weight_max", "fes_sr_mean", "fes_lr_mean"})
    tfx_monitor_add(ctx, name);
  return module;
}

void validate(tfx_context* ctx) {
  const Settings s = read_settings(ctx);
  char message[480];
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
        } else if (real_keyword(ctx, "DES_ES_DIELECTRIC", n) && (k_m - 1.0) * (k_n - 1.0) > kEdmAccurateLimit) {
          // Below the pole but near it the EDM is far off the exact two-sphere force at contact
          // (physics.md §4 solver, gap 0.02 a, opposite charges): 2.2x at k = 8, 5.2x at 10, 31x at
          // 12, 416x at 12.99 (tests/hard/test_hard_electrostatics.cpp).
          std::snprintf(message, sizeof message,
                        "phases %d and %d (k = %g, %g): (k_i-1)(k_j-1) = %.4g > %.0f, where the effective dipole force "
                        "of touching, oppositely charged particles is more than twice the exact two-sphere force "
                        "(5x at k = 10, 30x at k = 12, 400x near the pole); expect far too strong attraction at contact",
                        m, n, k_m, k_n, (k_m - 1.0) * (k_n - 1.0), kEdmAccurateLimit);
          tfx_input_warning(ctx, "DES_ES_DIELECTRIC", m, message);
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
  if (s.model == Model::DipoleLongRange && s.lr_exclude_sr && s.lr_interpolate)
    tfx_input_error(ctx, "DES_ES_LR_EXCLUDE_SR", 0,
                    "DES_ES_LR_EXCLUDE_SR = .T. takes out each short-range pair's cell-monopole share of the far "
                    "field, which only the own-cell assignment has: set DES_ES_LR_INTERPOLATE = .F. with it "
                    "(the cloud-in-cell default spreads each charge over 8 cells)");
  if (s.all_pairs)
    tfx_input_warning(ctx, "DES_ES_PAIRS", 0, "DES_ES_PAIRS = 'ALL' evaluates every pair (O(N^2)): for validation runs");
}

}  // namespace

const usr::ModuleEntry& force_model_module_entry() {
  static const usr::ModuleEntry entry{
      .name = "ES_FORCES",
      .doc = "Electrostatic forces: COULOMB, DIPOLE (seed eq. 8), DIPOLE_LR (seed eqs. 8-11) or DIPOLE_POISSON, with wall images",
      .keywords = force_model_keywords(),
      .selected = selected,
      .create = create,
      .validate = validate,
  };
  return entry;
}

}  // namespace tribofix::electrostatics

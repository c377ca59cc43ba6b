#include "electrostatics/tribocharging.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <unordered_map>
#include <vector>

#include "electrostatics/charge_column.h"
#include "electrostatics/effective_dipole.h"
#include "electrostatics/es_keywords.h"
#include "electrostatics/keyword_access.h"

namespace tribofix::electrostatics {

// Several ranks: the charge a substep's contacts on other ranks gave an owned particle, C
// (tfx_particle_reverse_column; applied and zeroed in usr2_des).
constexpr const char* kReceivedColumn = "charge_received";

double condenser_transfer(const ChargingPair& pair, double area, double q_i, double r_i, double q_j, double r_j,
                          bool wall) {
  const double inv_ri2 = 1.0 / (r_i * r_i);
  const double inv_rj2 = wall ? 0.0 : 1.0 / (r_j * r_j);
  const double drive = pair.potential + pair.xi_z_k * (q_i * inv_ri2 - (wall ? 0.0 : q_j * inv_rj2));  // seed eqs. 5-6
  const double c = pair.coefficient * area;
  return c * drive / (1.0 + c * pair.xi_z_k * (inv_ri2 + inv_rj2));  // implicit: charges after the transfer
}

namespace {

constexpr int kMaxPhases = 10;

struct Settings {
  std::array<double, kMaxPhases + 1> work_function{};  // eV, by phase
  std::array<double, 7> face_work_function{};          // eV, box faces 1..6
  double wall_work_function = 0.0;                     // eV, every other wall
  double eta = 1.0, z_pp = 4e-7, z_pw = 4e-7, xi_pp = 1.0, xi_pw = 2.0, acceleration = 1.0;
  double breakdown_field = 0.0;                        // V/m, 0 = none
  bool impact = false;                                 // IMPACT (else INCREMENTAL)
};

Settings read_settings(const tfx_context* ctx) {
  Settings s;
  for (int m = 1; m <= kMaxPhases; ++m)
    s.work_function[static_cast<std::size_t>(m)] = real_keyword(ctx, "DES_TC_WORK_FUNCTION", m).value_or(0.0);
  s.wall_work_function = real_keyword(ctx, "DES_TC_WALL_WORK_FUNCTION").value_or(0.0);
  for (int f = 1; f <= 6; ++f)
    s.face_work_function[static_cast<std::size_t>(f)] =
        real_keyword(ctx, "DES_TC_FACE_WORK_FUNCTION", f).value_or(s.wall_work_function);
  s.eta = real_keyword(ctx, "DES_TC_EFFICIENCY").value_or(1.0);
  s.z_pp = real_keyword(ctx, "DES_TC_Z_PP").value_or(4e-7);
  s.z_pw = real_keyword(ctx, "DES_TC_Z_PW").value_or(4e-7);
  s.xi_pp = real_keyword(ctx, "DES_TC_XI_PP").value_or(1.0);
  s.xi_pw = real_keyword(ctx, "DES_TC_XI_PW").value_or(2.0);
  s.acceleration = real_keyword(ctx, "DES_TC_ACCELERATION").value_or(1.0);
  s.breakdown_field = real_keyword(ctx, "DES_TC_BREAKDOWN_FIELD").value_or(0.0);
  s.impact = string_keyword(ctx, "DES_TC_TRANSFER") == "IMPACT";
  return s;
}

class TriboCharging final : public usr::Module {
 public:
  explicit TriboCharging(const Settings& settings) : settings_(settings) {}

  void usr0(tfx_context* ctx) override {
    initialize_charges(ctx);
    publish(ctx);
  }
  void usr3_des(tfx_context* ctx) override { publish(ctx); }

  bool wants_contact_events() const override { return true; }
  // The transfers of one substep are computed from the charges at its start (every pair's dq
  // from the same charges, whatever the order of the events) and applied in usr2_des, after the
  // substep's forces. The result does not depend on the order of the contacts, so two ranks that
  // both hold a cross-rank pair (each sees its events in its own order) compute the same dq, and
  // the charge the owner of i loses is exactly what the owner of j gains. Applying after the
  // substep also means that the ghosts' charges are those of their owners whenever the force
  // models read them (they are refreshed right after usr2_des). docs/parallel.md "Electrostatics
  // on N ranks". Several ranks: the DEM delivers a contact of an owned particle and a ghost on
  // one rank only (tfx_computes_cross_pair), and wall contacts of owned particles only. The
  // ghost's share goes into its charge_received row, which the DEM's reverse message of this
  // substep adds to the owner's (tfx_particle_reverse_column); usr2_des applies it there.
  void contact_events(tfx_context* ctx, const tfx_contact_event* events, std::size_t count) override {
    double* received = tfx_particle_column(ctx, kReceivedColumn);  // null on one rank
    const double* q = tfx_particle_column(ctx, kChargeColumn);
    const double* r = tfx_particle_column(ctx, "radius");
    const double* x[3] = {tfx_particle_column(ctx, "x"), tfx_particle_column(ctx, "y"), tfx_particle_column(ctx, "z")};
    const int64_t* phase = tfx_particle_phases(ctx);
    const int64_t* id = tfx_particle_ids(ctx);
    if (!q || !r || !phase || !id) return;
    const std::size_t owned = tfx_owned_particle_count(ctx);
    rows_at_events_ = tfx_particle_count(ctx);
    const Settings& s = settings_;
    for (std::size_t e = 0; e < count; ++e) {
      const tfx_contact_event& ev = events[e];
      // The transfer area: Hertz contact area pi R* delta (physics.md §5) of the new maximum.
      double grown = 0.0;
      if (s.impact) {
        if (ev.kind == TFX_CONTACT_END) grown = ev.max_overlap;
      } else if (ev.kind != TFX_CONTACT_END) {
        grown = ev.max_overlap - ev.previous_max_overlap;
      }
      if (!(grown > 0.0)) continue;
      const std::size_t i = ev.i;
      const double phi_i = s.work_function[static_cast<std::size_t>(std::clamp<int64_t>(phase[i], 1, kMaxPhases))];
      Transfer t;
      t.i = i;
      t.i_id = id[i];
      t.wall = ev.wall;
      if (ev.wall == 0) {
        const std::size_t j = ev.j;
        if (i >= owned && j >= owned) continue;
        const double r_star = r[i] * r[j] / (r[i] + r[j]);
        const double phi_j = s.work_function[static_cast<std::size_t>(std::clamp<int64_t>(phase[j], 1, kMaxPhases))];
        const ChargingPair pair{s.acceleration * s.eta * vacuum_permittivity / s.z_pp,
                                s.xi_pp * s.z_pp * coulomb_constant, phi_i - phi_j};
        t.dq = condenser_transfer(pair, pi * r_star * grown, q[i], r[i], q[j], r[j], false);  // seed eq. 5
        t.j = j;
        t.j_id = id[j];
        // A ghost's share to its owner (the pair is computed on this rank only).
        if (received && i >= owned) {
          received[i] -= t.dq;
          t.i_ghost = true;
        }
        if (received && j >= owned) {
          received[j] += t.dq;
          t.j_ghost = true;
        }
      } else {
        if (i >= owned) continue;
        const double phi_w = ev.wall >= 1 && ev.wall <= 6 ? s.face_work_function[static_cast<std::size_t>(ev.wall)]
                                                          : s.wall_work_function;
        const ChargingPair pair{s.acceleration * s.eta * vacuum_permittivity / s.z_pw,
                                s.xi_pw * s.z_pw * coulomb_constant, phi_i - phi_w};
        t.dq = condenser_transfer(pair, pi * r[i] * grown, q[i], r[i], 0.0, 0.0, true);  // seed eq. 6
        for (std::size_t a = 0; a < 3; ++a) t.point[a] = x[a][i] + r[i] * ev.normal[a];
      }
      pending_.push_back(t);
    }
  }

  void usr2_des(tfx_context* ctx) override {
    double* received = tfx_particle_column(ctx, kReceivedColumn);  // several ranks only
    if (pending_.empty() && !received) return;
    double* q = tfx_particle_column(ctx, kChargeColumn);
    const double* r = tfx_particle_column(ctx, "radius");
    if (!q || !r) {
      pending_.clear();
      return;
    }
    // Particles removed since the events (escapes, outlets: one rank only) shift the rows: by id.
    if (tfx_particle_count(ctx) != rows_at_events_) remap(ctx);
    const std::size_t owned = tfx_owned_particle_count(ctx);
    for (const Transfer& t : pending_) {
      // seed eq. 5: i gives dq to j; the pair's total is unchanged (a ghost's share went to its owner)
      if (t.i != kGone && !t.i_ghost) q[t.i] -= t.dq;
      if (t.wall == 0) {
        if (t.j != kGone && !t.j_ghost) q[t.j] += t.dq;
      } else if (t.i != kGone) {
        if (tfx_wall_charge_add(ctx, t.wall, t.point, t.dq) != TFX_OK) lost_pending_ += t.dq;  // seed eq. 6
      }
    }
    // What the other ranks' contacts gave the owned particles (the DEM's reverse message).
    if (received)
      for (std::size_t k = 0; k < owned; ++k)
        if (received[k] != 0.0) {
          q[k] += received[k];
          if (settings_.breakdown_field > 0.0) limit(q[k], r[k]);
          received[k] = 0.0;
        }
    if (settings_.breakdown_field > 0.0)
      for (const Transfer& t : pending_) {
        if (t.i != kGone && t.i < owned) limit(q[t.i], r[t.i]);
        if (t.wall == 0 && t.j != kGone && t.j < owned) limit(q[t.j], r[t.j]);
      }
    pending_.clear();
  }

  std::vector<double> checkpoint() const override { return {discharged_, lost_to_unknown_walls_}; }
  bool restore(tfx_context* ctx, std::span<const double> state) override {
    if (state.empty()) return true;  // written before tribocharging was on: nothing discharged yet
    if (state.size() != 2) {
      tfx_fail(ctx, "the restart file's tribocharging state has an unexpected size (another TriboFIX version?)");
      return false;
    }
    discharged_ = state[0];
    lost_to_unknown_walls_ = state[1];
    return true;
  }

 private:
  // Gas breakdown (optional): the surface field q/(4 pi eps0 r^2) is held at the limit; what is
  // cut off goes to the gas and is counted.
  void limit(double& q, double r) {
    if (settings_.breakdown_field <= 0.0) return;
    const double q_max = 4.0 * pi * vacuum_permittivity * r * r * settings_.breakdown_field;
    const double clipped = std::clamp(q, -q_max, q_max);
    discharged_pending_ += q - clipped;
    q = clipped;
  }
  // The counters are the same on every rank after each publish (the sums of every rank's share),
  // which is what a checkpoint (rank 0's) writes.
  void publish(tfx_context* ctx) {
    double pending[2] = {discharged_pending_, lost_pending_};
    tfx_allreduce_sum(ctx, pending, 2);  // COLLECTIVE; a no-op on one rank
    discharged_ += pending[0];
    lost_to_unknown_walls_ += pending[1];
    discharged_pending_ = lost_pending_ = 0.0;
    publish_charge_monitors(ctx);
    tfx_monitor_set(ctx, "charge_discharged_total", discharged_);
  }
  // The rows of the pending transfers after particles were removed: looked up by id.
  void remap(tfx_context* ctx) {
    const int64_t* id = tfx_particle_ids(ctx);
    const std::size_t n = tfx_particle_count(ctx);
    std::unordered_map<int64_t, std::size_t> row;
    row.reserve(2 * n);
    for (std::size_t k = 0; k < n; ++k) row.emplace(id[k], k);
    const auto find = [&](int64_t wanted) {
      const auto it = row.find(wanted);
      return it == row.end() ? kGone : it->second;
    };
    for (Transfer& t : pending_) {
      t.i = find(t.i_id);
      if (t.wall == 0) t.j = find(t.j_id);
    }
  }

  static constexpr std::size_t kGone = static_cast<std::size_t>(-1);
  struct Transfer {
    std::size_t i = 0, j = 0;
    int64_t i_id = 0, j_id = 0;
    int wall = 0;
    bool i_ghost = false, j_ghost = false;  // the share was sent to the owner (charge_received)
    double dq = 0.0;  // C, from i to j (or to the wall)
    double point[3] = {0.0, 0.0, 0.0};
  };
  std::vector<Transfer> pending_;  // this substep's, applied in usr2_des
  std::size_t rows_at_events_ = 0;
  double discharged_pending_ = 0.0, lost_pending_ = 0.0;  // since the last publish (this rank's)

  Settings settings_;
  double discharged_ = 0.0;             // C, removed by the breakdown limit since the start
  double lost_to_unknown_walls_ = 0.0;  // C, given to walls without charge cells (should stay 0)
};

bool selected(const tfx_context* ctx) { return logical_keyword(ctx, "DES_TRIBOCHARGING"); }

std::unique_ptr<usr::Module> create(tfx_context* ctx) {
  if (tfx_particle_add_column(ctx, kChargeColumn, 0.0) != TFX_OK) {
    tfx_fail(ctx, "DES_TRIBOCHARGING needs DEM particles (SOLIDS_MODEL(1) = 'DEM')");
    return nullptr;
  }
  tfx_particle_refresh_column(ctx, kChargeColumn);  // partners read it: the ghosts follow their owners
  // Several ranks: the ghost partners' shares of a substep's transfers, sent to their owners
  // (with DES_CROSS_RANK_PAIRS = 'TWICE' both ranks see the contact and apply their own share).
  const bool once = tfx_rank_count(ctx) > 1 && string_keyword(ctx, "DES_CROSS_RANK_PAIRS") != "TWICE";
  if (once && (tfx_particle_add_column(ctx, kReceivedColumn, 0.0) != TFX_OK ||
               tfx_particle_reverse_column(ctx, kReceivedColumn) != TFX_OK)) {
    tfx_fail(ctx, "DES_TRIBOCHARGING: could not add the charge_received column for several ranks");
    return nullptr;
  }
  declare_charge_monitors(ctx);
  tfx_monitor_add(ctx, "charge_discharged_total");
  return std::make_unique<TriboCharging>(read_settings(ctx));
}

void validate(tfx_context* ctx) {
  char message[300];
  const int phases = solids_phase_count(ctx);
  for (int m = 1; m <= phases; ++m)
    if (!real_keyword(ctx, "DES_TC_WORK_FUNCTION", m)) {
      std::snprintf(message, sizeof message,
                    "DES_TRIBOCHARGING = .T. needs the work function of solids phase %d: DES_TC_WORK_FUNCTION(%d), eV", m,
                    m);
      tfx_input_error(ctx, "DES_TC_WORK_FUNCTION", m, message);
    }
  bool every_face = true;
  for (int f = 1; f <= 6; ++f) every_face = every_face && real_keyword(ctx, "DES_TC_FACE_WORK_FUNCTION", f).has_value();
  if (!every_face && !real_keyword(ctx, "DES_TC_WALL_WORK_FUNCTION"))
    tfx_input_error(ctx, "DES_TC_WALL_WORK_FUNCTION", 0,
                    "DES_TRIBOCHARGING = .T. needs the walls' work function (eV): DES_TC_WALL_WORK_FUNCTION, or "
                    "DES_TC_FACE_WORK_FUNCTION(1:6) for every box face");
  std::string solids_model(32, '\0');
  if (tfx_keyword_string(ctx, "SOLIDS_MODEL", 1, 0, 0, solids_model.data(), solids_model.size()) != TFX_OK ||
      std::string(solids_model.c_str()) != "DEM")
    tfx_input_error(ctx, "DES_TRIBOCHARGING", 0, "tribocharging needs DEM particles: set SOLIDS_MODEL(1) = 'DEM'");
}

}  // namespace

const usr::ModuleEntry& tribocharging_module_entry() {
  static const usr::ModuleEntry entry{
      .name = "TRIBOCHARGING",
      .doc = "Condenser-model charge transfer at contacts (seed eqs. 5-6), implicit and charge-conserving",
      .keywords = tribocharging_keywords(),
      .selected = selected,
      .create = create,
      .validate = validate,
  };
  return entry;
}

}  // namespace tribofix::electrostatics

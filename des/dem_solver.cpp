#include "des/dem_solver.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "des/contact/contact_force.h"

namespace tribofix::des {

namespace {
constexpr std::size_t kBlock = 256;  // particles per block of the sweep: their data stays in L1/L2
}  // namespace

using contact::ContactGeometry;
using contact::Vec3;

std::string wall_spring_column(int axis, int component) {
  return std::string("wall_spring_") + "xyz"[axis] + "_" + std::to_string(component);
}
std::string wall_state_column(int axis) { return std::string("wall_max_overlap_") + "xyz"[axis]; }

DemSolver::DemSolver(ParticleStore particles, Domain domain, contact::ContactTable table, DemSettings settings)
    : particles_(std::move(particles)),
      domain_(std::move(domain)),
      table_(std::move(table)),
      settings_(settings),
      neighbors_(NeighborList::Settings{settings.skin, settings.neighbor_interval, settings.sort_interval}) {
  spring_payload_ = neighbors_.add_pair_payload(3, NeighborList::Orientation::Antisymmetric);
  state_payload_ = neighbors_.add_pair_payload(2);
  // One model for every phase pair (the deck has one DES_COLL_MODEL) lets the sweep inline it.
  const int phases = table_.phases();
  bool uniform = phases >= 1;
  for (int a = 1; a <= phases && uniform; ++a)
    for (int b = a; b <= phases && uniform; ++b) uniform = table_.pair(a, b).model == table_.pair(1, 1).model;
  if (uniform) kernel_ = table_.pair(1, 1).model == contact::ContactModel::Hertz ? Kernel::Hertz : Kernel::Lsd;
}

double DemSolver::kinetic_energy() const {
  const ParticleStore& p = particles_;
  const double *vx = p.real(Real::VX), *vy = p.real(Real::VY), *vz = p.real(Real::VZ);
  const double *wx = p.real(Real::WX), *wy = p.real(Real::WY), *wz = p.real(Real::WZ);
  const double *m = p.real(Real::Mass), *inv_i = p.real(Real::InverseInertia);
  double e = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    e += 0.5 * m[i] * (vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i]) +
         0.5 / inv_i[i] * (wx[i] * wx[i] + wy[i] * wy[i] + wz[i] * wz[i]);
  return e;
}

void DemSolver::prepare(bool restored) {
  for (int axis = 0; axis < 3; ++axis) {
    wall_spring_col_[static_cast<std::size_t>(axis)] = particles_.add_column(wall_spring_column(axis, 0));
    particles_.add_column(wall_spring_column(axis, 1));
    particles_.add_column(wall_spring_column(axis, 2));
    wall_state_col_[static_cast<std::size_t>(axis)] = particles_.add_column(wall_state_column(axis));
  }
  add_integrator_columns(particles_, settings_.integrator);
  // A restart stores the AB2 accelerations: a restored run is past its first step.
  first_ab2_step_ = true;
  if (settings_.integrator == Integrator::AdamsBashforth) {
    const double* ax = particles_.column(*particles_.find_column("ab2_ax"));
    const double* ay = particles_.column(*particles_.find_column("ab2_ay"));
    for (std::size_t i = 0; i < particles_.size() && first_ab2_step_; ++i)
      if (ax[i] != 0.0 || ay[i] != 0.0) first_ab2_step_ = false;
  }
  escape_flags_.reserve(particles_.size());
  events_.reserve(particles_.size() * 4);
  neighbors_.build(particles_, domain_.search_box());
  refresh_list_cache();
  prepared_ = true;
  if (settings_.integrator == Integrator::VelocityVerlet && !restored) {
    // The first kick needs forces: evaluate them once without advancing springs (dt = 0), and
    // forget the contact states so that the first substep reports initial contacts as begun.
    compute_forces(0.0, false);
    double* state = neighbors_.payload(state_payload_);
    std::fill_n(state, 2 * neighbors_.pair_count(), 0.0);
    for (std::size_t col : wall_state_col_) std::fill_n(particles_.column(col), particles_.size(), 0.0);
  }
}

void DemSolver::rebuild_neighbors() {
  // A restarted run builds (and sorts) its list from the restored particles: do the same here.
  neighbors_.request_sort();
  neighbors_.build(particles_, domain_.search_box());
}

std::vector<std::string> DemSolver::take_warnings() {
  std::vector<std::string> out;
  out.swap(warnings_);
  return out;
}

std::vector<std::string> DemSolver::take_notes() {
  std::vector<std::string> out;
  out.swap(notes_);
  return out;
}

namespace {

struct View {
  double *x, *y, *z, *vx, *vy, *vz, *wx, *wy, *wz, *fx, *fy, *fz, *tx, *ty, *tz, *r, *m;
  const std::int64_t *id, *phase;
  explicit View(ParticleStore& p)
      : x(p.real(Real::X)), y(p.real(Real::Y)), z(p.real(Real::Z)), vx(p.real(Real::VX)), vy(p.real(Real::VY)),
        vz(p.real(Real::VZ)), wx(p.real(Real::WX)), wy(p.real(Real::WY)), wz(p.real(Real::WZ)),
        fx(p.real(Real::FX)), fy(p.real(Real::FY)), fz(p.real(Real::FZ)), tx(p.real(Real::TX)),
        ty(p.real(Real::TY)), tz(p.real(Real::TZ)), r(p.real(Real::Radius)), m(p.real(Real::Mass)),
        id(p.integer(Int::Id)), phase(p.integer(Int::Phase)) {}
  Vec3 pos(std::size_t i) const { return {x[i], y[i], z[i]}; }
  Vec3 vel(std::size_t i) const { return {vx[i], vy[i], vz[i]}; }
  Vec3 omega(std::size_t i) const { return {wx[i], wy[i], wz[i]}; }
  void add_force(std::size_t i, const Vec3& f) {
    fx[i] += f.x;
    fy[i] += f.y;
    fz[i] += f.z;
  }
  void add_torque(std::size_t i, const Vec3& t) {
    tx[i] += t.x;
    ty[i] += t.y;
    tz[i] += t.z;
  }
};

tfx_contact_event make_event(int kind, int wall, std::int64_t i_id, std::int64_t j_id, std::size_t i, std::size_t j,
                             double overlap, double max_overlap, const Vec3& n, const Vec3& v,
                             double previous_max_overlap) {
  tfx_contact_event e{};
  e.kind = kind;
  e.wall = wall;
  e.i_id = i_id;
  e.j_id = j_id;
  e.i = i;
  e.j = j;
  e.overlap = overlap;
  e.max_overlap = max_overlap;
  e.normal[0] = n.x;
  e.normal[1] = n.y;
  e.normal[2] = n.z;
  e.relative_velocity[0] = v.x;
  e.relative_velocity[1] = v.y;
  e.relative_velocity[2] = v.z;
  e.previous_max_overlap = previous_max_overlap;
  return e;
}

}  // namespace

// ---- the list-derived arrays of the sweep ----

void DemSolver::refresh_list_cache() {
  const auto offsets = neighbors_.offsets();
  const auto partners = neighbors_.partners();
  const std::size_t pairs = neighbors_.pair_count();
  const std::size_t n = offsets.empty() ? 0 : offsets.size() - 1;
  if (cached_builds_ != neighbors_.stats().builds) {
    slot_row_.resize(pairs);
    for (std::size_t i = 0; i < n; ++i)
      for (std::uint32_t s = offsets[i]; s < offsets[i + 1]; ++s) slot_row_[s] = static_cast<std::uint32_t>(i);
    // Rows list their partners in increasing index, so a row's last partner is its farthest.
    block_reach_.clear();
    std::size_t widest = 1;
    for (std::size_t b0 = 0; b0 < n; b0 += kBlock) {
      const std::size_t b1 = std::min(n, b0 + kBlock);
      std::size_t reach = b1;
      for (std::size_t i = b0; i < b1; ++i)
        if (offsets[i + 1] > offsets[i]) reach = std::max<std::size_t>(reach, partners[offsets[i + 1] - 1] + 1);
      block_reach_.push_back(static_cast<std::uint32_t>(reach));
      widest = std::max<std::size_t>(widest, offsets[b1] - offsets[b0]);
    }
    hits_.resize(widest);
    cached_builds_ = neighbors_.stats().builds;
  }
  // Every advance: the state payload may have been written from outside (restart, prepare).
  const double* state = neighbors_.payload(state_payload_);
  touched_.resize(pairs);
  for (std::size_t s = 0; s < pairs; ++s) touched_[s] = state[2 * s] != 0.0;
  wall_candidates();
}

// ---- particle pairs ----
//
// The half list is swept in blocks of kBlock particles (rows). Per block, a branch-free pass over
// its slots keeps the pairs that touch or touched at the last substep (~15 % in a dense bed), then
// those pairs get their contact law, in slot order: so forces accumulate in the same order as a
// plain row-by-row loop and the results are the same bits.
//
// Fused (no contact events, usr1_des idle): after its pairs, the block's walls, integration and a
// cheap escape/NaN test. Exact because row i holds only pairs (i, j > i): once the rows up to the
// end of the block are done, no later row touches the block's particles, so they can move, while
// still in cache, without a later force seeing the new state. The accumulators of a particle are
// zeroed just before the first block whose pairs reach it (block_reach_), instead of in a
// separate pass over all particles; they keep the substep's forces after it, as the integrators
// promise (velocity Verlet and restarts read them).
//
// With copy rows (several ranks, set_copy_rows): the rows [0, receiving) wait for the other
// ranks' reactions and are integrated after the exchange (finish_receiving); the exchange starts
// after the block that ends them, since only those rows pair with copies.

namespace {

// The test pass keeps slightly more than pair_geometry accepts (rounding of the two evaluations
// may differ when the compiler contracts one into FMAs): pair_geometry has the last word.
constexpr double kTestSlack = 1.0 + 1e-9;
constexpr std::size_t kPrefetch = 6;  // contacts ahead whose spring and state are prefetched

}  // namespace

template <DemSolver::Kernel K, bool Events, bool Fused>
void DemSolver::sweep(double dt, const PostForceUpdate* update, bool clear_after) {
  View p(particles_);
  const contact::PairContact* single_phase = table_.phases() == 1 ? &table_.pair(1, 1) : nullptr;
  const std::uint32_t* offsets = neighbors_.offsets().data();
  const std::uint32_t* partners = neighbors_.partners().data();
  const std::uint32_t* row = slot_row_.data();
  double* spring = neighbors_.payload(spring_payload_);
  double* state = neighbors_.payload(state_payload_);
  std::uint8_t* touched = touched_.data();
  std::uint32_t* hits = hits_.data();
  const std::size_t n = particles_.size();
  // Fused: the accumulators of [0, zeroed) are cleared for this substep (all of them when the
  // previous substep cleared them after use).
  std::size_t zeroed = forces_zero_ ? n : 0;
  std::size_t contacts = 0;
  double max_ratio = max_ratio_step_;  // in locals: the force stores could alias the members
  std::int64_t max_ids[2] = {max_ratio_ids_[0], max_ratio_ids_[1]};
  DesHooks* in_flight = nullptr;  // the pair force exchange, once started in this sweep
  for (std::size_t b0 = 0, block = 0; b0 < n; b0 += kBlock, ++block) {
    const std::size_t b1 = std::min(n, b0 + kBlock);
    if constexpr (Fused) {
      const std::size_t reach = block_reach_[block];
      if (reach > zeroed) {
        for (double* f : {p.fx, p.fy, p.fz, p.tx, p.ty, p.tz}) std::fill(f + zeroed, f + reach, 0.0);
        zeroed = reach;
      }
    }
    const std::uint32_t s0 = offsets[b0], s1 = offsets[b1];
    std::size_t found = 0;
    for (std::uint32_t s = s0; s < s1; ++s) {
      const std::size_t i = row[s], j = partners[s];
      const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], dz = p.z[j] - p.z[i];
      const double reach = p.r[i] + p.r[j];
      const bool near = dx * dx + dy * dy + dz * dz < reach * reach * kTestSlack;
      hits[found] = s;  // kept when found moves on: no branch on the (unpredictable) test
      found += static_cast<std::size_t>(near | (touched[s] != 0));
    }
    for (std::size_t k = 0; k < found; ++k) {
      // The springs and states of the kept slots are sparse in their arrays (~1 slot in 7): a
      // hardware prefetcher does not follow, so ask a few contacts ahead.
      if (k + kPrefetch < found) {
        const std::size_t ahead = hits[k + kPrefetch];
        __builtin_prefetch(state + 2 * ahead, 1);
        __builtin_prefetch(spring + 3 * ahead, 1);
        __builtin_prefetch(spring + 3 * ahead + 2, 1);
      }
      const std::uint32_t slot = hits[k];
      const std::size_t i = row[slot], j = partners[slot];
      const double ri = p.r[i];
      double* st = state + 2 * static_cast<std::size_t>(slot);
      double* sp = spring + 3 * static_cast<std::size_t>(slot);
      ContactGeometry g;
      if (!contact::pair_geometry(ri, p.r[j], p.pos(j) - p.pos(i), g)) {
        if (touched[slot]) {  // the contact ended: its history goes with it
          if constexpr (Events)
            events_.push_back(
                make_event(TFX_CONTACT_END, 0, p.id[i], p.id[j], i, j, 0.0, st[1], Vec3{}, Vec3{}, st[1]));
          st[0] = 0.0;
          st[1] = 0.0;
          sp[0] = sp[1] = sp[2] = 0.0;
          touched[slot] = 0;
        }
        continue;
      }
      const Vec3 wi = p.omega(i), wj = p.omega(j);
      const Vec3 vc = contact::contact_velocity(g, p.vel(i), p.vel(j), wi, wj);
      const double m_eff = p.m[i] * p.m[j] / (p.m[i] + p.m[j]);
      const auto& params =
          single_phase ? *single_phase : table_.pair(static_cast<int>(p.phase[i]), static_cast<int>(p.phase[j]));
      contact::ContactForce cf;
      if constexpr (K == Kernel::Hertz)
        cf = contact::contact_force_model<contact::ContactModel::Hertz>(params, g, m_eff, vc, wi, wj, dt, sp);
      else if constexpr (K == Kernel::Lsd)
        cf = contact::contact_force_model<contact::ContactModel::LinearSpringDashpot>(params, g, m_eff, vc, wi, wj,
                                                                                      dt, sp);
      else
        cf = contact::contact_force(params, g, m_eff, vc, wi, wj, dt, sp);
      p.add_force(i, cf.force);
      p.add_force(j, -cf.force);
      p.add_torque(i, cf.torque_i);
      p.add_torque(j, cf.torque_j);
      ++contacts;
      // The division only for a candidate maximum (the multiplied test is slightly wider).
      const double smaller = std::min(ri, p.r[j]);
      if (g.overlap >= max_ratio * smaller * (1.0 - 1e-12)) {
        const double ratio = g.overlap / smaller;
        if (ratio > max_ratio) {
          max_ratio = ratio;
          max_ids[0] = p.id[i];
          max_ids[1] = p.id[j];
        }
      }
      const bool began = st[0] == 0.0;
      const double previous_max = st[1];
      st[0] = 1.0;
      st[1] = std::max(st[1], g.overlap);
      touched[slot] = 1;
      if constexpr (Events)
        events_.push_back(make_event(began ? TFX_CONTACT_BEGIN : TFX_CONTACT_ONGOING, 0, p.id[i], p.id[j], i, j,
                                     g.overlap, st[1], g.n, vc, previous_max));
    }
    if constexpr (Fused) {
      max_ratio_step_ = max_ratio;  // the walls of the block compare against the pairs' maximum
      max_ratio_ids_[0] = max_ids[0];
      max_ratio_ids_[1] = max_ids[1];
      wall_forces(b0, std::max(b0, std::min(b1, copy_rows_)), dt, false);  // a copy's walls are its owner's
      max_ratio = max_ratio_step_;
      max_ids[0] = max_ratio_ids_[0];
      max_ids[1] = max_ratio_ids_[1];
      // Rows before receiving_rows_ wait for the reactions of other ranks (finish_receiving);
      // copies are not integrated.
      const std::size_t first = std::max(b0, std::min(b1, receiving_rows_));
      const std::size_t last = std::max(first, std::min(b1, copy_rows_));
      if (clear_after)
        update->apply_and_clear(first, last);
      else
        update->apply(first, last);
      block_ok_ = inside_and_finite(first, std::max(first, std::min(last, checked_rows_)), dt) && block_ok_;
      if (!block_displaced_) block_displaced_ = neighbors_.displaced_beyond_half_skin(particles_, first, last);
      if (exchange_due_ && b1 >= receiving_rows_) {
        // The pairs with copies are all in the rows before receiving_rows_: the copies'
        // accumulators are complete once those rows are done, except that rows beyond what the
        // sweep reached so far still hold the previous substep's values (none reached them yet).
        if (zeroed < n) {
          for (double* f : {p.fx, p.fy, p.fz, p.tx, p.ty, p.tz}) std::fill(f + zeroed, f + n, 0.0);
          zeroed = n;
        }
        exchange_due_->start_pair_force_exchange(false);
        in_flight = exchange_due_;
        exchange_due_ = nullptr;
      } else if (in_flight && block % 8 == 0) {
        in_flight->progress_pair_force_exchange();
      }
    }
  }
  max_ratio_step_ = max_ratio;
  max_ratio_ids_[0] = max_ids[0];
  max_ratio_ids_[1] = max_ids[1];
  stats_.contacts += contacts;
}

void DemSolver::finish_receiving(const PostForceUpdate& update, bool clear_after, double h) {
  const std::size_t n = particles_.size();
  const std::size_t e = std::min(receiving_rows_, n);  // rows [0, e)
  if (clear_after) {
    update.apply_and_clear(0, e);
    // The copies' accumulators were sent: zero them too, as the next substep expects.
    const std::size_t copies = std::min(copy_rows_, n);
    for (Real c : {Real::FX, Real::FY, Real::FZ, Real::TX, Real::TY, Real::TZ})
      std::fill(particles_.real(c) + copies, particles_.real(c) + n, 0.0);
  } else {
    update.apply(0, e);
  }
  block_ok_ = inside_and_finite(0, std::min(e, checked_rows_), h) && block_ok_;
  if (!block_displaced_) block_displaced_ = neighbors_.displaced_beyond_half_skin(particles_, 0, e);
}

void DemSolver::pair_sweep(double dt, bool events, const PostForceUpdate* update, bool clear_after) {
  switch (kernel_) {
    case Kernel::Hertz:
      if (update) return sweep<Kernel::Hertz, false, true>(dt, update, clear_after);
      if (events) return sweep<Kernel::Hertz, true, false>(dt, update, clear_after);
      return sweep<Kernel::Hertz, false, false>(dt, update, clear_after);
    case Kernel::Lsd:
      if (update) return sweep<Kernel::Lsd, false, true>(dt, update, clear_after);
      if (events) return sweep<Kernel::Lsd, true, false>(dt, update, clear_after);
      return sweep<Kernel::Lsd, false, false>(dt, update, clear_after);
    case Kernel::PerPair:
      if (update) return sweep<Kernel::PerPair, false, true>(dt, update, clear_after);
      if (events) return sweep<Kernel::PerPair, true, false>(dt, update, clear_after);
      return sweep<Kernel::PerPair, false, false>(dt, update, clear_after);
  }
}

// ---- walls ----
//
// Box faces, a plane per face; a particle can only touch the wall on its side of the box centre
// of each axis, which owns the axis's spring and state columns.

namespace {

struct AxisWalls {
  const Wall* lower = nullptr;  // inward > 0
  const Wall* upper = nullptr;
};

AxisWalls axis_walls(const Domain& domain, std::size_t axis) {
  AxisWalls w;
  for (const Wall& wall : domain.walls)
    if (static_cast<std::size_t>(wall.axis) == axis) (wall.inward > 0.0 ? w.lower : w.upper) = &wall;
  return w;
}

}  // namespace

// The particles that may touch a wall of each axis before the next neighbour rebuild: nearer
// than r + skin to one (a particle moves less than skin / 2 from where it was at the build,
// so it moves less than skin from where it is now), or with a wall contact on record. Redone
// after each build and at each advance; most particles of a bed are on no list.
void DemSolver::wall_candidates() {
  const View p(particles_);
  const std::size_t n = particles_.size();
  const double skin = settings_.skin;
  for (std::size_t a = 0; a < 3; ++a) {
    std::vector<std::uint32_t>& list = wall_candidates_[a];
    list.clear();
    const AxisWalls w = axis_walls(domain_, a);
    if (!w.lower && !w.upper) continue;
    constexpr double kFar = std::numeric_limits<double>::infinity();  // a missing wall
    const double* coord = a == 0 ? p.x : a == 1 ? p.y : p.z;
    const double* st = particles_.column(wall_state_col_[a]);
    for (std::size_t i = 0; i < n; ++i) {
      const double c = coord[i];
      const double below = w.lower ? w.lower->inward * (c - w.lower->position) : kFar;
      const double above = w.upper ? w.upper->inward * (c - w.upper->position) : kFar;
      // Negated tests keep NaN coordinates (the contact code decides about them).
      if (!(below >= p.r[i] + skin) || !(above >= p.r[i] + skin) || st[i] != 0.0)
        list.push_back(static_cast<std::uint32_t>(i));
    }
  }
}

// All wall contacts of the particles [begin, end): the whole range in the unfused step, one
// block at a time in the fused one (same per-particle order either way: pairs, then walls by
// axis). Only the candidates are visited: the others cannot touch and have no history.
void DemSolver::wall_forces(std::size_t begin, std::size_t end, double dt, bool events) {
  if (domain_.walls.empty()) return;
  View p(particles_);
  for (std::size_t a = 0; a < 3; ++a) {
    const auto [lower, upper] = axis_walls(domain_, a);
    if (!lower && !upper) continue;
    const double middle = 0.5 * (domain_.lo[a] + domain_.hi[a]);
    double* sx = particles_.column(wall_spring_col_[a]);
    double* sy = particles_.column(wall_spring_col_[a] + 1);
    double* sz = particles_.column(wall_spring_col_[a] + 2);
    double* st = particles_.column(wall_state_col_[a]);
    const double* coord = a == 0 ? p.x : a == 1 ? p.y : p.z;
    const std::vector<std::uint32_t>& list = wall_candidates_[a];
    const auto first = std::lower_bound(list.begin(), list.end(), begin);
    const auto last = std::lower_bound(first, list.end(), end);
    for (auto it = first; it != last; ++it) {
      const std::size_t i = *it;
      const Wall* wall = coord[i] < middle ? lower : upper;
      ContactGeometry g;
      Vec3 to_wall{};
      bool touching = false;
      if (wall) (a == 0 ? to_wall.x : a == 1 ? to_wall.y : to_wall.z) = -wall->inward;
      // Over a hole of the face (an outlet) or an open part of it, the particle feels no wall.
      if (wall && wall->covers(p.x[i], p.y[i], p.z[i]))
        touching = contact::wall_geometry(p.r[i], to_wall, wall->inward * (coord[i] - wall->position), g);
      if (!touching) {
        if (st[i] != 0.0) {  // the contact ended (or the particle crossed to the other side)
          if (events && wall)
            events_.push_back(make_event(TFX_CONTACT_END, wall->number, p.id[i], -wall->number, i, 0, 0.0, st[i],
                                         to_wall, Vec3{}, st[i]));
          st[i] = 0.0;
          sx[i] = sy[i] = sz[i] = 0.0;
        }
        continue;
      }
      const Vec3 wi = p.omega(i);
      const Vec3 vc = contact::contact_velocity(g, p.vel(i), Vec3{}, wi, Vec3{});
      double spring[3] = {sx[i], sy[i], sz[i]};
      const auto& params = table_.wall(static_cast<int>(p.phase[i]));
      const contact::ContactForce cf = contact::contact_force(params, g, p.m[i], vc, wi, Vec3{}, dt, spring);
      sx[i] = spring[0];
      sy[i] = spring[1];
      sz[i] = spring[2];
      p.add_force(i, cf.force);
      p.add_torque(i, cf.torque_i);
      ++stats_.contacts;
      const double ratio = g.overlap / p.r[i];
      if (ratio > max_ratio_step_) {
        max_ratio_step_ = ratio;
        max_ratio_ids_[0] = p.id[i];
        max_ratio_ids_[1] = -wall->number;
      }
      const bool began = st[i] == 0.0;
      const double previous_max = st[i];
      st[i] = std::max(st[i], g.overlap);
      if (events)
        events_.push_back(make_event(began ? TFX_CONTACT_BEGIN : TFX_CONTACT_ONGOING, wall->number, p.id[i],
                                     -wall->number, i, 0, g.overlap, st[i], g.n, vc, previous_max));
    }
  }
}

void DemSolver::compute_forces(double dt, bool deliver_events) {
  const std::size_t n = particles_.size();
  for (Real c : {Real::FX, Real::FY, Real::FZ, Real::TX, Real::TY, Real::TZ}) std::fill_n(particles_.real(c), n, 0.0);
  stats_.contacts = 0;
  events_.clear();
  pair_sweep(dt, deliver_events, nullptr, false);
  forces_zero_ = false;
  wall_forces(0, std::min(n, copy_rows_), dt, deliver_events);  // a copy's walls are its owner's
}

// True when every particle of [begin, end) is inside the box with a finite position and velocity
// and moved at most substep_move_limit of its radius in the substep h: branch-free, so that it
// vectorises; check_particles() does the detailed work when it is false.
bool DemSolver::inside_and_finite(std::size_t begin, std::size_t end, double h) const {
  const ParticleStore& s = particles_;
  const double *x = s.real(Real::X), *y = s.real(Real::Y), *z = s.real(Real::Z);
  const double *vx = s.real(Real::VX), *vy = s.real(Real::VY), *vz = s.real(Real::VZ), *r = s.real(Real::Radius);
  const double x0 = domain_.lo[0], y0 = domain_.lo[1], z0 = domain_.lo[2];
  const double x1 = domain_.hi[0], y1 = domain_.hi[1], z1 = domain_.hi[2];
  // |v| h <= limit r, as |v|^2 <= (reach r)^2 (h = 0: nothing moved; an infinite limit: none).
  const double reach = h > 0.0 ? settings_.substep_move_limit / h : std::numeric_limits<double>::infinity();
  const double reach2 = reach * reach;
  // A count in a double of the failed tests, summed within the particle and then added once
  // (no bools, no branch, one reduction): the form GCC vectorises without -ffast-math.
  // v - v is 0 for finite v, NaN for NaN and infinities; NaN fails every comparison.
  double failed = 0.0;
  for (std::size_t i = begin; i < end; ++i) {
    const double v2 = vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i];
    const double here = (x[i] >= x0 ? 0.0 : 1.0) + (x[i] <= x1 ? 0.0 : 1.0) + (y[i] >= y0 ? 0.0 : 1.0) +
                        (y[i] <= y1 ? 0.0 : 1.0) + (z[i] >= z0 ? 0.0 : 1.0) + (z[i] <= z1 ? 0.0 : 1.0) +
                        (x[i] - x[i] == 0.0 ? 0.0 : 1.0) + (y[i] - y[i] == 0.0 ? 0.0 : 1.0) +
                        (z[i] - z[i] == 0.0 ? 0.0 : 1.0) + (vx[i] - vx[i] == 0.0 ? 0.0 : 1.0) +
                        (vy[i] - vy[i] == 0.0 ? 0.0 : 1.0) + (vz[i] - vz[i] == 0.0 ? 0.0 : 1.0) +
                        (v2 <= reach2 * r[i] * r[i] ? 0.0 : 1.0);
    failed += here;
  }
  return failed == 0.0;
}

bool DemSolver::check_particles(double time, double h) {
  const std::size_t rows = particles_.size();
  const std::size_t n = std::min(rows, checked_rows_);  // set_checked_rows: the rows beyond are copies
  if (inside_and_finite(0, n, h)) return true;  // the usual case, without the per-particle branches
  View p(particles_);
  std::size_t escaped = 0, outflowed = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(p.x[i]) || !std::isfinite(p.y[i]) || !std::isfinite(p.z[i]) || !std::isfinite(p.vx[i]) ||
        !std::isfinite(p.vy[i]) || !std::isfinite(p.vz[i])) {
      char buffer[320];
      std::snprintf(buffer, sizeof buffer,
                    "particle %lld has a non-finite position or velocity at t = %.6E s: the DEM time step "
                    "DTSOLID = %.3E s is too large for the contact stiffness (collision time %.3E s) or the "
                    "initial particles overlap; the last output and restart are kept",
                    static_cast<long long>(p.id[i]), time, settings_.dtsolid, settings_.collision_time);
      failure_ = buffer;
      return false;
    }
    if (domain_.contains(p.x[i], p.y[i], p.z[i])) {
      // Moving more than substep_move_limit (a run: DES_OVERLAP_ABORT) of its radius per substep,
      // a particle can step over a contact (pass through a particle or a wall unseen) or land
      // deeper in one than the overlap check allows: stop now, before it happens, with what to
      // change. (One that already left the box is an escape or an outflow below.)
      const double speed = std::sqrt(p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
      if (speed * h > settings_.substep_move_limit * p.r[i]) {
        char buffer[720];
        std::snprintf(buffer, sizeof buffer,
                      "particle %lld moves %.1f%% of its radius per DEM substep (%.3E m/s over %.3E s) at t = %.6E s, "
                      "above the %.0f%% at which the run stops (DES_OVERLAP_ABORT): it could step over a contact "
                      "(pass through a particle or a wall) or land in one deeper than that; recommended DTSOLID <= "
                      "%.3E s for this speed (5%% of the radius per substep; now %.3E s): a stiffer contact (KN / "
                      "E_YOUNG, DTSOLID follows the collision time) or a smaller DTSOLID, or less of what drives the "
                      "particle (gas, electrostatic or user forces)",
                      static_cast<long long>(p.id[i]), 100.0 * speed * h / p.r[i], speed, h, time,
                      100.0 * settings_.substep_move_limit, 0.05 * p.r[i] / speed, settings_.dtsolid);
        failure_ = buffer;
        return false;
      }
      continue;
    }
    if (escaped + outflowed == 0) escape_flags_.assign(rows, 0);  // only when something left: that is rare
    escape_flags_[i] = 1;
    // Through an outlet it is an outflow (MFIX des/mass_outflow_dem.f deletes it), not a problem.
    std::size_t k = 0;
    while (k < domain_.outlets.size() && !domain_.outlets[k].passed(p.x[i], p.y[i], p.z[i])) ++k;
    if (k < domain_.outlets.size()) {
      ++outflowed;
      ++outflows_this_advance_[k];
      ++stats_.outflows_by_outlet[k];
      stats_.outflow_mass += p.m[i];
      continue;
    }
    stats_.escaped_mass += p.m[i];
    if (++escaped <= 3) {
      char buffer[200];
      std::snprintf(buffer, sizeof buffer, "particle %lld left the domain at t = %.6E s (x, y, z = %.4E, %.4E, %.4E)",
                    static_cast<long long>(p.id[i]), time, p.x[i], p.y[i], p.z[i]);
      warnings_.emplace_back(buffer);
    }
  }
  if (escaped + outflowed > 0) {
    particles_.remove_flagged(escape_flags_);
    stats_.escapes += static_cast<long>(escaped);
    stats_.outflows += static_cast<long>(outflowed);
    if (escaped > 3) warnings_.push_back(std::to_string(escaped) + " particles left the domain in this substep");
    neighbors_.build(particles_, domain_.search_box());
  }
  return true;
}

// What to change when an overlap is too large. When DTSOLID is already at most the
// recommended collision time / 50, a smaller one does not help (an LSD contact reaches
// v sqrt(m*/k_n) whatever the step): the contact is too soft for the impact speed.
std::string DemSolver::overlap_remedy() const {
  const double recommended = settings_.collision_time / 50.0;
  char buffer[300];
  if (settings_.dtsolid <= recommended * (1.0 + 1e-9))
    std::snprintf(buffer, sizeof buffer,
                  "DTSOLID = %.3E s is already the recommended DTSOLID <= collision time / 50 = %.3E s, so the "
                  "contact is too soft for these impact speeds: stiffer KN / E_YOUNG, or slower impacts",
                  settings_.dtsolid, recommended);
  else
    std::snprintf(buffer, sizeof buffer,
                  "DTSOLID = %.3E s is too large or the contact too soft for these impact speeds (collision time "
                  "%.3E s; recommended DTSOLID <= %.3E s, or stiffer KN / E_YOUNG)",
                  settings_.dtsolid, settings_.collision_time, recommended);
  return buffer;
}

std::string DemSolver::overlap_abort_message() const {
  char buffer[200];
  std::snprintf(buffer, sizeof buffer,
                "overlap of particle %lld with %s%lld reached %.1f%% of the radius, above the %.0f%% at which the "
                "run stops (DES_OVERLAP_ABORT): ",
                static_cast<long long>(max_ratio_ids_[0]), max_ratio_ids_[1] < 0 ? "wall " : "particle ",
                static_cast<long long>(max_ratio_ids_[1] < 0 ? -max_ratio_ids_[1] : max_ratio_ids_[1]),
                100.0 * max_ratio_step_, 100.0 * settings_.overlap_abort);
  return buffer + overlap_remedy();
}

bool DemSolver::advance(double t, double dt, const std::array<double, 3>& gravity, DesHooks& hooks) {
  if (!prepared_) prepare(false);
  max_ratio_step_ = 0.0;
  outflows_this_advance_.assign(domain_.outlets.size(), 0);
  stats_.outflows_by_outlet.resize(domain_.outlets.size(), 0);
  const long substeps = std::max(1L, static_cast<long>(std::ceil(dt / settings_.dtsolid * (1.0 - 1e-12))));
  const bool events = hooks.wants_contact_events();
  if (!hooks.call(DesCallPoint::Usr0, t, settings_.dtsolid)) return false;
  // Without events and with an idle usr1_des nothing looks at the particles between the forces
  // and the integration: integrate inside the sweep (see sweep()).
  const bool fused = !events && !hooks.acts_at(DesCallPoint::Usr1);
  // The fused sweep also answers the next substep's displacement question while each block is
  // in cache, when nothing moves the particles between the sweep and the next neighbour update.
  const bool reuse_displacement =
      fused && settings_.integrator != Integrator::VelocityVerlet && !hooks.acts_at(DesCallPoint::Usr2);
  // Forces are kept after the last substep (outputs, restarts), when usr2_des reads them and
  // when the next substep needs them (velocity Verlet); else the fused sweep zeroes them in cache.
  const bool clear_forces = fused && settings_.integrator != Integrator::VelocityVerlet &&
                            !hooks.reads_forces_after_substep();
  const bool external_rebuilds = hooks.rebuilds_neighbors();
  bool displacement_known = false;  // block_displaced_ holds the answer for the current positions
  forces_zero_ = false;             // the caller may have written forces since the last advance
  refresh_list_cache();
  double time = t;
  for (long s = 0; s < substeps; ++s) {
    // The last substep is shortened so that the DEM lands exactly on t + dt (MFIX).
    const double h = s + 1 == substeps ? (t + dt) - time : settings_.dtsolid;
    // Positions move before the neighbour check in velocity Verlet, after the forces otherwise:
    // either way the list is checked at the positions the forces are computed at.
    if (settings_.integrator == Integrator::VelocityVerlet) verlet_kick_drift(particles_, h, gravity);
    if (external_rebuilds)
      neighbors_.update(particles_, domain_.search_box(), stats_.substeps, false);
    else if (displacement_known)
      neighbors_.update(particles_, domain_.search_box(), stats_.substeps, block_displaced_);
    else
      neighbors_.update(particles_, domain_.search_box(), stats_.substeps);
    if (neighbors_.stats().builds != cached_builds_) refresh_list_cache();
    if (fused) {
      stats_.contacts = 0;
      events_.clear();
      block_ok_ = true;
      // Preset to true when the answer is not used (something moves particles at usr2_des, or
      // the caller rebuilds the list): the sweep then skips the per-block test.
      block_displaced_ = !reuse_displacement;
      const PostForceUpdate update(particles_, settings_.integrator, h, gravity, first_ab2_step_);
      const bool clear = clear_forces && s + 1 < substeps;
      exchange_due_ = has_copy_rows() ? &hooks : nullptr;
      pair_sweep(h, false, &update, clear);
      if (has_copy_rows()) {
        if (exchange_due_) hooks.start_pair_force_exchange(false);  // no block reached it (no rows)
        exchange_due_ = nullptr;
        if (!hooks.finish_pair_force_exchange()) return false;
        finish_receiving(update, clear, h);
      }
      forces_zero_ = clear;
      if (!hooks.call(DesCallPoint::Usr1, time, h)) return false;
    } else {
      compute_forces(h, events);
      const bool delivered = !events || events_.empty() || hooks.contact_events(events_);
      if (has_copy_rows()) {
        // A rank whose events failed still takes part, so that its peers stop with it.
        hooks.start_pair_force_exchange(!delivered);
        if (delivered) hooks.while_pair_forces_travel();
        if (!hooks.finish_pair_force_exchange()) return false;
      }
      if (!delivered) return false;
      if (!hooks.call(DesCallPoint::Usr1, time, h)) return false;
      PostForceUpdate(particles_, settings_.integrator, h, gravity, first_ab2_step_)
          .apply(0, std::min(particles_.size(), copy_rows_));  // copies: their owners integrate them
    }
    first_ab2_step_ = false;
    time += h;
    ++stats_.substeps;
    if (!(fused && block_ok_) && !check_particles(time, h)) return false;
    displacement_known = reuse_displacement && block_ok_;  // else particles may have been removed
    // The overlap limit every substep (one compare): checked only at the end of the fluid step,
    // a pair or a wall contact could go on deepening for the rest of it, up to a centre through
    // the wall (removed as an escape) before the stop (issue 8 item 3).
    if (max_ratio_step_ > settings_.overlap_abort) {
      stats_.max_overlap_ratio = max_ratio_step_;
      failure_ = overlap_abort_message();
      return false;
    }
    const long builds_before_usr2 = neighbors_.stats().builds;
    const std::size_t rows_before_usr2 = particles_.size();
    if (!hooks.call(DesCallPoint::Usr2, time, h)) return false;
    // A hook that rebuilt the list (the parallel DEM's migration) may have brought rows whose
    // accumulators were not cleared.
    if (neighbors_.stats().builds != builds_before_usr2 || particles_.size() != rows_before_usr2) forces_zero_ = false;
  }
  stats_.max_overlap_ratio = max_ratio_step_;
  // One note per outlet and fluid step, not per particle: a discharging hopper is normal.
  for (std::size_t k = 0; k < domain_.outlets.size(); ++k)
    if (outflows_this_advance_[k] > 0) {
      const Outlet& o = domain_.outlets[k];
      char buffer[200];
      std::snprintf(buffer, sizeof buffer, "%ld particle(s) left through outlet BC %d (%s, wall %d) up to t = %.6E s; "
                    "%ld since the start", outflows_this_advance_[k], o.bc, o.type.c_str(), o.wall_number, time,
                    stats_.outflows_by_outlet[k]);
      notes_.emplace_back(buffer);
    }
  if (max_ratio_step_ > settings_.overlap_warn) {
    char buffer[200];
    std::snprintf(buffer, sizeof buffer, "overlap reached %.1f%% of the radius (particle %lld, %s%lld), above "
                  "DES_OVERLAP_WARN = %.0f%%: ",
                  100.0 * max_ratio_step_, static_cast<long long>(max_ratio_ids_[0]),
                  max_ratio_ids_[1] < 0 ? "wall " : "particle ",
                  static_cast<long long>(max_ratio_ids_[1] < 0 ? -max_ratio_ids_[1] : max_ratio_ids_[1]),
                  100.0 * settings_.overlap_warn);
    warnings_.emplace_back(buffer + overlap_remedy());
  }
  return hooks.call(DesCallPoint::Usr3, time, settings_.dtsolid);
}

}  // namespace tribofix::des

#include "des/dem_solver.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "des/contact/contact_force.h"

namespace tribofix::des {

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
      neighbors_(NeighborList::Settings{settings.skin, settings.neighbor_interval, 20}) {
  spring_payload_ = neighbors_.add_pair_payload(3);
  state_payload_ = neighbors_.add_pair_payload(2);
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

void DemSolver::pair_forces(double dt, bool events) {
  View p(particles_);
  const contact::PairContact* single_phase = table_.phases() == 1 ? &table_.pair(1, 1) : nullptr;
  const auto offsets = neighbors_.offsets();
  const auto partners = neighbors_.partners();
  double* spring = neighbors_.payload(spring_payload_);
  double* state = neighbors_.payload(state_payload_);
  const std::size_t n = particles_.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 xi = p.pos(i);
    const double ri = p.r[i];
    for (std::uint32_t slot = offsets[i]; slot < offsets[i + 1]; ++slot) {
      const std::size_t j = partners[slot];
      ContactGeometry g;
      double* st = state + 2 * static_cast<std::size_t>(slot);
      if (!contact::pair_geometry(ri, p.r[j], p.pos(j) - xi, g)) {
        if (st[0] != 0.0) {  // the contact ended: its history goes with it
          if (events)
            events_.push_back(
                make_event(TFX_CONTACT_END, 0, p.id[i], p.id[j], i, j, 0.0, st[1], Vec3{}, Vec3{}, st[1]));
          st[0] = 0.0;
          st[1] = 0.0;
          double* sp = spring + 3 * static_cast<std::size_t>(slot);
          sp[0] = sp[1] = sp[2] = 0.0;
        }
        continue;
      }
      const Vec3 wi = p.omega(i), wj = p.omega(j);
      const Vec3 vc = contact::contact_velocity(g, p.vel(i), p.vel(j), wi, wj);
      const double m_eff = p.m[i] * p.m[j] / (p.m[i] + p.m[j]);
      const auto& params =
          single_phase ? *single_phase : table_.pair(static_cast<int>(p.phase[i]), static_cast<int>(p.phase[j]));
      const contact::ContactForce cf =
          contact::contact_force(params, g, m_eff, vc, wi, wj, dt, spring + 3 * static_cast<std::size_t>(slot));
      p.add_force(i, cf.force);
      p.add_force(j, -cf.force);
      p.add_torque(i, cf.torque_i);
      p.add_torque(j, cf.torque_j);
      ++stats_.contacts;
      const double ratio = g.overlap / std::min(ri, p.r[j]);
      if (ratio > max_ratio_step_) {
        max_ratio_step_ = ratio;
        max_ratio_ids_[0] = p.id[i];
        max_ratio_ids_[1] = p.id[j];
      }
      const bool began = st[0] == 0.0;
      const double previous_max = st[1];
      st[0] = 1.0;
      st[1] = std::max(st[1], g.overlap);
      if (events)
        events_.push_back(make_event(began ? TFX_CONTACT_BEGIN : TFX_CONTACT_ONGOING, 0, p.id[i], p.id[j], i, j,
                                     g.overlap, st[1], g.n, vc, previous_max));
    }
  }
}

void DemSolver::wall_forces(double dt, bool events) {
  if (domain_.walls.empty()) return;
  View p(particles_);
  const std::size_t n = particles_.size();
  for (std::size_t a = 0; a < 3; ++a) {
    // The walls of axis a (lower first); a particle can only touch the one on its side of the
    // box centre, which owns the axis's spring columns.
    const Wall* lower = nullptr;
    const Wall* upper = nullptr;
    for (const Wall& wall : domain_.walls)
      if (static_cast<std::size_t>(wall.axis) == a) (wall.inward > 0.0 ? lower : upper) = &wall;
    if (!lower && !upper) continue;
    const double middle = 0.5 * (domain_.lo[a] + domain_.hi[a]);
    double* sx = particles_.column(wall_spring_col_[a]);
    double* sy = particles_.column(wall_spring_col_[a] + 1);
    double* sz = particles_.column(wall_spring_col_[a] + 2);
    double* st = particles_.column(wall_state_col_[a]);
    const double* coord = a == 0 ? p.x : a == 1 ? p.y : p.z;
    for (std::size_t i = 0; i < n; ++i) {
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
  pair_forces(dt, deliver_events);
  wall_forces(dt, deliver_events);
}

bool DemSolver::check_particles(double time) {
  View p(particles_);
  const std::size_t n = particles_.size();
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
    if (domain_.contains(p.x[i], p.y[i], p.z[i])) continue;
    if (escaped + outflowed == 0) escape_flags_.assign(n, 0);  // only when something left: that is rare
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

bool DemSolver::advance(double t, double dt, const std::array<double, 3>& gravity, DesHooks& hooks) {
  if (!prepared_) prepare(false);
  max_ratio_step_ = 0.0;
  outflows_this_advance_.assign(domain_.outlets.size(), 0);
  stats_.outflows_by_outlet.resize(domain_.outlets.size(), 0);
  const long substeps = std::max(1L, static_cast<long>(std::ceil(dt / settings_.dtsolid * (1.0 - 1e-12))));
  const bool events = hooks.wants_contact_events();
  if (!hooks.call(DesCallPoint::Usr0, t, settings_.dtsolid)) return false;
  double time = t;
  for (long s = 0; s < substeps; ++s) {
    // The last substep is shortened so that the DEM lands exactly on t + dt (MFIX).
    const double h = s + 1 == substeps ? (t + dt) - time : settings_.dtsolid;
    // Positions move before the neighbour check in velocity Verlet, after the forces otherwise:
    // either way the list is checked at the positions the forces are computed at.
    if (settings_.integrator == Integrator::VelocityVerlet) verlet_kick_drift(particles_, h, gravity);
    neighbors_.update(particles_, domain_.search_box(), stats_.substeps);
    compute_forces(h, events);
    if (events && !events_.empty() && !hooks.contact_events(events_)) return false;
    if (!hooks.call(DesCallPoint::Usr1, time, h)) return false;
    switch (settings_.integrator) {
      case Integrator::Euler: integrate_euler(particles_, h, gravity); break;
      case Integrator::AdamsBashforth:
        integrate_adams_bashforth(particles_, h, gravity, first_ab2_step_);
        first_ab2_step_ = false;
        break;
      case Integrator::VelocityVerlet: verlet_kick(particles_, h, gravity); break;
    }
    time += h;
    ++stats_.substeps;
    if (!check_particles(time)) return false;
    if (!hooks.call(DesCallPoint::Usr2, time, h)) return false;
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
  if (max_ratio_step_ > settings_.overlap_abort) {
    char buffer[400];
    std::snprintf(buffer, sizeof buffer,
                  "overlap of particle %lld with %s%lld reached %.1f%% of the radius, above the %.0f%% at which the "
                  "run stops (DES_OVERLAP_ABORT): DTSOLID = %.3E s is too large or the contact too soft for these "
                  "impact speeds (collision time %.3E s; recommended DTSOLID <= %.3E s, or stiffer KN / E_YOUNG)",
                  static_cast<long long>(max_ratio_ids_[0]), max_ratio_ids_[1] < 0 ? "wall " : "particle ",
                  static_cast<long long>(max_ratio_ids_[1] < 0 ? -max_ratio_ids_[1] : max_ratio_ids_[1]),
                  100.0 * max_ratio_step_, 100.0 * settings_.overlap_abort, settings_.dtsolid,
                  settings_.collision_time, settings_.collision_time / 50.0);
    failure_ = buffer;
    return false;
  }
  if (max_ratio_step_ > settings_.overlap_warn) {
    char buffer[400];
    std::snprintf(buffer, sizeof buffer,
                  "overlap reached %.1f%% of the radius (particle %lld, %s%lld), above DES_OVERLAP_WARN = %.0f%%: "
                  "recommended DTSOLID <= %.3E s (collision time / 50; now %.3E s) or a stiffer contact",
                  100.0 * max_ratio_step_, static_cast<long long>(max_ratio_ids_[0]),
                  max_ratio_ids_[1] < 0 ? "wall " : "particle ",
                  static_cast<long long>(max_ratio_ids_[1] < 0 ? -max_ratio_ids_[1] : max_ratio_ids_[1]),
                  100.0 * settings_.overlap_warn, settings_.collision_time / 50.0, settings_.dtsolid);
    warnings_.emplace_back(buffer);
  }
  return hooks.call(DesCallPoint::Usr3, time, settings_.dtsolid);
}

}  // namespace tribofix::des

#include "dem_loop.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "des/contact/contact_force.h"

namespace tribofix::bench {

using des::Int;
using des::Real;
using des::contact::ContactForce;
using des::contact::ContactGeometry;
using des::contact::ContactModel;
using des::contact::Vec3;

namespace {

using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

// The five walls: x = 0, x = L, y = 0, y = L, z = 0.
struct WallPlane {
  int axis;
  bool upper;  // the domain is below the plane
};
constexpr WallPlane kWalls[5] = {{0, false}, {0, true}, {1, false}, {1, true}, {2, false}};

}  // namespace

BenchDem::BenchDem(des::ParticleStore& store, const des::SearchBox& box, des::NeighborList::Settings settings,
                   des::contact::PairContact pair, des::contact::PairContact wall, double dt,
                   std::array<double, 3> gravity)
    : store_(store), box_(box), list_(settings), pair_(pair), wall_(wall), dt_(dt), gravity_(gravity) {
  spring_ = list_.add_pair_payload(3);
}

void BenchDem::prepare() {
  list_.build(store_, box_);
  rebuild_wall_candidates();
  rebuild_touched();
}

void BenchDem::rebuild_touched() {
  const std::size_t pairs = list_.pair_count();
  const double* spring = list_.payload(spring_);
  touched_.resize(pairs);
  for (std::size_t s = 0; s < pairs; ++s)
    touched_[s] = spring[3 * s] != 0.0 || spring[3 * s + 1] != 0.0 || spring[3 * s + 2] != 0.0;
  // Row of each slot, and room for the touching slots of the largest block.
  const auto offsets = list_.offsets();
  slot_row_.resize(pairs);
  std::size_t widest = 0;
  for (std::size_t i = 0; i + 1 < offsets.size(); ++i)
    for (std::uint32_t s = offsets[i]; s < offsets[i + 1]; ++s) slot_row_[s] = static_cast<std::uint32_t>(i);
  for (std::size_t b0 = 0; b0 + 1 < offsets.size(); b0 += kBlock)
    widest = std::max<std::size_t>(widest, offsets[std::min(offsets.size() - 1, b0 + kBlock)] - offsets[b0]);
  hits_.resize(std::max<std::size_t>(widest, 1));
}

std::size_t BenchDem::bytes() const {
  return wall_index_.capacity() * sizeof(std::uint32_t) + wall_id_.capacity() + wall_spring_.capacity() * sizeof(double) +
         wall_key_id_.capacity() * sizeof(std::int64_t) + wall_carry_.capacity() * sizeof(wall_carry_[0]) +
         touched_.capacity() + slot_row_.capacity() * sizeof(std::uint32_t) + hits_.capacity() * sizeof(std::uint32_t);
}

double BenchDem::kinetic_energy() const {
  const double *vx = store_.real(Real::VX), *vy = store_.real(Real::VY), *vz = store_.real(Real::VZ);
  const double *wx = store_.real(Real::WX), *wy = store_.real(Real::WY), *wz = store_.real(Real::WZ);
  const double *m = store_.real(Real::Mass), *inv_i = store_.real(Real::InverseInertia);
  double e = 0.0;
  for (std::size_t i = 0; i < store_.size(); ++i)
    e += 0.5 * m[i] * (vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i]) +
         0.5 / inv_i[i] * (wx[i] * wx[i] + wy[i] * wy[i] + wz[i] * wz[i]);
  return e;
}

std::uint64_t state_hash(const des::ParticleStore& store) {
  // FNV-1a over the bytes of position, velocity and angular velocity, particle by particle in
  // id order (so that the storage order does not matter): equal hashes, equal trajectories.
  const std::size_t n = store.size();
  const std::int64_t* id = store.integer(Int::Id);
  std::vector<std::size_t> at(n);
  for (std::size_t i = 0; i < n; ++i) at[static_cast<std::size_t>(id[i] - 1)] = i;
  const Real columns[] = {Real::X, Real::Y, Real::Z, Real::VX, Real::VY, Real::VZ, Real::WX, Real::WY, Real::WZ};
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t k = 0; k < n; ++k)
    for (Real col : columns) {
      std::uint64_t bits;
      std::memcpy(&bits, store.real(col) + at[k], sizeof bits);
      for (int byte = 0; byte < 8; ++byte) {
        h ^= (bits >> (8 * byte)) & 0xffu;
        h *= 1099511628211ull;
      }
    }
  return h;
}

std::uint64_t BenchDem::state_hash() const { return bench::state_hash(store_); }

void BenchDem::rebuild_wall_candidates() {
  const std::int64_t* id = store_.integer(Int::Id);
  // Keep the springs that carry something, by (id, wall).
  wall_carry_.clear();
  for (std::size_t e = 0; e < wall_index_.size(); ++e) {
    const double* s = &wall_spring_[3 * e];
    if (s[0] != 0.0 || s[1] != 0.0 || s[2] != 0.0)
      wall_carry_.push_back({static_cast<std::uint64_t>(wall_key_id_[e]) << 3 | wall_id_[e], {s[0], s[1], s[2]}});
  }
  std::sort(wall_carry_.begin(), wall_carry_.end(), [](const auto& a, const auto& b) { return a.first < b.first; });

  const std::size_t n = store_.size();
  const double* pos[3] = {store_.real(Real::X), store_.real(Real::Y), store_.real(Real::Z)};
  const double* r = store_.real(Real::Radius);
  const double reach = list_.settings().skin;
  wall_index_.clear();
  wall_id_.clear();
  wall_key_id_.clear();
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint8_t w = 0; w < 5; ++w) {
      const WallPlane& wall = kWalls[w];
      const std::size_t a = static_cast<std::size_t>(wall.axis);
      const double distance = wall.upper ? box_.hi[a] - pos[a][i] : pos[a][i] - box_.lo[a];
      if (distance < r[i] + reach) {
        wall_index_.push_back(static_cast<std::uint32_t>(i));
        wall_id_.push_back(w);
        wall_key_id_.push_back(id[i]);
      }
    }
  wall_spring_.assign(3 * wall_index_.size(), 0.0);
  if (wall_carry_.empty()) return;
  for (std::size_t e = 0; e < wall_index_.size(); ++e) {
    const std::uint64_t key = static_cast<std::uint64_t>(wall_key_id_[e]) << 3 | wall_id_[e];
    const auto it = std::lower_bound(wall_carry_.begin(), wall_carry_.end(), key,
                                     [](const auto& c, std::uint64_t k) { return c.first < k; });
    if (it != wall_carry_.end() && it->first == key) std::copy(it->second.begin(), it->second.end(), &wall_spring_[3 * e]);
  }
}

// The columns the sweep reads and writes.
struct Columns {
  double *x, *y, *z, *vx, *vy, *vz, *wx, *wy, *wz, *fx, *fy, *fz, *tx, *ty, *tz;
  const double *r, *inv_m, *mass, *inv_inertia;
  explicit Columns(des::ParticleStore& p)
      : x(p.real(Real::X)), y(p.real(Real::Y)), z(p.real(Real::Z)), vx(p.real(Real::VX)), vy(p.real(Real::VY)),
        vz(p.real(Real::VZ)), wx(p.real(Real::WX)), wy(p.real(Real::WY)), wz(p.real(Real::WZ)),
        fx(p.real(Real::FX)), fy(p.real(Real::FY)), fz(p.real(Real::FZ)), tx(p.real(Real::TX)),
        ty(p.real(Real::TY)), tz(p.real(Real::TZ)), r(p.real(Real::Radius)), inv_m(p.real(Real::InverseMass)),
        mass(p.real(Real::Mass)), inv_inertia(p.real(Real::InverseInertia)) {}
};

namespace {

// Semi-implicit Euler on n particles, zeroing their accumulators. Restrict parameters: the
// columns never overlap, which lets the loop vectorise.
void integrate_kernel(std::size_t n, double* __restrict x, double* __restrict y, double* __restrict z,
                      double* __restrict vx, double* __restrict vy, double* __restrict vz, double* __restrict wx,
                      double* __restrict wy, double* __restrict wz, double* __restrict fx, double* __restrict fy,
                      double* __restrict fz, double* __restrict tx, double* __restrict ty, double* __restrict tz,
                      const double* __restrict im, const double* __restrict ii, double dt, double gx, double gy,
                      double gz) {
  for (std::size_t i = 0; i < n; ++i) {
    const double ux = vx[i] + dt * (fx[i] * im[i] + gx);
    const double uy = vy[i] + dt * (fy[i] * im[i] + gy);
    const double uz = vz[i] + dt * (fz[i] * im[i] + gz);
    vx[i] = ux;
    vy[i] = uy;
    vz[i] = uz;
    x[i] += dt * ux;
    y[i] += dt * uy;
    z[i] += dt * uz;
    wx[i] += dt * tx[i] * ii[i];
    wy[i] += dt * ty[i] * ii[i];
    wz[i] += dt * tz[i] * ii[i];
    fx[i] = 0.0;
    fy[i] = 0.0;
    fz[i] = 0.0;
    tx[i] = 0.0;
    ty[i] = 0.0;
    tz[i] = 0.0;
  }
}

void integrate_range(const Columns& c, std::size_t begin, std::size_t end, double dt, double gx, double gy,
                     double gz) {
  const std::size_t b = begin;
  integrate_kernel(end - begin, c.x + b, c.y + b, c.z + b, c.vx + b, c.vy + b, c.vz + b, c.wx + b, c.wy + b, c.wz + b,
                   c.fx + b, c.fy + b, c.fz + b, c.tx + b, c.ty + b, c.tz + b, c.inv_m + b, c.inv_inertia + b, dt, gx,
                   gy, gz);
}

}  // namespace

void BenchDem::step(long substep) {
  const auto t0 = Clock::now();
  const bool rebuilt = list_.update(store_, box_, substep);
  if (rebuilt) {
    rebuild_wall_candidates();
    rebuild_touched();
  }
  const auto t1 = Clock::now();
  switch (loop_) {
    case LoopShape::Blocked: sweep_blocked(); break;
    case LoopShape::Rowwise: sweep_rowwise(); break;
    case LoopShape::Separate: sweep_separate(); break;
  }
  const auto t2 = Clock::now();
  (rebuilt ? times_.rebuild : times_.check) += seconds(t0, t1);
  times_.rebuilds += rebuilt ? 1 : 0;
  times_.sweep += seconds(t1, t2);
}

// Wall contacts of the candidates [begin, end): force and torque added to the particle's
// accumulators in memory.
inline void BenchDem::wall_contacts(const Columns& c, std::size_t begin, std::size_t end, std::size_t& contacts,
                                    double& max_overlap) {
  const double wall_pos[5] = {box_.lo[0], box_.hi[0], box_.lo[1], box_.hi[1], box_.lo[2]};
  for (std::size_t e = begin; e < end; ++e) {
    const std::size_t i = wall_index_[e];
    const std::uint8_t w = wall_id_[e];
    const WallPlane& wall = kWalls[w];
    const double coord = wall.axis == 0 ? c.x[i] : wall.axis == 1 ? c.y[i] : c.z[i];
    const double distance = wall.upper ? wall_pos[w] - coord : coord - wall_pos[w];
    double* sp = &wall_spring_[3 * e];
    Vec3 to_wall{};
    (wall.axis == 0 ? to_wall.x : wall.axis == 1 ? to_wall.y : to_wall.z) = wall.upper ? 1.0 : -1.0;
    ContactGeometry g;
    if (!des::contact::wall_geometry(c.r[i], to_wall, distance, g)) {
      if (sp[0] != 0.0 || sp[1] != 0.0 || sp[2] != 0.0) sp[0] = sp[1] = sp[2] = 0.0;
      continue;
    }
    const Vec3 vi{c.vx[i], c.vy[i], c.vz[i]};
    const Vec3 wi{c.wx[i], c.wy[i], c.wz[i]};
    const Vec3 vc = des::contact::contact_velocity(g, vi, Vec3{}, wi, Vec3{});
    const ContactForce cf =
        des::contact::contact_force_model<ContactModel::Hertz>(wall_, g, c.mass[i], vc, wi, Vec3{}, dt_, sp);
    c.fx[i] += cf.force.x;
    c.fy[i] += cf.force.y;
    c.fz[i] += cf.force.z;
    c.tx[i] += cf.torque_i.x;
    c.ty[i] += cf.torque_i.y;
    c.tz[i] += cf.torque_i.z;
    ++contacts;
    max_overlap = std::max(max_overlap, g.overlap);
  }
}

// One contact of the pair (i, j) whose spring is sp: forces on both sides.
inline void BenchDem::pair_contact(const Columns& c, std::size_t i, std::size_t j, double* sp,
                                   const ContactGeometry& g) {
  const Vec3 vi{c.vx[i], c.vy[i], c.vz[i]};
  const Vec3 wi{c.wx[i], c.wy[i], c.wz[i]};
  const Vec3 wj{c.wx[j], c.wy[j], c.wz[j]};
  const Vec3 vc = des::contact::contact_velocity(g, vi, Vec3{c.vx[j], c.vy[j], c.vz[j]}, wi, wj);
  const double m_eff = 1.0 / (c.inv_m[i] + c.inv_m[j]);
  const ContactForce cf = des::contact::contact_force_model<ContactModel::Hertz>(pair_, g, m_eff, vc, wi, wj, dt_, sp);
  c.fx[i] += cf.force.x;
  c.fy[i] += cf.force.y;
  c.fz[i] += cf.force.z;
  c.tx[i] += cf.torque_i.x;
  c.ty[i] += cf.torque_i.y;
  c.tz[i] += cf.torque_i.z;
  c.fx[j] -= cf.force.x;
  c.fy[j] -= cf.force.y;
  c.fz[j] -= cf.force.z;
  c.tx[j] += cf.torque_j.x;
  c.ty[j] += cf.torque_j.y;
  c.tz[j] += cf.torque_j.z;
}

// Row by row: the pairs of i (a branch per pair: touching or not), i's walls, then i itself
// when `fused`, else every particle after the whole sweep.
void BenchDem::sweep_rows(bool fused) {
  const Columns c(store_);
  const std::uint32_t* offsets = list_.offsets().data();
  const std::uint32_t* partners = list_.partners().data();
  double* spring = list_.payload(spring_);
  std::uint8_t* touched = touched_.data();
  const std::size_t n = store_.size();
  const std::size_t n_wall = wall_index_.size();
  std::size_t next_wall = 0;
  std::size_t pair_contacts = 0, wall_count = 0;
  double max_overlap = counts_.max_overlap;
  for (std::size_t i = 0; i < n; ++i) {
    const double xi = c.x[i], yi = c.y[i], zi = c.z[i], ri = c.r[i];
    for (std::uint32_t s = offsets[i]; s < offsets[i + 1]; ++s) {
      const std::size_t j = partners[s];
      ContactGeometry g;
      if (!des::contact::pair_geometry(ri, c.r[j], Vec3{c.x[j] - xi, c.y[j] - yi, c.z[j] - zi}, g)) {
        if (touched[s]) {  // the contact ended: its spring goes
          double* sp = spring + 3 * static_cast<std::size_t>(s);
          sp[0] = sp[1] = sp[2] = 0.0;
          touched[s] = 0;
        }
        continue;
      }
      touched[s] = 1;
      pair_contact(c, i, j, spring + 3 * static_cast<std::size_t>(s), g);
      ++pair_contacts;
      max_overlap = std::max(max_overlap, g.overlap);
    }
    std::size_t wall_end = next_wall;
    while (wall_end < n_wall && wall_index_[wall_end] == i) ++wall_end;
    wall_contacts(c, next_wall, wall_end, wall_count, max_overlap);
    next_wall = wall_end;
    if (fused) integrate_range(c, i, i + 1, dt_, gravity_[0], gravity_[1], gravity_[2]);
  }
  if (!fused) integrate_range(c, 0, n, dt_, gravity_[0], gravity_[1], gravity_[2]);
  counts_.pair_contacts = pair_contacts;
  counts_.wall_contacts = wall_count;
  counts_.max_overlap = max_overlap;
}

void BenchDem::sweep_rowwise() { sweep_rows(true); }
void BenchDem::sweep_separate() { sweep_rows(false); }

// Blocks of kBlock particles: a branch-free pass over the block's slots finds the touching
// pairs (and clears the springs of the contacts that ended), then the contacts, the walls, and a
// vectorisable integration of the block. Exact for the same reason as the row-wise sweep: the
// rows after the block never touch the block's particles.
void BenchDem::sweep_blocked() {
  const Columns c(store_);
  const std::uint32_t* offsets = list_.offsets().data();
  const std::uint32_t* partners = list_.partners().data();
  const std::uint32_t* row = slot_row_.data();
  double* spring = list_.payload(spring_);
  std::uint8_t* touched = touched_.data();
  std::uint32_t* hits = hits_.data();
  const std::size_t n = store_.size();
  const std::size_t n_wall = wall_index_.size();
  std::size_t next_wall = 0;
  std::size_t pair_contacts = 0, wall_count = 0;
  double max_overlap = counts_.max_overlap;
  for (std::size_t b0 = 0; b0 < n; b0 += kBlock) {
    const std::size_t b1 = std::min(n, b0 + kBlock);
    const std::uint32_t s0 = offsets[b0], s1 = offsets[b1];
    std::size_t found = 0;
    // Test and collect in one scalar pass. (A separate flag loop that vectorises with AVX-512
    // gathers under -march=native was slower on this machine: 27 against 35 M particle-steps/s.)
    for (std::uint32_t s = s0; s < s1; ++s) {
      const std::size_t i = row[s], j = partners[s];
      const double dx = c.x[j] - c.x[i], dy = c.y[j] - c.y[i], dz = c.z[j] - c.z[i];
      const double reach = c.r[i] + c.r[j];
      const bool touching = dx * dx + dy * dy + dz * dz < reach * reach;
      hits[found] = s;  // branch-free collection: the slot is kept when `found` moves on
      found += touching;
      if (!touching && touched[s]) {  // rare: the contact ended
        double* sp = spring + 3 * static_cast<std::size_t>(s);
        sp[0] = sp[1] = sp[2] = 0.0;
        touched[s] = 0;
      }
    }
    for (std::size_t k = 0; k < found; ++k) {
      const std::uint32_t s = hits[k];
      const std::size_t i = row[s], j = partners[s];
      ContactGeometry g;
      if (!des::contact::pair_geometry(c.r[i], c.r[j], Vec3{c.x[j] - c.x[i], c.y[j] - c.y[i], c.z[j] - c.z[i]}, g))
        continue;  // coincident centres
      touched[s] = 1;
      pair_contact(c, i, j, spring + 3 * static_cast<std::size_t>(s), g);
      ++pair_contacts;
      max_overlap = std::max(max_overlap, g.overlap);
    }
    std::size_t wall_end = next_wall;
    while (wall_end < n_wall && wall_index_[wall_end] < b1) ++wall_end;
    wall_contacts(c, next_wall, wall_end, wall_count, max_overlap);
    next_wall = wall_end;
    integrate_range(c, b0, b1, dt_, gravity_[0], gravity_[1], gravity_[2]);
  }
  counts_.pair_contacts = pair_contacts;
  counts_.wall_contacts = wall_count;
  counts_.max_overlap = max_overlap;
}

}  // namespace tribofix::bench

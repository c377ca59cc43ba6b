#include "model/parallel/partition_weights.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "des/neighbor_list.h"

namespace tribofix::parallel {

std::vector<std::int64_t> touching_half_contacts(const des::ParticleStore& store, std::size_t rows,
                                                 const des::Domain& domain) {
  if (rows > store.size()) throw std::invalid_argument("touching contacts: more rows than the store has");
  std::vector<std::int64_t> half(rows, 0);
  if (rows == 0) return half;
  // A copy of the rows (the list wants a store it may write to), never re-sorted, so that list
  // rows are store rows.
  des::ParticleStore copy = store;
  copy.resize(rows);
  const double* r = copy.real(des::Real::Radius);
  const double r_max = *std::max_element(r, r + rows);
  des::NeighborList list({.skin = 0.01 * r_max, .rebuild_interval = 0, .sort_interval = 0, .rebuild_margin = 0.0});
  list.build(copy, domain.search_box());
  const double *x = copy.real(des::Real::X), *y = copy.real(des::Real::Y), *z = copy.real(des::Real::Z);
  const auto offsets = list.offsets();
  const auto partners = list.partners();
  for (std::size_t i = 0; i + 1 < offsets.size(); ++i)
    for (std::uint32_t s = offsets[i]; s < offsets[i + 1]; ++s) {
      const std::size_t j = partners[s];
      const double dx = x[i] - x[j], dy = y[i] - y[j], dz = z[i] - z[j], cut = r[i] + r[j];
      if (dx * dx + dy * dy + dz * dz >= cut * cut) continue;  // within the skin, not touching
      ++half[i];
      ++half[j];
    }
  for (const des::Wall& wall : domain.walls) {
    const double* c = wall.axis == 0 ? x : wall.axis == 1 ? y : z;
    for (std::size_t i = 0; i < rows; ++i)
      if (wall.inward * (c[i] - wall.position) < r[i] && wall.covers(x[i], y[i], z[i])) half[i] += 2;
  }
  return half;
}

std::vector<std::int64_t> listed_half_contacts(des::DemSolver& solver, std::size_t owned) {
  const des::ParticleStore& p = solver.particles();
  if (owned > p.size()) throw std::invalid_argument("listed contacts: more owned rows than the store has");
  std::vector<std::int64_t> half(owned, 0);
  des::NeighborList& list = solver.neighbors();
  const auto offsets = list.offsets();
  const auto partners = list.partners();
  const double* state = list.payload(solver.state_payload());  // [touching this substep, max overlap]
  for (std::size_t i = 0; i + 1 < offsets.size(); ++i)
    for (std::uint32_t s = offsets[i]; s < offsets[i + 1]; ++s) {
      if (state[2 * static_cast<std::size_t>(s)] == 0.0) continue;
      const std::size_t j = partners[s];
      // Listed here, computed here: a ghost partner's whole pair is this rank's work.
      if (i < owned && j < owned) {
        ++half[i];
        ++half[j];
      } else if (i < owned) {
        half[i] += 2;
      } else if (j < owned) {
        half[j] += 2;
      }
    }
  for (int axis = 0; axis < 3; ++axis) {
    const std::optional<std::size_t> column = p.find_column(des::wall_state_column(axis));
    if (!column) continue;
    const double* st = p.column(*column);
    for (std::size_t i = 0; i < owned; ++i)
      if (st[i] != 0.0) half[i] += 2;
  }
  return half;
}

std::vector<std::int64_t> particle_work(std::span<const std::int64_t> half_contacts, double contact_weight) {
  if (!(contact_weight >= 0.0) || !std::isfinite(contact_weight))
    throw std::invalid_argument("particle work: the contact weight must be finite and >= 0");
  const auto per_half = static_cast<std::int64_t>(std::llround(50.0 * contact_weight));
  std::vector<std::int64_t> work(half_contacts.size());
  for (std::size_t i = 0; i < work.size(); ++i) work[i] = 100 + per_half * half_contacts[i];
  return work;
}

}  // namespace tribofix::parallel

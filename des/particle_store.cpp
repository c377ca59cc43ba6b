#include "des/particle_store.h"

#include <algorithm>
#include <numbers>
#include <stdexcept>

namespace tribofix::des {

const char* column_name(Real column) {
  static const char* const names[] = {"x",  "y",  "z",  "vx", "vy", "vz", "wx",     "wy",   "wz",           "fx",
                                      "fy", "fz", "tx", "ty", "tz", "radius", "mass", "inverse_mass", "inverse_inertia"};
  static_assert(sizeof(names) / sizeof(names[0]) == static_cast<std::size_t>(Real::Count));
  return names[static_cast<std::size_t>(column)];
}

ParticleStore::ParticleStore() {
  for (std::size_t c = 0; c < static_cast<std::size_t>(Real::Count); ++c) {
    reals_.emplace_back(c);
    real_names_.emplace_back(column_name(static_cast<Real>(c)));
    initial_values_.push_back(0.0);
  }
  for (std::size_t c = 0; c < static_cast<std::size_t>(Int::Count); ++c)
    ints_.emplace_back(static_cast<std::size_t>(Real::Count) + c);  // staggered after the reals
  int_names_ = {"id", "phase"};
}

void ParticleStore::reserve(std::size_t capacity) {
  for (auto& c : reals_) c.reserve(capacity);
  for (auto& c : ints_) c.reserve(capacity);
}

void ParticleStore::resize(std::size_t n) {
  for (std::size_t c = 0; c < reals_.size(); ++c) reals_[c].resize(n, initial_values_[c]);
  for (auto& c : ints_) c.resize(n, 0);
  size_ = n;
  ++layout_generation_;
}

std::size_t ParticleStore::add(double x, double y, double z, double radius, double density, int phase) {
  ++layout_generation_;
  if (!(radius > 0.0) || !(density > 0.0)) throw std::invalid_argument("particle radius and density must be positive");
  const std::size_t i = size_;
  resize(size_ + 1);
  reals_[static_cast<std::size_t>(Real::X)][i] = x;
  reals_[static_cast<std::size_t>(Real::Y)][i] = y;
  reals_[static_cast<std::size_t>(Real::Z)][i] = z;
  reals_[static_cast<std::size_t>(Real::Radius)][i] = radius;
  const double mass = density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  reals_[static_cast<std::size_t>(Real::Mass)][i] = mass;
  reals_[static_cast<std::size_t>(Real::InverseMass)][i] = 1.0 / mass;
  reals_[static_cast<std::size_t>(Real::InverseInertia)][i] = 1.0 / (0.4 * mass * radius * radius);
  ints_[static_cast<std::size_t>(Int::Id)][i] = next_id_++;
  ints_[static_cast<std::size_t>(Int::Phase)][i] = phase;
  return i;
}

std::size_t ParticleStore::add_column(std::string_view name, double initial_value) {
  if (auto existing = find_column(name)) return *existing;
  reals_.emplace_back(reals_.size() + ints_.size());
  reals_.back().resize(size_, initial_value);
  real_names_.emplace_back(name);
  initial_values_.push_back(initial_value);
  return reals_.size() - 1;
}

std::optional<std::size_t> ParticleStore::find_column(std::string_view name) const {
  for (std::size_t c = 0; c < real_names_.size(); ++c)
    if (real_names_[c] == name) return c;
  return std::nullopt;
}

void ParticleStore::permute(std::span<const std::uint32_t> order) {
  ++layout_generation_;
  if (order.size() != size_) throw std::invalid_argument("permutation size differs from particle count");
  scratch_real_.resize(size_);
  scratch_int_.resize(size_);
  for (auto& c : reals_) {
    for (std::size_t k = 0; k < size_; ++k) scratch_real_[k] = c[order[k]];
    std::copy(scratch_real_.begin(), scratch_real_.end(), c.data());
  }
  for (auto& c : ints_) {
    for (std::size_t k = 0; k < size_; ++k) scratch_int_[k] = c[order[k]];
    std::copy(scratch_int_.begin(), scratch_int_.end(), c.data());
  }
}

std::size_t ParticleStore::remove_flagged(std::span<const std::uint8_t> flags) {
  if (flags.size() != size_) throw std::invalid_argument("flag count differs from particle count");
  std::size_t kept = 0;
  for (std::size_t i = 0; i < size_; ++i) {
    if (flags[i]) continue;
    if (kept != i) {
      for (auto& c : reals_) c[kept] = c[i];
      for (auto& c : ints_) c[kept] = c[i];
    }
    ++kept;
  }
  const std::size_t removed = size_ - kept;
  for (auto& c : reals_) c.resize(kept, 0.0);
  for (auto& c : ints_) c.resize(kept, 0);
  size_ = kept;
  if (kept != flags.size()) ++layout_generation_;
  return removed;
}

}  // namespace tribofix::des

// Particles as a structure of arrays (design.md §1, issue 3 item 1).
//
// Every per-particle quantity is a column: the fixed ones below, plus named runtime columns that
// a module adds (e.g. "charge") or that DES_USR_VAR_SIZE asks for ("des_usr_var(1)" ...). All
// columns follow the particles through re-sorting, removal, output and restart, because those
// operations work over every column generically.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "des/large_page_allocator.h"

namespace tribofix::des {

// The fixed real columns, in storage order.
enum class Real : std::size_t {
  X, Y, Z,          // position, m
  VX, VY, VZ,       // velocity, m/s
  WX, WY, WZ,       // angular velocity, rad/s
  FX, FY, FZ,       // force accumulator, N (zeroed by the integrator)
  TX, TY, TZ,       // torque accumulator, N m
  Radius,           // m
  Mass,             // kg
  InverseMass,      // 1/kg
  InverseInertia,   // 1/(kg m^2), solid sphere 2/5 m r^2
  Count
};

// The fixed integer columns.
enum class Int : std::size_t {
  Id,     // global id, 1-based, stable for the life of the particle
  Phase,  // solids phase, 1-based (MFIX's M)
  Count
};

// One column: its values start `pad` elements into their allocation. Large vectors start at the
// same offset in a page (mmap; 2 MiB-aligned huge-page buffers from LargePageAllocator), so
// element i of every column would fall into the same L1 set and a loop reading ~18 columns
// thrashes a 12-way cache (bench/dem_throughput README); staggering column c by c cache lines
// keeps them in different sets.
template <class T>
class Column {
 public:
  explicit Column(std::size_t index = 0) : pad_((index % 64) * (64 / sizeof(T))) { storage_.resize(pad_); }
  T* data() { return storage_.data() + pad_; }
  const T* data() const { return storage_.data() + pad_; }
  T& operator[](std::size_t i) { return storage_[pad_ + i]; }
  const T& operator[](std::size_t i) const { return storage_[pad_ + i]; }
  void resize(std::size_t n, T value) { storage_.resize(pad_ + n, value); }
  void reserve(std::size_t n) { storage_.reserve(pad_ + n); }

 private:
  std::size_t pad_;
  LargeVector<T> storage_;
};

class ParticleStore {
 public:
  ParticleStore();

  std::size_t size() const { return size_; }
  void reserve(std::size_t capacity);
  // Appends one particle at rest; derived columns (mass, inverse mass and inertia) from radius
  // and density. Returns its index.
  std::size_t add(double x, double y, double z, double radius, double density, int phase);

  double* real(Real column) { return reals_[static_cast<std::size_t>(column)].data(); }
  const double* real(Real column) const { return reals_[static_cast<std::size_t>(column)].data(); }
  std::int64_t* integer(Int column) { return ints_[static_cast<std::size_t>(column)].data(); }
  const std::int64_t* integer(Int column) const { return ints_[static_cast<std::size_t>(column)].data(); }

  // Named runtime columns (real). add_column returns the existing column when the name is taken.
  std::size_t add_column(std::string_view name, double initial_value = 0.0);
  std::optional<std::size_t> find_column(std::string_view name) const;  // any real column by name
  double* column(std::size_t index) { return reals_[index].data(); }
  const double* column(std::size_t index) const { return reals_[index].data(); }
  std::size_t real_column_count() const { return reals_.size(); }
  std::size_t int_column_count() const { return ints_.size(); }
  const std::string& real_column_name(std::size_t index) const { return real_names_[index]; }
  const std::string& int_column_name(std::size_t index) const { return int_names_[index]; }

  // Reorders every column: particle k of the result is particle order[k] of now.
  void permute(std::span<const std::uint32_t> order);
  // Removes particles whose flag is non-zero (escapes, outflow); keeps the order of the others.
  std::size_t remove_flagged(std::span<const std::uint8_t> flags);
  // Next id for a new particle.
  std::int64_t next_id() const { return next_id_; }
  void set_next_id(std::int64_t id) { next_id_ = id; }
  // Resizes every column (restart reading); new entries are zero.
  void resize(std::size_t n);

  // Changes whenever particle indices change meaning (add, remove, permute, resize), so that
  // index-based structures built elsewhere (neighbour lists of modules) know to rebuild.
  std::uint64_t layout_generation() const { return layout_generation_; }

  std::size_t bytes_per_particle() const { return reals_.size() * sizeof(double) + ints_.size() * sizeof(std::int64_t); }

 private:
  std::size_t size_ = 0;
  std::int64_t next_id_ = 1;
  std::uint64_t layout_generation_ = 0;
  std::vector<Column<double>> reals_;
  std::vector<Column<std::int64_t>> ints_;
  std::vector<std::string> real_names_;
  std::vector<std::string> int_names_;
  std::vector<double> initial_values_;
  std::vector<double> scratch_real_;
  std::vector<std::int64_t> scratch_int_;
};

const char* column_name(Real column);  // "x", "vx", "radius", ...

}  // namespace tribofix::des

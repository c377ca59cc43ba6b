// Linked cells + half Verlet list in CSR (see neighbor_list.h).
//
// A build: bin every particle into a cell no smaller than the largest pair cutoff 2 r_max + skin
// (counting sort, stable), optionally re-sort the particles in cell order through
// ParticleStore::permute(), then keep every pair with |x_i - x_j| < r_i + r_j + skin among the
// particles of touching cells, under its lower row i (j > i), each row listing its partners in
// increasing index. Rows in cell order (the serial DEM) scan, per row, the half of the 27 cells
// at or after their own; rows in any other order (the parallel DEM) go over the touching pairs
// of cells once each and counting-sort the pairs found by row (build_pairs_by_cell_pairs). Both
// give the same list. Cells outside the grid are skipped, never clamped, so a grid one cell
// thick (a 2-D slab) visits each cell once; particles outside the search box are binned
// into the edge cells, which is still exact because clamping never moves two particles' cell
// coordinates further apart than they were.
//
// Payloads follow the pairs by particle id: before the old list is overwritten, the slots whose
// payload is non-zero are saved with the key (min id, max id) in a small open-addressing table;
// each slot of the new list looks its key up there and starts from zero when it is absent. A
// zero payload and an absent one mean the same thing, so only the pairs that carry something are
// saved (in a dense bed, the touching pairs: a fraction of the list).
#include "des/neighbor_list.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "usr/tribofix_usr.h"

namespace tribofix::des {
namespace {

constexpr std::uint64_t kEmptyKey = std::numeric_limits<std::uint64_t>::max();
constexpr std::uint32_t kMaxCellsPerAxis = 1u << 20;
constexpr std::size_t kChunk = 2048;  // displacement check: particles between early-exit tests

// Pair key from two ids, smaller id in the high word. Ids are checked to be in [0, 2^32 - 1), so
// no key equals kEmptyKey.
inline std::uint64_t pair_key(std::int64_t a, std::int64_t b) {
  const auto ua = static_cast<std::uint64_t>(a);
  const auto ub = static_cast<std::uint64_t>(b);
  return ua < ub ? (ua << 32) | ub : (ub << 32) | ua;
}

inline std::size_t table_hash(std::uint64_t key, unsigned shift) {
  return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> shift);
}

// Cell coordinate along one axis, clamped to [0, n): below the grid, NaN and a degenerate axis
// (inv = 0) give 0, above it n - 1.
inline std::uint32_t cell_coordinate(double x, double lo, double inv, std::uint32_t n) {
  const double t = (x - lo) * inv;
  if (!(t >= 1.0)) return 0;
  if (t >= static_cast<double>(n)) return n - 1;
  return static_cast<std::uint32_t>(t);
}

}  // namespace

std::size_t NeighborList::add_pair_payload(std::size_t width, Orientation orientation) {
  if (width == 0) throw std::invalid_argument("NeighborList: a pair payload needs a width of at least 1");
  payload_widths_.push_back(width);
  payload_orientations_.push_back(orientation);
  payloads_.emplace_back(partners_.size() * width, 0.0);
  return payloads_.size() - 1;
}

double* NeighborList::payload(std::size_t handle) { return payloads_.at(handle).data(); }

std::size_t NeighborList::payload_width(std::size_t handle) const { return payload_widths_.at(handle); }

std::size_t NeighborList::bytes() const {
  auto held = [](const auto& v) { return v.capacity() * sizeof(typename std::decay_t<decltype(v)>::value_type); };
  std::size_t total = held(offsets_) + held(partners_) + held(x0_) + held(y0_) + held(z0_) + held(ids_) +
                      held(payload_widths_) + held(carry_keys_) + held(carry_values_) + held(table_keys_) +
                      held(table_entries_) + held(cell_of_) + held(cell_start_) + held(cell_particles_) +
                      held(slots_) + held(pair_buffer_);
  for (const auto& p : payloads_) total += held(p);
  return total;
}

// ---- grid and binning ----

void NeighborList::setup_grid(const ParticleStore& store, const SearchBox& box) {
  const std::size_t n = store.size();
  const double* r = store.real(Real::Radius);
  double r_max = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    if (r[i] > r_max) r_max = r[i];  // NaN radii are ignored (such a particle never pairs)
  const double cutoff = 2.0 * r_max + settings_.skin;

  std::array<double, 3> length{};
  for (std::size_t d = 0; d < 3; ++d) {
    length[d] = box.hi[d] - box.lo[d];
    grid_lo_[d] = std::isfinite(box.lo[d]) ? box.lo[d] : 0.0;
    const double fit = length[d] / cutoff;  // whole cells of at least the cutoff
    if (!(fit >= 2.0) || !std::isfinite(length[d]))
      cells_[d] = 1;
    else
      cells_[d] = fit >= static_cast<double>(kMaxCellsPerAxis) ? kMaxCellsPerAxis
                                                                : static_cast<std::uint32_t>(fit);
  }
  // Bound the cell count by the particle count (a huge box around a few particles): coarser cells
  // stay exact, they only hold more candidates.
  const std::uint64_t cap = std::max<std::uint64_t>(4096, 4 * static_cast<std::uint64_t>(n));
  auto product = [&] {
    return static_cast<std::uint64_t>(cells_[0]) * cells_[1] * cells_[2];
  };
  while (product() > cap) {
    const std::size_t d = static_cast<std::size_t>(
        std::max_element(cells_.begin(), cells_.end()) - cells_.begin());
    cells_[d] = (cells_[d] + 1) / 2;
  }
  for (std::size_t d = 0; d < 3; ++d)
    inv_cell_width_[d] = cells_[d] > 1 ? static_cast<double>(cells_[d]) / length[d] : 0.0;
}

void NeighborList::bin_particles(const ParticleStore& store) {
  const std::size_t n = store.size();
  const double* x = store.real(Real::X);
  const double* y = store.real(Real::Y);
  const double* z = store.real(Real::Z);
  const std::uint32_t nx = cells_[0], ny = cells_[1], nz = cells_[2];
  const std::size_t ncell = static_cast<std::size_t>(nx) * ny * nz;

  cell_of_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t cx = cell_coordinate(x[i], grid_lo_[0], inv_cell_width_[0], nx);
    const std::uint32_t cy = cell_coordinate(y[i], grid_lo_[1], inv_cell_width_[1], ny);
    const std::uint32_t cz = cell_coordinate(z[i], grid_lo_[2], inv_cell_width_[2], nz);
    cell_of_[i] = cx + nx * (cy + ny * cz);
  }
  // Counting sort, stable: cell_start_[c] ends as the first slot of cell c.
  cell_start_.assign(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_of_[i]];
  std::uint32_t running = 0;
  for (std::size_t c = 0; c < ncell; ++c) {
    running += cell_start_[c];
    cell_start_[c] = running;  // end of cell c
  }
  cell_start_[ncell] = static_cast<std::uint32_t>(n);
  cell_particles_.resize(n);
  for (std::size_t i = n; i-- > 0;) cell_particles_[--cell_start_[cell_of_[i]]] = static_cast<std::uint32_t>(i);
}

// ---- payload carrying ----

void NeighborList::collect_carried_payloads() {
  carry_keys_.clear();
  carry_values_.clear();
  carry_row_has_larger_id_.clear();
  if (!built_ || payloads_.empty()) return;
  const std::size_t handles = payloads_.size();
  for (std::size_t i = 0; i < n_built_; ++i) {
    for (std::uint32_t s = offsets_[i]; s < offsets_[i + 1]; ++s) {
      bool nonzero = false;
      for (std::size_t h = 0; h < handles && !nonzero; ++h) {
        const double* p = payloads_[h].data() + s * payload_widths_[h];
        for (std::size_t k = 0; k < payload_widths_[h]; ++k) nonzero = nonzero || p[k] != 0.0;
      }
      if (!nonzero) continue;
      carry_keys_.push_back(pair_key(ids_[i], ids_[partners_[s]]));
      carry_row_has_larger_id_.push_back(ids_[i] > ids_[partners_[s]] ? 1 : 0);
      for (std::size_t h = 0; h < handles; ++h) {
        const double* p = payloads_[h].data() + s * payload_widths_[h];
        carry_values_.insert(carry_values_.end(), p, p + payload_widths_[h]);
      }
    }
  }
  if (carry_keys_.empty()) return;
  unsigned bits = 4;
  while ((std::size_t{1} << bits) < 2 * carry_keys_.size()) ++bits;
  const std::size_t mask = (std::size_t{1} << bits) - 1;
  table_keys_.assign(mask + 1, kEmptyKey);
  table_entries_.resize(mask + 1);
  for (std::size_t e = 0; e < carry_keys_.size(); ++e) {
    std::size_t h = table_hash(carry_keys_[e], 64 - bits);
    while (table_keys_[h] != kEmptyKey && table_keys_[h] != carry_keys_[e]) h = (h + 1) & mask;
    if (table_keys_[h] == kEmptyKey) {
      table_keys_[h] = carry_keys_[e];
      table_entries_[h] = static_cast<std::uint32_t>(e);
    }
  }
}

void NeighborList::restore_payloads() {
  const std::size_t pairs = partners_.size();
  for (std::size_t h = 0; h < payloads_.size(); ++h) payloads_[h].assign(pairs * payload_widths_[h], 0.0);
  if (carry_keys_.empty()) return;
  std::size_t total_width = 0;
  for (std::size_t w : payload_widths_) total_width += w;
  const std::size_t mask = table_keys_.size() - 1;
  unsigned bits = 0;
  while ((std::size_t{1} << bits) < table_keys_.size()) ++bits;
  const std::size_t n = n_built_;
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t id_i = ids_[i];
    for (std::uint32_t s = offsets_[i]; s < offsets_[i + 1]; ++s) {
      const std::uint64_t key = pair_key(id_i, ids_[partners_[s]]);
      std::size_t h = table_hash(key, 64 - bits);
      while (table_keys_[h] != kEmptyKey) {
        if (table_keys_[h] == key) {
          const std::uint32_t entry = table_entries_[h];
          const double* src = carry_values_.data() + entry * total_width;
          // The re-sort may have turned the pair round (the other particle is now the row).
          const bool turned = (id_i > ids_[partners_[s]]) != (carry_row_has_larger_id_[entry] != 0);
          for (std::size_t p = 0; p < payloads_.size(); ++p) {
            const std::size_t w = payload_widths_[p];
            double* dst = payloads_[p].data() + s * w;
            if (turned && payload_orientations_[p] == Orientation::Antisymmetric)
              for (std::size_t k = 0; k < w; ++k) dst[k] = -src[k];
            else
              std::copy(src, src + w, dst);
            src += w;
          }
          break;
        }
        h = (h + 1) & mask;
      }
    }
  }
}

// ---- the list ----

void NeighborList::build_pairs(const ParticleStore& store) {
  const std::size_t n = store.size();
  // In cell order (right after a sort, or when no particle changed order since) slot k of the
  // cell table holds particle k, and j > i means slot > i: the rows of cells wholly before i's
  // cell are skipped and the others start at slot i + 1 (a half stencil without a test per j).
  bool in_cell_order = true;
  for (std::size_t k = 0; k < n && in_cell_order; ++k) in_cell_order = cell_particles_[k] == k;
  if (!in_cell_order) {
    build_pairs_by_cell_pairs(store);
    return;
  }
  const double* x = store.real(Real::X);
  const double* y = store.real(Real::Y);
  const double* z = store.real(Real::Z);
  const double* r = store.real(Real::Radius);
  const double skin = settings_.skin;
  const std::uint32_t nx = cells_[0], ny = cells_[1], nz = cells_[2];

  offsets_.resize(n + 1);
  offsets_[0] = 0;
  partners_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    // A pair is listed under its lower row: rows from paired_rows_ on pair only among themselves.
    if (i >= paired_rows_) {
      offsets_[i + 1] = static_cast<std::uint32_t>(partners_.size());
      continue;
    }
    const std::uint32_t c = cell_of_[i];
    const std::uint32_t cx = c % nx, cy = (c / nx) % ny, cz = c / nx / ny;
    const std::uint32_t x_lo = cx > 0 ? cx - 1 : 0, x_hi = cx + 1 < nx ? cx + 1 : cx;
    const std::uint32_t y_lo = cy > 0 ? cy - 1 : 0, y_hi = cy + 1 < ny ? cy + 1 : cy;
    const std::uint32_t z_hi = cz + 1 < nz ? cz + 1 : cz;
    const double xi = x[i], yi = y[i], zi = z[i], ri = r[i] + skin;
    const std::size_t row = partners_.size();
    // The rows of up to three cells along x to scan (contiguous cells, so contiguous slots): in
    // cell order only those at or after i's, (cy, cz), (cy + 1, cz) and the three of cz + 1.
    std::uint32_t rows_y[9], rows_z[9];
    unsigned rows = 0;
    rows_y[rows] = cy;
    rows_z[rows++] = cz;
    if (cy + 1 < ny) {
      rows_y[rows] = cy + 1;
      rows_z[rows++] = cz;
    }
    if (z_hi != cz)
      for (std::uint32_t ky = y_lo; ky <= y_hi; ++ky) {
        rows_y[rows] = ky;
        rows_z[rows++] = z_hi;
      }
    for (unsigned q = 0; q < rows; ++q) {
      const std::size_t base = static_cast<std::size_t>(nx) * (rows_y[q] + static_cast<std::size_t>(ny) * rows_z[q]);
      std::uint32_t begin = cell_start_[base + x_lo];
      const std::uint32_t end = cell_start_[base + x_hi + 1];
      if (begin <= i) begin = static_cast<std::uint32_t>(i + 1);
      for (std::uint32_t j = begin; j < end; ++j) {
        const double dx = xi - x[j], dy = yi - y[j], dz = zi - z[j];
        const double cut = ri + r[j];
        if (dx * dx + dy * dy + dz * dz < cut * cut) partners_.push_back(j);
      }
    }
    if (cross_pairs_once_) {
      // Copies sit after the own rows: the pairs the rule gives to the copy's rank are its.
      const std::int64_t id_i = ids_[i];
      const std::size_t own = paired_rows_;
      partners_.erase(std::remove_if(partners_.begin() + static_cast<std::ptrdiff_t>(row), partners_.end(),
                                     [&](std::uint32_t j) { return j >= own && !tfx_computes_cross_pair(id_i, ids_[j]); }),
                      partners_.end());
    }
    if (partners_.size() >= std::numeric_limits<std::uint32_t>::max())
      throw std::length_error("NeighborList: more than 2^32 - 1 pairs");
    offsets_[i + 1] = static_cast<std::uint32_t>(partners_.size());
  }
}

// Rows in any order (the parallel DEM's): a half stencil over cells, not over rows. Each
// unordered pair of cells that touch (a cell with itself and with its 13 forward neighbours
// (+1, 0, 0), (-1..1, +1, 0), (-1..1, -1..1, +1); neighbours outside the grid skipped, so a grid
// one cell thick still meets each pair of cells once) is scanned once, on copies of the
// particles in slot order (contiguous, so the scan does not chase random rows). A pair (a, b)
// found is listed under min(a, b) with partner max(a, b), with the distance computed exactly as
// the in-order path and the former per-row scan compute it (the lower row's r + skin first:
// floating-point addition is not associative), so the list is the same pair for pair.
// The pairs are gathered as (lower row, partner) keys, then counted per row into offsets_ and
// scattered into partners_ in gather order; each row is then sorted in place. A row holds a few
// dozen partners at most (the particles within one cutoff), in L1 while it is sorted, so an
// insertion sort needs no second buffer and no second pass over the pair array. Measured
// against a stable two-pass scatter (by partner, then by row) in thread CPU time, scatter + sort
// per build on the bench/neighbor_list_build beds: rows as the parallel DEM holds them (spatially
// coherent) 0.25 against 0.19-0.23 ms at 20k particles, 1.5-1.7 against 1.6-1.75 ms at 120k: a
// tie; rows shuffled at random 0.43 against 0.30 and 2.7-2.9 against 2.3 ms. The pair search
// itself takes 1.6-2 and 8-10 ms, so the tie goes to the variant without the extra buffers.
void NeighborList::build_pairs_by_cell_pairs(const ParticleStore& store) {
  const std::size_t n = store.size();
  const double* x = store.real(Real::X);
  const double* y = store.real(Real::Y);
  const double* z = store.real(Real::Z);
  const double* r = store.real(Real::Radius);
  const double skin = settings_.skin;
  const std::uint32_t nx = cells_[0], ny = cells_[1], nz = cells_[2];
  const std::size_t paired = paired_rows_;
  const bool cross_pairs_once = cross_pairs_once_;

  slots_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t p = cell_particles_[k];
    slots_[k] = SlotParticle{x[p], y[p], z[p], r[p], p};
  }
  const SlotParticle* slot = slots_.data();
  const std::int64_t* ids = ids_.data();
  pair_buffer_.clear();
  // Tests slot a against slots [begin, end) (b > a in slot order when both are in one cell). A
  // pair of two rows from paired_rows_ on is never listed: when a is such a row, the other one
  // is tested first, before any arithmetic (the old row scan never looked at those pairs).
  auto scan = [&](const SlotParticle& a, std::uint32_t begin, std::uint32_t end) {
    const bool a_paired = a.row < paired;
    for (std::uint32_t k = begin; k < end; ++k) {
      const SlotParticle& b = slot[k];
      if (!a_paired && b.row >= paired) continue;
      const bool a_lower = a.row < b.row;
      const double dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;  // sign does not change dx * dx
      const double d2 = dx * dx + dy * dy + dz * dz;
      // Both orders of the sum and a select without a branch: with rows in random order which
      // particle is the lower row is a coin toss, and a branch on it costs more than the sum
      // (shuffled 20k bed: 2.7 against 3.3 ms a build).
      const double cut_a = (a.r + skin) + b.r, cut_b = (b.r + skin) + a.r;
      const bool hit = (a_lower & (d2 < cut_a * cut_a)) | (!a_lower & (d2 < cut_b * cut_b));
      if (hit) {
        const std::uint32_t lo = std::min(a.row, b.row), hi = std::max(a.row, b.row);
        // The parallel DEM's rule: a pair of an own row and a copy (lo is always an own row)
        // is listed only on the rank the rule gives it to.
        if (cross_pairs_once && hi >= paired && !tfx_computes_cross_pair(ids[lo], ids[hi])) continue;
        pair_buffer_.push_back(static_cast<std::uint64_t>(lo) << 32 | hi);
      }
    }
  };
  for (std::uint32_t cz = 0; cz < nz; ++cz)
    for (std::uint32_t cy = 0; cy < ny; ++cy)
      for (std::uint32_t cx = 0; cx < nx; ++cx) {
        const std::size_t c = cx + static_cast<std::size_t>(nx) * (cy + static_cast<std::size_t>(ny) * cz);
        const std::uint32_t c_begin = cell_start_[c], c_end = cell_start_[c + 1];
        if (c_begin == c_end) continue;
        // The forward neighbours as runs of contiguous cells along x, so of contiguous slots.
        const std::uint32_t x_lo = cx > 0 ? cx - 1 : 0, x_hi = cx + 1 < nx ? cx + 1 : cx;
        const std::uint32_t y_lo = cy > 0 ? cy - 1 : 0, y_hi = cy + 1 < ny ? cy + 1 : cy;
        std::uint32_t run_begin[5], run_end[5];
        unsigned runs = 0;
        if (cx + 1 < nx) {
          run_begin[runs] = cell_start_[c + 1];
          run_end[runs++] = cell_start_[c + 2];
        }
        if (cy + 1 < ny) {
          const std::size_t base = static_cast<std::size_t>(nx) * (cy + 1 + static_cast<std::size_t>(ny) * cz);
          run_begin[runs] = cell_start_[base + x_lo];
          run_end[runs++] = cell_start_[base + x_hi + 1];
        }
        if (cz + 1 < nz)
          for (std::uint32_t ky = y_lo; ky <= y_hi; ++ky) {
            const std::size_t base = static_cast<std::size_t>(nx) * (ky + static_cast<std::size_t>(ny) * (cz + 1));
            run_begin[runs] = cell_start_[base + x_lo];
            run_end[runs++] = cell_start_[base + x_hi + 1];
          }
        for (std::uint32_t k = c_begin; k < c_end; ++k) {
          const SlotParticle& a = slot[k];
          scan(a, k + 1, c_end);
          for (unsigned q = 0; q < runs; ++q) scan(a, run_begin[q], run_end[q]);
        }
        if (pair_buffer_.size() >= std::numeric_limits<std::uint32_t>::max())
          throw std::length_error("NeighborList: more than 2^32 - 1 pairs");
      }

  // Counting sort by lower row: offsets_[i] counts row i, then holds its first slot; the scatter
  // advances it to the row's end (= the next row's first slot), and a shift by one gives the CSR.
  offsets_.assign(n + 1, 0);
  for (std::uint64_t key : pair_buffer_) ++offsets_[key >> 32];
  std::uint32_t running = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t count = offsets_[i];
    offsets_[i] = running;
    running += count;
  }
  partners_.resize(pair_buffer_.size());
  for (std::uint64_t key : pair_buffer_)
    partners_[offsets_[key >> 32]++] = static_cast<std::uint32_t>(key);
  std::copy_backward(offsets_.begin(), offsets_.begin() + static_cast<std::ptrdiff_t>(n), offsets_.end());
  offsets_[0] = 0;
  std::uint32_t* part = partners_.data();
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t begin = offsets_[i], end = offsets_[i + 1];
    if (end - begin > 32) {
      std::sort(part + begin, part + end);
      continue;
    }
    for (std::uint32_t s = begin + 1; s < end; ++s) {
      const std::uint32_t v = part[s];
      std::uint32_t t = s;
      for (; t > begin && part[t - 1] > v; --t) part[t] = part[t - 1];
      part[t] = v;
    }
  }
}

void NeighborList::build(ParticleStore& store, const SearchBox& box) {
  if (!(settings_.skin > 0.0) || !std::isfinite(settings_.skin))
    throw std::invalid_argument("NeighborList: the skin must be positive and finite");
  const std::size_t n = store.size();
  if (n >= std::numeric_limits<std::uint32_t>::max())
    throw std::length_error("NeighborList: more than 2^32 - 1 particles");

  collect_carried_payloads();  // reads the old list and the ids at the last build
  setup_grid(store, box);
  bin_particles(store);

  // Sort at the first build, every sort_interval builds after a sort, and when asked: a restart
  // point asks, so that a run continued from it sorts at the same builds as the uninterrupted one.
  const bool sort = settings_.sort_interval > 0 && n > 1 &&
                    (builds_since_sort_ == 0 || builds_since_sort_ >= settings_.sort_interval);
  builds_since_sort_ = sort ? 1 : builds_since_sort_ + 1;
  if (sort) {
    store.permute(cell_particles_);
    // Now particle k is the k-th in cell order: its cell is the cell whose range holds k.
    const std::size_t ncell = cell_start_.size() - 1;
    for (std::size_t c = 0; c < ncell; ++c)
      for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) cell_of_[k] = static_cast<std::uint32_t>(c);
    for (std::size_t k = 0; k < n; ++k) cell_particles_[k] = static_cast<std::uint32_t>(k);
    ++stats_.sorts;
  }

  const std::int64_t* id = store.integer(Int::Id);
  ids_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (id[i] < 0 || id[i] >= static_cast<std::int64_t>(std::numeric_limits<std::uint32_t>::max()))
      throw std::out_of_range("NeighborList: particle id " + std::to_string(id[i]) +
                              " is outside [0, 2^32 - 1) (pair keys pack two ids in 64 bits)");
    ids_[i] = id[i];
  }
  const double* x = store.real(Real::X);
  const double* y = store.real(Real::Y);
  const double* z = store.real(Real::Z);
  x0_.assign(x, x + n);
  y0_.assign(y, y + n);
  z0_.assign(z, z + n);

  build_pairs(store);
  n_built_ = n;
  restore_payloads();

  built_ = true;
  substep_unknown_ = true;
  ++stats_.builds;
  stats_.pairs = partners_.size();
}

bool NeighborList::displaced_beyond_half_skin(const ParticleStore& store, std::size_t begin, std::size_t end) const {
  const double margin = settings_.rebuild_margin > 0.0 ? settings_.rebuild_margin : settings_.skin;
  const double limit = 0.25 * margin * margin;
  const double* x = store.real(Real::X);
  const double* y = store.real(Real::Y);
  const double* z = store.real(Real::Z);
  const double* x0 = x0_.data();
  const double* y0 = y0_.data();
  const double* z0 = z0_.data();
  // A count in a double, not a branch or an integer: this form vectorises even on plain SSE2.
  double beyond = 0.0;
  for (std::size_t i = begin; i < end; ++i) {
    const double dx = x[i] - x0[i], dy = y[i] - y0[i], dz = z[i] - z0[i];
    beyond += dx * dx + dy * dy + dz * dz > limit ? 1.0 : 0.0;
  }
  return beyond != 0.0;
}

bool NeighborList::displaced_beyond_half_skin(const ParticleStore& store) const {
  for (std::size_t begin = 0; begin < n_built_; begin += kChunk)
    if (displaced_beyond_half_skin(store, begin, std::min(n_built_, begin + kChunk))) return true;
  return false;
}

bool NeighborList::update(ParticleStore& store, const SearchBox& box, long substep) {
  return update_with(store, box, substep, nullptr);
}

bool NeighborList::update(ParticleStore& store, const SearchBox& box, long substep, bool displaced) {
  return update_with(store, box, substep, &displaced);
}

bool NeighborList::update_with(ParticleStore& store, const SearchBox& box, long substep, const bool* displaced) {
  bool rebuild = !built_ || store.size() != n_built_;
  if (!rebuild && substep_unknown_) {
    last_build_substep_ = substep - 1;  // build() was called directly, just before this substep
    substep_unknown_ = false;
  }
  if (!rebuild && settings_.rebuild_interval > 0 && substep - last_build_substep_ >= settings_.rebuild_interval)
    rebuild = true;
  if (!rebuild) rebuild = displaced ? *displaced : displaced_beyond_half_skin(store);
  if (rebuild) {
    build(store, box);
    last_build_substep_ = substep;
    substep_unknown_ = false;
  }
  return rebuild;
}

}  // namespace tribofix::des

// Neighbour search: linked cells + a Verlet list with a skin (issue 3 item 4).
//
// The list holds every pair (i, j) with |x_i - x_j| < r_i + r_j + skin, each pair once (half
// list, CSR by i). It is rebuilt when the largest displacement since the last build exceeds half
// the skin (so no contact can be missed in between), or every NEIGHBOR_SEARCH_N substeps when
// that is asked for. At a rebuild the particles may be re-sorted by cell for memory locality.
//
// Per-pair payloads (the tangential spring of a contact, its maximum overlap, ...) live here,
// aligned with the pair slots, and are carried across rebuilds and re-sorts by particle id, so
// a contact keeps its history for as long as the pair stays in the list.
//
// No allocation in steady state: buffers grow at rebuilds only (capacity is kept).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "des/large_page_allocator.h"
#include "des/particle_store.h"

namespace tribofix::des {

struct SearchBox {
  std::array<double, 3> lo{0.0, 0.0, 0.0};
  std::array<double, 3> hi{1.0, 1.0, 1.0};
};

class NeighborList {
 public:
  struct Settings {
    double skin = 0.0;            // m, added to r_i + r_j; > 0
    long rebuild_interval = 0;    // rebuild at least every n substeps; 0 = displacement only
    long sort_interval = 20;      // re-sort particles by cell every n rebuilds; 0 = never
    double rebuild_margin = 0.0;  // m, the part of the skin that is spare (rebuild when a particle
                                  // moved half of it); 0 = all of it (the DEM's list)
  };
  struct Stats {
    long builds = 0;
    long sorts = 0;
    std::size_t pairs = 0;
  };

  NeighborList() = default;
  explicit NeighborList(Settings settings) : settings_(settings) {}

  // A per-pair payload of `width` doubles; returns its handle. Register before the first build.
  // Orientation::Antisymmetric: the values belong to the pair taken from its row particle to its
  // partner and change sign when a rebuild lists the pair the other way round (the tangential
  // spring: i's displacement relative to j); Symmetric values (contact state) are copied as they are.
  enum class Orientation { Symmetric, Antisymmetric };
  std::size_t add_pair_payload(std::size_t width, Orientation orientation = Orientation::Symmetric);
  double* payload(std::size_t handle);
  std::size_t payload_width(std::size_t handle) const;

  // Builds the list from scratch (may re-sort the particles: permutes every column of store).
  void build(ParticleStore& store, const SearchBox& box);
  // The next build re-sorts the particles whatever the interval (restart points).
  void request_sort() { builds_since_sort_ = 0; }
  // Changes the re-sort interval (0 = never): the parallel DEM keeps its ghost rows after the
  // owned ones, so its list must not permute the store (model/parallel/dem_parallel.h).
  void set_sort_interval(long interval) { settings_.sort_interval = interval; }
  // Changes the forced rebuild interval (0 = displacement only). The parallel DEM rebuilds the
  // list itself at the displacement rule and skips the list's own test, so a build in between
  // would leave the list without that guarantee: it sets 0.
  void set_rebuild_interval(long interval) { settings_.rebuild_interval = interval; }
  // Only pairs with at least one of the rows [0, rows) (default: all rows). The parallel DEM
  // keeps copies of foreign particles (ghosts) after its own rows: a pair of two ghosts is
  // computed by their owners, so listing it would only cost time.
  // With cross_pairs_once, a pair of an own row and a copy (a row from `rows` on) is listed only
  // when tfx_computes_cross_pair(own id, copy id): of the two ranks that hold such a pair, exactly
  // one lists it (the parallel DEM computes every pair once).
  void set_paired_rows(std::size_t rows, bool cross_pairs_once = false) {
    paired_rows_ = rows;
    cross_pairs_once_ = cross_pairs_once;
  }
  // Rebuilds when needed (displacement > skin/2, or the interval); true when it rebuilt.
  bool update(ParticleStore& store, const SearchBox& box, long substep);
  // For a caller that moves the particles block by block (the DEM's fused sweep) and so can
  // test each block while it is in cache: whether any particle of [begin, end) moved more than
  // skin/2 since the last build, and the update() that takes the answer for all particles.
  bool displaced_beyond_half_skin(const ParticleStore& store, std::size_t begin, std::size_t end) const;
  bool update(ParticleStore& store, const SearchBox& box, long substep, bool displaced);

  // Pairs of particle i: partners()[offsets()[i] .. offsets()[i+1]), slot = position in partners().
  std::span<const std::uint32_t> offsets() const { return offsets_; }
  std::span<const std::uint32_t> partners() const { return partners_; }
  std::size_t pair_count() const { return partners_.size(); }

  const Settings& settings() const { return settings_; }
  const Stats& stats() const { return stats_; }
  std::size_t bytes() const;  // memory held, for the benchmark's bytes per particle

 private:
  bool displaced_beyond_half_skin(const ParticleStore& store) const;
  bool update_with(ParticleStore& store, const SearchBox& box, long substep, const bool* displaced);
  void setup_grid(const ParticleStore& store, const SearchBox& box);
  void bin_particles(const ParticleStore& store);
  void collect_carried_payloads();
  void build_pairs(const ParticleStore& store);
  void build_pairs_by_cell_pairs(const ParticleStore& store);  // rows not in cell order
  void restore_payloads();

  Settings settings_;
  Stats stats_;
  long builds_since_sort_ = 0;  // 0: the next build sorts
  bool built_ = false;
  std::size_t n_built_ = 0;            // particle count at the last build
  std::size_t paired_rows_ = static_cast<std::size_t>(-1);  // set_paired_rows
  bool cross_pairs_once_ = false;
  long last_build_substep_ = 0;        // substep of the last build (set by update())
  bool substep_unknown_ = true;        // build() was called directly: take the next substep
  // The arrays the DEM sweep streams every substep: huge pages for large lists.
  LargeVector<std::uint32_t> offsets_;
  LargeVector<std::uint32_t> partners_;
  // Positions and ids at the last build (displacement check; payload keys by id).
  LargeVector<double> x0_, y0_, z0_;
  std::vector<std::int64_t> ids_;
  // Payloads: width and data (slot-major, width doubles a slot) per handle.
  std::vector<std::size_t> payload_widths_;
  std::vector<Orientation> payload_orientations_;
  std::vector<LargeVector<double>> payloads_;
  // Carrying across a rebuild: the old slots with a non-zero payload, as (min id, max id) keys,
  // their values (all handles, packed), and an open-addressing table key -> carried entry.
  std::vector<std::uint64_t> carry_keys_;
  std::vector<double> carry_values_;
  std::vector<std::uint8_t> carry_row_has_larger_id_;  // per carried entry: how the old list held the pair
  std::vector<std::uint64_t> table_keys_;
  std::vector<std::uint32_t> table_entries_;
  // Linked cells: grid, cell of each particle, particles of each cell (counting sort, CSR).
  std::array<std::uint32_t, 3> cells_{1, 1, 1};
  std::array<double, 3> grid_lo_{0.0, 0.0, 0.0};
  std::array<double, 3> inv_cell_width_{0.0, 0.0, 0.0};
  std::vector<std::uint32_t> cell_of_;
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::uint32_t> cell_particles_;
  // Rows not in cell order: the particles copied in cell order (position, radius, row), and the
  // pairs found as (lower row << 32 | partner) before the counting sort into offsets_/partners_.
  struct SlotParticle {
    double x, y, z, r;
    std::uint32_t row;
  };
  std::vector<SlotParticle> slots_;
  std::vector<std::uint64_t> pair_buffer_;
};

}  // namespace tribofix::des

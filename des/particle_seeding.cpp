#include "des/particle_seeding.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <random>
#include <set>
#include <unordered_map>

#include "model/input/validation.h"

namespace tribofix::des {

const char* lattice_name(Lattice lattice) { return lattice == Lattice::Cubic ? "CUBIC" : "HEXA"; }

namespace {

constexpr const char* kAxis[] = {"x", "y", "z"};

std::string index_text(int ic, int m) { return "(" + std::to_string(ic) + "," + std::to_string(m) + ")"; }

double particle_volume(double d) { return std::numbers::pi / 6.0 * d * d * d; }

// More particles than one seeding may ask for: beyond it counts are clamped (and refused).
constexpr double kMostParticles = 2147483647.0;

// Sites first, first + step, ... not above `last` (round-off tolerant).
std::size_t sites(double first, double step, double last, double scale) {
  const double eps = 1e-9 * scale;
  if (first > last + eps) return 0;
  return static_cast<std::size_t>(std::min(std::floor((last - first + eps) / step), kMostParticles)) + 1;
}

// The lattice of one phase in one region, as lines of sites along x: line (j, k) is layer j (y)
// and row k (z); its sites are x_first(j, k) + i * x_step for i < x_count(j, k).
class LatticeGeometry {
 public:
  LatticeGeometry(const BoxRegion& box, double y_floor, const SeedPhase& phase) {
    const double d = phase.diameter;
    r_ = 0.5 * d;
    std::array<double, 3> gap{};
    for (std::size_t a = 0; a < 3; ++a) gap[a] = phase.spacing * phase.space_factor[a] * d;
    const double min_gap = std::min({gap[0], gap[1], gap[2]});
    for (std::size_t a = 0; a < 3; ++a)
      amp_[a] = phase.lattice == Lattice::Cubic ? 0.5 * phase.rand * phase.rand_factor[a] * gap[a]
                                                : 0.25 * phase.rand * phase.rand_factor[a] * min_gap;
    scale_ = d;
    lo_ = box.lo;
    lo_[1] = y_floor;
    for (std::size_t a = 0; a < 3; ++a) last_[a] = box.hi[a] - r_ - amp_[a];
    if (phase.lattice == Lattice::Cubic) {
      kind_ = Kind::Cubic;
      for (std::size_t a = 0; a < 3; ++a) half_[a] = 0.5 * (d + gap[a]);
      layer_step_ = 2.0 * half_[1];
      row_step_ = 2.0 * half_[2];
      x_step_ = 2.0 * half_[0];
      // A region too thin for a row with its gaps (a pseudo-2-D slab about one diameter deep)
      // gets one row at mid z.
      if (rows(0) == 0) single_row_ = true;
    } else {
      for (std::size_t a = 0; a < 3; ++a) half_[a] = r_ + 0.5 * gap[a];  // half the neighbour distance
      x_step_ = 2.0 * half_[0];
      row_step_ = std::sqrt(3.0) * half_[2];
      layer_step_ = 2.0 * std::sqrt(6.0) / 3.0 * half_[1];
      kind_ = Kind::Hexa;
      // Layer B rows sit a third of a row higher in z; without room for one, pack a triangular
      // x-y layer at mid z instead.
      if (rows(0) == 0 || rows(1) == 0) {
        kind_ = Kind::Triangular;
        single_row_ = true;
        layer_step_ = std::sqrt(3.0) * half_[1];
      }
    }
    mid_z_ = 0.5 * (box.lo[2] + box.hi[2]);
  }

  std::size_t layers() const { return sites(lo_[1] + half_[1], layer_step_, last_[1], scale_); }
  double layer_y(std::size_t j) const { return lo_[1] + half_[1] + static_cast<double>(j) * layer_step_; }
  std::size_t rows(std::size_t j) const {
    if (single_row_)
      return (mid_z_ >= lo_[2] + r_ + amp_[2] - 1e-9 * scale_ && mid_z_ <= last_[2] + 1e-9 * scale_) ? 1 : 0;
    return sites(row_z(j, 0), row_step_, last_[2], scale_);
  }
  double row_z(std::size_t j, std::size_t k) const {
    if (single_row_) return mid_z_;
    const double shift = (kind_ == Kind::Hexa && j % 2 == 1) ? row_step_ / 3.0 : 0.0;
    return lo_[2] + half_[2] + shift + static_cast<double>(k) * row_step_;
  }
  double x_first(std::size_t j, std::size_t k) const {
    bool offset = false;
    if (kind_ == Kind::Hexa) offset = (j + k) % 2 == 1;
    if (kind_ == Kind::Triangular) offset = j % 2 == 1;
    return lo_[0] + half_[0] + (offset ? half_[0] : 0.0);
  }
  double x_step() const { return x_step_; }
  std::size_t x_count(std::size_t j, std::size_t k) const { return sites(x_first(j, k), x_step_, last_[0], scale_); }
  // Top of the lattice above layer j: where the next phase's floor is.
  double top_of_layer(std::size_t j) const { return layer_y(j) + half_[1]; }
  const std::array<double, 3>& amplitude() const { return amp_; }

  // Sites of layer j (they repeat with the parity of j).
  std::size_t per_layer(std::size_t j) const {
    const std::size_t n_rows = rows(j);
    std::size_t total = 0;
    for (std::size_t kp = 0; kp < 2 && kp < n_rows; ++kp) total += ((n_rows - kp + 1) / 2) * x_count(j, kp);
    return total;
  }
  // In double: a huge region of fine particles must not overflow the count (clamped at 1e18).
  std::size_t capacity() const {
    const std::size_t n_layers = layers();
    double total = 0.0;
    for (std::size_t jp = 0; jp < 2 && jp < n_layers; ++jp)
      total += static_cast<double>((n_layers - jp + 1) / 2) * static_cast<double>(per_layer(jp));
    return static_cast<std::size_t>(std::min(total, 1e18));
  }
  // The layer that holds site n (1-based, n <= capacity()): the top layer when n sites are filled.
  std::size_t layer_holding(std::size_t n) const {
    const std::size_t per_pair = per_layer(0) + per_layer(1);
    std::size_t j = per_pair > 0 ? 2 * ((n - 1) / per_pair) : 0;
    std::size_t filled = per_pair > 0 ? ((n - 1) / per_pair) * per_pair : 0;
    while (filled + per_layer(j) < n) filled += per_layer(j++);
    return j;
  }

 private:
  enum class Kind { Cubic, Hexa, Triangular };
  Kind kind_ = Kind::Cubic;
  bool single_row_ = false;  // one row at mid z
  double r_ = 0.0;
  double scale_ = 1.0;
  std::array<double, 3> lo_{};
  std::array<double, 3> last_{};  // largest centre coordinate along each axis
  std::array<double, 3> half_{};  // half pitch (cubic) or half neighbour distance (hexa)
  std::array<double, 3> amp_{};   // largest random displacement along each axis
  double x_step_ = 0.0, row_step_ = 0.0, layer_step_ = 0.0, mid_z_ = 0.0;
};

// splitmix64: a fixed, portable mix of the seed with the region and phase.
std::uint64_t mix(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

std::string amount_text(const SeedPhase& p, int ic) {
  const std::string key = p.amount_keyword + index_text(ic, p.phase);
  switch (p.amount) {
    case SeedPhase::Amount::VolumeFraction:
      if (p.amount_keyword == "IC_EP_G")
        return "IC_EP_G(" + std::to_string(ic) + ") = " + input::message_number(1.0 - p.volume_fraction);
      if (p.amount_keyword == "IC_ROP_S") return key + " = " + input::message_number(p.volume_fraction * p.density);
      return key + " = " + input::message_number(p.volume_fraction);
    case SeedPhase::Amount::Mass: return key + " = " + input::message_number(p.mass) + " kg";
    case SeedPhase::Amount::Count: return key + " = " + std::to_string(p.count);
  }
  return key;
}

}  // namespace

long requested_count(const SeedRegion& region, const SeedPhase& phase) {
  const double vp = particle_volume(phase.diameter);
  double n = 0.0;
  switch (phase.amount) {
    case SeedPhase::Amount::VolumeFraction: n = std::floor(phase.volume_fraction * region.box.volume() / vp); break;
    case SeedPhase::Amount::Mass: n = std::floor(phase.mass / (phase.density * vp)); break;
    case SeedPhase::Amount::Count: return phase.count;
  }
  if (!(n > 0.0)) return 0;
  return static_cast<long>(std::min(n, 1e18));
}

std::size_t lattice_capacity(const BoxRegion& box, double y_floor, const SeedPhase& phase) {
  return LatticeGeometry(box, y_floor, phase).capacity();
}

namespace {

// How many particles each phase of each region gets, and the floor it starts from.
struct PhasePlan {
  std::size_t count = 0;
  double y_floor = 0.0;
};

std::vector<std::vector<PhasePlan>> plan_regions(std::span<const SeedRegion> regions, input::Diagnostics& diagnostics,
                                                 bool& failed) {
  std::vector<std::vector<PhasePlan>> plans;
  for (const SeedRegion& region : regions) {
    std::vector<PhasePlan>& plan = plans.emplace_back();
    double y_floor = region.box.lo[1];
    std::string below;  // what was seeded under the current phase, for messages
    for (const SeedPhase& phase : region.phases) {
      PhasePlan& p = plan.emplace_back();
      p.y_floor = y_floor;
      const long asked = requested_count(region, phase);
      if (asked <= 0) continue;
      if (static_cast<double>(asked) > kMostParticles) {
        diagnostics.error(phase.amount_where, phase.amount_keyword,
                          "IC " + std::to_string(region.ic) + " asks for " + std::to_string(asked) +
                              " particles of phase " + std::to_string(phase.phase) + " (" +
                              amount_text(phase, region.ic) + "), more than one run can hold (at most " +
                              input::message_number(kMostParticles) + ")");
        failed = true;
        continue;
      }
      const LatticeGeometry lattice(region.box, y_floor, phase);
      const std::size_t capacity = lattice.capacity();
      std::size_t n = static_cast<std::size_t>(asked);
      if (capacity < n) {
        const double fits_fraction =
            static_cast<double>(capacity) * particle_volume(phase.diameter) / region.box.volume();
        const std::string im = index_text(region.ic, phase.phase);
        const std::string message =
            "IC " + std::to_string(region.ic) + " asks for " + std::to_string(asked) + " particles of phase " +
            std::to_string(phase.phase) + " (" + amount_text(phase, region.ic) + ", d = " + input::message_number(phase.diameter) +
            " m) but the region holds at most " + std::to_string(capacity) + (below.empty() ? "" : " above " + below) +
            " on a " + lattice_name(phase.lattice) + " lattice with spacing IC_DES_SPACING" + im + " = " +
            input::message_number(phase.spacing) + " d (a solids volume fraction of " + input::message_number(fits_fraction) +
            "); enlarge the region, lower " + phase.amount_keyword +
            (phase.amount_keyword == "IC_EP_G" ? "(" + std::to_string(region.ic) + ")" : im) + " or the spacing" +
            (phase.lattice == Lattice::Cubic ? ", or use IC_DES_LATTICE" + im + " = 'HEXA'" : "");
        if (phase.abort_on_failure) {
          diagnostics.error(phase.amount_where, phase.amount_keyword,
                            message + " (IC_DES_ABORT_ON_FAILED_SEEDING" + im + " = .F. seeds what fits)");
          failed = true;
          continue;
        }
        diagnostics.warning(
            phase.amount_where, phase.amount_keyword,
            message + "; seeding " + std::to_string(capacity) + " as IC_DES_ABORT_ON_FAILED_SEEDING" + im + " = .F.");
        n = capacity;
      }
      p.count = n;
      if (n == 0) continue;
      y_floor = lattice.top_of_layer(lattice.layer_holding(n));
      below +=
          (below.empty() ? "the " : " and ") + std::to_string(n) + " particles of phase " + std::to_string(phase.phase);
    }
  }
  return plans;
}

}  // namespace

bool check_seeding(std::span<const SeedRegion> regions, input::Diagnostics& diagnostics) {
  bool failed = false;
  (void)plan_regions(regions, diagnostics, failed);
  return !failed;
}

std::size_t seed_regions(std::span<const SeedRegion> regions, ParticleStore& store, input::Diagnostics& diagnostics,
                         std::uint64_t seed) {
  const std::size_t first = store.size();
  bool failed = false;
  const std::vector<std::vector<PhasePlan>> plans = plan_regions(regions, diagnostics, failed);
  if (failed) return 0;
  std::size_t total = 0;
  for (const auto& plan : plans)
    for (const PhasePlan& p : plan) total += p.count;
  store.reserve(first + total);
  std::vector<std::size_t> region_of;  // region index of each seeded particle
  region_of.reserve(total);
  for (std::size_t g = 0; g < regions.size(); ++g) {
    const SeedRegion& region = regions[g];
    for (std::size_t q = 0; q < region.phases.size(); ++q) {
      const SeedPhase& phase = region.phases[q];
      const std::size_t n = plans[g][q].count;
      if (n == 0) continue;
      const LatticeGeometry lattice(region.box, plans[g][q].y_floor, phase);
      std::mt19937_64 rng(
          mix(seed ^ mix(static_cast<std::uint64_t>(region.ic) * 64 + static_cast<std::uint64_t>(phase.phase))));
      const std::array<double, 3>& amp = lattice.amplitude();
      const bool displace = phase.rand > 0.0;
      std::size_t added = 0;
      const std::size_t n_layers = lattice.layers();
      for (std::size_t j = 0; j < n_layers && added < n; ++j) {
        const double y = lattice.layer_y(j);
        const std::size_t n_rows = lattice.rows(j);
        for (std::size_t k = 0; k < n_rows && added < n; ++k) {
          const double z = lattice.row_z(j, k);
          const double x0 = lattice.x_first(j, k);
          const std::size_t n_x = lattice.x_count(j, k);
          for (std::size_t i = 0; i < n_x && added < n; ++i) {
            std::array<double, 3> pos{x0 + static_cast<double>(i) * lattice.x_step(), y, z};
            if (displace)
              for (std::size_t a = 0; a < 3; ++a) pos[a] += (2.0 * uniform01(rng) - 1.0) * amp[a];
            const std::size_t p = store.add(pos[0], pos[1], pos[2], 0.5 * phase.diameter, phase.density, phase.phase);
            store.real(Real::VX)[p] = phase.velocity[0];
            store.real(Real::VY)[p] = phase.velocity[1];
            store.real(Real::VZ)[p] = phase.velocity[2];
            region_of.push_back(g);
            ++added;
          }
        }
      }
    }
  }

  // The check after seeding: inside the region, and no two particles overlap.
  const double* x = store.real(Real::X);
  const double* y = store.real(Real::Y);
  const double* z = store.real(Real::Z);
  const double* r = store.real(Real::Radius);
  const std::int64_t* phase_of = store.integer(Int::Phase);
  int reported = 0;
  for (std::size_t p = first; p < store.size(); ++p) {
    const SeedRegion& region = regions[region_of[p - first]];
    const double c[3] = {x[p], y[p], z[p]};
    for (std::size_t a = 0; a < 3; ++a) {
      const double tol = 1e-6 * r[p];
      if (c[a] - r[p] < region.box.lo[a] - tol || c[a] + r[p] > region.box.hi[a] + tol) {
        if (reported++ < 5)
          diagnostics.error({}, "",
                            "seeding error: a particle of phase " + std::to_string(phase_of[p]) + " at (" + input::message_number(x[p]) +
                                ", " + input::message_number(y[p]) + ", " + input::message_number(z[p]) + ") crosses the " + kAxis[a] + " faces of IC " +
                                std::to_string(region.ic));
        failed = true;
        break;
      }
    }
  }
  for (const Overlap& o : find_overlaps(store, first, 5)) {
    const SeedRegion& ra = regions[region_of[o.a - first]];
    const SeedRegion& rb = regions[region_of[o.b - first]];
    std::string message = "seeded particles overlap: phase " + std::to_string(phase_of[o.a]) + " at (" + input::message_number(x[o.a]) +
                          ", " + input::message_number(y[o.a]) + ", " + input::message_number(z[o.a]) + ") of IC " + std::to_string(ra.ic) +
                          " and phase " + std::to_string(phase_of[o.b]) + " at (" + input::message_number(x[o.b]) + ", " + input::message_number(y[o.b]) +
                          ", " + input::message_number(z[o.b]) + ") of IC " + std::to_string(rb.ic) + " are " + input::message_number(o.distance) +
                          " m apart, less than the sum of their radii";
    if (ra.ic != rb.ic)
      message +=
          "; IC regions " + std::to_string(ra.ic) + " and " + std::to_string(rb.ic) + " overlap: make them disjoint";
    diagnostics.error({}, "", message);
    failed = true;
  }
  if (failed) {
    std::vector<std::uint8_t> drop(store.size(), 0);
    std::fill(drop.begin() + static_cast<long>(first), drop.end(), std::uint8_t{1});
    store.remove_flagged(drop);
    return 0;
  }
  return store.size() - first;
}

std::vector<Overlap> find_overlaps(const ParticleStore& store, std::size_t first, std::size_t max_reports) {
  std::vector<Overlap> found;
  const std::size_t n = store.size() > first ? store.size() - first : 0;
  if (n < 2) return found;
  const double* x = store.real(Real::X);
  const double* y = store.real(Real::Y);
  const double* z = store.real(Real::Z);
  const double* r = store.real(Real::Radius);
  double r_max = 0.0;
  std::array<double, 3> lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                           std::numeric_limits<double>::max()};
  std::array<double, 3> hi{-lo[0], -lo[1], -lo[2]};
  for (std::size_t p = first; p < store.size(); ++p) {
    r_max = std::max(r_max, r[p]);
    const double c[3] = {x[p], y[p], z[p]};
    for (std::size_t a = 0; a < 3; ++a) lo[a] = std::min(lo[a], c[a]), hi[a] = std::max(hi[a], c[a]);
  }
  // Cells of edge >= the largest contact distance, holding a few particles each; at most 2^20
  // along an axis.
  double h = std::max(2.0 * r_max, 1e-300);
  const double bbox = (hi[0] - lo[0] + h) * (hi[1] - lo[1] + h) * (hi[2] - lo[2] + h);
  h = std::max(h, std::cbrt(4.0 * bbox / static_cast<double>(n)));
  for (std::size_t a = 0; a < 3; ++a) h = std::max(h, (hi[a] - lo[a]) / 1048000.0);
  const auto cell_of = [&](std::size_t p) {
    const double c[3] = {x[p], y[p], z[p]};
    std::uint64_t key = 0;
    for (std::size_t a = 0; a < 3; ++a) key = (key << 21) | static_cast<std::uint64_t>(std::floor((c[a] - lo[a]) / h));
    return key;
  };
  std::vector<std::pair<std::uint64_t, std::uint32_t>> cells(n);
  for (std::size_t k = 0; k < n; ++k) cells[k] = {cell_of(first + k), static_cast<std::uint32_t>(first + k)};
  std::sort(cells.begin(), cells.end());
  // Unique cells and where their particles start.
  std::vector<std::uint64_t> keys;
  std::vector<std::size_t> start;
  for (std::size_t k = 0; k < n; ++k)
    if (k == 0 || cells[k].first != cells[k - 1].first) keys.push_back(cells[k].first), start.push_back(k);
  start.push_back(n);
  std::unordered_map<std::uint64_t, std::size_t> cell_index;
  cell_index.reserve(keys.size());
  for (std::size_t c = 0; c < keys.size(); ++c) cell_index.emplace(keys[c], c);
  const auto unpack = [](std::uint64_t key, std::size_t a) {
    return static_cast<std::int64_t>((key >> (21 * (2 - a))) & ((1u << 21) - 1));
  };
  for (std::size_t c = 0; c < keys.size(); ++c) {
    const std::int64_t ix = unpack(keys[c], 0), iy = unpack(keys[c], 1), iz = unpack(keys[c], 2);
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const std::int64_t jx = ix + dx, jy = iy + dy, jz = iz + dz;
          if (jx < 0 || jy < 0 || jz < 0) continue;
          const std::uint64_t other = (static_cast<std::uint64_t>(jx) << 42) | (static_cast<std::uint64_t>(jy) << 21) |
                                      static_cast<std::uint64_t>(jz);
          if (other < keys[c]) continue;  // each pair of cells once
          const auto it = cell_index.find(other);
          if (it == cell_index.end()) continue;
          const std::size_t o = it->second;
          for (std::size_t u = start[c]; u < start[c + 1]; ++u) {
            const std::size_t a = cells[u].second;
            for (std::size_t v = (o == c ? u + 1 : start[o]); v < start[o + 1]; ++v) {
              const std::size_t b = cells[v].second;
              const double ddx = x[a] - x[b], ddy = y[a] - y[b], ddz = z[a] - z[b];
              const double reach = (r[a] + r[b]) * (1.0 - 1e-9);
              const double d2 = ddx * ddx + ddy * ddy + ddz * ddz;
              if (d2 < reach * reach) {
                found.push_back({std::min(a, b), std::max(a, b), std::sqrt(d2)});
                if (found.size() >= max_reports) return found;
              }
            }
          }
        }
  }
  return found;
}

DomainExtent domain_extent(const input::Deck& deck) {
  DomainExtent extent;
  const char* const min_names[] = {"X_MIN", "Y_MIN", "Z_MIN"};
  const char* const max_names[] = {"X_MAX", "Y_MAX", "Z_MAX"};
  const char* const length_names[] = {"XLENGTH", "YLENGTH", "ZLENGTH"};
  const auto real = [&](const char* name) -> std::optional<double> {
    if (!deck.registry().find(name)) return std::nullopt;
    return deck.real_if_defined(name);
  };
  for (std::size_t a = 0; a < 3; ++a) {
    const double lo = real(min_names[a]).value_or(0.0);
    std::optional<double> hi = real(max_names[a]);
    if (!hi)
      if (const auto length = real(length_names[a])) hi = lo + *length;
    if (!hi) continue;
    extent.known[a] = true;
    extent.box.lo[a] = lo;
    extent.box.hi[a] = *hi;
  }
  return extent;
}

// ---- from the deck ----

namespace {

const char* const kFaceNames[] = {"IC_X_W", "IC_X_E", "IC_Y_S", "IC_Y_N", "IC_Z_B", "IC_Z_T"};
const char* const kAmountNames[] = {"IC_EP_S", "IC_ROP_S", "IC_DES_SM", "IC_DES_NP"};

bool known(const input::Deck& deck, const char* name) { return deck.registry().find(name) != nullptr; }

std::optional<double> real_at(const input::Deck& deck, const char* name, const input::Index& index) {
  if (!known(deck, name)) return std::nullopt;
  return deck.real_if_defined(name, index);
}

double real_or(const input::Deck& deck, const char* name, const input::Index& index, double fallback) {
  return real_at(deck, name, index).value_or(fallback);
}

// A solids amount written for (ic, m): explicitly set and above 0 (0 asks for nothing, and
// IC_DES_SM / IC_DES_NP default to 0).
struct Given {
  const char* keyword = nullptr;
  double value = 0.0;
};

std::optional<Given> given(const input::Deck& deck, const char* name, int ic, int m) {
  const input::Deck::Entry* e = deck.find(name, input::Index(ic, m));
  if (!e) return std::nullopt;
  double v = 0.0;
  if (const double* d = std::get_if<double>(&e->value))
    v = *d;
  else if (const long* l = std::get_if<long>(&e->value))
    v = static_cast<double>(*l);
  if (v <= 0.0) return std::nullopt;  // IC_EP_S(ic,m) = 0.0: no particles of phase m (GUI files write it)
  return Given{name, v};
}

}  // namespace

std::vector<SeedRegion> seed_regions_from_deck(const input::Deck& deck, const std::string& input_file,
                                               input::Diagnostics& diagnostics) {
  using input::Index;
  using input::location_of;
  std::vector<SeedRegion> regions;
  const auto error = [&](const std::string& keyword, const Index& index, const std::string& message) {
    diagnostics.error(location_of(deck, keyword, input_file, index), keyword, message);
  };
  const long mmax = deck.integer("MMAX");
  const bool two_d = known(deck, "NO_K") && deck.logical("NO_K");

  // Which regions and (region, phase) pairs the deck mentions.
  std::set<int> with_faces;
  std::set<std::pair<int, int>> with_amount;
  for (const auto& [key, entry] : deck.entries()) {
    const std::string& name = key.first;
    for (const char* face : kFaceNames)
      if (name == face) with_faces.insert(key.second.at[0]);
    for (const char* amount : kAmountNames)
      if (name == amount && given(deck, amount, key.second.at[0], key.second.at[1]))
        with_amount.insert({key.second.at[0], key.second.at[1]});
  }
  // One solids phase and only IC_EP_G: the solids take the rest (MFIX).
  if (mmax == 1)
    for (const auto& [key, entry] : deck.entries())
      if (key.first == "IC_EP_G" && with_faces.count(key.second.at[0]) && deck.real("IC_EP_G", key.second) < 1.0)
        with_amount.insert({key.second.at[0], 1});

  std::set<int> regions_with_solids;
  for (const auto& [ic, m] : with_amount) {
    if (!with_faces.count(ic)) {
      for (const char* amount : kAmountNames)
        if (given(deck, amount, ic, m))
          error(amount, Index(ic, m),
                std::string(amount) + index_text(ic, m) + " is given but IC region " + std::to_string(ic) +
                    " has no coordinates; give IC_X_W, IC_X_E, IC_Y_S, IC_Y_N, IC_Z_B and IC_Z_T(" +
                    std::to_string(ic) + ")");
      continue;
    }
    if (m > mmax) {
      for (const char* amount : kAmountNames)
        if (given(deck, amount, ic, m))
          error(amount, Index(ic, m),
                std::string(amount) + index_text(ic, m) + " is for phase " + std::to_string(m) +
                    " but MMAX = " + std::to_string(mmax) + "; raise MMAX or remove it");
      continue;
    }
    regions_with_solids.insert(ic);
  }
  if (two_d && !regions_with_solids.empty()) {
    diagnostics.error(location_of(deck, "NO_K", input_file), "NO_K",
                      "seeding IC regions (GENER_PART_CONFIG = .T.) of a 2-D case (NO_K = .T.) is not implemented");
    return regions;
  }

  const DomainExtent domain = domain_extent(deck);
  for (const int ic : regions_with_solids) {
    const Index at(ic);
    SeedRegion region;
    region.ic = ic;
    bool ok = true;
    for (std::size_t a = 0; a < 3; ++a) {
      const char* lo_name = kFaceNames[2 * a];
      const char* hi_name = kFaceNames[2 * a + 1];
      const auto lo = real_at(deck, lo_name, at);
      const auto hi = real_at(deck, hi_name, at);
      for (const auto& [value, name] : {std::pair{lo, lo_name}, std::pair{hi, hi_name}})
        if (!value)
          error(name, at,
                std::string("IC region ") + std::to_string(ic) + " has solids to seed but no " + name + "(" +
                    std::to_string(ic) + "); a region needs IC_X_W, IC_X_E, IC_Y_S, IC_Y_N, IC_Z_B and IC_Z_T");
      if (!lo || !hi) {
        ok = false;
        continue;
      }
      if (!(*hi > *lo)) {
        error(hi_name, at,
              std::string(hi_name) + "(" + std::to_string(ic) + ") = " + input::message_number(*hi) + " is not above " + lo_name + "(" +
                  std::to_string(ic) + ") = " + input::message_number(*lo) + ": the region has no volume");
        ok = false;
        continue;
      }
      region.box.lo[a] = *lo;
      region.box.hi[a] = *hi;
      if (domain.known[a]) {
        const double tol = 1e-9 * std::max(1.0, domain.box.hi[a] - domain.box.lo[a]);
        const bool below = *lo < domain.box.lo[a] - tol;
        const bool above = *hi > domain.box.hi[a] + tol;
        if (below || above)
          error(below ? lo_name : hi_name, at,
                std::string("IC region ") + std::to_string(ic) + " reaches " + kAxis[a] + " = " +
                    input::message_number(below ? *lo : *hi) + ", outside the domain (" + input::message_number(domain.box.lo[a]) + " to " +
                    input::message_number(domain.box.hi[a]) + " m in " + kAxis[a] + "); particles must be seeded inside the box");
        ok = ok && !below && !above;
      }
    }

    for (int m = 1; m <= mmax; ++m) {
      const Index im(ic, m);
      std::vector<Given> asked;
      for (const char* amount : kAmountNames)
        if (auto g = given(deck, amount, ic, m)) asked.push_back(*g);
      bool from_gas = false;
      if (asked.empty() && mmax == 1 && deck.defined("IC_EP_G", at) && deck.real("IC_EP_G", at) < 1.0) from_gas = true;
      if (asked.empty() && !from_gas) continue;
      if (asked.size() > 1) {
        error(asked[1].keyword, im,
              std::string("conflicting keywords: ") + asked[0].keyword + index_text(ic, m) + " and " +
                  asked[1].keyword + index_text(ic, m) + " both say how many particles of phase " + std::to_string(m) +
                  " to seed in IC " + std::to_string(ic) + "; give one of IC_EP_S, IC_ROP_S, IC_DES_SM, IC_DES_NP");
        ok = false;
        continue;
      }
      SeedPhase phase;
      phase.phase = m;
      const auto dp = real_at(deck, "D_P0", Index(m));
      const auto rho = real_at(deck, "RO_S0", Index(m));
      const std::string asker = from_gas ? std::string("IC_EP_G") : std::string(asked[0].keyword);
      const Index asker_index = from_gas ? at : im;
      if (!dp || !rho) {
        error(!dp ? "D_P0" : "RO_S0", Index(m),
              std::string(!dp ? "D_P0(" : "RO_S0(") + std::to_string(m) + ") is undefined but IC " +
                  std::to_string(ic) + " seeds particles of phase " + std::to_string(m) + " (" + asker +
                  (from_gas ? "(" + std::to_string(ic) + ")" : index_text(ic, m)) + "); give the " +
                  (!dp ? "particle diameter" : "particle density") + " of phase " + std::to_string(m));
        ok = false;
        continue;
      }
      if (known(deck, "IC_PSD_TYPE")) {
        const std::string psd = deck.string("IC_PSD_TYPE", im);
        if (psd != "MONO") {
          error("IC_PSD_TYPE", im,
                "IC_PSD_TYPE" + index_text(ic, m) + " = '" + psd +
                    "': particle size distributions are not implemented; only 'MONO' (every particle D_P0(" +
                    std::to_string(m) + ")) is seeded");
          ok = false;
          continue;
        }
      }
      phase.diameter = *dp;
      phase.density = *rho;
      phase.amount_keyword = asker;
      phase.amount_where = location_of(deck, asker, input_file, asker_index);
      if (from_gas) {
        phase.amount = SeedPhase::Amount::VolumeFraction;
        phase.volume_fraction = 1.0 - deck.real("IC_EP_G", at);
      } else if (asker == "IC_EP_S") {
        phase.amount = SeedPhase::Amount::VolumeFraction;
        phase.volume_fraction = asked[0].value;
      } else if (asker == "IC_ROP_S") {
        phase.amount = SeedPhase::Amount::VolumeFraction;
        phase.volume_fraction = asked[0].value / *rho;
      } else if (asker == "IC_DES_SM") {
        phase.amount = SeedPhase::Amount::Mass;
        phase.mass = asked[0].value;
      } else {
        phase.amount = SeedPhase::Amount::Count;
        phase.count = static_cast<long>(asked[0].value);
      }
      if (phase.amount == SeedPhase::Amount::VolumeFraction && phase.volume_fraction > 1.0) {
        error(asker, asker_index,
              asker + " of IC " + std::to_string(ic) + " gives a solids volume fraction of " +
                  input::message_number(phase.volume_fraction) + " for phase " + std::to_string(m) + "; expected at most 1");
        ok = false;
        continue;
      }
      phase.lattice = deck.string("IC_DES_LATTICE", im) == "CUBIC" ? Lattice::Cubic : Lattice::Hexa;
      phase.spacing = deck.real("IC_DES_SPACING", im);
      phase.space_factor = {deck.real("IC_DES_SPACE_FACTOR_X", im), deck.real("IC_DES_SPACE_FACTOR_Y", im),
                            deck.real("IC_DES_SPACE_FACTOR_Z", im)};
      phase.rand = deck.real("IC_DES_RAND", im);
      phase.rand_factor = {deck.real("IC_DES_RAND_FACTOR_X", im), deck.real("IC_DES_RAND_FACTOR_Y", im),
                           deck.real("IC_DES_RAND_FACTOR_Z", im)};
      phase.velocity = {real_or(deck, "IC_U_S", im, 0.0), real_or(deck, "IC_V_S", im, 0.0),
                        real_or(deck, "IC_W_S", im, 0.0)};
      phase.abort_on_failure = deck.logical("IC_DES_ABORT_ON_FAILED_SEEDING", im);
      region.phases.push_back(std::move(phase));
    }
    if (ok && !region.phases.empty()) regions.push_back(std::move(region));
  }

  // Regions that share volume would seed particles into each other.
  for (std::size_t a = 0; a < regions.size(); ++a)
    for (std::size_t b = a + 1; b < regions.size(); ++b) {
      bool overlap = true;
      for (std::size_t k = 0; k < 3; ++k)
        overlap = overlap && regions[a].box.lo[k] < regions[b].box.hi[k] && regions[b].box.lo[k] < regions[a].box.hi[k];
      if (!overlap) continue;
      const int ia = regions[a].ic, ib = regions[b].ic;
      error("IC_X_W", Index(ib),
            "IC regions " + std::to_string(ia) + " and " + std::to_string(ib) +
                " overlap and both have solids to seed, so their particles would overlap; make the regions disjoint "
                "(they may share faces)");
    }
  return regions;
}

}  // namespace tribofix::des

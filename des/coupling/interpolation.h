// Particle <-> grid transfer for the gas-particle coupling (issue #4 item 3; mfix.md §5.5).
// Independent of the gas solver's classes: a uniform Cartesian grid of cell-centred fields stored
// as plain arrays, x fastest (index = i + nx (j + ny k)).
//
// Schemes, as MFIX defines them (des/calc_interp_weights.f, des/set_filter_des.f,
// des/drag_gs_des0.f, des/drag_gs_des1.f, check_data/check_solids_common_discrete.f):
//  * NONE (or DES_INTERP_ON = .F.): the cell that holds the particle centre (PIJK).
//  * SQUARE_DPVM: over the 27 (3D) neighbouring cells, per direction the fraction of a sphere of
//    radius W/2 (W = DES_INTERP_WIDTH) centred on the particle that lies beyond each face
//    (cap volume h^2 (3r - h)/(4 r^3), h = r - distance to the face), the centre cell keeping the
//    rest; 3D weight = product. Weights of cells outside the domain go to the particle's own cell
//    (MFIX: non-fluid cells -> PIJK). Needs W/2 <= min cell width.
//  * GARG_2012 (Garg et al. 2012): trilinear on the node (cell corner) grid; node values are the
//    average of the cells around the node and cell values the average of their 8 nodes. On a
//    uniform grid both directions reduce to the same separable cell weights per direction
//    (1-ξ)/c_lo, (1-ξ)/c_lo + ξ/c_hi, ξ/c_hi for cells i-1, i, i+1, ξ the fractional position in
//    the cell and c = cells around the node in the domain (2 inside, 1 on the boundary, i.e. a
//    zero-gradient ghost: MFIX's boundary node volumes). Exact for linear fields for particles in
//    cells not touching the boundary; conservative everywhere.
// Which transfers use the stencil (MFIX): GARG_2012 -> gas velocity and both depositions (MFIX
// forces DES_INTERP_MEAN_FIELDS), ε_g and ∇p from the own cell; SQUARE_DPVM -> velocity, ε_g, ∇p
// and drag deposition when DES_INTERP_ON, volume deposition when DES_INTERP_MEAN_FIELDS.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace tribofix::des::coupling {

struct Grid {
  std::array<double, 3> lo{0.0, 0.0, 0.0};  // m, lower corner
  std::array<double, 3> dx{1.0, 1.0, 1.0};  // m, cell widths
  std::array<int, 3> cells{1, 1, 1};        // cells per direction (1 in z: 2D, 9-cell stencil)

  std::size_t size() const {
    return static_cast<std::size_t>(cells[0]) * static_cast<std::size_t>(cells[1]) * static_cast<std::size_t>(cells[2]);
  }
  std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(cells[0]) * (static_cast<std::size_t>(j) + static_cast<std::size_t>(cells[1]) * static_cast<std::size_t>(k));
  }
  std::array<int, 3> ijk(std::size_t index) const;
  double cell_volume() const { return dx[0] * dx[1] * dx[2]; }
  std::array<double, 3> centre(int i, int j, int k) const {
    return {lo[0] + (i + 0.5) * dx[0], lo[1] + (j + 0.5) * dx[1], lo[2] + (k + 0.5) * dx[2]};
  }
  // The cell holding point (x, y, z), clamped into the grid (MFIX PIJK).
  // Inline: called for every particle every DEM substep (the binning).
  std::array<int, 3> cell_of(double x, double y, double z) const {
    const double p[3] = {x, y, z};
    std::array<int, 3> c{};
    for (std::size_t d = 0; d < 3; ++d) {
      const double f = std::floor((p[d] - lo[d]) / dx[d]);
      c[d] = f < 0.0 ? 0 : (f >= cells[d] ? cells[d] - 1 : static_cast<int>(f));
    }
    return c;
  }
};

enum class InterpScheme { None, Garg2012, SquareDpvm };

struct InterpolationSettings {
  InterpScheme scheme = InterpScheme::None;  // DES_INTERP_SCHEME
  bool interp_on = false;                    // DES_INTERP_ON
  bool interp_mean_fields = false;           // DES_INTERP_MEAN_FIELDS
  double width = 0.0;                        // DES_INTERP_WIDTH, m (SQUARE_DPVM)
};

// Which transfers use the stencil weights (true) or the own cell (false), per MFIX.
struct StencilUse {
  bool velocity = false;        // u_g -> particle
  bool scalars = false;         // ε_g, ∇p -> particle
  bool volume_deposit = false;  // particle volume -> ε_s
  bool drag_deposit = false;    // F_gp, F_gp v_p -> gas cells
};
StencilUse stencil_use(const InterpolationSettings& s);

// Per-particle weights: up to 27 (cell, weight) pairs summing to 1, plus the own cell.
// compute() reuses its storage: no allocation unless the particle count grows.
class ParticleWeights {
 public:
  static constexpr std::size_t kStencil = 27;

  void compute(const Grid& grid, const InterpolationSettings& s, const double* x, const double* y,
               const double* z, std::size_t n);
  std::size_t size() const { return own_.size(); }
  std::uint32_t own_cell(std::size_t p) const { return own_[p]; }
  std::size_t count(std::size_t p) const { return count_[p]; }
  const std::uint32_t* cells(std::size_t p) const { return cell_.data() + p * kStencil; }
  const double* weights(std::size_t p) const { return weight_.data() + p * kStencil; }

 private:
  std::vector<std::uint32_t> own_;
  std::vector<std::uint8_t> count_;
  std::vector<std::uint32_t> cell_;
  std::vector<double> weight_;
};

// Value of a cell field at particle p: Σ_c W_pc f_c (stencil) or f(own cell).
inline double interpolate(const ParticleWeights& w, std::size_t p, bool use_stencil, const double* field) {
  if (!use_stencil) return field[w.own_cell(p)];
  const std::uint32_t* c = w.cells(p);
  const double* wt = w.weights(p);
  double sum = 0.0;
  for (std::size_t k = 0, n = w.count(p); k < n; ++k) sum += wt[k] * field[c[k]];
  return sum;
}

// sums[c] = Σ_p q[p] W_pc (or q[p] into the own cell): conservative, Σ_c sums = Σ_p q to
// round-off. Overwrites sums (size grid.size()).
void deposit(const ParticleWeights& w, bool use_stencil, const double* q, std::span<double> sums);
// The same over the rows [0, rows) only (rows <= w.size()): on several MPI ranks the owned
// particles deposit and their ghost copies, which follow them, do not (docs/parallel.md
// "CFD-DEM on N ranks").
void deposit(const ParticleWeights& w, bool use_stencil, const double* q, std::span<double> sums, std::size_t rows);

// A cell whose particles fill it (MFIX calc_epg_des.f, "Error 1100: Unphysical gas phase volume
// fraction"), or where DES_EPG_CLIP was applied.
struct OverpackedCell {
  std::size_t cell = 0;             // linear index
  std::array<int, 3> ijk{0, 0, 0};  // 0-based cell indices
  double eps_s = 0.0;               // deposited solids fraction before clipping
  std::size_t particles = 0;        // particles whose centre is in the cell (MFIX PINC)
  bool fatal = false;               // ε_g <= 0: MFIX stops (no DES_EPG_CLIP); else clipped
};

struct VolumeFractionReport {
  std::vector<OverpackedCell> cells;
  std::size_t fatal_count() const;
  std::size_t clipped_count() const;
  // "unphysical gas volume fraction (MFIX Error 1100) in 2 cells: cell (3,4,0) [index 123]:
  // eps_s = 1.04 from 12 particles; ..." (fatal cells), up to max_cells listed.
  std::string message(std::size_t max_cells = 10) const;
};

// ε_s = Σ_p V_p W_pc / V_c, ε_g = 1 - min(packed, ε_s), packed = 1 - DES_EPG_CLIP (undefined: 1)
// (MFIX comp_mean_fields + calc_epg_des.f). Overpacked and clipped cells go to the report
// (cleared first); particle counts are only gathered when there is something to report.
void volume_fractions(const Grid& grid, const ParticleWeights& w, bool use_stencil, const double* particle_volume,
                      std::optional<double> epg_clip, std::span<double> eps_s, std::span<double> eps_g,
                      VolumeFractionReport& report);

// volume_fractions in two parts, for a deposit summed over MPI ranks in between:
// finish_volume_fractions turns the deposited particle volume per cell (eps_s on entry, m^3)
// into ε_s and ε_g and fills the report without particle counts (cleared first); true when it
// reported a cell. count_reported_particles then adds the particles of rows [0, rows) whose
// centre lies in each reported cell.
bool finish_volume_fractions(const Grid& grid, std::optional<double> epg_clip, std::span<double> eps_s,
                             std::span<double> eps_g, VolumeFractionReport& report);
void count_reported_particles(const ParticleWeights& w, std::size_t rows, VolumeFractionReport& report);

}  // namespace tribofix::des::coupling

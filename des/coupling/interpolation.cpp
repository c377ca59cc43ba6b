#include "des/coupling/interpolation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace tribofix::des::coupling {

std::array<int, 3> Grid::ijk(std::size_t index) const {
  const std::size_t nx = static_cast<std::size_t>(cells[0]);
  const std::size_t ny = static_cast<std::size_t>(cells[1]);
  return {static_cast<int>(index % nx), static_cast<int>((index / nx) % ny), static_cast<int>(index / (nx * ny))};
}

StencilUse stencil_use(const InterpolationSettings& s) {
  StencilUse u;
  switch (s.scheme) {
    case InterpScheme::None:
      break;
    case InterpScheme::Garg2012:
      // drag_gs_des0.f: velocity trilinear from the nodes, EP_G(IJK) and P_FORCE(:,IJK) of the own
      // cell; drag and volume deposited through the nodes (DES_INTERP_MEAN_FIELDS forced .T.).
      u.velocity = true;
      u.volume_deposit = true;
      u.drag_deposit = true;
      break;
    case InterpScheme::SquareDpvm:
      // drag_gs_des1.f / calc_pg_grad.f: FILTER_WEIGHT when DES_INTERP_ON; comp_mean_fields when
      // DES_INTERP_MEAN_FIELDS.
      u.velocity = u.scalars = u.drag_deposit = s.interp_on;
      u.volume_deposit = s.interp_mean_fields;
      break;
  }
  return u;
}

namespace {

// Fraction of a sphere of radius r beyond a plane at distance `dist` from its centre
// (MFIX CALC_FILTER_WEIGHTS: cap volume over sphere volume).
double cap_fraction(double dist, double r) {
  if (dist >= r) return 0.0;
  const double h = std::min(r - dist, 2.0 * r);
  return h * h * (3.0 * r - h) * (0.25 / (r * r * r));
}

}  // namespace

void ParticleWeights::compute(const Grid& grid, const InterpolationSettings& s, const double* x, const double* y,
                              const double* z, std::size_t n) {
  own_.resize(n);
  count_.resize(n);
  cell_.resize(n * kStencil);
  weight_.resize(n * kStencil);
  const double* pos[3] = {x, y, z};
  for (std::size_t p = 0; p < n; ++p) {
    const std::array<int, 3> c = grid.cell_of(x[p], y[p], z[p]);
    const auto own = static_cast<std::uint32_t>(grid.index(c[0], c[1], c[2]));
    own_[p] = own;
    std::uint32_t* cells = cell_.data() + p * kStencil;
    double* wt = weight_.data() + p * kStencil;
    if (s.scheme == InterpScheme::None) {
      count_[p] = 1;
      cells[0] = own;
      wt[0] = 1.0;
      continue;
    }
    // Per-direction weights of cells c-1, c, c+1.
    double w1[3][3];
    bool inside[3][3];
    for (int d = 0; d < 3; ++d) {
      const int n_d = grid.cells[d];
      inside[d][0] = c[d] > 0;
      inside[d][1] = true;
      inside[d][2] = c[d] + 1 < n_d;
      const double face_lo = grid.lo[d] + c[d] * grid.dx[d];
      const double xi = std::clamp((pos[d][p] - face_lo) / grid.dx[d], 0.0, 1.0);
      if (n_d == 1) {
        // A single cell across (2D, MFIX DO_K = .F.): no neighbours in this direction.
        w1[d][0] = w1[d][2] = 0.0;
        w1[d][1] = 1.0;
      } else if (s.scheme == InterpScheme::Garg2012) {
        // Node lo shared by c-1 and c (1 cell on the boundary), node hi by c and c+1.
        const double c_lo = inside[d][0] ? 2.0 : 1.0;
        const double c_hi = inside[d][2] ? 2.0 : 1.0;
        w1[d][0] = inside[d][0] ? (1.0 - xi) / c_lo : 0.0;
        w1[d][2] = inside[d][2] ? xi / c_hi : 0.0;
        w1[d][1] = (1.0 - xi) / c_lo + xi / c_hi;
      } else {
        const double r = 0.5 * s.width;
        w1[d][0] = cap_fraction(xi * grid.dx[d], r);
        w1[d][2] = cap_fraction((1.0 - xi) * grid.dx[d], r);
        w1[d][1] = 1.0 - w1[d][0] - w1[d][2];
      }
    }
    std::size_t k = 0;
    double folded = 0.0;
    std::size_t own_slot = 0;
    for (int dk = -1; dk <= 1; ++dk)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const double w = w1[0][di + 1] * w1[1][dj + 1] * w1[2][dk + 1];
          const bool in = inside[0][di + 1] && inside[1][dj + 1] && inside[2][dk + 1];
          if (di == 0 && dj == 0 && dk == 0) {
            own_slot = k;
            cells[k] = own;
            wt[k++] = w;
          } else if (!in) {
            folded += w;  // MFIX: weight of a non-fluid cell goes to the particle's own cell
          } else if (w != 0.0) {
            cells[k] = static_cast<std::uint32_t>(grid.index(c[0] + di, c[1] + dj, c[2] + dk));
            wt[k++] = w;
          }
        }
    wt[own_slot] += folded;
    count_[p] = static_cast<std::uint8_t>(k);
  }
}

void deposit(const ParticleWeights& w, bool use_stencil, const double* q, std::span<double> sums) {
  deposit(w, use_stencil, q, sums, w.size());
}

void deposit(const ParticleWeights& w, bool use_stencil, const double* q, std::span<double> sums, std::size_t rows) {
  std::fill(sums.begin(), sums.end(), 0.0);
  const std::size_t n = std::min(rows, w.size());
  if (!use_stencil) {
    for (std::size_t p = 0; p < n; ++p) sums[w.own_cell(p)] += q[p];
    return;
  }
  for (std::size_t p = 0; p < n; ++p) {
    const std::uint32_t* c = w.cells(p);
    const double* wt = w.weights(p);
    for (std::size_t k = 0, m = w.count(p); k < m; ++k) sums[c[k]] += q[p] * wt[k];
  }
}

std::size_t VolumeFractionReport::fatal_count() const {
  return static_cast<std::size_t>(std::count_if(cells.begin(), cells.end(), [](const OverpackedCell& c) { return c.fatal; }));
}

std::size_t VolumeFractionReport::clipped_count() const { return cells.size() - fatal_count(); }

std::string VolumeFractionReport::message(std::size_t max_cells) const {
  const std::size_t fatal = fatal_count();
  if (fatal == 0) return {};
  std::string text = "unphysical gas volume fraction (MFIX Error 1100: the particles overfill the cell) in " +
                     std::to_string(fatal) + (fatal == 1 ? " cell" : " cells") + ":";
  std::size_t listed = 0;
  for (const OverpackedCell& c : cells) {
    if (!c.fatal) continue;
    if (listed++ == max_cells) {
      text += " ...";
      break;
    }
    char buf[200];
    std::snprintf(buf, sizeof buf, " cell (%d,%d,%d) [index %zu]: eps_s = %.4g from %zu particle%s;", c.ijk[0],
                  c.ijk[1], c.ijk[2], c.cell, c.eps_s, c.particles, c.particles == 1 ? "" : "s");
    text += buf;
  }
  text += " set DES_EPG_CLIP (a gas volume fraction floor, e.g. 0.35) or fix the initial packing";
  return text;
}

void volume_fractions(const Grid& grid, const ParticleWeights& w, bool use_stencil, const double* particle_volume,
                      std::optional<double> epg_clip, std::span<double> eps_s, std::span<double> eps_g,
                      VolumeFractionReport& report) {
  deposit(w, use_stencil, particle_volume, eps_s);
  if (finish_volume_fractions(grid, epg_clip, eps_s, eps_g, report)) count_reported_particles(w, w.size(), report);
}

bool finish_volume_fractions(const Grid& grid, std::optional<double> epg_clip, std::span<double> eps_s,
                             std::span<double> eps_g, VolumeFractionReport& report) {
  report.cells.clear();
  const double inv_vol = 1.0 / grid.cell_volume();
  const double packed = epg_clip ? 1.0 - *epg_clip : 1.0;  // calc_epg_des.f PACKED_EPS
  bool any = false;
  for (std::size_t c = 0; c < eps_s.size(); ++c) {
    eps_s[c] *= inv_vol;
    eps_g[c] = 1.0 - std::min(packed, eps_s[c]);
    const bool clipped = epg_clip && eps_s[c] > packed;
    const bool fatal = eps_g[c] <= 0.0;
    if (clipped || fatal) {
      any = true;
      report.cells.push_back({c, grid.ijk(c), eps_s[c], 0, fatal});
    }
  }
  return any;
}

void count_reported_particles(const ParticleWeights& w, std::size_t rows, VolumeFractionReport& report) {
  // Error path only: particle counts of the reported cells (sorted by cell).
  for (std::size_t p = 0, n = std::min(rows, w.size()); p < n; ++p) {
    const std::uint32_t own = w.own_cell(p);
    const auto it = std::lower_bound(report.cells.begin(), report.cells.end(), static_cast<std::size_t>(own),
                                     [](const OverpackedCell& c, std::size_t v) { return c.cell < v; });
    if (it != report.cells.end() && it->cell == own) ++it->particles;
  }
}

}  // namespace tribofix::des::coupling

#include "electrostatics/long_range_field.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "electrostatics/effective_dipole.h"

namespace tribofix::electrostatics {

void CellField::configure(const Grid& grid, double cutoff, bool centroid, bool cloud_in_cell) {
  cloud_in_cell_ = cloud_in_cell;
  grid_ = grid;
  for (std::size_t a = 0; a < 3; ++a) {
    grid_.cells[a] = std::max(1, grid_.cells[a]);
    width_[a] = (grid_.hi[a] - grid_.lo[a]) / grid_.cells[a];
  }
  cutoff_ = cutoff > 0.0 ? cutoff : std::numeric_limits<double>::infinity();
  centroid_ = centroid;
  const std::size_t n = static_cast<std::size_t>(grid_.cells[0]) * static_cast<std::size_t>(grid_.cells[1]) *
                        static_cast<std::size_t>(grid_.cells[2]);
  charge_.assign(n, 0.0);
  moment_.assign(3 * n, 0.0);
  abs_charge_.assign(n, 0.0);
  target_.assign(n, 0);
  field_.assign(3 * n, 0.0);
  // The field of a unit charge at every cell offset, once (translation invariance of the grid).
  for (std::size_t a = 0; a < 3; ++a) kernel_half_[a] = grid_.cells[a] - 1;
  const int ni = 2 * kernel_half_[0] + 1, nj = 2 * kernel_half_[1] + 1, nk = 2 * kernel_half_[2] + 1;
  const std::size_t offsets = static_cast<std::size_t>(ni) * static_cast<std::size_t>(nj) * static_cast<std::size_t>(nk);
  // The table is 24 bytes per offset: on very large grids the direct sum is used instead.
  use_kernel_ = !centroid_ && offsets <= 4'000'000;
  kernel_.assign(use_kernel_ ? 3 * offsets : 0, 0.0);
  if (!use_kernel_) return;
  for (int dk = -kernel_half_[2]; dk <= kernel_half_[2]; ++dk)
    for (int dj = -kernel_half_[1]; dj <= kernel_half_[1]; ++dj)
      for (int di = -kernel_half_[0]; di <= kernel_half_[0]; ++di) {
        const double d[3] = {di * width_[0], dj * width_[1], dk * width_[2]};
        const double dist = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        if (dist == 0.0 || dist > cutoff_) continue;  // own cell left out; beyond the cut-off nothing
        const std::size_t slot = static_cast<std::size_t>(((dk + kernel_half_[2]) * nj + (dj + kernel_half_[1])) * ni +
                                                          (di + kernel_half_[0]));
        const double scale = coulomb_constant / (dist * dist * dist);  // seed eq. 10 per unit charge
        for (std::size_t a = 0; a < 3; ++a) kernel_[3 * slot + a] = scale * d[a];
      }
}

std::size_t CellField::cell_of(const double x[3]) const {
  std::size_t index[3];
  for (std::size_t a = 0; a < 3; ++a) {
    const double c = std::floor((x[a] - grid_.lo[a]) / width_[a]);
    const double clamped = std::isfinite(c) ? std::clamp(c, 0.0, static_cast<double>(grid_.cells[a] - 1)) : 0.0;
    index[a] = static_cast<std::size_t>(clamped);
  }
  return (index[2] * static_cast<std::size_t>(grid_.cells[1]) + index[1]) * static_cast<std::size_t>(grid_.cells[0]) +
         index[0];
}

std::array<double, 3> CellField::cell_centre(std::size_t cell) const {
  const std::size_t ni = static_cast<std::size_t>(grid_.cells[0]), nj = static_cast<std::size_t>(grid_.cells[1]);
  const std::size_t idx[3] = {cell % ni, (cell / ni) % nj, cell / (ni * nj)};
  std::array<double, 3> c{};
  for (std::size_t a = 0; a < 3; ++a) c[a] = grid_.lo[a] + (static_cast<double>(idx[a]) + 0.5) * width_[a];
  return c;
}

void CellField::append_state(std::vector<double>& out) const {
  for (const std::vector<double>* v : {&charge_, &moment_, &abs_charge_, &field_}) out.insert(out.end(), v->begin(), v->end());
}

bool CellField::restore_state(std::span<const double> state) {
  if (state.size() != charge_.size() + moment_.size() + abs_charge_.size() + field_.size()) return false;
  std::size_t at = 0;
  for (std::vector<double>* v : {&charge_, &moment_, &abs_charge_, &field_}) {
    std::copy(state.begin() + static_cast<std::ptrdiff_t>(at), state.begin() + static_cast<std::ptrdiff_t>(at + v->size()),
              v->begin());
    at += v->size();
  }
  return true;
}

std::vector<double> CellField::sources() const {
  std::vector<double> out;
  out.reserve(charge_.size() + moment_.size() + abs_charge_.size() + target_.size());
  for (const std::vector<double>* v : {&charge_, &moment_, &abs_charge_}) out.insert(out.end(), v->begin(), v->end());
  for (std::uint8_t t : target_) out.push_back(t ? 1.0 : 0.0);
  return out;
}

void CellField::set_sources(std::span<const double> summed) {
  std::size_t at = 0;
  for (std::vector<double>* v : {&charge_, &moment_, &abs_charge_})
    for (double& value : *v) value = summed[at++];
  for (std::uint8_t& t : target_) t = summed[at++] > 0.0 ? 1 : 0;
}

void CellField::clear() {
  std::fill(charge_.begin(), charge_.end(), 0.0);
  std::fill(moment_.begin(), moment_.end(), 0.0);
  std::fill(abs_charge_.begin(), abs_charge_.end(), 0.0);
  std::fill(target_.begin(), target_.end(), std::uint8_t{0});
}

void CellField::add_charge(const double x[3], double q) {
  if (cloud_in_cell_) {
    std::size_t cells[8];
    double weights[8];
    trilinear(x, cells, weights);
    for (std::size_t k = 0; k < 8; ++k) {
      if (weights[k] == 0.0) continue;
      charge_[cells[k]] += weights[k] * q;
      abs_charge_[cells[k]] += weights[k] * std::fabs(q);
      for (std::size_t a = 0; a < 3; ++a) moment_[3 * cells[k] + a] += weights[k] * q * x[a];
    }
    return;
  }
  const std::size_t c = cell_of(x);
  charge_[c] += q;  // seed eq. 9
  abs_charge_[c] += std::fabs(q);
  for (std::size_t a = 0; a < 3; ++a) moment_[3 * c + a] += q * x[a];
}

std::array<double, 3> CellField::source_position(std::size_t cell) const {
  std::array<double, 3> centre = cell_centre(cell);
  // The centroid of a cell whose charges nearly cancel is ill-defined (it runs off to infinity
  // as Q -> 0, while its monopole vanishes): such a cell stays at its centre.
  if (!centroid_ || !(std::fabs(charge_[cell]) > 1e-6 * abs_charge_[cell])) return centre;
  for (std::size_t a = 0; a < 3; ++a) centre[a] = moment_[3 * cell + a] / charge_[cell];
  return centre;
}

void CellField::trilinear(const double x[3], std::size_t cells[8], double weights[8]) const {
  std::size_t lower[3];
  double weight[3];
  for (std::size_t a = 0; a < 3; ++a) {
    const double u = (x[a] - grid_.lo[a]) / width_[a] - 0.5;  // in cell-centre units
    const double top = static_cast<double>(grid_.cells[a] - 1);
    const double clamped = std::isfinite(u) ? std::clamp(u, 0.0, top) : 0.0;
    const double base = std::min(std::floor(clamped), std::max(0.0, top - 1.0));
    lower[a] = static_cast<std::size_t>(base);
    weight[a] = grid_.cells[a] > 1 ? clamped - base : 0.0;
  }
  const std::size_t ni = static_cast<std::size_t>(grid_.cells[0]), nj = static_cast<std::size_t>(grid_.cells[1]);
  for (std::size_t corner = 0; corner < 8; ++corner) {
    std::size_t idx[3];
    double w = 1.0;
    for (std::size_t a = 0; a < 3; ++a) {
      const bool up = (corner >> a) & 1u;
      idx[a] = lower[a] + (up && grid_.cells[a] > 1 ? 1 : 0);
      w *= up ? weight[a] : 1.0 - weight[a];
    }
    cells[corner] = (idx[2] * nj + idx[1]) * ni + idx[0];
    weights[corner] = w;
  }
}

void CellField::field_at(const double x[3], bool interpolate, double out[3]) const {
  if (!interpolate) {
    const double* e = field(cell_of(x));
    for (std::size_t a = 0; a < 3; ++a) out[a] = e[a];
    return;
  }
  std::size_t cells[8];
  double weights[8];
  trilinear(x, cells, weights);
  for (std::size_t a = 0; a < 3; ++a) out[a] = 0.0;
  for (std::size_t c = 0; c < 8; ++c) {
    if (weights[c] == 0.0) continue;
    const double* e = field(cells[c]);
    for (std::size_t a = 0; a < 3; ++a) out[a] += weights[c] * e[a];
  }
}

void CellField::unit_field(std::size_t target, std::size_t source, double out[3]) const {
  out[0] = out[1] = out[2] = 0.0;
  if (target == source) return;
  const auto xt = cell_centre(target);
  const auto xc = cell_centre(source);
  double c2 = 0.0;
  for (std::size_t a = 0; a < 3; ++a) c2 += (xt[a] - xc[a]) * (xt[a] - xc[a]);
  if (c2 > cutoff_ * cutoff_) return;
  const auto xs = source_position(source);
  const double d[3] = {xt[0] - xs[0], xt[1] - xs[1], xt[2] - xs[2]};
  const double dist2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  if (!(dist2 > 0.0)) return;
  const double scale = coulomb_constant / (dist2 * std::sqrt(dist2));
  for (std::size_t a = 0; a < 3; ++a) out[a] = scale * d[a];
}

void CellField::compute() {
  std::vector<std::size_t> sources;
  for (std::size_t c = 0; c < charge_.size(); ++c)
    if (charge_[c] != 0.0) sources.push_back(c);
  sources_last_ = static_cast<long>(sources.size());
  std::fill(field_.begin(), field_.end(), 0.0);
  const int ni = grid_.cells[0], nj = grid_.cells[1];
  const int kni = 2 * kernel_half_[0] + 1, knj = 2 * kernel_half_[1] + 1;
  std::vector<std::array<double, 3>> positions;
  if (!use_kernel_)
    for (std::size_t s : sources) positions.push_back(source_position(s));
  for (std::size_t t = 0; t < charge_.size(); ++t) {
    if (!target_[t]) continue;
    const int ti = static_cast<int>(t % static_cast<std::size_t>(ni));
    const int tj = static_cast<int>((t / static_cast<std::size_t>(ni)) % static_cast<std::size_t>(nj));
    const int tk = static_cast<int>(t / (static_cast<std::size_t>(ni) * static_cast<std::size_t>(nj)));
    double e[3] = {0.0, 0.0, 0.0};
    if (use_kernel_) {
      for (std::size_t s : sources) {
        const int si = static_cast<int>(s % static_cast<std::size_t>(ni));
        const int sj = static_cast<int>((s / static_cast<std::size_t>(ni)) % static_cast<std::size_t>(nj));
        const int sk = static_cast<int>(s / (static_cast<std::size_t>(ni) * static_cast<std::size_t>(nj)));
        const std::size_t slot = static_cast<std::size_t>(((tk - sk + kernel_half_[2]) * knj + (tj - sj + kernel_half_[1])) *
                                                              kni +
                                                          (ti - si + kernel_half_[0]));
        const double q = charge_[s];
        e[0] += q * kernel_[3 * slot];
        e[1] += q * kernel_[3 * slot + 1];
        e[2] += q * kernel_[3 * slot + 2];
      }
    } else {
      const std::array<double, 3> xt = cell_centre(t);
      for (std::size_t k = 0; k < sources.size(); ++k) {
        if (sources[k] == t) continue;
        const double d[3] = {xt[0] - positions[k][0], xt[1] - positions[k][1], xt[2] - positions[k][2]};
        const double dist2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        const double dist = std::sqrt(dist2);
        // The cut-off is between cell centres in both placements (the same cells take part).
        const std::array<double, 3> xs = cell_centre(sources[k]);
        const double c2 = (xt[0] - xs[0]) * (xt[0] - xs[0]) + (xt[1] - xs[1]) * (xt[1] - xs[1]) +
                          (xt[2] - xs[2]) * (xt[2] - xs[2]);
        if (c2 > cutoff_ * cutoff_ || dist == 0.0) continue;
        const double scale = coulomb_constant * charge_[sources[k]] / (dist2 * dist);
        for (std::size_t a = 0; a < 3; ++a) e[a] += scale * d[a];
      }
    }
    for (std::size_t a = 0; a < 3; ++a) field_[3 * t + a] = e[a];
  }
}

}  // namespace tribofix::electrostatics

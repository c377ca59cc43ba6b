// A 7-point ("septadiagonal", as MFIX's) matrix on a structured index box: row r = (i,j,k) with
// i fastest. Stored as MFIX writes its equations: a_P x_P - sum_nb a_nb x_nb = b, with the
// neighbour coefficients a_nb >= 0 for an M-matrix; a neighbour outside the box has a_nb = 0.
// Direction d = 0..5 is west, east, south, north, bottom, top (-x, +x, -y, +y, -z, +z).
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <span>
#include <vector>

namespace tribofix::fluid {

class StencilMatrix {
 public:
  StencilMatrix() = default;
  explicit StencilMatrix(std::array<int, 3> counts) { resize(counts); }
  void resize(std::array<int, 3> counts) {
    counts_ = counts;
    const std::size_t n = size();
    diagonal_.assign(n, 0.0);
    for (auto& c : neighbour_) c.assign(n, 0.0);
  }
  void clear() {
    std::fill(diagonal_.begin(), diagonal_.end(), 0.0);
    for (auto& c : neighbour_) std::fill(c.begin(), c.end(), 0.0);
  }
  // Zeros the rows [begin, end) only (a rank's slab; the other rows are never assembled there).
  void clear_rows(std::size_t begin, std::size_t end) {
    std::fill(diagonal_.begin() + static_cast<std::ptrdiff_t>(begin), diagonal_.begin() + static_cast<std::ptrdiff_t>(end), 0.0);
    for (auto& c : neighbour_)
      std::fill(c.begin() + static_cast<std::ptrdiff_t>(begin), c.begin() + static_cast<std::ptrdiff_t>(end), 0.0);
  }
  std::size_t size() const { return static_cast<std::size_t>(counts_[0]) * counts_[1] * counts_[2]; }
  const std::array<int, 3>& counts() const { return counts_; }
  // Row offset of one step along axis.
  std::size_t stride(int axis) const {
    return axis == 0 ? 1 : (axis == 1 ? static_cast<std::size_t>(counts_[0])
                                      : static_cast<std::size_t>(counts_[0]) * counts_[1]);
  }

  double& diagonal(std::size_t row) { return diagonal_[row]; }
  double diagonal(std::size_t row) const { return diagonal_[row]; }
  // a_nb of direction d (2*axis + upper).
  double& neighbour(int d, std::size_t row) { return neighbour_[static_cast<std::size_t>(d)][row]; }
  double neighbour(int d, std::size_t row) const { return neighbour_[static_cast<std::size_t>(d)][row]; }
  std::span<const double> diagonal_span() const { return diagonal_; }

  // y[r] = (A x)[r] for the rows [begin, end) only (x whole; the other entries of y untouched),
  // with multiply's operations in its order.
  void multiply_rows(std::span<const double> x, std::span<double> y, std::size_t begin, std::size_t end) const {
    const std::size_t n = size();
    for (std::size_t r = begin; r < end; ++r) y[r] = diagonal_[r] * x[r];
    for (int axis = 0; axis < 3; ++axis) {
      const std::size_t s = stride(axis);
      const std::vector<double>& lo = neighbour_[static_cast<std::size_t>(2 * axis)];
      const std::vector<double>& hi = neighbour_[static_cast<std::size_t>(2 * axis + 1)];
      for (std::size_t r = std::max(begin, s); r < end; ++r) y[r] -= lo[r] * x[r - s];
      for (std::size_t r = begin; r < end && r + s < n; ++r) y[r] -= hi[r] * x[r + s];
    }
  }

  // y = A x.
  void multiply(std::span<const double> x, std::span<double> y) const {
    const std::size_t n = size();
    for (std::size_t r = 0; r < n; ++r) y[r] = diagonal_[r] * x[r];
    for (int axis = 0; axis < 3; ++axis) {
      const std::size_t s = stride(axis);
      const std::vector<double>& lo = neighbour_[static_cast<std::size_t>(2 * axis)];
      const std::vector<double>& hi = neighbour_[static_cast<std::size_t>(2 * axis + 1)];
      // a_nb of a row at the box edge is zero, so the guarded ranges below never read outside x.
      for (std::size_t r = s; r < n; ++r) y[r] -= lo[r] * x[r - s];
      for (std::size_t r = 0; r + s < n; ++r) y[r] -= hi[r] * x[r + s];
    }
  }

 private:
  std::array<int, 3> counts_{0, 0, 0};
  std::vector<double> diagonal_;
  std::array<std::vector<double>, 6> neighbour_;
};

}  // namespace tribofix::fluid

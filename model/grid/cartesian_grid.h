// The Cartesian staggered grid of the MFIX box (mfix.md §4.2, §6.1): uniform cells from
// X_MIN..X_MAX (or XLENGTH) and IMAX/JMAX/KMAX; NO_K = .T. makes a 2-D grid of one cell layer in z.
// Scalars (pressure, volume fraction) live at cell centres, velocity component a on the faces
// normal to axis a ("staggered", numerics.pdf §4). Independent of any solver: the gas solver, the
// particle coupling and the electrostatics grid all index cells through it.
//
// Indexing (0-based, i fastest): cell (i,j,k), i in [0,ni), ...; cell id = i + ni*(j + nj*k).
// Faces normal to a: (i,j,k) with the a-index in [0, n_a] (0 and n_a on the box faces); face id
// = i + (ni+da)*(j + (nj+db)*k) where exactly one of the three counts is extended by one.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>

#include "model/geometry/boundary_regions.h"
#include "model/input/deck.h"
#include "model/input/diagnostics.h"

namespace tribofix::grid {

struct CellIndex {
  int i = 0, j = 0, k = 0;
  int& operator[](int a) { return a == 0 ? i : (a == 1 ? j : k); }
  int operator[](int a) const { return a == 0 ? i : (a == 1 ? j : k); }
};

class CartesianGrid {
 public:
  CartesianGrid() = default;
  // lo/hi: the box; cells per axis (>= 1); two_d: NO_K (one layer in z, no z fluxes).
  CartesianGrid(const geometry::Box& box, std::array<int, 3> cells, bool two_d);

  // The grid of a deck (X_MIN..Z_MAX or XLENGTH..ZLENGTH, IMAX/JMAX/KMAX, NO_K); problems go to
  // diagnostics as file:line: KEYWORD: message, and then nullopt is returned.
  static std::optional<CartesianGrid> from_deck(const input::Deck& deck, const std::string& input_file,
                                                input::Diagnostics& diagnostics);

  const geometry::Box& box() const { return box_; }
  int cells(int axis) const { return n_[static_cast<std::size_t>(axis)]; }
  std::array<int, 3> cells() const { return n_; }
  double spacing(int axis) const { return d_[static_cast<std::size_t>(axis)]; }
  bool two_d() const { return two_d_; }
  // Axes that carry a velocity equation: x, y, and z unless NO_K.
  int active_axes() const { return two_d_ ? 2 : 3; }
  std::size_t cell_count() const { return static_cast<std::size_t>(n_[0]) * n_[1] * n_[2]; }
  double cell_volume() const { return d_[0] * d_[1] * d_[2]; }
  // Area of a face normal to axis.
  double face_area(int axis) const { return cell_volume() / spacing(axis); }

  std::size_t cell(int i, int j, int k) const {
    return static_cast<std::size_t>(i) + static_cast<std::size_t>(n_[0]) * (static_cast<std::size_t>(j) +
                                                                            static_cast<std::size_t>(n_[1]) * k);
  }
  std::size_t cell(const CellIndex& c) const { return cell(c.i, c.j, c.k); }
  CellIndex cell_index(std::size_t id) const;
  bool inside(const CellIndex& c) const {
    return c.i >= 0 && c.j >= 0 && c.k >= 0 && c.i < n_[0] && c.j < n_[1] && c.k < n_[2];
  }
  // The cell holding a point (clamped into the box), e.g. a particle's.
  CellIndex cell_of(const std::array<double, 3>& x) const;

  // Faces normal to axis: counts per direction and ids.
  std::array<int, 3> face_counts(int axis) const {
    std::array<int, 3> c = n_;
    c[static_cast<std::size_t>(axis)] += 1;
    return c;
  }
  std::size_t face_count(int axis) const {
    const std::array<int, 3> c = face_counts(axis);
    return static_cast<std::size_t>(c[0]) * c[1] * c[2];
  }
  std::size_t face(int axis, int i, int j, int k) const {
    const std::array<int, 3> c = face_counts(axis);
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(c[0]) * (static_cast<std::size_t>(j) + static_cast<std::size_t>(c[1]) * k);
  }
  std::size_t face(int axis, const CellIndex& f) const { return face(axis, f.i, f.j, f.k); }
  CellIndex face_index(int axis, std::size_t id) const;

  // Coordinates: cell centre along axis, face position along axis (face index 0..n).
  double centre(int axis, int index) const { return box_.lo[static_cast<std::size_t>(axis)] + (index + 0.5) * spacing(axis); }
  double face_position(int axis, int index) const { return box_.lo[static_cast<std::size_t>(axis)] + index * spacing(axis); }
  std::array<double, 3> cell_centre(const CellIndex& c) const { return {centre(0, c.i), centre(1, c.j), centre(2, c.k)}; }

 private:
  geometry::Box box_;
  std::array<int, 3> n_{1, 1, 1};
  std::array<double, 3> d_{1.0, 1.0, 1.0};
  bool two_d_ = false;
};

}  // namespace tribofix::grid

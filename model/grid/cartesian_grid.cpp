#include "model/grid/cartesian_grid.h"

#include <algorithm>
#include <cmath>

#include "model/input/validation.h"

namespace tribofix::grid {

CartesianGrid::CartesianGrid(const geometry::Box& box, std::array<int, 3> cells, bool two_d)
    : box_(box), n_(cells), two_d_(two_d) {
  if (two_d_) n_[2] = 1;
  for (std::size_t a = 0; a < 3; ++a) d_[a] = (box_.hi[a] - box_.lo[a]) / n_[a];
}

CellIndex CartesianGrid::cell_index(std::size_t id) const {
  CellIndex c;
  c.i = static_cast<int>(id % static_cast<std::size_t>(n_[0]));
  id /= static_cast<std::size_t>(n_[0]);
  c.j = static_cast<int>(id % static_cast<std::size_t>(n_[1]));
  c.k = static_cast<int>(id / static_cast<std::size_t>(n_[1]));
  return c;
}

CellIndex CartesianGrid::face_index(int axis, std::size_t id) const {
  const std::array<int, 3> c = face_counts(axis);
  CellIndex f;
  f.i = static_cast<int>(id % static_cast<std::size_t>(c[0]));
  id /= static_cast<std::size_t>(c[0]);
  f.j = static_cast<int>(id % static_cast<std::size_t>(c[1]));
  f.k = static_cast<int>(id / static_cast<std::size_t>(c[1]));
  return f;
}

CellIndex CartesianGrid::cell_of(const std::array<double, 3>& x) const {
  CellIndex c;
  for (int a = 0; a < 3; ++a) {
    const auto s = static_cast<std::size_t>(a);
    const double t = std::floor((x[s] - box_.lo[s]) / d_[s]);
    c[a] = std::clamp(static_cast<int>(std::isfinite(t) ? t : 0.0), 0, n_[s] - 1);
  }
  return c;
}

std::optional<CartesianGrid> CartesianGrid::from_deck(const input::Deck& deck, const std::string& input_file,
                                                      input::Diagnostics& diagnostics) {
  static const char* const names[3][4] = {{"X_MIN", "X_MAX", "XLENGTH", "IMAX"},
                                          {"Y_MIN", "Y_MAX", "YLENGTH", "JMAX"},
                                          {"Z_MIN", "Z_MAX", "ZLENGTH", "KMAX"}};
  const bool two_d = deck.logical("NO_K");
  geometry::Box box;
  std::array<int, 3> cells{1, 1, 1};
  bool ok = true;
  for (std::size_t a = 0; a < 3; ++a) {
    const std::string min_name = names[a][0], max_name = names[a][1], length_name = names[a][2],
                      count_name = names[a][3];
    const bool has_length = deck.defined(length_name), has_max = deck.defined(max_name);
    if (has_length && has_max) {
      diagnostics.error(input::location_of(deck, length_name, input_file), length_name,
                        "conflicting keywords: " + length_name + " and " + max_name +
                            " both give the domain size; expected " + min_name + "/" + max_name + " or " +
                            length_name);
      ok = false;
      continue;
    }
    box.lo[a] = deck.real_if_defined(min_name).value_or(0.0);
    if (has_max) box.hi[a] = deck.real(max_name);
    else if (has_length) box.hi[a] = box.lo[a] + deck.real(length_name);
    else {
      diagnostics.error({input_file, 0}, max_name,
                        "the gas grid needs the domain size along " + std::string(1, "xyz"[a]) + ": expected " +
                            min_name + " and " + max_name + " (or " + length_name + "), in m");
      ok = false;
      continue;
    }
    if (!(box.hi[a] > box.lo[a])) {
      diagnostics.error(input::location_of(deck, has_max ? max_name : length_name, input_file),
                        has_max ? max_name : length_name,
                        max_name + " must be larger than " + min_name + " (the box is empty); expected a positive extent");
      ok = false;
    }
    if (a == 2 && two_d) {
      // MFIX sets KMAX = 1 for NO_K; a larger KMAX would be silently dropped, so say it.
      if (deck.defined(count_name) && deck.integer(count_name) != 1)
        diagnostics.warning(input::location_of(deck, count_name, input_file), count_name,
                            "NO_K = .T. makes a 2-D grid of one cell layer in z: KMAX = " +
                                std::to_string(deck.integer(count_name)) + " is replaced by 1, as in MFIX");
      continue;
    }
    if (!deck.defined(count_name)) {
      diagnostics.error({input_file, 0}, count_name,
                        "the gas grid needs the number of cells along " + std::string(1, "xyz"[a]) + ": expected " +
                            count_name + " = N (N >= 1)" + (a == 2 ? ", or NO_K = .T. for a 2-D case" : ""));
      ok = false;
      continue;
    }
    cells[a] = static_cast<int>(deck.integer(count_name));
  }
  if (!ok) return std::nullopt;
  return CartesianGrid(box, cells, two_d);
}

}  // namespace tribofix::grid

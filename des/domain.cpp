#include "des/domain.h"

#include "model/input/deck.h"
#include "model/input/diagnostics.h"
#include "model/input/validation.h"

namespace tribofix::des {

Domain Domain::box(std::array<double, 3> lo, std::array<double, 3> hi, bool walls) {
  Domain d;
  d.lo = lo;
  d.hi = hi;
  if (walls)
    for (int axis = 0; axis < 3; ++axis) {
      d.walls.push_back({2 * axis + 1, axis, lo[static_cast<std::size_t>(axis)], 1.0});
      d.walls.push_back({2 * axis + 2, axis, hi[static_cast<std::size_t>(axis)], -1.0});
    }
  return d;
}

Domain Domain::from_deck(const input::Deck& deck, const std::string& input_file, input::Diagnostics& diagnostics) {
  static const char* const axes[3][3] = {{"X_MIN", "X_MAX", "XLENGTH"}, {"Y_MIN", "Y_MAX", "YLENGTH"}, {"Z_MIN", "Z_MAX", "ZLENGTH"}};
  std::array<double, 3> lo{}, hi{};
  bool ok = true;
  for (std::size_t a = 0; a < 3; ++a) {
    const std::string min_name = axes[a][0], max_name = axes[a][1], length_name = axes[a][2];
    const bool has_length = deck.defined(length_name);
    const bool has_max = deck.defined(max_name);
    if (has_length && has_max) {
      diagnostics.error(input::location_of(deck, length_name, input_file), length_name,
                        "conflicting keywords: " + length_name + " and " + max_name + " both give the domain size; "
                        "use " + min_name + "/" + max_name + " or " + length_name);
      ok = false;
      continue;
    }
    lo[a] = deck.real_if_defined(min_name).value_or(0.0);
    if (has_max) {
      hi[a] = deck.real(max_name);
    } else if (has_length) {
      hi[a] = lo[a] + deck.real(length_name);
    } else {
      diagnostics.error({input_file, 0}, max_name,
                        "the DEM domain needs its size along " + std::string(1, "xyz"[a]) + ": give " + min_name +
                            " and " + max_name + " (or " + length_name + "), in m");
      ok = false;
      continue;
    }
    if (!(hi[a] > lo[a])) {
      diagnostics.error(input::location_of(deck, has_max ? max_name : length_name, input_file),
                        has_max ? max_name : length_name,
                        max_name + " must be larger than " + min_name + " (the box is empty)");
      ok = false;
    }
  }
  Domain d = box(lo, hi, ok && deck.logical("BC_DEFAULT_WALLS"));
  return d;
}

}  // namespace tribofix::des

// The DEM domain: the box of the case and its walls (issue 3 item 3).
//
// The box comes from X_MIN..Z_MAX, or XLENGTH/YLENGTH/ZLENGTH with the minimum at 0 (MFIX's two
// ways). With BC_DEFAULT_WALLS = .T. (MFIX default) its six faces are walls: contact planes with
// the wall parameters. Wall numbers: 1..6 = x-, x+, y-, y+, z-, z+ (the j_id of a wall contact
// event is -wall). A particle whose centre leaves the box is an escape: counted and reported.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "des/neighbor_list.h"

namespace tribofix::input {
class Deck;
class Diagnostics;
}  // namespace tribofix::input

namespace tribofix::des {

struct Wall {
  int number = 0;           // 1..6 for the box faces
  int axis = 0;             // 0 x, 1 y, 2 z
  double position = 0.0;    // plane coordinate along axis, m
  double inward = 1.0;      // +1: the domain is on the positive side of the plane
};

struct Domain {
  std::array<double, 3> lo{0.0, 0.0, 0.0};
  std::array<double, 3> hi{0.0, 0.0, 0.0};
  std::vector<Wall> walls;

  SearchBox search_box() const { return {lo, hi}; }
  bool contains(double x, double y, double z) const {
    return x >= lo[0] && x <= hi[0] && y >= lo[1] && y <= hi[1] && z >= lo[2] && z <= hi[2];
  }

  // A box with all six faces as walls (tests, benchmarks).
  static Domain box(std::array<double, 3> lo, std::array<double, 3> hi, bool walls = true);
  // From the keywords; problems go to diagnostics as file:line: KEYWORD: message.
  static Domain from_deck(const input::Deck& deck, const std::string& input_file, input::Diagnostics& diagnostics);
};

}  // namespace tribofix::des

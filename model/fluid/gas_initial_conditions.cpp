#include "model/fluid/gas_initial_conditions.h"

#include <set>

#include "model/input/validation.h"

namespace tribofix::fluid {
namespace {

constexpr const char* kLow[3] = {"IC_X_W", "IC_Y_S", "IC_Z_B"};
constexpr const char* kHigh[3] = {"IC_X_E", "IC_Y_N", "IC_Z_T"};

struct IcRegion {
  int index = 0;
  geometry::Box box;
};

std::vector<IcRegion> ic_regions(const input::Deck& deck, const grid::CartesianGrid& grid, const std::string& input_file,
                                 input::Diagnostics* diagnostics) {
  std::set<int> mentioned;
  for (const auto& [key, entry] : deck.entries()) {
    for (int a = 0; a < 3; ++a)
      if (key.first == kLow[a] || key.first == kHigh[a]) mentioned.insert(key.second.at[0]);
  }
  std::vector<IcRegion> regions;
  for (const int ic : mentioned) {
    IcRegion r;
    r.index = ic;
    bool complete = true;
    for (std::size_t a = 0; a < 3; ++a) {
      const auto lo = deck.real_if_defined(kLow[a], ic), hi = deck.real_if_defined(kHigh[a], ic);
      if (a == 2 && grid.two_d() && !lo && !hi) {
        r.box.lo[a] = grid.box().lo[a];
        r.box.hi[a] = grid.box().hi[a];
        continue;
      }
      if (!lo || !hi) {
        if (diagnostics)
          diagnostics->error(input::location_of(deck, lo ? kHigh[a] : kLow[a], input_file, ic), lo ? kHigh[a] : kLow[a],
                             "IC region " + std::to_string(ic) + " is incomplete; expected all six of IC_X_W .. IC_Z_T");
        complete = false;
        break;
      }
      r.box.lo[a] = *lo;
      r.box.hi[a] = *hi;
    }
    if (complete) regions.push_back(r);
  }
  return regions;
}

bool holds(const geometry::Box& box, const std::array<double, 3>& x) {
  for (std::size_t a = 0; a < 3; ++a)
    if (x[a] < box.lo[a] || x[a] > box.hi[a]) return false;
  return true;
}

}  // namespace

void check_gas_initial_conditions(const input::Deck& deck, const grid::CartesianGrid& grid, bool ideal_gas,
                                  const std::string& input_file, input::Diagnostics& diagnostics) {
  for (const IcRegion& r : ic_regions(deck, grid, input_file, &diagnostics)) {
    const input::Index at(r.index);
    if (const auto ep = deck.real_if_defined("IC_EP_G", at); ep && !(*ep > 0.0 && *ep <= 1.0))
      diagnostics.error(input::location_of(deck, "IC_EP_G", input_file, at), "IC_EP_G",
                        "IC_EP_G(" + std::to_string(r.index) + ") = " + input::message_number(*ep) +
                            "; expected 0 < IC_EP_G <= 1");
    if (const auto t = deck.real_if_defined("IC_T_G", at); t && !(*t > 0.0))
      diagnostics.error(input::location_of(deck, "IC_T_G", input_file, at), "IC_T_G",
                        "IC_T_G(" + std::to_string(r.index) + ") = " + input::message_number(*t) +
                            "; expected an absolute temperature > 0 K");
    if (ideal_gas && !deck.defined("IC_T_G", at))
      diagnostics.error(input::location_of(deck, "IC_X_W", input_file, at), "IC_T_G",
                        "the ideal gas (MW_AVG) needs the gas temperature of IC region " + std::to_string(r.index) +
                            ": expected IC_T_G(" + std::to_string(r.index) + ") in K");
  }
}

void apply_gas_initial_conditions(GasSolver& solver, const input::Deck& deck, const std::string& input_file,
                                  input::Diagnostics& diagnostics) {
  const grid::CartesianGrid& grid = solver.grid();
  const std::vector<IcRegion> regions = ic_regions(deck, grid, input_file, nullptr);
  std::span<double> ep = solver.volume_fraction();
  std::span<double> p = solver.pressure_field();
  std::span<double> t = solver.temperature_field();
  bool hydrostatic = regions.empty();
  std::size_t uncovered = 0;
  for (std::size_t c = 0; c < grid.cell_count(); ++c) {
    const std::array<double, 3> x = grid.cell_centre(grid.cell_index(c));
    bool covered = false;
    for (const IcRegion& r : regions) {
      if (!holds(r.box, x)) continue;
      covered = true;
      const input::Index at(r.index);
      ep[c] = deck.real_if_defined("IC_EP_G", at).value_or(1.0);
      if (const auto pg = deck.real_if_defined("IC_P_G", at)) p[c] = *pg;
      else hydrostatic = true;
      if (const auto tg = deck.real_if_defined("IC_T_G", at)) t[c] = *tg;
    }
    if (!covered) ++uncovered;
  }
  static const char* const velocity[3] = {"IC_U_G", "IC_V_G", "IC_W_G"};
  for (int a = 0; a < grid.active_axes(); ++a) {
    std::span<double> u = solver.velocity_field(a);
    for (std::size_t f = 0; f < u.size(); ++f) {
      const grid::CellIndex fi = grid.face_index(a, f);
      std::array<double, 3> x{};
      for (int b = 0; b < 3; ++b)
        x[static_cast<std::size_t>(b)] = b == a ? grid.face_position(b, fi[b]) : grid.centre(b, fi[b]);
      for (const IcRegion& r : regions)
        if (holds(r.box, x)) u[f] = deck.real_if_defined(velocity[a], r.index).value_or(0.0);
    }
  }
  if (uncovered > 0)
    diagnostics.warning({input_file, 0}, "IC_X_W",
                        std::to_string(uncovered) + " gas cell(s) lie in no IC region: they start with EP_G = 1 and "
                                                    "no velocity (MFIX would stop; expected IC regions covering the box)");
  if (hydrostatic) solver.set_hydrostatic_pressure();
  solver.finish_initialisation();
}

}  // namespace tribofix::fluid

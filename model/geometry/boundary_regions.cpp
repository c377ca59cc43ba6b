#include "model/geometry/boundary_regions.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>

#include "model/input/validation.h"

namespace tribofix::geometry {

namespace {

using input::Index;

// Low and high coordinate keywords per axis.
constexpr const char* kLow[3] = {"BC_X_W", "BC_Y_S", "BC_Z_B"};
constexpr const char* kHigh[3] = {"BC_X_E", "BC_Y_N", "BC_Z_T"};
constexpr char kAxis[3] = {'x', 'y', 'z'};
constexpr const char* kBoxLow[3] = {"X_MIN", "Y_MIN", "Z_MIN"};
constexpr const char* kBoxHigh[3] = {"X_MAX", "Y_MAX", "Z_MAX"};

struct TypeName {
  const char* name;
  std::optional<BcType> type;  // nullopt: known to MFIX, refused here (cut cells)
};

// The short and long forms of MFIX (bc_mod VALID_BC_TYPE); DUMMY is handled before.
const TypeName kTypes[] = {
    {"MASS_INFLOW", BcType::MassInflow},     {"MI", BcType::MassInflow},
    {"MASS_OUTFLOW", BcType::MassOutflow},   {"MO", BcType::MassOutflow},
    {"P_INFLOW", BcType::PressureInflow},    {"PI", BcType::PressureInflow},
    {"P_OUTFLOW", BcType::PressureOutflow},  {"PO", BcType::PressureOutflow},
    {"OUTFLOW", BcType::Outflow},            {"OF", BcType::Outflow},
    {"NO_SLIP_WALL", BcType::NoSlipWall},    {"NSW", BcType::NoSlipWall},
    {"FREE_SLIP_WALL", BcType::FreeSlipWall}, {"FSW", BcType::FreeSlipWall},
    {"PAR_SLIP_WALL", BcType::PartialSlipWall}, {"PSW", BcType::PartialSlipWall},
    {"CG_NSW", std::nullopt}, {"CG_FSW", std::nullopt}, {"CG_PSW", std::nullopt},
    {"CG_MI", std::nullopt},  {"CG_PO", std::nullopt},
};

std::string number(double v) { return input::message_number(v); }

// Round-off allowance when comparing a coordinate with the box: users write the same decimal
// as X_MAX, or an @( ) expression that may differ in the last bits.
double tolerance(const Box& box, std::size_t a) { return 1e-9 * std::max(box.hi[a] - box.lo[a], 1e-300); }

}  // namespace

const char* bc_type_name(BcType type) {
  switch (type) {
    case BcType::MassInflow: return "MASS_INFLOW";
    case BcType::MassOutflow: return "MASS_OUTFLOW";
    case BcType::PressureInflow: return "P_INFLOW";
    case BcType::PressureOutflow: return "P_OUTFLOW";
    case BcType::Outflow: return "OUTFLOW";
    case BcType::NoSlipWall: return "NO_SLIP_WALL";
    case BcType::FreeSlipWall: return "FREE_SLIP_WALL";
    case BcType::PartialSlipWall: return "PAR_SLIP_WALL";
  }
  return "?";
}

bool is_flow(BcType type) { return !is_wall(type); }
bool is_wall(BcType type) {
  return type == BcType::NoSlipWall || type == BcType::FreeSlipWall || type == BcType::PartialSlipWall;
}

const char* face_name(BoxFace face) {
  switch (face) {
    case BoxFace::West: return "x- face (X_MIN)";
    case BoxFace::East: return "x+ face (X_MAX)";
    case BoxFace::South: return "y- face (Y_MIN)";
    case BoxFace::North: return "y+ face (Y_MAX)";
    case BoxFace::Bottom: return "z- face (Z_MIN)";
    case BoxFace::Top: return "z+ face (Z_MAX)";
    case BoxFace::Internal: break;
  }
  return "inside the box";
}

bool BoundaryRegion::is_plane() const {
  int zero = 0;
  for (std::size_t a = 0; a < 3; ++a) zero += lo[a] == hi[a] ? 1 : 0;
  return zero == 1;
}

bool BoundaryRegion::is_volume() const { return lo[0] < hi[0] && lo[1] < hi[1] && lo[2] < hi[2]; }

bool BoundaryRegion::covers(double x, double y, double z) const {
  const double p[3] = {x, y, z};
  const int normal = face == BoxFace::Internal ? -1 : face_axis(face);
  for (std::size_t a = 0; a < 3; ++a)
    if (static_cast<int>(a) != normal && (p[a] < lo[a] || p[a] > hi[a])) return false;
  return true;
}

std::vector<BoundaryRegion> boundary_regions_from_deck(const input::Deck& deck, const Box& box,
                                                       const std::string& input_file,
                                                       input::Diagnostics& diagnostics) {
  const auto where = [&](const char* name, int bc) { return input::location_of(deck, name, input_file, Index(bc)); };
  const auto error = [&](const char* name, int bc, const std::string& message) {
    diagnostics.error(where(name, bc), name, message);
  };
  const auto indexed = [](const char* name, int bc) { return std::string(name) + "(" + std::to_string(bc) + ")"; };

  // The regions the deck mentions, by index (a region is what its coordinates or type name).
  std::set<int> mentioned;
  for (const auto& [key, entry] : deck.entries()) {
    const std::string& name = key.first;
    bool region_keyword = name == "BC_TYPE";
    for (std::size_t a = 0; a < 3; ++a) region_keyword = region_keyword || name == kLow[a] || name == kHigh[a];
    if (region_keyword) mentioned.insert(key.second.at[0]);
  }
  // 2-D cases (NO_K): MFIX lets the z extent default to the box.
  const bool no_k = deck.registry().find("NO_K") && deck.defined("NO_K") && deck.logical("NO_K");

  std::vector<BoundaryRegion> regions;
  for (const int bc : mentioned) {
    const Index at(bc);
    const input::Deck::Entry* type_entry = deck.find("BC_TYPE", at);
    const std::string type_text = type_entry ? std::get<std::string>(type_entry->value) : "";
    if (type_text == "DUMMY") continue;  // MFIX: a DUMMY region is not defined, whatever it says

    std::array<std::optional<double>, 3> low, high;
    const char* first_given = nullptr;
    for (std::size_t a = 0; a < 3; ++a) {
      low[a] = deck.real_if_defined(kLow[a], at);
      high[a] = deck.real_if_defined(kHigh[a], at);
      if (!first_given && low[a]) first_given = kLow[a];
      if (!first_given && high[a]) first_given = kHigh[a];
    }
    if (!first_given) {
      // MFIX ignores a type without coordinates (BC_DEFINED is false): say so, it is a typo or
      // a half-deleted region more often than intended.
      diagnostics.warning(where("BC_TYPE", bc), "BC_TYPE",
                          indexed("BC_TYPE", bc) + " = '" + type_text + "' but BC region " + std::to_string(bc) +
                              " has no coordinates (BC_X_W .. BC_Z_T): it is ignored, as in MFIX");
      continue;
    }
    if (!type_entry) {
      error(first_given, bc,
            "BC region " + std::to_string(bc) + " has coordinates but no BC_TYPE; expected " +
                indexed("BC_TYPE", bc) + " = 'NSW', 'FSW', 'PSW', 'MI', 'MO', 'PI', 'PO' (or 'DUMMY' to switch it off)");
      continue;
    }
    const TypeName* found = nullptr;
    for (const TypeName& t : kTypes)
      if (type_text == t.name) found = &t;
    if (!found) continue;  // the registry's allowed list reported it already
    if (!found->type) {
      error("BC_TYPE", bc,
            indexed("BC_TYPE", bc) + " = '" + type_text + "' is a cut-cell BC, which needs an STL geometry "
            "(CARTESIAN_GRID, USE_STL): not implemented; expected a box BC (NSW, FSW, PSW, MI, MO, PI, PO)");
      continue;
    }

    BoundaryRegion region;
    region.index = bc;
    region.type = *found->type;
    region.where = type_entry->where;
    bool ok = true;
    for (std::size_t a = 0; a < 3; ++a) {
      if (no_k && a == 2) {
        if (!low[a]) low[a] = box.lo[a];
        if (!high[a]) high[a] = box.hi[a];
      }
      for (const auto& [value, name] : {std::pair{low[a], kLow[a]}, std::pair{high[a], kHigh[a]}})
        if (!value) {
          error(name, bc,
                "BC region " + std::to_string(bc) + " has no " + indexed(name, bc) +
                    "; expected all of BC_X_W, BC_X_E, BC_Y_S, BC_Y_N, BC_Z_B, BC_Z_T (m)");
          ok = false;
        }
      if (!low[a] || !high[a]) continue;
      const double tol = tolerance(box, a);
      double lo = *low[a], hi = *high[a];
      // Snap onto the box within round-off so that faces compare exactly.
      for (double* v : {&lo, &hi}) {
        if (std::abs(*v - box.lo[a]) <= tol) *v = box.lo[a];
        if (std::abs(*v - box.hi[a]) <= tol) *v = box.hi[a];
      }
      if (std::abs(hi - lo) <= tol) hi = lo;
      for (const auto& [value, name] : {std::pair{lo, kLow[a]}, std::pair{hi, kHigh[a]}})
        if (value < box.lo[a] || value > box.hi[a]) {
          error(name, bc,
                indexed(name, bc) + " = " + number(value) + " is outside the domain; expected " + kBoxLow[a] +
                    " <= " + name + " <= " + kBoxHigh[a] + " (" + number(box.lo[a]) + " to " + number(box.hi[a]) +
                    " m along " + kAxis[a] + ")");
          ok = false;
        }
      if (lo > hi) {
        error(kHigh[a], bc,
              indexed(kHigh[a], bc) + " = " + number(hi) + " is less than " + indexed(kLow[a], bc) + " = " +
                  number(lo) + "; expected " + kLow[a] + " <= " + kHigh[a]);
        ok = false;
      }
      region.lo[a] = lo;
      region.hi[a] = hi;
    }
    if (!ok) continue;

    // Which face: a plane at the box's low or high coordinate of its normal axis.
    int zero_axes = 0;
    std::size_t normal = 0;
    for (std::size_t a = 0; a < 3; ++a)
      if (region.lo[a] == region.hi[a]) {
        ++zero_axes;
        normal = a;
      }
    if (zero_axes == 1) {
      if (region.lo[normal] == box.lo[normal]) region.face = static_cast<BoxFace>(2 * normal + 1);
      if (region.lo[normal] == box.hi[normal]) region.face = static_cast<BoxFace>(2 * normal + 2);
    }
    const std::string name = std::string(bc_type_name(region.type));
    if (zero_axes > 1) {
      error("BC_TYPE", bc,
            "BC region " + std::to_string(bc) + " (" + name + ") is a line or a point (" + std::to_string(zero_axes) +
                " of its coordinate pairs are equal); expected a plane (one pair equal, e.g. BC_Z_B = BC_Z_T)" +
                (is_wall(region.type) ? " or a volume" : ""));
      continue;
    }
    if (is_flow(region.type)) {
      if (zero_axes == 0) {
        error("BC_TYPE", bc,
              "BC region " + std::to_string(bc) + " (" + name + ") is a volume; a flow BC must be a plane: expected "
              "one coordinate pair equal (e.g. BC_Z_B(" + std::to_string(bc) + ") = BC_Z_T(" + std::to_string(bc) +
                  ") = Z_MIN for an inlet or outlet at the bottom)");
        continue;
      }
      if (region.face == BoxFace::Internal) {
        error(kLow[normal], bc,
              "BC region " + std::to_string(bc) + " (" + name + ") is a plane inside the box at " + kAxis[normal] +
                  " = " + number(region.lo[normal]) + "; expected a flow BC on the domain boundary: " +
                  kLow[normal] + " = " + kHigh[normal] + " = " + kBoxLow[normal] + " (" + number(box.lo[normal]) +
                  ") or " + kBoxHigh[normal] + " (" + number(box.hi[normal]) + ")");
        continue;
      }
    }
    regions.push_back(region);
  }

  // Two regions on the same face must not share an area: which one a particle or a gas cell
  // there belongs to would depend on the order. (Touching edges are fine.)
  std::vector<bool> keep(regions.size(), true);
  for (std::size_t i = 0; i < regions.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) {
      const BoundaryRegion& a = regions[i];
      const BoundaryRegion& b = regions[j];
      if (a.face == BoxFace::Internal || a.face != b.face || !keep[j]) continue;
      bool overlap = true;
      for (std::size_t k = 0; k < 3; ++k)
        if (static_cast<int>(k) != face_axis(a.face))
          overlap = overlap && std::min(a.hi[k], b.hi[k]) - std::max(a.lo[k], b.lo[k]) > tolerance(box, k);
      if (!overlap) continue;
      diagnostics.error(a.where, "BC_TYPE",
                        "BC region " + std::to_string(a.index) + " (" + bc_type_name(a.type) + ") overlaps BC region " +
                            std::to_string(b.index) + " (" + bc_type_name(b.type) + ") on the " + face_name(a.face) +
                            "; expected regions on a face not to overlap");
      keep[i] = false;
      break;
    }
  std::vector<BoundaryRegion> out;
  for (std::size_t i = 0; i < regions.size(); ++i)
    if (keep[i]) out.push_back(regions[i]);
  return out;
}

}  // namespace tribofix::geometry

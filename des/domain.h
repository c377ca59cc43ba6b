// The DEM domain: the box of the case, its walls and its outlets (issue 3 item 3).
//
// The box comes from X_MIN..Z_MAX, or XLENGTH/YLENGTH/ZLENGTH with the minimum at 0 (MFIX's two
// ways). Wall numbers: 1..6 = x-, x+, y-, y+, z-, z+ (the j_id of a wall contact event is -wall).
//
// What the particles see of the BC regions (model/geometry/boundary_regions.h), as MFiX 25.2.1
// (check_data/check_bc_dem.f, des/stl_preproc_des_mod.f, des/mass_outflow_dem.f):
//  - BC_DEFAULT_WALLS = .T.: every box face is a wall; .F.: only the wall regions are.
//  - NSW / FSW / PSW on a face: wall there (whatever BC_DEFAULT_WALLS says).
//  - PO and MO (with BC_PO_APPLY_TO_DES = .T., the default): an outlet, a hole in the wall; a
//    particle whose centre crosses it is removed and counted as an outflow.
//  - MI: with DEM solids (BC_EP_S > 0) an inlet (not implemented: refused); gas only with
//    BC_EP_G = 1 and BC_PO_APPLY_TO_DES an outlet (MFIX drains beds that way); else a wall.
//  - PI and OUTFLOW: refused (MFIX: "Unsupported boundary condition ... with DEM simulation").
//  - Wall regions inside the box (MFIX blocked cells): refused, see from_deck.
// A particle whose centre leaves the box anywhere else is an escape: counted and reported.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "des/neighbor_list.h"
#include "model/geometry/boundary_regions.h"

namespace tribofix::input {
class Deck;
class Diagnostics;
}  // namespace tribofix::input

namespace tribofix::des {

// A rectangle on a box face: bounds on the two axes other than the wall's (the wall's own axis
// is not tested).
struct FacePatch {
  std::array<double, 3> lo{0.0, 0.0, 0.0};
  std::array<double, 3> hi{0.0, 0.0, 0.0};
};

struct Wall {
  int number = 0;           // 1..6 for the box faces
  int axis = 0;             // 0 x, 1 y, 2 z
  double position = 0.0;    // plane coordinate along axis, m
  double inward = 1.0;      // +1: the domain is on the positive side of the plane
  // The wall is solid where the particle's centre projects onto the face, except inside the
  // patches, where it is the opposite: holes (outlets) of a default wall, or the wall regions
  // of a face that is open otherwise. Regions do not overlap (the BC parser refuses it).
  bool solid_outside_patches = true;
  std::vector<FacePatch> patches;

  bool covers(double x, double y, double z) const {
    if (patches.empty()) return solid_outside_patches;  // the common case: a plain box face
    const double p[3] = {x, y, z};
    const std::size_t u = static_cast<std::size_t>((axis + 1) % 3), v = static_cast<std::size_t>((axis + 2) % 3);
    for (const FacePatch& f : patches)
      if (p[u] >= f.lo[u] && p[u] <= f.hi[u] && p[v] >= f.lo[v] && p[v] <= f.hi[v]) return !solid_outside_patches;
    return solid_outside_patches;
  }
};

// A hole in a face through which particles leave on purpose (PO, MO, gas-only MI).
struct Outlet {
  int bc = 0;                 // BC region index
  std::string type;           // "P_OUTFLOW", ...
  int wall_number = 0;        // the face, 1..6
  int axis = 0;
  double position = 0.0;      // face coordinate
  double outward = -1.0;      // -1: particles leave towards lower coordinates (x-, y-, z- faces)
  FacePatch extent;

  // The particle's centre is past the face and inside the outlet's rectangle.
  bool passed(double x, double y, double z) const {
    const double p[3] = {x, y, z};
    const std::size_t a = static_cast<std::size_t>(axis);
    if (outward * (p[a] - position) <= 0.0) return false;
    const std::size_t u = (a + 1) % 3, v = (a + 2) % 3;
    return p[u] >= extent.lo[u] && p[u] <= extent.hi[u] && p[v] >= extent.lo[v] && p[v] <= extent.hi[v];
  }
};

// What one BC region is to the particles (from_deck decides it from the BC type and keywords).
enum class ParticleBoundary { Wall, Outlet };

struct ParticleBc {
  geometry::BoundaryRegion region;  // on a box face
  ParticleBoundary role = ParticleBoundary::Wall;
};

struct Domain {
  std::array<double, 3> lo{0.0, 0.0, 0.0};
  std::array<double, 3> hi{0.0, 0.0, 0.0};
  std::vector<Wall> walls;       // at most one per face
  std::vector<Outlet> outlets;

  SearchBox search_box() const { return {lo, hi}; }
  bool contains(double x, double y, double z) const {
    return x >= lo[0] && x <= hi[0] && y >= lo[1] && y <= hi[1] && z >= lo[2] && z <= hi[2];
  }

  // A box with all six faces as walls (tests, benchmarks).
  static Domain box(std::array<double, 3> lo, std::array<double, 3> hi, bool walls = true);
  // A box with BC regions on its faces: default_walls as BC_DEFAULT_WALLS.
  static Domain with_regions(std::array<double, 3> lo, std::array<double, 3> hi, bool default_walls,
                             const std::vector<ParticleBc>& regions);
  // From the keywords; problems go to diagnostics as file:line: KEYWORD: message.
  static Domain from_deck(const input::Deck& deck, const std::string& input_file, input::Diagnostics& diagnostics);
};

}  // namespace tribofix::des

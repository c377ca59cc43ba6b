// Boundary-condition regions of mfix.dat (BC_X_W .. BC_Z_T and BC_TYPE, bc = 1..500), read and
// checked once, independent of what uses them: the DEM makes walls and outlets of them
// (des/domain.h), the gas solver (issue 4) will set its boundary values on them.
//
// MFIX's rules (MFiX 25.2.1 check_data/check_bc_geometry.f, stl_preproc_des_mod.f):
//  - a region is defined when any of its coordinates is given; BC_TYPE = 'DUMMY' switches it off;
//  - a defined region needs all six coordinates (with NO_K = .T. the z ones default to the box);
//  - a flow BC (MI, MO, PI, PO, OUTFLOW) is a plane: exactly one pair of coordinates is equal;
//  - a wall BC (NSW, FSW, PSW) is a plane or a volume (MFIX blocks the cells of a volume).
// TriboFIX adds (no grid yet, so nothing can be snapped to cells): coordinates must lie in the
// box, a flow plane must lie on a box face (MFIX also accepts a flow plane next to blocked cells;
// we have none), and two regions on the same box face must not overlap. Cut-cell types (CG_*)
// need an STL geometry and are refused.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "model/input/deck.h"
#include "model/input/diagnostics.h"
#include "model/input/source_location.h"

namespace tribofix::geometry {

enum class BcType {
  MassInflow,       // 'MASS_INFLOW' / 'MI'
  MassOutflow,      // 'MASS_OUTFLOW' / 'MO'
  PressureInflow,   // 'P_INFLOW' / 'PI'
  PressureOutflow,  // 'P_OUTFLOW' / 'PO'
  Outflow,          // 'OUTFLOW' / 'OF'
  NoSlipWall,       // 'NO_SLIP_WALL' / 'NSW'
  FreeSlipWall,     // 'FREE_SLIP_WALL' / 'FSW'
  PartialSlipWall,  // 'PAR_SLIP_WALL' / 'PSW'
};

const char* bc_type_name(BcType type);  // MFIX's long name: "P_OUTFLOW"
bool is_flow(BcType type);              // MI, MO, PI, PO, OUTFLOW
bool is_wall(BcType type);              // NSW, FSW, PSW

// Which face of the box a region lies on. The numbers are the DEM wall numbers (1..6 =
// x-, x+, y-, y+, z-, z+; MFIX's W, E, S, N, B, T); Internal = inside the box.
enum class BoxFace { Internal = 0, West = 1, East = 2, South = 3, North = 4, Bottom = 5, Top = 6 };

const char* face_name(BoxFace face);  // "x- (X_MIN)", ..., "internal"
inline int face_axis(BoxFace face) { return (static_cast<int>(face) - 1) / 2; }  // 0 x, 1 y, 2 z
inline bool face_is_upper(BoxFace face) { return static_cast<int>(face) % 2 == 0; }

struct Box {
  std::array<double, 3> lo{0.0, 0.0, 0.0};
  std::array<double, 3> hi{0.0, 0.0, 0.0};
};

// One BC region after the checks. For a region on a face, lo and hi are equal along the face's
// axis and equal to the box's coordinate there (values within round-off are snapped onto it),
// so a user may compare positions with ==. For a gas solver: the plane's outward normal is
// -x for West, +x for East, ...; the region's cells are those whose face centres lie in
// [lo, hi] on the two tangential axes.
struct BoundaryRegion {
  int index = 0;                   // bc, 1..500
  BcType type = BcType::NoSlipWall;
  std::array<double, 3> lo{};      // BC_X_W, BC_Y_S, BC_Z_B, m
  std::array<double, 3> hi{};      // BC_X_E, BC_Y_N, BC_Z_T, m
  BoxFace face = BoxFace::Internal;
  input::SourceLocation where;     // of BC_TYPE(bc), for later messages about this region

  bool is_plane() const;           // exactly one zero extent
  bool is_volume() const;          // no zero extent
  // Inside the region on the two axes other than the face's (closed bounds); faces only.
  bool covers(double x, double y, double z) const;
};

// The regions of the deck in index order; every problem goes to diagnostics as
// file:line: KEYWORD: message. Regions with errors are left out of the result.
std::vector<BoundaryRegion> boundary_regions_from_deck(const input::Deck& deck, const Box& box,
                                                       const std::string& input_file,
                                                       input::Diagnostics& diagnostics);

}  // namespace tribofix::geometry

// Gas boundary conditions on the box faces (mfix.md §4.7): the BC regions of the deck
// (geometry::boundary_regions_from_deck), snapped onto the grid's face elements
// (grid::BoundaryFaces), with their gas values resolved.
//
//   NSW  no-slip wall: u = 0; tangential shear from the wall at half a cell (ghost value -u).
//   FSW  free-slip wall: u_n = 0, no shear.
//   MI   mass inflow: the face velocity is given (BC_U_G/V_G/W_G, or the normal part from
//        BC_VOLFLOW_G = eps u A or BC_MASSFLOW_G = rho eps u A, positive into the box as in MFIX),
//        with BC_EP_G (default 1) in the inflow mass flux.
//   PI/PO pressure inflow/outflow: BC_P_G in the ghost cell beyond the face; the face velocity is
//        solved from its momentum equation with zero-gradient velocity outside.
// Uncovered elements with BC_DEFAULT_WALLS = .T. are no-slip walls. PSW, MO and OUTFLOW are
// refused for the gas (not implemented), as are moving walls (BC_UW_G ..).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "model/geometry/boundary_regions.h"
#include "model/grid/boundary_faces.h"
#include "model/grid/cartesian_grid.h"

namespace tribofix::fluid {

enum class GasBcKind { NoSlipWall, FreeSlipWall, MassInflow, PressureInflow, PressureOutflow };

struct GasBc {
  GasBcKind kind = GasBcKind::NoSlipWall;
  int index = 0;                             // the BC number, 0 for a default wall
  geometry::BoxFace face = geometry::BoxFace::Internal;
  std::array<double, 3> velocity{0, 0, 0};   // MI, m/s
  double pressure = 0.0;                     // PI/PO: BC_P_G, Pa (gauge, as P_G)
  double volume_fraction = 1.0;              // MI/PI: BC_EP_G
  double area = 0.0;                         // snapped area, m2
  bool pressure_bc() const { return kind == GasBcKind::PressureInflow || kind == GasBcKind::PressureOutflow; }
  bool wall() const { return kind == GasBcKind::NoSlipWall || kind == GasBcKind::FreeSlipWall; }
};

class GasBoundaries {
 public:
  // density: RO_G0 for BC_MASSFLOW_G (0 for an ideal gas, where BC_MASSFLOW_G is refused).
  static std::optional<GasBoundaries> from_deck(const input::Deck& deck, const grid::CartesianGrid& grid,
                                                double density, const std::string& input_file,
                                                input::Diagnostics& diagnostics);

  // The BC of the boundary face element next to cell c on the lower/upper box face along axis.
  const GasBc& at(const grid::CellIndex& c, int axis, bool upper) const {
    const int owner = faces_.owner_next_to(c, axis, upper);
    return owner == grid::kDefaultWall ? default_wall_ : bcs_[static_cast<std::size_t>(owner)];
  }
  const std::vector<GasBc>& regions() const { return bcs_; }
  bool has_pressure_boundary() const;

 private:
  grid::BoundaryFaces faces_;
  std::vector<GasBc> bcs_;
  GasBc default_wall_;
};

}  // namespace tribofix::fluid

// Which boundary condition owns each cell face on the six box faces: the grid's flags for the
// gas solver (MFIX's flags of the ghost cells around the box, set from the BC regions and, where no
// region lies, from BC_DEFAULT_WALLS).
//
// A face element (one cell face on a box face) belongs to a BC region when its centre lies in the
// region's [lo, hi] on the two tangential axes (geometry::BoundaryRegion::covers), which snaps a
// region to whole cell faces as MFIX does. Uncovered elements are no-slip walls when
// BC_DEFAULT_WALLS = .T. (MFIX default). All cells inside the box are fluid: internal obstacles
// (wall volumes or baffles inside the box) are not implemented for the gas and are refused.
// With NO_K the two z faces carry no flux and get no flags.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "model/geometry/boundary_regions.h"
#include "model/grid/cartesian_grid.h"

namespace tribofix::grid {

inline constexpr int kDefaultWall = -1;  // owner of an element no region covers

class BoundaryFaces {
 public:
  // regions: as from geometry::boundary_regions_from_deck, kept by the caller (owners are indices
  // into it). Problems go to diagnostics; nullopt then.
  static std::optional<BoundaryFaces> build(const CartesianGrid& grid,
                                            const std::vector<geometry::BoundaryRegion>& regions,
                                            bool default_walls, const input::Deck& deck,
                                            const std::string& input_file, input::Diagnostics& diagnostics);

  // Tangential axes of a face normal to axis, in increasing order.
  static std::array<int, 2> tangential_axes(int axis) {
    return axis == 0 ? std::array<int, 2>{1, 2} : (axis == 1 ? std::array<int, 2>{0, 2} : std::array<int, 2>{0, 1});
  }
  // Owner (index into the regions, or kDefaultWall) of the element of box face `face` at the cell
  // indices t1, t2 along its tangential axes.
  int owner(geometry::BoxFace face, int t1, int t2) const {
    const auto f = static_cast<std::size_t>(static_cast<int>(face) - 1);
    return owner_[f][static_cast<std::size_t>(t1) + static_cast<std::size_t>(stride_[f]) * t2];
  }
  // Owner of the boundary face element next to cell c on the lower/upper side along axis.
  int owner_next_to(const CellIndex& c, int axis, bool upper) const {
    const std::array<int, 2> t = tangential_axes(axis);
    return owner(face_of(axis, upper), c[t[0]], c[t[1]]);
  }
  static geometry::BoxFace face_of(int axis, bool upper) {
    return static_cast<geometry::BoxFace>(2 * axis + (upper ? 2 : 1));
  }
  // Number of elements a region owns (its snapped area = count x face area).
  int element_count(int region) const { return counts_.at(static_cast<std::size_t>(region)); }

 private:
  std::array<std::vector<int>, 6> owner_;
  std::array<int, 6> stride_{};
  std::vector<int> counts_;
};

}  // namespace tribofix::grid

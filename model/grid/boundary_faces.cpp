#include "model/grid/boundary_faces.h"

#include "model/input/validation.h"

namespace tribofix::grid {

std::optional<BoundaryFaces> BoundaryFaces::build(const CartesianGrid& grid,
                                                  const std::vector<geometry::BoundaryRegion>& regions,
                                                  bool default_walls, const input::Deck& deck,
                                                  const std::string& input_file, input::Diagnostics& diagnostics) {
  BoundaryFaces faces;
  faces.counts_.assign(regions.size(), 0);
  bool ok = true;
  for (std::size_t r = 0; r < regions.size(); ++r) {
    const geometry::BoundaryRegion& region = regions[r];
    const std::string label = "BC region " + std::to_string(region.index) + " (" + geometry::bc_type_name(region.type) + ")";
    if (region.face == geometry::BoxFace::Internal) {
      diagnostics.error(region.where, "BC_TYPE",
                        label + " lies inside the box: internal obstacles and flow planes are not implemented for "
                                "the gas; expected a plane on a box face");
      ok = false;
    } else if (grid.two_d() && geometry::face_axis(region.face) == 2) {
      diagnostics.error(region.where, "BC_TYPE",
                        label + " lies on a z face of a 2-D case (NO_K = .T.), which carries no flow; expected a "
                                "region on an x or y face");
      ok = false;
    }
  }
  if (!ok) return std::nullopt;

  for (int axis = 0; axis < 3; ++axis) {
    const std::array<int, 2> t = tangential_axes(axis);
    for (const bool upper : {false, true}) {
      const geometry::BoxFace face = face_of(axis, upper);
      const auto f = static_cast<std::size_t>(static_cast<int>(face) - 1);
      faces.stride_[f] = grid.cells(t[0]);
      faces.owner_[f].assign(static_cast<std::size_t>(grid.cells(t[0])) * grid.cells(t[1]), kDefaultWall);
      if (grid.two_d() && axis == 2) continue;
      int uncovered = 0;
      for (int c2 = 0; c2 < grid.cells(t[1]); ++c2)
        for (int c1 = 0; c1 < grid.cells(t[0]); ++c1) {
          std::array<double, 3> x{};
          x[static_cast<std::size_t>(axis)] = grid.face_position(axis, upper ? grid.cells(axis) : 0);
          x[static_cast<std::size_t>(t[0])] = grid.centre(t[0], c1);
          x[static_cast<std::size_t>(t[1])] = grid.centre(t[1], c2);
          int owner = kDefaultWall;
          for (std::size_t r = 0; r < regions.size() && owner == kDefaultWall; ++r)
            if (regions[r].face == face && regions[r].covers(x[0], x[1], x[2])) owner = static_cast<int>(r);
          if (owner != kDefaultWall) ++faces.counts_[static_cast<std::size_t>(owner)];
          else ++uncovered;
          faces.owner_[f][static_cast<std::size_t>(c1) + static_cast<std::size_t>(faces.stride_[f]) * c2] = owner;
        }
      if (uncovered > 0 && !default_walls) {
        diagnostics.error(input::location_of(deck, "BC_DEFAULT_WALLS", input_file), "BC_DEFAULT_WALLS",
                          std::string("BC_DEFAULT_WALLS = .F. but ") + std::to_string(uncovered) +
                              " cell face(s) of the " + geometry::face_name(face) +
                              " have no BC region; expected BC regions covering every box face, or "
                              "BC_DEFAULT_WALLS = .T. (no-slip walls there)");
        ok = false;
      }
    }
  }
  for (std::size_t r = 0; r < regions.size(); ++r)
    if (faces.counts_[r] == 0) {
      diagnostics.error(regions[r].where, "BC_TYPE",
                        "BC region " + std::to_string(regions[r].index) +
                            " covers no cell face centre of the grid (it is narrower than a cell); expected a region "
                            "spanning at least one cell face (cell size " +
                            input::message_number(grid.spacing(BoundaryFaces::tangential_axes(
                                geometry::face_axis(regions[r].face))[0])) + " m)");
      ok = false;
    }
  if (!ok) return std::nullopt;
  return faces;
}

}  // namespace tribofix::grid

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
      d.walls.push_back({2 * axis + 1, axis, lo[static_cast<std::size_t>(axis)], 1.0, true, {}});
      d.walls.push_back({2 * axis + 2, axis, hi[static_cast<std::size_t>(axis)], -1.0, true, {}});
    }
  return d;
}

Domain Domain::with_regions(std::array<double, 3> lo, std::array<double, 3> hi, bool default_walls,
                             const std::vector<ParticleBc>& regions) {
  Domain d = box(lo, hi, false);
  for (int number = 1; number <= 6; ++number) {
    const int axis = (number - 1) / 2;
    const bool upper = number % 2 == 0;
    Wall wall{number, axis, upper ? hi[static_cast<std::size_t>(axis)] : lo[static_cast<std::size_t>(axis)],
              upper ? -1.0 : 1.0, default_walls, {}};
    bool any_solid = default_walls;
    for (const ParticleBc& bc : regions) {
      if (static_cast<int>(bc.region.face) != number) continue;
      const FacePatch patch{bc.region.lo, bc.region.hi};
      const bool solid = bc.role == ParticleBoundary::Wall;
      // Only the exceptions to the face's default are kept: a wall region on a default wall
      // changes nothing for the particles.
      if (solid != default_walls) wall.patches.push_back(patch);
      any_solid = any_solid || solid;
      if (bc.role == ParticleBoundary::Outlet)
        d.outlets.push_back({bc.region.index, geometry::bc_type_name(bc.region.type), number, axis, wall.position,
                             upper ? 1.0 : -1.0, patch});
    }
    if (any_solid) d.walls.push_back(std::move(wall));  // a face without any wall is open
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
  if (!ok) return box(lo, hi, false);

  const std::vector<geometry::BoundaryRegion> regions =
      geometry::boundary_regions_from_deck(deck, {lo, hi}, input_file, diagnostics);
  std::vector<ParticleBc> for_particles;
  const long phases = deck.integer("MMAX");
  for (const geometry::BoundaryRegion& region : regions) {
    const int bc = region.index;
    const std::string label = "BC region " + std::to_string(bc) + " (" + geometry::bc_type_name(region.type) + ")";
    const auto refuse = [&](const std::string& message) { diagnostics.error(region.where, "BC_TYPE", message); };
    ParticleBoundary role = ParticleBoundary::Wall;
    switch (region.type) {
      case geometry::BcType::NoSlipWall:
      case geometry::BcType::FreeSlipWall:
      case geometry::BcType::PartialSlipWall:
        if (region.face == geometry::BoxFace::Internal) {
          // MFIX blocks the cells of such a region and makes its faces STL facets; finite
          // obstacle faces would need per-facet contact history, which the walls do not have.
          refuse(label + " lies inside the box (" + (region.is_volume() ? "a blocked volume" : "a baffle") +
                 "): internal walls are not implemented for the DEM; expected a wall plane on a box face, e.g. "
                 "BC_X_W(" + std::to_string(bc) + ") = BC_X_E(" + std::to_string(bc) + ") = X_MIN");
          continue;
        }
        break;
      case geometry::BcType::PressureOutflow:
      case geometry::BcType::MassOutflow:
        role = deck.logical("BC_PO_APPLY_TO_DES", bc) ? ParticleBoundary::Outlet : ParticleBoundary::Wall;
        break;
      case geometry::BcType::MassInflow: {
        bool dem_solids = false;
        for (int m = 1; m <= phases && m <= 10; ++m)
          if (auto ep = deck.real_if_defined("BC_EP_S", {bc, m}); ep && *ep > 0.0) dem_solids = true;
        if (dem_solids) {
          refuse(label + " brings in DEM solids (BC_EP_S > 0): particle inflow through a BC is not implemented; "
                 "expected particles from IC regions or a particle input file");
          continue;
        }
        // MFIX (check_bc_dem.f): a gas-only inlet lets particles out, to drain a bed from below.
        const auto ep_g = deck.real_if_defined("BC_EP_G", bc);
        if (ep_g && *ep_g == 1.0 && deck.logical("BC_PO_APPLY_TO_DES", bc)) role = ParticleBoundary::Outlet;
        break;
      }
      case geometry::BcType::PressureInflow:
      case geometry::BcType::Outflow:
        refuse(label + " is not supported with DEM particles (MFIX refuses it too: \"Unsupported boundary "
               "condition ... with DEM simulation\"); expected P_OUTFLOW or MASS_OUTFLOW for an outlet");
        continue;
    }
    for_particles.push_back({region, role});
  }
  return with_regions(lo, hi, deck.logical("BC_DEFAULT_WALLS"), for_particles);
}

}  // namespace tribofix::des

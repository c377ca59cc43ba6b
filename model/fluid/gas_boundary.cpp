#include "model/fluid/gas_boundary.h"

#include <cmath>

#include "model/input/validation.h"

namespace tribofix::fluid {

bool GasBoundaries::has_pressure_boundary() const {
  for (const GasBc& bc : bcs_)
    if (bc.pressure_bc()) return true;
  return false;
}

std::optional<GasBoundaries> GasBoundaries::from_deck(const input::Deck& deck, const grid::CartesianGrid& grid,
                                                      double density, const std::string& input_file,
                                                      input::Diagnostics& diagnostics) {
  const std::vector<geometry::BoundaryRegion> regions =
      geometry::boundary_regions_from_deck(deck, grid.box(), input_file, diagnostics);
  if (diagnostics.has_errors()) return std::nullopt;
  std::optional<grid::BoundaryFaces> faces =
      grid::BoundaryFaces::build(grid, regions, deck.logical("BC_DEFAULT_WALLS"), deck, input_file, diagnostics);
  if (!faces) return std::nullopt;

  GasBoundaries result;
  result.faces_ = std::move(*faces);
  bool ok = true;
  static const char* const velocity_names[3] = {"BC_U_G", "BC_V_G", "BC_W_G"};
  for (std::size_t r = 0; r < regions.size(); ++r) {
    const geometry::BoundaryRegion& region = regions[r];
    const int bc = region.index;
    const input::Index at(bc);
    const std::string label = "BC region " + std::to_string(bc) + " (" + geometry::bc_type_name(region.type) + ")";
    const auto error = [&](const char* name, const std::string& message) {
      // A keyword that is missing is reported at the region's BC_TYPE line.
      diagnostics.error(deck.find(name, at) ? input::location_of(deck, name, input_file, at) : region.where, name, message);
      ok = false;
    };
    GasBc g;
    g.index = bc;
    g.face = region.face;
    const int normal = geometry::face_axis(region.face);
    const double inward = geometry::face_is_upper(region.face) ? -1.0 : 1.0;
    g.area = result.faces_.element_count(static_cast<int>(r)) * grid.face_area(normal);
    for (const char* moving : {"BC_UW_G", "BC_VW_G", "BC_WW_G"})
      if (deck.find(moving, at)) error(moving, label + ": moving walls are not implemented for the gas; expected a stationary wall (remove " + std::string(moving) + ")");
    switch (region.type) {
      case geometry::BcType::NoSlipWall: g.kind = GasBcKind::NoSlipWall; break;
      case geometry::BcType::FreeSlipWall: g.kind = GasBcKind::FreeSlipWall; break;
      case geometry::BcType::PartialSlipWall:
        error("BC_TYPE", label + ": partial-slip walls are not implemented for the gas; expected 'NSW' or 'FSW'");
        break;
      case geometry::BcType::MassOutflow:
      case geometry::BcType::Outflow:
        error("BC_TYPE", label + " is not implemented for the gas; expected 'PO' (pressure outflow) for an outlet");
        break;
      case geometry::BcType::PressureInflow:
      case geometry::BcType::PressureOutflow: {
        g.kind = region.type == geometry::BcType::PressureInflow ? GasBcKind::PressureInflow : GasBcKind::PressureOutflow;
        if (!deck.defined("BC_P_G", at)) error("BC_P_G", label + " needs the gas pressure: expected BC_P_G(" + std::to_string(bc) + ") in Pa (gauge, P_REF is added)");
        else g.pressure = deck.real("BC_P_G", at);
        g.volume_fraction = deck.real_if_defined("BC_EP_G", at).value_or(1.0);
        break;
      }
      case geometry::BcType::MassInflow: {
        g.kind = GasBcKind::MassInflow;
        g.volume_fraction = deck.real_if_defined("BC_EP_G", at).value_or(1.0);
        if (!(g.volume_fraction > 0.0 && g.volume_fraction <= 1.0)) {
          error("BC_EP_G", label + ": BC_EP_G = " + input::message_number(g.volume_fraction) + "; expected 0 < BC_EP_G <= 1");
          break;
        }
        for (int a = 0; a < 3; ++a) g.velocity[static_cast<std::size_t>(a)] = deck.real_if_defined(velocity_names[a], at).value_or(0.0);
        const char* normal_name = velocity_names[normal];
        std::optional<double> from_flow;
        std::string flow_name;
        if (const auto q = deck.real_if_defined("BC_VOLFLOW_G", at)) {
          from_flow = inward * *q / (g.volume_fraction * g.area);
          flow_name = "BC_VOLFLOW_G";
        }
        if (const auto m = deck.real_if_defined("BC_MASSFLOW_G", at)) {
          if (!(density > 0.0)) {
            error("BC_MASSFLOW_G", label + ": BC_MASSFLOW_G with an ideal gas is not implemented; expected BC_VOLFLOW_G or a velocity");
            break;
          }
          const double u = inward * *m / (density * g.volume_fraction * g.area);
          if (from_flow && std::fabs(u - *from_flow) > 1e-6 * std::fabs(u)) {
            error("BC_MASSFLOW_G", label + ": BC_MASSFLOW_G and BC_VOLFLOW_G disagree; expected one of them (or consistent values)");
            break;
          }
          from_flow = u;
          flow_name = "BC_MASSFLOW_G";
        }
        const bool has_velocity = deck.defined(normal_name, at);
        if (from_flow && has_velocity &&
            std::fabs(*from_flow - g.velocity[static_cast<std::size_t>(normal)]) > 1e-6 * std::fabs(*from_flow)) {
          error(normal_name, label + ": " + normal_name + " = " + input::message_number(g.velocity[static_cast<std::size_t>(normal)]) +
                                 " disagrees with " + flow_name + ", which gives " + input::message_number(*from_flow) +
                                 " m/s over the region's " + input::message_number(g.area) + " m2; expected one of them");
          break;
        }
        if (from_flow) g.velocity[static_cast<std::size_t>(normal)] = *from_flow;
        else if (!has_velocity) {
          error("BC_TYPE", label + " needs the inflow: expected " + std::string(normal_name) + "(" + std::to_string(bc) +
                               ") in m/s, BC_VOLFLOW_G (m3/s) or BC_MASSFLOW_G (kg/s)");
          break;
        }
        if (grid.two_d()) g.velocity[2] = 0.0;
        break;
      }
    }
    result.bcs_.push_back(g);
  }
  if (!ok) return std::nullopt;
  return result;
}

}  // namespace tribofix::fluid

#include "model/fluid/gas_setup.h"

#include "model/fluid/gas_initial_conditions.h"

namespace tribofix::fluid {

std::unique_ptr<GasSolver> make_gas_solver(const input::Deck& deck, const std::string& input_file,
                                           input::Diagnostics& diagnostics) {
  GasSettings settings = gas_settings_from_deck(deck, input_file, diagnostics);
  std::optional<grid::CartesianGrid> grid = grid::CartesianGrid::from_deck(deck, input_file, diagnostics);
  if (!grid) return nullptr;
  std::optional<GasBoundaries> boundaries =
      GasBoundaries::from_deck(deck, *grid, settings.ideal_gas ? 0.0 : settings.density, input_file, diagnostics);
  if (!boundaries) return nullptr;
  check_gas_initial_conditions(deck, *grid, settings.ideal_gas, input_file, diagnostics);
  if (diagnostics.has_errors()) return nullptr;
  return std::make_unique<GasSolver>(std::move(*grid), std::move(*boundaries), settings);
}

void validate_gas(const input::Deck& deck, const std::string& input_file, input::Diagnostics& diagnostics) {
  if (!gas_requested(deck)) return;
  (void)make_gas_solver(deck, input_file, diagnostics);
}

}  // namespace tribofix::fluid

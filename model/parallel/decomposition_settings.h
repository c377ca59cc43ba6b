// The decomposition keywords of a deck (model/input/keywords/parallel.cpp), checked against the
// number of ranks and the grid:
//   DOMAIN_DECOMPOSITION  'CARTESIAN' (default): NODESI x NODESJ x NODESK blocks (MFIX); an
//                         undefined count is 1, and when all three are undefined the split is
//                         along y, NODESJ = ranks (a vertical column cut into horizontal
//                         slabs). The product must equal the rank count (MFIX's rule).
//                         'METIS': k-way on the cell graph with fluid + particle weights;
//                         NODESI/J/K must then be left undefined.
//   DLB_DT                simulated seconds between load checks (undefined = never; METIS only).
//   DLB_IMBALANCE         re-partition when max/mean work per rank exceeds it.
//   PARTITION_CONTACT_WEIGHT  the METIS weight of a contact per particle's (partition_weights.h).
// Problems go to diagnostics as file:line: KEYWORD: message, and then nullopt is returned.
#pragma once

#include <array>
#include <optional>
#include <string>

#include "model/input/deck.h"
#include "model/input/diagnostics.h"

namespace tribofix::parallel {

enum class DecompositionMethod { Cartesian, Metis };

struct DecompositionSettings {
  DecompositionMethod method = DecompositionMethod::Cartesian;
  std::array<int, 3> nodes{1, 1, 1};       // Cartesian only
  std::optional<double> rebalance_interval;  // DLB_DT, s
  double imbalance_threshold = 1.2;          // DLB_IMBALANCE
  double contact_weight = 1.0;               // PARTITION_CONTACT_WEIGHT
};

std::optional<DecompositionSettings> read_decomposition(const input::Deck& deck, int ranks,
                                                        std::array<int, 3> cells,
                                                        input::Diagnostics& diagnostics);

}  // namespace tribofix::parallel

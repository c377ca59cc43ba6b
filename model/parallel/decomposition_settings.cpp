#include "model/parallel/decomposition_settings.h"

#include <string>

namespace tribofix::parallel {

std::optional<DecompositionSettings> read_decomposition(const input::Deck& deck, int ranks,
                                                        std::array<int, 3> cells,
                                                        input::Diagnostics& diagnostics) {
  static const char* const kNodes[3] = {"NODESI", "NODESJ", "NODESK"};
  static const char* const kCells[3] = {"IMAX", "JMAX", "KMAX"};
  const int before = diagnostics.error_count();
  DecompositionSettings s;
  s.method = deck.string("DOMAIN_DECOMPOSITION") == "METIS" ? DecompositionMethod::Metis : DecompositionMethod::Cartesian;
  s.imbalance_threshold = deck.real("DLB_IMBALANCE");
  s.contact_weight = deck.real("PARTITION_CONTACT_WEIGHT");
  s.rebalance_interval = deck.real_if_defined("DLB_DT");

  bool any_nodes = false;
  const char* first_set = nullptr;
  for (int a = 0; a < 3; ++a) {
    if (!deck.defined(kNodes[a])) continue;
    any_nodes = true;
    if (!first_set) first_set = kNodes[a];
    s.nodes[static_cast<std::size_t>(a)] = static_cast<int>(deck.integer(kNodes[a]));
  }

  if (s.method == DecompositionMethod::Metis) {
    for (const char* name : kNodes)
      if (deck.defined(name))
        diagnostics.error(deck.where(name), name,
                          std::string(name) + " is set but DOMAIN_DECOMPOSITION = 'METIS' chooses the parts itself; "
                          "remove it or use DOMAIN_DECOMPOSITION = 'CARTESIAN'");
    s.nodes = {1, 1, 1};
    const long long n = static_cast<long long>(cells[0]) * cells[1] * cells[2];
    if (ranks > n)
      diagnostics.error(deck.where("DOMAIN_DECOMPOSITION"), "DOMAIN_DECOMPOSITION",
                        "METIS cannot split " + std::to_string(n) + " cells among " + std::to_string(ranks) +
                            " ranks; expected at most one rank per cell");
  } else {
    if (!any_nodes) {
      s.nodes = {1, ranks, 1};  // all undefined: slabs along y
    } else {
      const long long product = static_cast<long long>(s.nodes[0]) * s.nodes[1] * s.nodes[2];
      if (product != ranks)
        diagnostics.error(deck.where(first_set), first_set,
                          "NODESI x NODESJ x NODESK = " + std::to_string(product) + " but the run has " +
                              std::to_string(ranks) + (ranks == 1 ? " rank" : " ranks") +
                              "; expected a product equal to the number of MPI ranks");
    }
    for (int a = 0; a < 3; ++a) {
      const auto s_a = static_cast<std::size_t>(a);
      if (s.nodes[s_a] > cells[s_a]) {
        const input::SourceLocation where = deck.defined(kNodes[a]) ? deck.where(kNodes[a]) : input::SourceLocation{};
        diagnostics.error(where, kNodes[a],
                          std::string(kNodes[a]) + " = " + std::to_string(s.nodes[s_a]) + " blocks of " + kCells[a] +
                              " = " + std::to_string(cells[s_a]) + " cells; expected at most one block per cell");
      }
    }
    if (s.rebalance_interval)
      diagnostics.error(deck.where("DLB_DT"), "DLB_DT",
                        "dynamic load balancing re-partitions with METIS; set DOMAIN_DECOMPOSITION = 'METIS' "
                        "or leave DLB_DT undefined");
  }
  if (diagnostics.error_count() != before) return std::nullopt;
  return s;
}

}  // namespace tribofix::parallel

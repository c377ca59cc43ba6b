#include "model/input/core_keywords.h"

namespace tribofix::input {

void add_core_keywords(KeywordRegistry& registry) {
  constexpr const char* kOrigin = "core";
  registry.add(run_control_keywords(), kOrigin);
  registry.add(physics_keywords(), kOrigin);
  registry.add(geometry_keywords(), kOrigin);
  registry.add(gas_keywords(), kOrigin);
  registry.add(solids_keywords(), kOrigin);
  registry.add(des_keywords(), kOrigin);
  registry.add(initial_condition_keywords(), kOrigin);
  registry.add(boundary_condition_keywords(), kOrigin);
  registry.add(numerics_keywords(), kOrigin);
  registry.add(output_keywords(), kOrigin);
  registry.add(parallel_keywords(), kOrigin);
  registry.add(deprecated_keywords(), kOrigin);
}

}  // namespace tribofix::input

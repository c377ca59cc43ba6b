#include "model/input/validation.h"

namespace tribofix::input {

SourceLocation location_of(const Deck& deck, const std::string& name, const std::string& input_file,
                           const Index& index) {
  SourceLocation where = deck.where(name, index);
  if (where.is_default()) where = {input_file, 0};
  return where;
}

void check_required(const Deck& deck, const std::string& input_file, Diagnostics& diagnostics) {
  for (const Keyword* kw : deck.registry().sorted()) {
    if (!kw->required()) continue;
    Index first;
    for (std::size_t d = 0; d < kw->dims.size(); ++d) first.at[d] = kw->dims[d].lower;
    if (!deck.defined(kw->name, first))
      diagnostics.error({input_file, 0}, kw->name,
                        "required keyword missing: " + std::string(kw->spec->doc));
  }
}

}  // namespace tribofix::input

// Renders the registry for people: `tribofix --keywords` (text) and docs/keywords.md (markdown).
#pragma once

#include <iosfwd>

#include "model/input/keyword_registry.h"

namespace tribofix::input {

enum class DocFormat { Text, Markdown };

void write_keyword_docs(const KeywordRegistry& registry, DocFormat format, std::ostream& out);

}  // namespace tribofix::input

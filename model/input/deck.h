// The resolved keyword set of a run: what the input file and the command-line overrides set,
// with the registry's defaults behind them.
#pragma once

#include <array>
#include <compare>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "model/input/keyword_registry.h"
#include "model/input/source_location.h"
#include "model/input/value.h"

namespace tribofix::input {

// MFIX indices of one element; entries past the keyword's rank are 0.
struct Index {
  std::array<int, 3> at{0, 0, 0};
  Index() = default;
  Index(int i) : at{i, 0, 0} {}  // NOLINT: Index{1} and plain 1 both read naturally
  Index(int i, int j) : at{i, j, 0} {}
  Index(int i, int j, int k) : at{i, j, k} {}
  auto operator<=>(const Index&) const = default;
  std::string to_string(std::size_t rank) const;  // "(3,1)" or "" for scalars
};

// Thrown when code asks for a value the deck cannot give (unknown keyword, wrong type, an
// UNDEFINED keyword without default): a programming error or a missing validation rule.
class DeckError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

class Deck {
 public:
  struct Entry {
    Value value;
    SourceLocation where;
  };

  explicit Deck(const KeywordRegistry& registry) : registry_(&registry) {}

  const KeywordRegistry& registry() const { return *registry_; }

  // Sets one element; returns where it was set before, if it was.
  std::optional<SourceLocation> set(const Keyword& keyword, const Index& index, Value value,
                                    SourceLocation where);

  // The explicitly set element, or nullptr.
  const Entry* find(std::string_view name, const Index& index = {}) const;
  // Set or default value; nullopt when UNDEFINED. Throws DeckError for unknown keywords and
  // out-of-range indices.
  std::optional<Value> value(std::string_view name, const Index& index = {}) const;
  bool defined(std::string_view name, const Index& index = {}) const {
    return value(name, index).has_value();
  }
  // Typed access; throw DeckError when UNDEFINED or of another type.
  double real(std::string_view name, const Index& index = {}) const;
  long integer(std::string_view name, const Index& index = {}) const;
  bool logical(std::string_view name, const Index& index = {}) const;
  std::string string(std::string_view name, const Index& index = {}) const;
  std::optional<double> real_if_defined(std::string_view name, const Index& index = {}) const;

  // Where the element's value came from (default location when not set).
  SourceLocation where(std::string_view name, const Index& index = {}) const;

  // Explicitly set elements, by keyword name then index.
  const std::map<std::pair<std::string, Index>, Entry>& entries() const { return entries_; }

  // Column-major (first index fastest) position of an element, and its inverse.
  static std::size_t linear_position(const Keyword& keyword, const Index& index);
  static Index index_at(const Keyword& keyword, std::size_t position);
  static bool in_range(const Keyword& keyword, const Index& index);

 private:
  const Keyword& keyword(std::string_view name, const Index& index) const;

  const KeywordRegistry* registry_;
  std::map<std::pair<std::string, Index>, Entry> entries_;
};

}  // namespace tribofix::input

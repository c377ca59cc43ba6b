// The keyword registry: the single source of truth about every mfix.dat keyword TriboFIX knows
// (its own and MFIX's, implemented or not). The parser validates against it, `tribofix
// --keywords` prints it and docs/keywords.md is generated from it.
#pragma once

#include <cstddef>
#include <limits>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "model/input/value.h"
#include "usr/tribofix_usr.h"

namespace tribofix::input {

struct IndexRange {
  int lower = 1;
  int upper = 1;
  int extent() const { return upper - lower + 1; }
};

struct NumericRange {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;
  bool max_open = false;
  std::string text;  // as written in the table, "" = any
  bool contains(double x) const;
};

// A registry row with its strings parsed once.
struct Keyword {
  const tfx_keyword_spec* spec = nullptr;
  std::string name;                  // upper case
  std::vector<IndexRange> dims;      // empty = scalar
  NumericRange range;
  std::vector<std::string> allowed;  // upper case; empty = any string
  std::vector<Value> defaults;       // empty = UNDEFINED; one value = every element
  std::vector<Value> accepted;       // IGNORED keywords: values that are harmless; empty = all
  std::string origin;                // which table it came from ("mfix", a module name, ...)

  tfx_keyword_type type() const { return spec->type; }
  tfx_keyword_status status() const { return spec->status; }
  bool keeps_case() const { return (spec->flags & TFX_KW_KEEP_CASE) != 0; }
  bool required() const { return (spec->flags & TFX_KW_REQUIRED) != 0; }
  std::size_t element_count() const;
  std::string shape_text() const;  // "(1:500, 1:10)" or ""
};

class KeywordRegistry {
 public:
  // Adds a table. Malformed rows (bad shape/range/default, duplicate names) are programming
  // errors and throw std::logic_error naming the row, so a broken table fails its unit test.
  void add(std::span<const tfx_keyword_spec> table, std::string_view origin);

  const Keyword* find(std::string_view name) const;  // case-insensitive
  // Up to max_count known names closest to an unknown one (edit distance), best first.
  std::vector<std::string> suggestions(std::string_view name, std::size_t max_count = 3) const;

  // All keywords sorted by name.
  std::vector<const Keyword*> sorted() const;
  std::size_t size() const { return keywords_.size(); }

 private:
  std::map<std::string, Keyword, std::less<>> keywords_;
};

const char* status_name(tfx_keyword_status status);  // "implemented", "ignored", ...

}  // namespace tribofix::input

#include "model/input/keyword_registry.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <stdexcept>

namespace tribofix::input {

const char* status_name(tfx_keyword_status status) {
  switch (status) {
    case TFX_KW_IMPLEMENTED: return "implemented";
    case TFX_KW_IGNORED: return "accepted, no effect";
    case TFX_KW_DEPRECATED: return "deprecated in MFIX";
    case TFX_KW_NOT_IMPLEMENTED: return "not implemented";
    case TFX_KW_TRIBOFIX: return "TriboFIX extension";
  }
  return "?";
}

bool NumericRange::contains(double x) const {
  if (min_open ? !(x > min) : !(x >= min)) return false;
  if (max_open ? !(x < max) : !(x <= max)) return false;
  return true;
}

std::size_t Keyword::element_count() const {
  std::size_t count = 1;
  for (const IndexRange& r : dims) count *= static_cast<std::size_t>(r.extent());
  return count;
}

std::string Keyword::shape_text() const {
  if (dims.empty()) return "";
  std::string text = "(";
  for (std::size_t d = 0; d < dims.size(); ++d) {
    if (d) text += ", ";
    text += std::to_string(dims[d].lower) + ":" + std::to_string(dims[d].upper);
  }
  return text + ")";
}

namespace {

[[noreturn]] void bad_row(const tfx_keyword_spec& row, const std::string& what) {
  throw std::logic_error(std::string("keyword table row ") + (row.name ? row.name : "<null>") +
                         ": " + what);
}

std::vector<IndexRange> parse_shape(const tfx_keyword_spec& row) {
  std::vector<IndexRange> dims;
  std::string_view text = row.shape ? row.shape : "";
  while (!text.empty()) {
    const std::size_t comma = text.find(',');
    const std::string part(text.substr(0, comma));
    const std::size_t colon = part.find(':');
    if (colon == std::string::npos) bad_row(row, "shape part '" + part + "' is not lo:hi");
    char* end = nullptr;
    const long lo = std::strtol(part.c_str(), &end, 10);
    const long hi = std::strtol(part.c_str() + colon + 1, &end, 10);
    if (hi < lo) bad_row(row, "shape part '" + part + "' is empty");
    dims.push_back({static_cast<int>(lo), static_cast<int>(hi)});
    text = comma == std::string_view::npos ? std::string_view{} : text.substr(comma + 1);
  }
  if (dims.size() > 3) bad_row(row, "more than 3 dimensions");
  return dims;
}

NumericRange parse_range(const tfx_keyword_spec& row) {
  NumericRange range;
  range.text = row.range ? row.range : "";
  if (range.text.empty()) return range;
  const std::string& t = range.text;
  const std::size_t comma = t.find(',');
  if (t.size() < 3 || (t.front() != '[' && t.front() != '(') ||
      (t.back() != ']' && t.back() != ')') || comma == std::string::npos)
    bad_row(row, "range '" + t + "' is not like [0,1] or (0,)");
  range.min_open = t.front() == '(';
  range.max_open = t.back() == ')';
  const std::string lo = t.substr(1, comma - 1);
  const std::string hi = t.substr(comma + 1, t.size() - comma - 2);
  if (!lo.empty()) range.min = std::strtod(lo.c_str(), nullptr);
  if (!hi.empty()) range.max = std::strtod(hi.c_str(), nullptr);
  return range;
}

std::vector<std::string> split_words(std::string_view text) {
  std::vector<std::string> words;
  std::string current;
  for (char c : text) {
    if (c == '|') {
      if (!current.empty()) words.push_back(to_upper(current));
      current.clear();
    } else {
      current += c;
    }
  }
  if (!current.empty()) words.push_back(to_upper(current));
  return words;
}

// Defaults are written in mfix.dat syntax, values separated by blanks: "0.9", ".T.", "'SI'",
// "20 20 5 5" (one per element in fill order) or "3*0.5".
std::vector<Value> parse_defaults(const Keyword& kw) {
  std::vector<Value> values;
  const char* text = kw.spec->default_value;
  if (!text) return values;
  std::string_view rest = text;
  while (!rest.empty()) {
    while (!rest.empty() && rest.front() == ' ') rest.remove_prefix(1);
    if (rest.empty()) break;
    std::size_t end = 0;
    if (rest.front() == '\'' || rest.front() == '"') {
      end = rest.find(rest.front(), 1);
      if (end == std::string_view::npos) bad_row(*kw.spec, "unterminated default string");
      ++end;
    } else {
      end = std::min(rest.find(' '), rest.size());
    }
    std::string_view token = rest.substr(0, end);
    rest.remove_prefix(end);
    long repeat = 1;
    if (const std::size_t star = token.find('*');
        star != std::string_view::npos && token.front() != '\'' && token.front() != '"') {
      repeat = std::strtol(std::string(token.substr(0, star)).c_str(), nullptr, 10);
      token = token.substr(star + 1);
    }
    LiteralResult lit = parse_literal(token, kw.type(), false);
    if (!lit.value) bad_row(*kw.spec, "default '" + std::string(token) + "' is not " + lit.expected);
    for (long r = 0; r < repeat; ++r) values.push_back(*lit.value);
  }
  if (values.size() > 1 && values.size() != kw.element_count())
    bad_row(*kw.spec, "default gives " + std::to_string(values.size()) + " values for " +
                          std::to_string(kw.element_count()) + " elements");
  return values;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> previous(b.size() + 1), current(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) previous[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    current[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitution = previous[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      current[j] = std::min({previous[j] + 1, current[j - 1] + 1, substitution});
    }
    std::swap(previous, current);
  }
  return previous[b.size()];
}

}  // namespace

void KeywordRegistry::add(std::span<const tfx_keyword_spec> table, std::string_view origin) {
  for (const tfx_keyword_spec& row : table) {
    if (!row.name || !*row.name) bad_row(row, "empty name");
    Keyword kw;
    kw.spec = &row;
    kw.name = to_upper(row.name);
    if (kw.name != row.name) bad_row(row, "name must be upper case");
    if (row.type < TFX_KW_REAL || row.type > TFX_KW_STRING) bad_row(row, "bad type");
    if (!row.category || !*row.category) bad_row(row, "no category");
    if (!row.doc || !*row.doc) bad_row(row, "no doc line");
    kw.dims = parse_shape(row);
    kw.range = parse_range(row);
    kw.allowed = split_words(row.allowed ? row.allowed : "");
    kw.defaults = parse_defaults(kw);
    for (const std::string& word : split_words(row.accepted ? row.accepted : "")) {
      LiteralResult lit = parse_literal(word, kw.type(), false);
      if (!lit.value) bad_row(row, "accepted value '" + word + "' is not " + lit.expected);
      kw.accepted.push_back(*lit.value);
    }
    if (!kw.accepted.empty() && row.status != TFX_KW_IGNORED) bad_row(row, "accepted values on a keyword that is not ignored");
    kw.origin = std::string(origin);
    for (const Value& v : kw.defaults) {
      if (const double* d = std::get_if<double>(&v); d && !kw.range.contains(*d))
        bad_row(row, "default outside its range " + kw.range.text);
      if (const long* i = std::get_if<long>(&v); i && !kw.range.contains(static_cast<double>(*i)))
        bad_row(row, "default outside its range " + kw.range.text);
      if (const std::string* s = std::get_if<std::string>(&v); s && !kw.allowed.empty() &&
          std::find(kw.allowed.begin(), kw.allowed.end(), to_upper(*s)) == kw.allowed.end())
        bad_row(row, "default '" + *s + "' is not an allowed value");
    }
    if (row.status == TFX_KW_DEPRECATED && (!row.note || !*row.note))
      bad_row(row, "deprecated keyword without a note naming its replacement");
    const std::string name = kw.name;
    if (!keywords_.emplace(name, std::move(kw)).second)
      bad_row(row, "defined twice (again by " + std::string(origin) + ")");
  }
}

const Keyword* KeywordRegistry::find(std::string_view name) const {
  const auto it = keywords_.find(to_upper(name));
  return it == keywords_.end() ? nullptr : &it->second;
}

std::vector<std::string> KeywordRegistry::suggestions(std::string_view name,
                                                      std::size_t max_count) const {
  const std::string wanted = to_upper(name);
  std::vector<std::pair<std::size_t, std::string>> scored;
  for (const auto& [known, kw] : keywords_) {
    if (kw.status() == TFX_KW_DEPRECATED) continue;
    // Close enough to be a typo: a third of the length, at least 2 edits; or a shared prefix.
    const std::size_t limit = std::max<std::size_t>(2, wanted.size() / 3);
    const bool prefix = wanted.size() >= 4 && known.rfind(wanted, 0) == 0;
    // The distance is at least the difference in length: skip the O(n m) table when that alone
    // rules the name out (unknown names against 1100 keywords were the input fuzzer's hot spot).
    const std::size_t length_gap = wanted.size() > known.size() ? wanted.size() - known.size() : known.size() - wanted.size();
    if (!prefix && length_gap > limit) continue;
    const std::size_t d = edit_distance(wanted, known);
    if (d <= limit || prefix) scored.emplace_back(prefix ? std::min(d, limit) : d, known);
  }
  std::sort(scored.begin(), scored.end());
  std::vector<std::string> out;
  for (std::size_t i = 0; i < scored.size() && i < max_count; ++i) out.push_back(scored[i].second);
  return out;
}

std::vector<const Keyword*> KeywordRegistry::sorted() const {
  std::vector<const Keyword*> out;
  out.reserve(keywords_.size());
  for (const auto& [name, kw] : keywords_) out.push_back(&kw);
  return out;
}

}  // namespace tribofix::input

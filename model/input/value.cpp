#include "model/input/value.h"

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace tribofix::input {

const char* type_name(tfx_keyword_type type) {
  switch (type) {
    case TFX_KW_REAL: return "real";
    case TFX_KW_INTEGER: return "integer";
    case TFX_KW_LOGICAL: return "logical";
    case TFX_KW_STRING: return "string";
  }
  return "?";
}

std::string to_mfix_syntax(const Value& value) {
  if (const double* d = std::get_if<double>(&value)) {
    char buffer[40];
    std::snprintf(buffer, sizeof buffer, "%.10G", *d);
    std::string text = buffer;
    // Keep it visibly real: 1 -> 1.0, 1E+10 -> 1.0E+10.
    if (text.find_first_of(".EN") == std::string::npos) text += ".0";
    else if (text.find('.') == std::string::npos && text.find('E') != std::string::npos)
      text.insert(text.find('E'), ".0");
    return text;
  }
  if (const long* i = std::get_if<long>(&value)) return std::to_string(*i);
  if (const bool* b = std::get_if<bool>(&value)) return *b ? ".TRUE." : ".FALSE.";
  std::string quoted = "'";
  for (char c : std::get<std::string>(value)) {
    quoted += c;
    if (c == '\'') quoted += '\'';
  }
  return quoted + "'";
}

std::string to_upper(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

namespace {

// Fortran real literal: optional sign, digits with optional point, optional exponent E/D.
std::optional<double> parse_real(std::string_view token) {
  std::string text = to_upper(token);
  std::size_t i = 0;
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
  std::size_t digits = 0;
  while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) ++i, ++digits;
  if (i < text.size() && text[i] == '.') {
    ++i;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) ++i, ++digits;
  }
  if (digits == 0) return std::nullopt;
  if (i < text.size() && (text[i] == 'E' || text[i] == 'D')) {
    text[i] = 'E';
    ++i;
    if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
    std::size_t exponent_digits = 0;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) ++i, ++exponent_digits;
    if (exponent_digits == 0) return std::nullopt;
  }
  if (i != text.size()) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<long> parse_integer(std::string_view token) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  long value = 0;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec != std::errc() || ptr != token.data() + token.size() || token.empty()) return std::nullopt;
  return value;
}

std::optional<bool> parse_logical(std::string_view token) {
  const std::string text = to_upper(token);
  if (text == ".T." || text == ".TRUE." || text == "T" || text == ".T" || text == "TRUE") return true;
  if (text == ".F." || text == ".FALSE." || text == "F" || text == ".F" || text == "FALSE") return false;
  return std::nullopt;
}

}  // namespace

LiteralResult parse_literal(std::string_view token, tfx_keyword_type type, bool allow_bare_string) {
  LiteralResult result;
  switch (type) {
    case TFX_KW_REAL:
      if (auto v = parse_real(token)) result.value = *v;
      else result.expected = "a real number like 1.5, 2.0d-3 or 1.0E+2";
      break;
    case TFX_KW_INTEGER:
      if (auto v = parse_integer(token)) result.value = *v;
      else result.expected = "an integer like 12";
      break;
    case TFX_KW_LOGICAL:
      if (auto v = parse_logical(token)) result.value = *v;
      else result.expected = "a logical: .T., .F., .TRUE. or .FALSE.";
      break;
    case TFX_KW_STRING:
      if (token.size() >= 2 && (token.front() == '\'' || token.front() == '"') &&
          token.back() == token.front()) {
        const char quote = token.front();
        std::string text;
        for (std::size_t i = 1; i + 1 < token.size(); ++i) {
          text += token[i];
          if (token[i] == quote && i + 2 < token.size() && token[i + 1] == quote) ++i;
        }
        result.value = std::move(text);
      } else if (allow_bare_string && !token.empty() && token.front() != '\'' && token.front() != '"') {
        result.value = std::string(token);
      } else {
        result.expected = "a quoted string like 'TEXT'";
      }
      break;
  }
  return result;
}

}  // namespace tribofix::input

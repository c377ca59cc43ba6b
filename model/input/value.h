// A keyword value and the parsing of one Fortran list-directed literal (mfix.md §3 "Values").
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include "usr/tribofix_usr.h"

namespace tribofix::input {

// double for TFX_KW_REAL, long for TFX_KW_INTEGER, bool for TFX_KW_LOGICAL, string for TFX_KW_STRING.
using Value = std::variant<double, long, bool, std::string>;

const char* type_name(tfx_keyword_type type);

// ASCII upper case (keywords, logicals, enumerated values).
std::string to_upper(std::string_view text);  // "real", "integer", "logical", "string"

// Renders a value in mfix.dat syntax: 1.0E-03, 25, .TRUE., 'NEW'.
std::string to_mfix_syntax(const Value& value);

struct LiteralResult {
  std::optional<Value> value;  // set on success
  std::string expected;        // on failure: what was expected, e.g. "a real number like 1.5d-3"
};

// Parses one literal token (no repeat count) as the keyword type wants it:
//  real     1, 1.5, .5, 1.0d-3, 1.0E-3, -2D+1   (Fortran d/D exponents accepted)
//  integer  12, -3
//  logical  .T. .F. .TRUE. .FALSE. T F (any case)
//  string   'text' or "text" (quotes required, a doubled quote inside is one quote);
//           unquoted words only when allow_bare_string (command-line overrides).
LiteralResult parse_literal(std::string_view token, tfx_keyword_type type, bool allow_bare_string);

}  // namespace tribofix::input

#include "model/input/arithmetic.h"

#include <cctype>
#include <cmath>
#include <numbers>

#include "model/input/value.h"

namespace tribofix::input {

ArithmeticResult evaluate_arithmetic(std::string_view expression) {
  ArithmeticResult result;
  std::string text;
  for (char c : to_upper(expression))
    if (c != ' ') text += c;
  if (text.empty()) {
    result.error = "empty arithmetic '@()'";
    return result;
  }
  double accumulated = 1.0;
  char pending = '*';  // the operator before the next operand
  std::size_t i = 0;
  while (i < text.size()) {
    // One operand: PI or a Fortran real literal.
    std::size_t end = i;
    if (text.compare(i, 2, "PI") == 0) {
      end = i + 2;
    } else {
      if (end < text.size() && (text[end] == '+' || text[end] == '-')) ++end;
      while (end < text.size() && text[end] != '*' && text[end] != '/') {
        // An exponent sign belongs to the literal: 1.0E-3, 2D+1.
        if ((text[end] == '+' || text[end] == '-') && !(text[end - 1] == 'E' || text[end - 1] == 'D'))
          break;
        ++end;
      }
    }
    const std::string operand = text.substr(i, end - i);
    double value = 0.0;
    if (operand == "PI") {
      value = std::numbers::pi;
    } else {
      const LiteralResult lit = parse_literal(operand, TFX_KW_REAL, false);
      if (!lit.value) {
        result.error = operand.empty() ? "missing number in '@(" + std::string(expression) + ")'"
                                       : "'" + operand + "' in '@(" + std::string(expression) +
                                             ")' is not a number or PI (only numbers, PI, * and / are allowed)";
        return result;
      }
      value = std::get<double>(*lit.value);
    }
    if (pending == '*') {
      accumulated *= value;
    } else {
      if (value == 0.0) {
        result.error = "division by zero in '@(" + std::string(expression) + ")'";
        return result;
      }
      accumulated /= value;
    }
    i = end;
    if (i == text.size()) break;
    if (text[i] != '*' && text[i] != '/') {
      result.error = "unexpected '" + std::string(1, text[i]) + "' in '@(" + std::string(expression) +
                     ")' (only numbers, PI, * and / are allowed)";
      return result;
    }
    pending = text[i];
    ++i;
    if (i == text.size()) {
      result.error = "'@(" + std::string(expression) + ")' ends with an operator";
      return result;
    }
  }
  if (!std::isfinite(accumulated)) {
    result.error = "'@(" + std::string(expression) + ")' overflows";
    return result;
  }
  result.ok = true;
  result.value = accumulated;
  return result;
}

}  // namespace tribofix::input

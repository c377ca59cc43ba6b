// MFIX's in-line arithmetic "@( ... )" (mfix.md §3): numbers, PI, '*' and '/', evaluated left to
// right, replaced by its value before the value is read.
#pragma once

#include <string>
#include <string_view>

namespace tribofix::input {

struct ArithmeticResult {
  bool ok = false;
  double value = 0.0;
  std::string error;  // what is wrong, when !ok
};

// expression is the text between "@(" and ")".
ArithmeticResult evaluate_arithmetic(std::string_view expression);

}  // namespace tribofix::input

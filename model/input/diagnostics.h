// Errors and warnings about the input, collected so that all problems of a file are reported at
// once. Format: "file:line: KEYWORD: what is wrong, what was expected".
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "model/input/source_location.h"

namespace tribofix::input {

enum class Severity { Error, Warning };

struct Diagnostic {
  Severity severity = Severity::Error;
  SourceLocation where;
  std::string keyword;  // upper case; empty for problems not tied to a keyword
  std::string message;

  // "mfix.dat:12: DT: expected a real number, got 'abc'" (errors);
  // "mfix.dat:12: warning: ENERGY_EQ: ..." (warnings).
  std::string format() const;
};

// A number in a message as a user would write it: 1E-07, 0.001, 2500 (printf %G).
std::string message_number(double value);

class Diagnostics {
 public:
  void error(SourceLocation where, std::string keyword, std::string message);
  void warning(SourceLocation where, std::string keyword, std::string message);

  bool has_errors() const { return error_count_ > 0; }
  int error_count() const { return error_count_; }
  const std::vector<Diagnostic>& all() const { return items_; }

  // Writes every diagnostic, one per line, in the order found.
  void print(std::ostream& out) const;

 private:
  std::vector<Diagnostic> items_;
  int error_count_ = 0;
};

}  // namespace tribofix::input

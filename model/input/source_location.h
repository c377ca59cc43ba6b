// Where a keyword value came from: a file and line, a command-line argument, or the default.
#pragma once

#include <string>

namespace tribofix::input {

struct SourceLocation {
  std::string file;  // input file as the user named it; "<command line>" for overrides
  int line = 0;      // 1-based line, or argument number for overrides; 0 = registry default

  bool is_default() const { return file.empty(); }
  std::string to_string() const;  // "mfix.dat:12", "<command line>:3", "default"
};

}  // namespace tribofix::input

#include "model/input/diagnostics.h"

#include <cstdio>
#include <ostream>

namespace tribofix::input {

std::string SourceLocation::to_string() const {
  if (is_default()) return "default";
  if (line <= 0) return file;  // a problem of the whole file, e.g. a required keyword missing
  return file + ":" + std::to_string(line);
}

std::string Diagnostic::format() const {
  std::string text = where.is_default() ? std::string("tribofix") : where.to_string();
  text += ": ";
  if (severity == Severity::Warning) text += "warning: ";
  if (!keyword.empty()) text += keyword + ": ";
  text += message;
  return text;
}

std::string message_number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%G", value);
  return buffer;
}

void Diagnostics::error(SourceLocation where, std::string keyword, std::string message) {
  items_.push_back({Severity::Error, std::move(where), std::move(keyword), std::move(message)});
  ++error_count_;
}

void Diagnostics::warning(SourceLocation where, std::string keyword, std::string message) {
  items_.push_back({Severity::Warning, std::move(where), std::move(keyword), std::move(message)});
}

void Diagnostics::print(std::ostream& out) const {
  for (const Diagnostic& d : items_) out << d.format() << '\n';
}

}  // namespace tribofix::input

// Text helpers shared by the XML writers (XDMF, VTP, PVD).
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

namespace tribofix::des::io {

// Escapes & < > " ' for XML attribute values and text.
inline std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

// A double with 17 significant digits: reads back to the same value.
inline std::string format_real(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

}  // namespace tribofix::des::io

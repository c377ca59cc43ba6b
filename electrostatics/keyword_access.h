// Reading resolved keywords through the usr API (the electrostatics modules see nothing else).
#pragma once

#include <optional>
#include <string>

#include "usr/tribofix_usr.h"

namespace tribofix::electrostatics {

inline std::optional<double> real_keyword(const tfx_context* ctx, const char* name, int index = 0) {
  double value = 0.0;
  if (tfx_keyword_real(ctx, name, index, 0, 0, &value) != TFX_OK) return std::nullopt;
  return value;
}

inline long integer_keyword(const tfx_context* ctx, const char* name, long fallback) {
  long value = fallback;
  tfx_keyword_integer(ctx, name, 0, 0, 0, &value);
  return value;
}

inline bool logical_keyword(const tfx_context* ctx, const char* name) {
  int value = 0;
  tfx_keyword_logical(ctx, name, 0, 0, 0, &value);
  return value != 0;
}

inline std::string string_keyword(const tfx_context* ctx, const char* name) {
  char buffer[256] = {0};
  if (tfx_keyword_string(ctx, name, 0, 0, 0, buffer, sizeof buffer) != TFX_OK) return {};
  return buffer;
}

// Solids phases in use: MMAX when given, else the highest phase with a diameter (D_P0).
inline int solids_phase_count(const tfx_context* ctx) {
  long mmax = 0;
  if (tfx_keyword_integer(ctx, "MMAX", 0, 0, 0, &mmax) == TFX_OK && mmax > 0) return static_cast<int>(mmax);
  int count = 1;
  for (int m = 1; m <= 10; ++m)
    if (real_keyword(ctx, "D_P0", m)) count = m;
  return count;
}

}  // namespace tribofix::electrostatics

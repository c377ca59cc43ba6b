// A small keyword table for parser tests, independent of the MFIX tables.
#pragma once

#include <string>

#include "model/input/deck.h"
#include "model/input/diagnostics.h"
#include "model/input/keyword_registry.h"
#include "model/input/mfix_parser.h"

namespace tribofix::testing {

inline const tfx_keyword_spec kTestKeywords[] = {
    {.name = "RNAME", .type = TFX_KW_STRING, .shape = "", .unit = "", .default_value = nullptr, .range = "",
     .allowed = "", .category = "t", .doc = "string", .status = TFX_KW_IMPLEMENTED, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DESC", .type = TFX_KW_STRING, .shape = "", .unit = "", .default_value = nullptr, .range = "",
     .allowed = "", .category = "t", .doc = "string keeping case", .status = TFX_KW_IMPLEMENTED, .note = "",
     .flags = TFX_KW_KEEP_CASE, .accepted = nullptr},
    {.name = "MODE", .type = TFX_KW_STRING, .shape = "", .unit = "", .default_value = "'NEW'", .range = "",
     .allowed = "NEW|OLD", .category = "t", .doc = "enumerated", .status = TFX_KW_IMPLEMENTED, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "DT", .type = TFX_KW_REAL, .shape = "", .unit = "s", .default_value = nullptr, .range = "(0,)",
     .allowed = "", .category = "t", .doc = "positive real", .status = TFX_KW_IMPLEMENTED, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "FAC", .type = TFX_KW_REAL, .shape = "", .unit = "1", .default_value = "0.9", .range = "(0,1]",
     .allowed = "", .category = "t", .doc = "factor", .status = TFX_KW_IMPLEMENTED, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "COUNT", .type = TFX_KW_INTEGER, .shape = "", .unit = "", .default_value = "25", .range = "[1,)",
     .allowed = "", .category = "t", .doc = "integer", .status = TFX_KW_IMPLEMENTED, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "FLAG", .type = TFX_KW_LOGICAL, .shape = "", .unit = "", .default_value = ".FALSE.", .range = "",
     .allowed = "", .category = "t", .doc = "logical", .status = TFX_KW_IMPLEMENTED, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "VEC", .type = TFX_KW_REAL, .shape = "1:10", .unit = "", .default_value = nullptr, .range = "",
     .allowed = "", .category = "t", .doc = "vector", .status = TFX_KW_IMPLEMENTED, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "EQ", .type = TFX_KW_LOGICAL, .shape = "0:3", .unit = "", .default_value = ".TRUE.", .range = "",
     .allowed = "", .category = "t", .doc = "from index 0", .status = TFX_KW_IMPLEMENTED, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "IT", .type = TFX_KW_INTEGER, .shape = "1:4", .unit = "", .default_value = "20 20 5 5", .range = "",
     .allowed = "", .category = "t", .doc = "per-element defaults", .status = TFX_KW_IMPLEMENTED, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "MAT", .type = TFX_KW_REAL, .shape = "1:3,1:2", .unit = "", .default_value = nullptr, .range = "",
     .allowed = "", .category = "t", .doc = "matrix", .status = TFX_KW_IMPLEMENTED, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "CUBE", .type = TFX_KW_REAL, .shape = "1:2,1:2,1:2", .unit = "", .default_value = nullptr, .range = "",
     .allowed = "", .category = "t", .doc = "rank 3", .status = TFX_KW_IMPLEMENTED, .note = "", .flags = 0, .accepted = nullptr},
    {.name = "BCT", .type = TFX_KW_STRING, .shape = "1:5", .unit = "", .default_value = nullptr, .range = "",
     .allowed = "MI|PO|NSW|FSW", .category = "t", .doc = "enumerated array", .status = TFX_KW_IMPLEMENTED, .note = "",
     .flags = 0, .accepted = nullptr},
    {.name = "OLDKEY", .type = TFX_KW_REAL, .shape = "", .unit = "", .default_value = nullptr, .range = "",
     .allowed = "", .category = "t", .doc = "deprecated", .status = TFX_KW_DEPRECATED,
     .note = "deprecated in MFIX 24.4; use NEWKEY", .flags = 0, .accepted = nullptr},
    {.name = "NOTYET", .type = TFX_KW_REAL, .shape = "", .unit = "", .default_value = nullptr, .range = "",
     .allowed = "", .category = "t", .doc = "not implemented", .status = TFX_KW_NOT_IMPLEMENTED, .note = "",
     .flags = 0, .accepted = nullptr},
    {.name = "HARMLESS", .type = TFX_KW_LOGICAL, .shape = "", .unit = "", .default_value = nullptr, .range = "",
     .allowed = "", .category = "t", .doc = "ignored", .status = TFX_KW_IGNORED, .note = "isothermal", .flags = 0, .accepted = nullptr},
};

struct Parsed {
  input::KeywordRegistry registry;
  input::Deck deck{registry};
  input::Diagnostics diagnostics;

  explicit Parsed(const std::string& text) {
    registry.add(kTestKeywords, "test");
    input::parse_mfix_text(text, "case.dat", deck, diagnostics);
  }
  Parsed(const Parsed&) = delete;
  std::string messages() const {
    std::string all;
    for (const auto& d : diagnostics.all()) all += d.format() + "\n";
    return all;
  }
};

}  // namespace tribofix::testing

// validate_coupling (des/coupling/coupling_keywords.h): MFIX's interpolation rules (errors
// 2001, 2100, 2120, 2130), unsupported drag laws and schemes, no-effect warnings, and the settings
// read from a deck.
#include <gtest/gtest.h>

#include <string>

#include "des/coupling/coupling_keywords.h"
#include "model/input/mfix_parser.h"
#include "model/run/module_table.h"

using namespace tribofix;
using namespace tribofix::des::coupling;

namespace {

const input::KeywordRegistry& registry() {
  static const input::KeywordRegistry r = run::build_registry();
  return r;
}

struct Checked {
  input::Deck deck{registry()};
  input::Diagnostics parse, check;
  explicit Checked(const std::string& text) {
    input::parse_mfix_text(text, "mfix.dat", deck, parse);
    validate_coupling(deck, "mfix.dat", check);
  }
  std::string all() const {
    std::string t;
    for (const auto& d : parse.all()) t += "parse: " + d.format() + "\n";
    for (const auto& d : check.all()) t += d.format() + "\n";
    return t;
  }
  bool has(const std::string& start) const {
    for (const auto& d : check.all())
      if (d.format().rfind(start, 0) == 0) return true;
    return false;
  }
};

}  // namespace

TEST(CouplingKeywords, DefaultsAreValidAndReadAsMfix) {
  Checked c("RO_G0 = 1.2\n");
  EXPECT_FALSE(c.parse.has_errors()) << c.all();
  EXPECT_TRUE(c.check.all().empty()) << c.all();
  const CouplingSettings s = coupling_settings_from_deck(c.deck);
  EXPECT_EQ(s.drag.law, DragLaw::SyamOBrien);
  EXPECT_DOUBLE_EQ(s.drag.c1, 0.8);
  EXPECT_DOUBLE_EQ(s.drag.d1, 2.65);
  EXPECT_EQ(s.interpolation.scheme, InterpScheme::None);
  EXPECT_FALSE(s.explicitly_coupled);
  EXPECT_FALSE(s.oneway);
  EXPECT_FALSE(s.epg_clip.has_value());
}

TEST(CouplingKeywords, ImplementedRowsParseAndReachTheSettings) {
  Checked c("RO_G0 = 1.2\nDRAG_TYPE = 'WEN_YU'\nDES_INTERP_ON = .T.\nDES_INTERP_SCHEME = 'GARG_2012'\n"
            "DES_EXPLICITLY_COUPLED = .T.\nDES_ONEWAY_COUPLED = .T.\nDES_EPG_CLIP = 0.35\n");
  EXPECT_FALSE(c.parse.has_errors()) << c.all();
  EXPECT_FALSE(c.check.has_errors()) << c.all();
  const CouplingSettings s = coupling_settings_from_deck(c.deck);
  EXPECT_EQ(s.drag.law, DragLaw::WenYu);
  EXPECT_EQ(s.interpolation.scheme, InterpScheme::Garg2012);
  EXPECT_TRUE(s.interpolation.interp_mean_fields);  // GARG_2012 forces it (MFIX)
  EXPECT_TRUE(s.explicitly_coupled);
  EXPECT_TRUE(s.oneway);
  EXPECT_DOUBLE_EQ(*s.epg_clip, 0.35);
}

TEST(CouplingKeywords, BadCombinationsAreErrorsAtTheirLine) {
  EXPECT_TRUE(Checked("RO_G0 = 1.2\nDRAG_TYPE = 'KOCH_HILL'\n").has("mfix.dat:2: DRAG_TYPE: 'KOCH_HILL'"));
  EXPECT_TRUE(Checked("RO_G0 = 1.2\nDES_INTERP_ON = .T.\n").has("mfix.dat:2: DES_INTERP_ON: needs an interpolation"));
  EXPECT_TRUE(Checked("RO_G0 = 1.2\nDES_INTERP_MEAN_FIELDS = .T.\n").has("mfix.dat:2: DES_INTERP_MEAN_FIELDS:"));
  EXPECT_TRUE(Checked("RO_G0 = 1.2\nDES_INTERP_WIDTH = 0.001\n").has("mfix.dat:2: DES_INTERP_WIDTH:"));
  EXPECT_TRUE(Checked("RO_G0 = 1.2\nDES_INTERP_SCHEME = 'GARG_2012'\nDES_INTERP_WIDTH = 0.001\n")
                  .has("mfix.dat:3: DES_INTERP_WIDTH: DES_INTERP_SCHEME = 'GARG_2012'"));
  EXPECT_TRUE(Checked("RO_G0 = 1.2\nDES_INTERP_ON = .T.\nDES_INTERP_SCHEME = 'SQUARE_DPVM'\n")
                  .has("mfix.dat:3: DES_INTERP_SCHEME: 'SQUARE_DPVM' needs DES_INTERP_WIDTH"));
  EXPECT_TRUE(Checked("RO_G0 = 1.2\nDES_INTERP_SCHEME = 'GAUSS_DPVM'\n").has("mfix.dat:2: DES_INTERP_SCHEME:"));
  EXPECT_TRUE(Checked("RO_G0 = 1.2\nDES_EPG_CLIP = 1.0\n").has("mfix.dat:2: DES_EPG_CLIP:"));
  // MFIX Error 2130: half the width above the smallest cell (1 cm cells, width 3 cm).
  const Checked wide("RO_G0 = 1.2\nXLENGTH = 0.1\nIMAX = 10\nDES_INTERP_ON = .T.\nDES_INTERP_SCHEME = 'SQUARE_DPVM'\n"
                     "DES_INTERP_WIDTH = 0.03\n");
  EXPECT_TRUE(wide.has("mfix.dat:6: DES_INTERP_WIDTH: 0.03 m is too large")) << wide.all();
  const Checked fine("RO_G0 = 1.2\nXLENGTH = 0.1\nIMAX = 10\nDES_INTERP_ON = .T.\nDES_INTERP_SCHEME = 'SQUARE_DPVM'\n"
                     "DES_INTERP_WIDTH = 0.015\n");
  EXPECT_FALSE(fine.check.has_errors()) << fine.all();
}

TEST(CouplingKeywords, NoEffectWarnings) {
  const Checked c1("RO_G0 = 1.2\nDRAG_TYPE = 'GIDASPOW'\nDRAG_C1 = 0.5\n");
  EXPECT_FALSE(c1.check.has_errors()) << c1.all();
  EXPECT_TRUE(c1.has("mfix.dat:3: warning: DRAG_C1: has no effect")) << c1.all();
  const Checked granular("RO_G0 = 0.0\nDRAG_TYPE = 'WEN_YU'\n");
  EXPECT_FALSE(granular.check.has_errors()) << granular.all();
  EXPECT_TRUE(granular.has("mfix.dat:2: warning: DRAG_TYPE: has no effect in a pure granular run")) << granular.all();
}

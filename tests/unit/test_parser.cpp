// One test per mfix.dat syntax rule (mfix.md §3), on a small table of test keywords.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "test_support.h"

using tribofix::input::Index;
using tribofix::testing::Parsed;

TEST(Parser, OneAssignmentPerLine) {
  Parsed p("DT = 0.5\nCOUNT = 3\n");
  EXPECT_FALSE(p.diagnostics.has_errors()) << p.messages();
  EXPECT_DOUBLE_EQ(p.deck.real("DT"), 0.5);
  EXPECT_EQ(p.deck.integer("COUNT"), 3);
  EXPECT_EQ(p.deck.where("COUNT").line, 2);
}

TEST(Parser, HashAndBangComments) {
  Parsed p("# a comment line\nDT = 0.5 # trailing\n! bang line\nCOUNT = 4 ! trailing bang\n");
  EXPECT_FALSE(p.diagnostics.has_errors()) << p.messages();
  EXPECT_DOUBLE_EQ(p.deck.real("DT"), 0.5);
  EXPECT_EQ(p.deck.integer("COUNT"), 4);
}

TEST(Parser, CommentCharacterInsideQuotesEndsTheLineAsInMfix) {
  Parsed p("DESC = 'a # b'\n");
  ASSERT_TRUE(p.diagnostics.has_errors());
  EXPECT_NE(p.messages().find("even inside quotes"), std::string::npos) << p.messages();
}

TEST(Parser, KeywordsAreCaseInsensitive) {
  Parsed p("dt = 0.25\nCoUnT = 7\n");
  EXPECT_FALSE(p.diagnostics.has_errors()) << p.messages();
  EXPECT_DOUBLE_EQ(p.deck.real("DT"), 0.25);
  EXPECT_EQ(p.deck.integer("count"), 7);
}

TEST(Parser, LogicalForms) {
  const std::pair<const char*, bool> forms[] = {{".T.", true},     {".F.", false}, {".TRUE.", true},
                                                {".FALSE.", false}, {"T", true},    {"F", false},
                                                {".true.", true},  {"f", false}};
  for (const auto& [text, expected] : forms) {
    Parsed p(std::string("FLAG = ") + text + "\n");
    EXPECT_FALSE(p.diagnostics.has_errors()) << text << ": " << p.messages();
    EXPECT_EQ(p.deck.logical("FLAG"), expected) << text;
  }
}

TEST(Parser, FortranRealExponents) {
  const std::pair<const char*, double> forms[] = {
      {"1.0d-3", 1.0e-3}, {"1.0E-3", 1.0e-3}, {"1.0D+2", 100.0}, {"2", 2.0}, {".5", 0.5}, {"3.", 3.0}, {"1e2", 100.0}};
  for (const auto& [text, expected] : forms) {
    Parsed p(std::string("DT = ") + text + "\n");
    EXPECT_FALSE(p.diagnostics.has_errors()) << text << ": " << p.messages();
    EXPECT_DOUBLE_EQ(p.deck.real("DT"), expected) << text;
  }
}

TEST(Parser, QuotedStringsSingleAndDouble) {
  Parsed p("DESC = 'Hello World'\nRNAME = \"bub01\"\n");
  EXPECT_FALSE(p.diagnostics.has_errors()) << p.messages();
  EXPECT_EQ(p.deck.string("DESC"), "Hello World");  // keeps case (flagged)
  EXPECT_EQ(p.deck.string("RNAME"), "BUB01");       // upper-cased as MFIX does
}

TEST(Parser, DoubledQuoteInsideString) {
  Parsed p("DESC = 'it''s'\n");
  EXPECT_FALSE(p.diagnostics.has_errors()) << p.messages();
  EXPECT_EQ(p.deck.string("DESC"), "it's");
}

TEST(Parser, RepeatCounts) {
  Parsed p("VEC = 3*1.5 2.0\nBCT(1:2) = 2*'FSW'\nIT = 4*9\n");
  EXPECT_FALSE(p.diagnostics.has_errors()) << p.messages();
  EXPECT_DOUBLE_EQ(p.deck.real("VEC", 1), 1.5);
  EXPECT_DOUBLE_EQ(p.deck.real("VEC", 3), 1.5);
  EXPECT_DOUBLE_EQ(p.deck.real("VEC", 4), 2.0);
  EXPECT_FALSE(p.deck.defined("VEC", 5));
  EXPECT_EQ(p.deck.string("BCT", 1), "FSW");
  EXPECT_EQ(p.deck.string("BCT", 2), "FSW");
  EXPECT_EQ(p.deck.integer("IT", 4), 9);
}

TEST(Parser, SingleIndex) {
  Parsed p("VEC(7) = 4.0\n");
  EXPECT_FALSE(p.diagnostics.has_errors()) << p.messages();
  EXPECT_DOUBLE_EQ(p.deck.real("VEC", 7), 4.0);
  EXPECT_FALSE(p.deck.defined("VEC", 1));
}

TEST(Parser, TwoIndices) {
  Parsed p("MAT(2,1) = 5.0\nMAT( 3 , 2 ) = 6.0\n");
  EXPECT_FALSE(p.diagnostics.has_errors()) << p.messages();
  EXPECT_DOUBLE_EQ(p.deck.real("MAT", Index(2, 1)), 5.0);
  EXPECT_DOUBLE_EQ(p.deck.real("MAT", Index(3, 2)), 6.0);  // blanks inside parentheses ignored
}

TEST(Parser, ThreeIndices) {
  Parsed p("CUBE(2,1,2) = 8.0\n");
  EXPECT_FALSE(p.diagnostics.has_errors()) << p.messages();
  EXPECT_DOUBLE_EQ(p.deck.real("CUBE", Index(2, 1, 2)), 8.0);
}

TEST(Parser, IndexZeroWhereTheArrayStartsAtZero) {
  Parsed p("EQ(0) = .F.\n");
  EXPECT_FALSE(p.diagnostics.has_errors()) << p.messages();
  EXPECT_FALSE(p.deck.logical("EQ", 0));
  EXPECT_TRUE(p.deck.logical("EQ", 1));  // default
}

TEST(Parser, SliceSetsEachElement) {
  Parsed p("EQ(0:1) = .F. .F.\nVEC(2:4) = 1 2 3\n");
  EXPECT_FALSE(p.diagnostics.has_errors()) << p.messages();
  EXPECT_FALSE(p.deck.logical("EQ", 0));
  EXPECT_FALSE(p.deck.logical("EQ", 1));
  EXPECT_TRUE(p.deck.logical("EQ", 2));
  EXPECT_DOUBLE_EQ(p.deck.real("VEC", 2), 1.0);
  EXPECT_DOUBLE_EQ(p.deck.real("VEC", 4), 3.0);
  EXPECT_FALSE(p.deck.defined("VEC", 5));
}

TEST(Parser, SliceOverTwoDimensionsFillsFirstIndexFastest) {
  Parsed p("MAT(1:3,1:2) = 11 21 31 12 22 32\n");
  EXPECT_FALSE(p.diagnostics.has_errors()) << p.messages();
  for (int j = 1; j <= 2; ++j)
    for (int i = 1; i <= 3; ++i) EXPECT_DOUBLE_EQ(p.deck.real("MAT", Index(i, j)), 10.0 * i + j);
}

TEST(Parser, SeveralValuesFillFirstIndexFastest) {
  // mfix.md §3: IC_EP_S(1,1) = a b sets (1,1),(2,1) -- not the next phase.
  Parsed p("MAT(1,1) = 0.4 0.5 0.6 0.7\n");
  EXPECT_FALSE(p.diagnostics.has_errors()) << p.messages();
  EXPECT_DOUBLE_EQ(p.deck.real("MAT", Index(1, 1)), 0.4);
  EXPECT_DOUBLE_EQ(p.deck.real("MAT", Index(2, 1)), 0.5);
  EXPECT_DOUBLE_EQ(p.deck.real("MAT", Index(3, 1)), 0.6);
  EXPECT_DOUBLE_EQ(p.deck.real("MAT", Index(1, 2)), 0.7);
  EXPECT_FALSE(p.deck.defined("MAT", Index(2, 2)));
}

TEST(Parser, ArrayWithoutIndexStartsAtTheFirstElement) {
  Parsed p("VEC = 1.0 2.0\n");
  EXPECT_FALSE(p.diagnostics.has_errors()) << p.messages();
  EXPECT_DOUBLE_EQ(p.deck.real("VEC", 1), 1.0);
  EXPECT_DOUBLE_EQ(p.deck.real("VEC", 2), 2.0);
}

TEST(Parser, ArithmeticWithPi) {
  Parsed p("DT = @(2*PI)\nVEC(1) = @(25.9/0.42)\nVEC(2) = @(1/2/4)\nVEC(3) = @( pi / 2 )\n");
  EXPECT_FALSE(p.diagnostics.has_errors()) << p.messages();
  EXPECT_DOUBLE_EQ(p.deck.real("DT"), 2 * std::numbers::pi);
  EXPECT_DOUBLE_EQ(p.deck.real("VEC", 1), 25.9 / 0.42);
  EXPECT_DOUBLE_EQ(p.deck.real("VEC", 2), 0.125);  // left to right
  EXPECT_DOUBLE_EQ(p.deck.real("VEC", 3), std::numbers::pi / 2);
}

TEST(Parser, SeveralKeywordsOnOneLine) {
  Parsed p("DT = 0.5 COUNT = 3  FLAG = .T. VEC(2) = 1 2\n");
  EXPECT_FALSE(p.diagnostics.has_errors()) << p.messages();
  EXPECT_DOUBLE_EQ(p.deck.real("DT"), 0.5);
  EXPECT_EQ(p.deck.integer("COUNT"), 3);
  EXPECT_TRUE(p.deck.logical("FLAG"));
  EXPECT_DOUBLE_EQ(p.deck.real("VEC", 3), 2.0);
}

TEST(Parser, CommaSeparatedValues) {
  Parsed p("VEC = 1.0, 2.0,3.0\n");
  EXPECT_FALSE(p.diagnostics.has_errors()) << p.messages();
  EXPECT_DOUBLE_EQ(p.deck.real("VEC", 3), 3.0);
}

TEST(Parser, ThermoDataEndsParsing) {
  Parsed p("DT = 0.5\nTHERMO DATA\nthis is not keyword input = ???\n");
  EXPECT_FALSE(p.diagnostics.has_errors()) << p.messages();
  EXPECT_DOUBLE_EQ(p.deck.real("DT"), 0.5);
}

TEST(Parser, ThermoDataOnlyInColumnOneAndUpperCase) {
  Parsed p(" THERMO DATA\n");
  EXPECT_TRUE(p.diagnostics.has_errors());  // not at column 1: an ordinary (bad) line
}

TEST(Parser, MfixGuiLinesAreComments) {
  Parsed p("#!MFIX-GUI regions_dict = {\"order\": [\"Background IC\"]}\nDT = 0.5 #!MFIX-GUI eq{float(1/2)}\n");
  EXPECT_FALSE(p.diagnostics.has_errors()) << p.messages();
  EXPECT_DOUBLE_EQ(p.deck.real("DT"), 0.5);
}

TEST(Parser, TabsAndCarriageReturns) {
  Parsed p("DT\t=\t0.5\r\nCOUNT = 2\r\n");
  EXPECT_FALSE(p.diagnostics.has_errors()) << p.messages();
  EXPECT_DOUBLE_EQ(p.deck.real("DT"), 0.5);
  EXPECT_EQ(p.deck.integer("COUNT"), 2);
}

TEST(Parser, LaterAssignmentWinsWithAWarning) {
  Parsed p("DT = 0.5\nDT = 0.25\n");
  EXPECT_FALSE(p.diagnostics.has_errors()) << p.messages();
  EXPECT_DOUBLE_EQ(p.deck.real("DT"), 0.25);
  EXPECT_NE(p.messages().find("case.dat:2: warning: DT: DT is set again (first at line 1)"), std::string::npos)
      << p.messages();
}

TEST(Parser, DefaultsFromTheRegistry) {
  Parsed p("");
  EXPECT_DOUBLE_EQ(p.deck.real("FAC"), 0.9);
  EXPECT_EQ(p.deck.integer("IT", 1), 20);
  EXPECT_EQ(p.deck.integer("IT", 3), 5);
  EXPECT_EQ(p.deck.string("MODE"), "NEW");
  EXPECT_FALSE(p.deck.defined("DT"));
  EXPECT_TRUE(p.deck.where("FAC").is_default());
}

TEST(Parser, EnumeratedStringsAreCaseInsensitive) {
  Parsed p("MODE = 'old'\nBCT(1) = 'nsw'\n");
  EXPECT_FALSE(p.diagnostics.has_errors()) << p.messages();
  EXPECT_EQ(p.deck.string("MODE"), "OLD");
  EXPECT_EQ(p.deck.string("BCT", 1), "NSW");
}

TEST(Parser, ReactionBlockWithContentIsNotImplemented) {
  Parsed p("DT = 0.5\n@(RXNS)\n  r1 { chem_eq = \"A --> B\" }\n@(END)\nCOUNT = 2\n");
  EXPECT_EQ(p.diagnostics.error_count(), 1) << p.messages();
  EXPECT_NE(p.messages().find("case.dat:2: @(RXNS): chemical reaction blocks are not implemented"), std::string::npos)
      << p.messages();
  EXPECT_EQ(p.deck.integer("COUNT"), 2);  // parsing goes on after the block
}

TEST(Parser, EmptyReactionBlockIsAccepted) {
  Parsed p("@(RXNS)\n@(END)\nDT = 0.5\n");
  EXPECT_FALSE(p.diagnostics.has_errors()) << p.messages();
}

TEST(Parser, IgnoredKeywordWarns) {
  Parsed p("HARMLESS = .T.\n");
  EXPECT_FALSE(p.diagnostics.has_errors());
  EXPECT_NE(p.messages().find("case.dat:1: warning: HARMLESS: MFIX keyword accepted but has no effect here: isothermal"),
            std::string::npos)
      << p.messages();
}

TEST(Parser, AllErrorsOfAFileAreReported) {
  Parsed p("DT = abc\nCOUNT = 1.5\nNOSUCH = 1\nFLAG = maybe\nDT2 = 3\n");
  EXPECT_EQ(p.diagnostics.error_count(), 5) << p.messages();
  int line = 0;
  for (const auto& d : p.diagnostics.all()) EXPECT_EQ(d.where.line, ++line);
}

TEST(Override, CommandLineValuesNeedNoQuotes) {
  Parsed p("RNAME = 'a'\nDT = 0.5\n");
  tribofix::input::parse_override("RNAME=other", 3, p.deck, p.diagnostics);
  tribofix::input::parse_override("DESC=Path/With Case.so", 4, p.deck, p.diagnostics);
  tribofix::input::parse_override("DT=1.0d-2", 5, p.deck, p.diagnostics);
  tribofix::input::parse_override("MODE=\"OLD\"", 6, p.deck, p.diagnostics);
  EXPECT_FALSE(p.diagnostics.has_errors()) << p.messages();
  EXPECT_EQ(p.deck.string("RNAME"), "OTHER");
  EXPECT_EQ(p.deck.string("DESC"), "Path/With Case.so");
  EXPECT_DOUBLE_EQ(p.deck.real("DT"), 1.0e-2);
  EXPECT_EQ(p.deck.string("MODE"), "OLD");
  EXPECT_EQ(p.deck.where("DT").file, "<command line>");
  EXPECT_EQ(p.deck.where("DT").line, 5);
  EXPECT_EQ(p.messages().find("set again"), std::string::npos);  // overriding is the point
}

TEST(Override, SameValidationAsTheFile) {
  Parsed p("");
  tribofix::input::parse_override("DT=-1", 2, p.deck, p.diagnostics);
  ASSERT_EQ(p.diagnostics.error_count(), 1);
  EXPECT_EQ(p.diagnostics.all()[0].format(), "<command line>:2: DT: value -1 is out of range; expected a value in (0,)");
}

TEST(Parser, IgnoredSwitchRefusesAValueThatAsksForAMissingModel) {
  const tfx_keyword_spec table[] = {
      {.name = "ENERGY", .type = TFX_KW_LOGICAL, .shape = "", .unit = "", .default_value = ".TRUE.", .range = "",
       .allowed = "", .category = "t", .doc = "switch", .status = TFX_KW_IGNORED, .note = "isothermal", .flags = 0,
       .accepted = ".FALSE."}};
  tribofix::input::KeywordRegistry registry;
  registry.add(table, "t");
  tribofix::input::Deck deck(registry);
  tribofix::input::Diagnostics diagnostics;
  tribofix::input::parse_mfix_text("ENERGY = .F.\nENERGY = .T.\n", "case.dat", deck, diagnostics);
  ASSERT_EQ(diagnostics.error_count(), 1);
  EXPECT_EQ(diagnostics.all().back().format(),
            "case.dat:2: ENERGY: MFIX keyword ENERGY = .TRUE. is not implemented here (isothermal); TriboFIX runs as "
            "with ENERGY = .FALSE.");
  // The harmless value needs no warning: it is what TriboFIX does.
  EXPECT_EQ(diagnostics.all().size(), 1u);
}

// The NUL check is in parse_mfix_text itself (not only when a file is read), so text from anywhere
// -- the input fuzzer, tests/fuzz -- takes the path of a file.
TEST(Parser, TextWithNulBytesIsRefusedAsAFileIs) {
  Parsed p(std::string("DT = 0.5\n", 9) + std::string(1, '\0') + "COUNT = 3\n");
  ASSERT_EQ(p.diagnostics.error_count(), 1) << p.messages();
  EXPECT_EQ(p.diagnostics.all().front().where.line, 0);
  EXPECT_NE(p.messages().find("NUL bytes"), std::string::npos) << p.messages();
  EXPECT_TRUE(p.deck.entries().empty());
}

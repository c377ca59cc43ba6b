// Fortran literals, @() arithmetic and the deck's element order.
#include <gtest/gtest.h>

#include <numbers>

#include "model/input/arithmetic.h"
#include "model/input/deck.h"
#include "model/input/value.h"
#include "test_support.h"

using namespace tribofix::input;

TEST(Literal, RejectsWhatFortranRejects) {
  for (const char* bad : {"1.0.0", "e3", "1e", "1d+", "--1", "1,0", "", "NaN", "inf", "1e999"})
    EXPECT_FALSE(parse_literal(bad, TFX_KW_REAL, false).value) << bad;
  for (const char* bad : {"1.0", "1e3", "x", "", "99999999999999999999"})
    EXPECT_FALSE(parse_literal(bad, TFX_KW_INTEGER, false).value) << bad;
  for (const char* bad : {"yes", "1", ".X.", ""}) EXPECT_FALSE(parse_literal(bad, TFX_KW_LOGICAL, false).value) << bad;
  EXPECT_FALSE(parse_literal("'open", TFX_KW_STRING, false).value);
  EXPECT_FALSE(parse_literal("bare", TFX_KW_STRING, false).value);
  EXPECT_TRUE(parse_literal("bare", TFX_KW_STRING, true).value);
}

TEST(Literal, RendersInMfixSyntax) {
  EXPECT_EQ(to_mfix_syntax(Value(1.0)), "1.0");
  EXPECT_EQ(to_mfix_syntax(Value(2.5e-3)), "0.0025");
  EXPECT_EQ(to_mfix_syntax(Value(1e20)), "1.0E+20");
  EXPECT_EQ(to_mfix_syntax(Value(12L)), "12");
  EXPECT_EQ(to_mfix_syntax(Value(true)), ".TRUE.");
  EXPECT_EQ(to_mfix_syntax(Value(std::string("it's"))), "'it''s'");
  // Round trip: what --check prints reads back to the same value.
  for (double x : {1.0 / 3.0, 6.02214076e23, -1.5e-300}) {
    const auto lit = parse_literal(to_mfix_syntax(Value(x)), TFX_KW_REAL, false);
    ASSERT_TRUE(lit.value);
    EXPECT_NEAR(std::get<double>(*lit.value), x, std::abs(x) * 1e-9);
  }
}

TEST(Arithmetic, LeftToRightWithPi) {
  EXPECT_DOUBLE_EQ(evaluate_arithmetic("2*PI").value, 2 * std::numbers::pi);
  EXPECT_DOUBLE_EQ(evaluate_arithmetic("8/2/2").value, 2.0);
  EXPECT_DOUBLE_EQ(evaluate_arithmetic("1.0d-3*4").value, 4e-3);
  EXPECT_DOUBLE_EQ(evaluate_arithmetic("-2*3").value, -6.0);
  EXPECT_DOUBLE_EQ(evaluate_arithmetic("1.5E+2/3").value, 50.0);
}

TEST(Arithmetic, ErrorsSayWhatIsWrong) {
  EXPECT_NE(evaluate_arithmetic("").error.find("empty"), std::string::npos);
  EXPECT_NE(evaluate_arithmetic("2+3").error.find("only numbers, PI, * and /"), std::string::npos);
  EXPECT_NE(evaluate_arithmetic("1/0").error.find("division by zero"), std::string::npos);
  EXPECT_NE(evaluate_arithmetic("2*").error.find("ends with an operator"), std::string::npos);
  EXPECT_NE(evaluate_arithmetic("FOO*2").error.find("'FOO'"), std::string::npos);
  EXPECT_FALSE(evaluate_arithmetic("1e300*1e300").ok);
}

TEST(Deck, ColumnMajorPositions) {
  KeywordRegistry registry;
  registry.add(tribofix::testing::kTestKeywords, "t");
  const Keyword& mat = *registry.find("MAT");  // (1:3, 1:2)
  EXPECT_EQ(Deck::linear_position(mat, Index(1, 1)), 0u);
  EXPECT_EQ(Deck::linear_position(mat, Index(3, 1)), 2u);
  EXPECT_EQ(Deck::linear_position(mat, Index(1, 2)), 3u);
  for (std::size_t n = 0; n < mat.element_count(); ++n)
    EXPECT_EQ(Deck::linear_position(mat, Deck::index_at(mat, n)), n);
  const Keyword& eq = *registry.find("EQ");  // (0:3)
  EXPECT_EQ(Deck::index_at(eq, 0).at[0], 0);
  EXPECT_FALSE(Deck::in_range(eq, Index(4)));
}

TEST(Deck, TypedAccessThrowsOnMisuse) {
  KeywordRegistry registry;
  registry.add(tribofix::testing::kTestKeywords, "t");
  const Deck deck(registry);
  EXPECT_THROW((void)deck.real("DT"), DeckError);       // UNDEFINED, no default
  EXPECT_THROW((void)deck.integer("FAC"), DeckError);   // wrong type
  EXPECT_THROW((void)deck.real("NOSUCH"), DeckError);   // unknown
  EXPECT_THROW((void)deck.real("VEC", 11), DeckError);  // out of range
  EXPECT_DOUBLE_EQ(deck.real("FAC"), 0.9);
}

// The bad-input suite: every file in tests/input/bad/ is a malformed case. Its header comments
// say what the real executable must report:
//   ! expect: LINE KEYWORD   -> stderr holds "<file>:LINE: KEYWORD: " (LINE 0 = the whole file,
//                               "<file>: KEYWORD: "; KEYWORD - = no keyword)
//   ! args: KEY=VALUE ...    -> extra command-line arguments (overrides)
// and the run must exit non-zero without doing any work.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "cli_support.h"

namespace fs = std::filesystem;

namespace {

struct Expectation {
  int line = 0;
  std::string keyword;
};

struct BadCase {
  fs::path file;
  std::vector<Expectation> expect;
  std::vector<std::string> args;
};

std::vector<BadCase> load_cases() {
  std::vector<BadCase> cases;
  const fs::path dir = fs::path(TRIBOFIX_SOURCE_DIR) / "tests" / "input" / "bad";
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".dat" && entry.path().extension() != ".mfx") continue;
    BadCase c;
    c.file = entry.path();
    std::istringstream text(tribofix::testing::read_file(entry.path()));
    std::string line;
    while (std::getline(text, line)) {
      std::istringstream words(line);
      std::string bang, tag;
      words >> bang >> tag;
      if (bang != "!") continue;
      if (tag == "expect:") {
        Expectation e;
        words >> e.line >> e.keyword;
        c.expect.push_back(e);
      } else if (tag == "args:") {
        std::string arg;
        while (words >> arg) c.args.push_back(arg);
      }
    }
    cases.push_back(c);
  }
  std::sort(cases.begin(), cases.end(), [](const BadCase& a, const BadCase& b) { return a.file < b.file; });
  return cases;
}

// gtest prints the parameter of a failing test: the file name, not the bytes.
void PrintTo(const BadCase& c, std::ostream* os) { *os << c.file.filename().string(); }

class BadInput : public ::testing::TestWithParam<BadCase> {};

}  // namespace

TEST_P(BadInput, ReportsFileLineKeywordAndExitsNonZero) {
  const BadCase& c = GetParam();
  ASSERT_FALSE(c.expect.empty()) << c.file << " has no '! expect:' line";
  std::vector<std::string> args = {"-f", c.file.filename().string()};
  args.insert(args.end(), c.args.begin(), c.args.end());
  // A copy in a folder of its own: a case that wrongly ran must not leave outputs in the source
  // tree (nor make the next case fail for them).
  const tribofix::testing::TempDir dir("bad_" + c.file.stem().string());
  fs::copy_file(c.file, dir.path() / c.file.filename());
  const auto r = tribofix::testing::run_tribofix(dir.path(), args);
  EXPECT_NE(r.exit_code, 0) << c.file;
  EXPECT_NE(r.exit_code, -1) << c.file << " crashed";
  for (const Expectation& e : c.expect) {
    std::string where = c.file.filename().string();
    if (e.line > 0) where += ":" + std::to_string(e.line);
    if (e.line < 0) where = "<command line>:" + std::to_string(-e.line);
    const std::string wanted = where + ": " + (e.keyword == "-" ? "" : e.keyword + ": ");
    EXPECT_NE(r.err.find(wanted), std::string::npos) << c.file << ": expected '" << wanted << "' in\n" << r.err;
  }
  EXPECT_NE(r.err.find("nothing was run"), std::string::npos) << r.err;
  // No work was done: nothing but the input is in the folder.
  for (const auto& entry : fs::directory_iterator(dir.path()))
    EXPECT_EQ(entry.path().filename(), c.file.filename()) << "the run wrote " << entry.path();
}

INSTANTIATE_TEST_SUITE_P(Suite, BadInput, ::testing::ValuesIn(load_cases()),
                         [](const ::testing::TestParamInfo<BadCase>& param_info) {
                           std::string name = param_info.param.file.stem().string();
                           for (char& ch : name)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return name;
                         });

TEST(BadInputSuite, HasAtLeastFortyCases) { EXPECT_GE(load_cases().size(), 40u); }

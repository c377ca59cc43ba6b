// Helpers of the des/io output tests: a scratch folder per test, a small particle store, a deck
// with the core keywords and the DEM output table, and a minimal XML well-formedness check.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "des/io/output_keywords.h"
#include "des/particle_store.h"
#include "model/input/core_keywords.h"
#include "model/input/deck.h"
#include "model/input/diagnostics.h"
#include "model/input/mfix_parser.h"

namespace tribofix::testing::output {

namespace fs = std::filesystem;

// A folder removed at the end of the test; fails the test when a temporary file is left in it.
class ScratchDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("tribofix_output_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    for (const auto& entry : fs::recursive_directory_iterator(dir_))
      EXPECT_EQ(entry.path().filename().string().find(".tmp."), std::string::npos)
          << "temporary file left behind: " << entry.path();
    fs::remove_all(dir_);
  }
  fs::path dir_;
};

// n particles on a line with varied values in every column, plus the runtime columns given.
inline des::ParticleStore make_store(std::size_t n, const std::vector<std::string>& runtime = {}) {
  des::ParticleStore store;
  for (const auto& name : runtime) store.add_column(name, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double k = static_cast<double>(i);
    store.add(0.01 * k + 0.001, 0.1 / 3.0 + 0.002 * k, -0.005 * k, 0.001 * (1.0 + 0.1 * k), 2500.0,
              static_cast<int>(1 + i % 2));
  }
  for (std::size_t c = 0; c < store.real_column_count(); ++c) {
    const auto name = store.real_column_name(c);
    if (name == "x" || name == "y" || name == "z" || name == "radius" || name == "mass" ||
        name == "inverse_mass" || name == "inverse_inertia")
      continue;
    double* v = store.column(c);
    for (std::size_t i = 0; i < n; ++i) v[i] = std::sin(1.0 + static_cast<double>(c * 31 + i)) * 1.0e-3 / 7.0;
  }
  return store;
}

// The run's registry: core tables and the DEM output table.
struct DeckFixture {
  input::KeywordRegistry registry;
  input::Deck deck{registry};
  input::Diagnostics diagnostics;
  explicit DeckFixture(const std::string& text) {
    input::add_core_keywords(registry);
    if (registry.find("PART_SNAPSHOT_DT") == nullptr) registry.add(des::io::des_output_keywords(), "des output");
    input::parse_mfix_text(text, "case.dat", deck, diagnostics);
  }
  DeckFixture(const DeckFixture&) = delete;
  std::string messages() const {
    std::string all;
    for (const auto& d : diagnostics.all()) all += d.format() + "\n";
    return all;
  }
};

inline std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string text;  // character data directly inside
  std::vector<std::unique_ptr<XmlElement>> children;
  std::vector<const XmlElement*> all(const std::string& element_name) const {
    std::vector<const XmlElement*> out;
    for (const auto& c : children) {
      if (c->name == element_name) out.push_back(c.get());
      for (const XmlElement* d : c->all(element_name)) out.push_back(d);
    }
    return out;
  }
};

// A strict little XML reader (declarations, comments, elements, attributes in double quotes,
// character data). Returns the root, or nullptr and an error when the text is not well formed.
inline std::unique_ptr<XmlElement> parse_xml(const std::string& text, std::string& error) {
  auto root = std::make_unique<XmlElement>();
  std::vector<XmlElement*> stack{root.get()};
  std::size_t at = 0;
  const auto fail = [&](const std::string& why) {
    error = why + " at byte " + std::to_string(at);
    return nullptr;
  };
  while (at < text.size()) {
    const std::size_t open = text.find('<', at);
    const std::string chars = text.substr(at, open == std::string::npos ? std::string::npos : open - at);
    if (chars.find('>') != std::string::npos) return fail("stray '>'");
    if (stack.size() == 1 && chars.find_first_not_of(" \t\r\n") != std::string::npos)
      return fail("text outside the root element");
    stack.back()->text += chars;
    if (open == std::string::npos) break;
    at = open;
    if (text.compare(at, 4, "<!--") == 0) {
      const std::size_t end = text.find("-->", at);
      if (end == std::string::npos) return fail("unclosed comment");
      at = end + 3;
      continue;
    }
    if (text.compare(at, 2, "<?") == 0) {
      const std::size_t end = text.find("?>", at);
      if (end == std::string::npos) return fail("unclosed declaration");
      at = end + 2;
      continue;
    }
    const std::size_t close = text.find('>', at);
    if (close == std::string::npos) return fail("unclosed tag");
    std::string tag = text.substr(at + 1, close - at - 1);
    at = close + 1;
    if (!tag.empty() && tag[0] == '/') {
      if (stack.size() < 2 || stack.back()->name != tag.substr(1)) return fail("mismatched </" + tag.substr(1) + ">");
      stack.pop_back();
      continue;
    }
    const bool self_closing = !tag.empty() && tag.back() == '/';
    if (self_closing) tag.pop_back();
    auto element = std::make_unique<XmlElement>();
    std::size_t p = 0;
    while (p < tag.size() && !std::isspace(static_cast<unsigned char>(tag[p]))) ++p;
    element->name = tag.substr(0, p);
    if (element->name.empty()) return fail("empty tag");
    while (true) {
      while (p < tag.size() && std::isspace(static_cast<unsigned char>(tag[p]))) ++p;
      if (p >= tag.size()) break;
      const std::size_t eq = tag.find('=', p);
      if (eq == std::string::npos || eq + 1 >= tag.size() || tag[eq + 1] != '"') return fail("bad attribute in <" + element->name);
      const std::size_t end = tag.find('"', eq + 2);
      if (end == std::string::npos) return fail("unclosed attribute value");
      const std::string key = tag.substr(p, eq - p);
      if (!element->attributes.emplace(key, tag.substr(eq + 2, end - eq - 2)).second) return fail("duplicate attribute " + key);
      p = end + 1;
    }
    XmlElement* raw = element.get();
    stack.back()->children.push_back(std::move(element));
    if (!self_closing) stack.push_back(raw);
  }
  if (stack.size() != 1) return fail("unclosed <" + stack.back()->name + ">");
  if (root->children.size() != 1) return fail("not exactly one root element");
  return root;
}

}  // namespace tribofix::testing::output

// libFuzzer target on what a user's mfix.dat goes through before any work: the parser (MFIX's
// syntax, keyword type / range / index checks), the command-line overrides, and every layer's
// cross-keyword validators -- the path of `tribofix --check` (model/run/command_line.cpp) minus
// the process exit and the console output. Built only with -DTRIBOFIX_FUZZ=ON (clang);
// scripts/fuzz.sh builds and runs it, docs/robustness.md says what it found.
//
// Input bytes: the file's text, then optionally command-line overrides, each after a 0x01 byte
// ("file\x01DT=1\x01RUN_NAME=x" is `tribofix -f file DT=1 RUN_NAME=x`).
//
// A crash, a sanitizer report, an uncaught exception (the executable does not catch them: a
// DeckError here is a missing validation rule) or a leak is a bug. The target never writes a
// file: the case folder it names does not exist, so no particle file is found or read either.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "model/input/deck.h"
#include "model/input/diagnostics.h"
#include "model/input/mfix_parser.h"
#include "model/input/value.h"
#include "model/run/module_table.h"

namespace {

namespace input = tribofix::input;

constexpr char kOverrideSeparator = '\x01';
// Messages call the file this; validators look for particle files in its folder, which must not
// exist (a fuzzer input must not depend on the machine's files).
const std::string kFileLabel = "/nonexistent-tribofix-fuzz/mfix.dat";

void check_bytes(std::string_view bytes) {
  static const input::KeywordRegistry registry = tribofix::run::build_registry();

  const std::size_t split = bytes.find(kOverrideSeparator);
  const std::string_view file = bytes.substr(0, split);
  std::vector<std::string> overrides;
  if (split != std::string_view::npos) {
    std::string_view rest = bytes.substr(split + 1);
    while (true) {
      const std::size_t next = rest.find(kOverrideSeparator);
      std::string argument(rest.substr(0, next));
      // An argv string ends at its first NUL; the command line takes only KEY=VALUE words that do
      // not start with '-' as overrides (anything else is a usage error, exit 2, no parsing).
      argument = argument.substr(0, argument.find('\0'));
      if (argument.find('=') != std::string::npos && !argument.empty() && argument.front() != '-')
        overrides.push_back(argument);
      if (next == std::string_view::npos) break;
      rest.remove_prefix(next + 1);
    }
  }

  input::Deck deck(registry);
  input::Diagnostics diagnostics;
  input::parse_mfix_text(file, kFileLabel, deck, diagnostics);
  for (std::size_t n = 0; n < overrides.size(); ++n)
    input::parse_override(overrides[n], static_cast<int>(n) + 3, deck, diagnostics);
  tribofix::run::validate_input(deck, kFileLabel, diagnostics);

  // What the console would get: every message, and for a clean deck the resolved listing of
  // --check (the values written back in mfix.dat syntax).
  std::ostringstream sink;
  diagnostics.print(sink);
  if (!diagnostics.has_errors()) {
    for (const auto& [key, entry] : deck.entries()) {
      const input::Keyword* kw = deck.registry().find(key.first);
      sink << key.first << key.second.to_string(kw->dims.size()) << " = " << input::to_mfix_syntax(entry.value)
           << "  ! " << entry.where.to_string() << "\n";
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  check_bytes(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}

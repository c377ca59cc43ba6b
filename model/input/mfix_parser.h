// mfix.dat / .mfx input with MFIX semantics (mfix.md §3): one assignment group per line, '#' and
// '!' comments, case-insensitive keywords, Fortran literals, r*value repeats, KEY(i[,j[,k]]),
// slices, first-index-fastest fill, @( ... ) arithmetic, several keywords on a line, and a
// "THERMO DATA" line that ends keyword parsing.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "model/input/deck.h"
#include "model/input/diagnostics.h"

namespace tribofix::input {

// Reads a whole file into the deck. Every problem goes to diagnostics (all of them, not only the
// first); a file that cannot be read is an error too.
void parse_mfix_file(const std::filesystem::path& path, Deck& deck, Diagnostics& diagnostics);

// The same for text already in memory (NUL bytes are refused as in a file); file_label is what
// messages call the file.
void parse_mfix_text(std::string_view text, const std::string& file_label, Deck& deck,
                     Diagnostics& diagnostics);

// One command-line override "KEY=VALUE" (argument number argno), read after the file with the
// same rules, except that string values may be given without quotes (the shell eats them).
void parse_override(std::string_view argument, int argno, Deck& deck, Diagnostics& diagnostics);

inline constexpr int kMfixMaxColumns = 300;  // MFIX refuses longer lines (LINE_TOO_BIG)

}  // namespace tribofix::input

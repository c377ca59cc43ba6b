#include "model/input/mfix_parser.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>
#include <vector>

#include "model/input/arithmetic.h"

namespace tribofix::input {
namespace {

enum class TokenKind { Name, Paren, Equals, Literal };

struct Token {
  TokenKind kind;
  std::string text;  // Name: upper case; Paren: contents, blanks removed; Literal: as written
  std::string raw;   // as written (messages show what the user typed)
};

bool is_name_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool is_name_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

struct LineContext {
  SourceLocation where;
  bool command_line = false;
  bool comment_cut = false;  // a '#' or '!' ended the line early
  Deck* deck = nullptr;
  Diagnostics* diagnostics = nullptr;

  void error(const std::string& keyword, const std::string& message) const {
    diagnostics->error(where, keyword, message);
  }
  void warning(const std::string& keyword, const std::string& message) const {
    diagnostics->warning(where, keyword, message);
  }
};

std::string format_real(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17G", value);
  std::string text = buffer;
  if (text.find_first_of(".E") == std::string::npos) text += ".0";
  return text;
}

// Reads a quoted string starting at text[i]; returns the index past the closing quote or npos.
std::size_t skip_quoted(std::string_view text, std::size_t i) {
  const char quote = text[i];
  for (std::size_t j = i + 1; j < text.size(); ++j) {
    if (text[j] != quote) continue;
    if (j + 1 < text.size() && text[j + 1] == quote) {
      ++j;  // doubled quote stands for one quote
      continue;
    }
    return j + 1;
  }
  return std::string_view::npos;
}

// "x*2" is one (malformed) repeat, not a name followed by "*2".
bool word_with_star(std::string_view text, std::size_t i) {
  while (i < text.size() && is_name_char(text[i])) ++i;
  return i < text.size() && text[i] == '*';
}

// The keyword whose value is being read: the name before the last '=' (for messages).
std::string current_keyword(const std::vector<Token>& tokens) {
  for (std::size_t k = tokens.size(); k-- > 0;) {
    if (tokens[k].kind != TokenKind::Equals) continue;
    std::size_t name = k;
    if (name > 0 && tokens[name - 1].kind == TokenKind::Paren) --name;
    if (name > 0 && tokens[name - 1].kind == TokenKind::Name) return tokens[name - 1].text;
    return "";
  }
  return !tokens.empty() && tokens.front().kind == TokenKind::Name ? tokens.front().text : "";
}

// Drops the assignment a lexical error interrupted, keeping the complete ones before it.
void drop_broken_assignment(std::vector<Token>& tokens) {
  for (std::size_t k = tokens.size(); k-- > 0;) {
    if (tokens[k].kind != TokenKind::Equals) continue;
    std::size_t start = k;
    if (start > 0 && tokens[start - 1].kind == TokenKind::Paren) --start;
    if (start > 0 && tokens[start - 1].kind == TokenKind::Name) --start;
    tokens.resize(start);
    return;
  }
  tokens.clear();
}

// Splits a line into tokens; false after reporting a lexical error (tokens then hold what came
// before it).
bool tokenize(std::string_view text, const LineContext& ctx, std::vector<Token>& tokens) {
  std::size_t i = 0;
  const auto unterminated = [&] {
    std::string message = "unterminated string: a quote opened here is never closed";
    if (ctx.comment_cut)
      message += " ('#' and '!' start a comment even inside quotes, as in MFIX)";
    ctx.error(current_keyword(tokens), message);
  };
  while (i < text.size()) {
    const char c = text[i];
    if (c == ' ' || c == ',') {
      ++i;
    } else if (c == '=') {
      tokens.push_back({TokenKind::Equals, "=", "="});
      ++i;
    } else if (c == '(') {
      // Index list of the name before it (blanks inside parentheses are ignored, as in MFIX).
      const std::size_t close = text.find(')', i);
      const std::string keyword =
          !tokens.empty() && tokens.back().kind == TokenKind::Name ? tokens.back().text : "";
      if (close == std::string_view::npos) {
        ctx.error(keyword.empty() ? current_keyword(tokens) : keyword, "unbalanced parenthesis: '(' without ')'");
        return false;
      }
      if (keyword.empty()) {
        ctx.error(current_keyword(tokens), "unexpected '(': parentheses may only follow a keyword name, as in KEY(1)");
        return false;
      }
      std::string inside;
      for (char ch : text.substr(i + 1, close - i - 1))
        if (ch != ' ') inside += ch;
      tokens.push_back({TokenKind::Paren, inside, inside});
      i = close + 1;
    } else if (c == ')') {
      ctx.error(current_keyword(tokens), "unbalanced parenthesis: ')' without '('");
      return false;
    } else if (c == '@' && i + 1 < text.size() && text[i + 1] == '(') {
      const std::size_t close = text.find(')', i);
      const std::string keyword = current_keyword(tokens);
      if (close == std::string_view::npos) {
        ctx.error(keyword, "arithmetic '@(' is never closed with ')'");
        return false;
      }
      const ArithmeticResult r = evaluate_arithmetic(text.substr(i + 2, close - i - 2));
      if (!r.ok) {
        ctx.error(keyword, "malformed arithmetic: " + r.error);
        return false;
      }
      tokens.push_back({TokenKind::Literal, format_real(r.value), format_real(r.value)});
      i = close + 1;
    } else if (c == '\'' || c == '"') {
      const std::size_t end = skip_quoted(text, i);
      if (end == std::string_view::npos) {
        unterminated();
        return false;
      }
      tokens.push_back({TokenKind::Literal, std::string(text.substr(i, end - i)), std::string(text.substr(i, end - i))});
      i = end;
    } else if (is_name_start(c) && !word_with_star(text, i)) {
      std::size_t end = i;
      while (end < text.size() && is_name_char(text[end])) ++end;
      std::string name(text.substr(i, end - i));
      const std::string raw = name;
      for (char& ch : name) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
      tokens.push_back({TokenKind::Name, name, raw});
      i = end;
    } else {
      // A literal: number, logical, repeat r*value (the value may be quoted).
      std::size_t end = i;
      while (end < text.size() && text[end] != ' ' && text[end] != ',' && text[end] != '=') {
        if (text[end] == '\'' || text[end] == '"') {
          const std::size_t q = skip_quoted(text, end);
          if (q == std::string_view::npos) {
            unterminated();
            return false;
          }
          end = q;
        } else {
          ++end;
        }
      }
      tokens.push_back({TokenKind::Literal, std::string(text.substr(i, end - i)), std::string(text.substr(i, end - i))});
      i = end;
    }
  }
  return true;
}

struct Assignment {
  std::string name;
  std::optional<std::string> indices;  // contents of the parentheses
  std::vector<Token> values;
};

// Groups tokens into "NAME[(...)] = values" assignments.
bool group(const std::vector<Token>& tokens, const LineContext& ctx, std::vector<Assignment>& out) {
  const auto starts_assignment = [&](std::size_t k) {
    if (tokens[k].kind != TokenKind::Name) return false;
    std::size_t next = k + 1;
    if (next < tokens.size() && tokens[next].kind == TokenKind::Paren) ++next;
    return next < tokens.size() && tokens[next].kind == TokenKind::Equals;
  };
  std::size_t k = 0;
  while (k < tokens.size()) {
    if (!starts_assignment(k)) {
      if (tokens[k].kind == TokenKind::Name) {
        const bool has_index = k + 1 < tokens.size() && tokens[k + 1].kind == TokenKind::Paren;
        ctx.error(tokens[k].text, std::string("expected '=' after ") + tokens[k].text +
                                      (has_index ? "(" + tokens[k + 1].text + ")" : "") +
                                      " (the form is KEYWORD = value)");
      } else if (tokens[k].kind == TokenKind::Equals) {
        ctx.error("", "'=' without a keyword before it");
      } else {
        ctx.error("", "value '" + tokens[k].text +
                          "' without a keyword: MFIX input has no continuation lines; write "
                          "KEYWORD = values on one line");
      }
      return false;
    }
    Assignment a;
    a.name = tokens[k].text;
    ++k;
    if (tokens[k].kind == TokenKind::Paren) a.indices = tokens[k++].text;
    ++k;  // '='
    while (k < tokens.size() && !starts_assignment(k)) {
      if (tokens[k].kind == TokenKind::Equals) {
        ctx.error(a.name, "'=' without a keyword before it");
        return false;
      }
      if (tokens[k].kind == TokenKind::Paren) {
        ctx.error(a.name, "unexpected '(" + tokens[k].text + ")' among the values");
        return false;
      }
      a.values.push_back(tokens[k++]);
    }
    out.push_back(std::move(a));
  }
  return true;
}

bool parse_int(std::string_view text, int& value) {
  if (text.empty()) return false;
  std::size_t i = 0;
  bool negative = false;
  if (text[0] == '-' || text[0] == '+') {
    negative = text[0] == '-';
    i = 1;
  }
  if (i == text.size()) return false;
  long v = 0;
  for (; i < text.size(); ++i) {
    if (!std::isdigit(static_cast<unsigned char>(text[i]))) return false;
    v = v * 10 + (text[i] - '0');
    if (v > 1000000000L) return false;
  }
  value = static_cast<int>(negative ? -v : v);
  return true;
}

// The elements an assignment writes: a slice gives exactly its elements; a single element (or
// none, meaning the first) starts a first-index-fastest run to the end of the array.
struct Target {
  std::vector<Index> slice;  // non-empty for a slice
  Index start;
  bool is_slice = false;
};

bool resolve_target(const Keyword& kw, const Assignment& a, const LineContext& ctx, Target& target) {
  const std::size_t rank = kw.dims.size();
  if (!a.indices) {
    for (std::size_t d = 0; d < rank; ++d) target.start.at[d] = kw.dims[d].lower;
    return true;
  }
  if (rank == 0) {
    ctx.error(kw.name, kw.name + " is not an array; write " + kw.name + " = value without (" +
                           *a.indices + ")");
    return false;
  }
  std::vector<std::string> parts;
  {
    std::string part;
    for (char c : *a.indices) {
      if (c == ',') {
        parts.push_back(part);
        part.clear();
      } else {
        part += c;
      }
    }
    parts.push_back(part);
  }
  if (parts.size() != rank) {
    ctx.error(kw.name, kw.name + " takes " + std::to_string(rank) + " index" +
                           (rank > 1 ? "es " : " ") + kw.shape_text() + ", got (" + *a.indices + ")");
    return false;
  }
  std::array<IndexRange, 3> ranges{};
  for (std::size_t d = 0; d < rank; ++d) {
    const std::string& p = parts[d];
    const std::size_t colon = p.find(':');
    int lo = 0;
    int hi = 0;
    const bool ok = colon == std::string::npos
                        ? parse_int(p, lo) && (hi = lo, true)
                        : parse_int(std::string_view(p).substr(0, colon), lo) &&
                              parse_int(std::string_view(p).substr(colon + 1), hi);
    if (!ok) {
      ctx.error(kw.name, "index '" + p + "' of " + kw.name + "(" + *a.indices +
                             ") is not an integer or a slice lo:hi");
      return false;
    }
    if (colon != std::string::npos) {
      if (hi < lo) {
        ctx.error(kw.name, "empty slice " + p + " in " + kw.name + "(" + *a.indices + ")");
        return false;
      }
      target.is_slice = true;
    }
    const IndexRange allowed = kw.dims[d];
    if (lo < allowed.lower || hi > allowed.upper) {
      ctx.error(kw.name, "index " + (lo < allowed.lower ? std::to_string(lo) : std::to_string(hi)) +
                             " out of range in " + kw.name + "(" + *a.indices + "): valid " +
                             kw.name + kw.shape_text());
      return false;
    }
    ranges[d] = {lo, hi};
  }
  for (std::size_t d = 0; d < rank; ++d) target.start.at[d] = ranges[d].lower;
  if (target.is_slice) {
    // All elements of the slice, first index fastest.
    Index idx = target.start;
    while (true) {
      target.slice.push_back(idx);
      std::size_t d = 0;
      for (; d < rank; ++d) {
        if (idx.at[d] < ranges[d].upper) {
          ++idx.at[d];
          break;
        }
        idx.at[d] = ranges[d].lower;
      }
      if (d == rank) break;
    }
  }
  return true;
}

// Expands r*value repeats and converts each literal to the keyword's type.
bool convert_values(const Keyword& kw, const Assignment& a, const LineContext& ctx,
                    std::vector<Value>& values) {
  bool ok = true;
  for (const Token& token : a.values) {
    std::string_view text = token.kind == TokenKind::Name ? std::string_view(token.raw) : std::string_view(token.text);
    long repeat = 1;
    const std::size_t star = text.find('*');
    const std::size_t quote = text.find_first_of("'\"");
    if (token.kind == TokenKind::Literal && star != std::string_view::npos &&
        (quote == std::string_view::npos || star < quote)) {
      int r = 0;
      if (!parse_int(text.substr(0, star), r) || r <= 0 || star + 1 == text.size()) {
        ctx.error(kw.name, "malformed repeat '" + token.text +
                               "': expected r*value with a positive integer r, like 3*0.5");
        ok = false;
        continue;
      }
      // Checked before expanding: 999999999*1.0 must be an error, not an allocation.
      if (static_cast<std::size_t>(r) > kw.element_count()) {
        ctx.error(kw.name, "repeat count " + std::to_string(r) + " in '" + token.text + "' exceeds the " +
                               std::to_string(kw.element_count()) + " element(s) of " + kw.name + kw.shape_text());
        ok = false;
        continue;
      }
      repeat = r;
      text = text.substr(star + 1);
    }
    if (kw.type() == TFX_KW_STRING && token.kind == TokenKind::Name && !ctx.command_line) {
      ctx.error(kw.name, "expected a quoted string like '" + token.text + "', got " + token.text +
                             " without quotes");
      ok = false;
      continue;
    }
    LiteralResult lit = parse_literal(text, kw.type(), ctx.command_line);
    if (!lit.value) {
      const bool quoted = !text.empty() && (text.front() == '\'' || text.front() == '"');
      ctx.error(kw.name, "expected " + lit.expected + ", got " +
                             (quoted ? std::string(text) + " (a quoted string)" : "'" + std::string(text) + "'"));
      ok = false;
      continue;
    }
    Value v = std::move(*lit.value);
    if (const double* d = std::get_if<double>(&v); d && !kw.range.contains(*d)) {
      ctx.error(kw.name, "value " + std::string(text) + " is out of range; expected a value in " +
                             kw.range.text);
      ok = false;
      continue;
    }
    if (const long* n = std::get_if<long>(&v); n && !kw.range.contains(static_cast<double>(*n))) {
      ctx.error(kw.name, "value " + std::string(text) + " is out of range; expected a value in " +
                             kw.range.text);
      ok = false;
      continue;
    }
    if (std::string* s = std::get_if<std::string>(&v)) {
      if (!kw.keeps_case() || !kw.allowed.empty()) *s = to_upper(*s);
      if (!kw.allowed.empty()) {
        bool found = false;
        for (const std::string& allowed : kw.allowed) found = found || allowed == *s;
        if (!found) {
          std::string list;
          for (const std::string& allowed : kw.allowed) list += (list.empty() ? "'" : ", '") + allowed + "'";
          ctx.error(kw.name, "'" + *s + "' is not a valid value; expected one of " + list);
          ok = false;
          continue;
        }
      }
    }
    if (values.size() + static_cast<std::size_t>(repeat) > kw.element_count()) {
      ctx.error(kw.name, "more values than the " + std::to_string(kw.element_count()) + " element(s) of " + kw.name +
                             kw.shape_text());
      return false;
    }
    for (long r = 0; r < repeat; ++r) values.push_back(v);
  }
  return ok;
}

void apply(const Assignment& a, const LineContext& ctx) {
  const KeywordRegistry& registry = ctx.deck->registry();
  const Keyword* kw = registry.find(a.name);
  if (!kw) {
    std::string message = "unknown keyword";
    const std::vector<std::string> close = registry.suggestions(a.name);
    if (!close.empty()) {
      message += "; did you mean ";
      for (std::size_t i = 0; i < close.size(); ++i)
        message += (i ? (i + 1 == close.size() ? " or " : ", ") : "") + close[i];
      message += "?";
    } else {
      message += " (tribofix --keywords lists all keywords)";
    }
    ctx.error(a.name, message);
    return;
  }
  const std::string note = kw->spec->note ? kw->spec->note : "";
  switch (kw->status()) {
    case TFX_KW_DEPRECATED:
      ctx.error(kw->name, "deprecated keyword: " + note);
      return;
    case TFX_KW_NOT_IMPLEMENTED:
      ctx.error(kw->name, "MFIX keyword " + kw->name + " is not implemented here" +
                              (note.empty() ? "" : " (" + note + ")") +
                              "; remove it or see docs/keywords.md");
      return;
    default:
      break;
  }
  if (a.values.empty()) {
    ctx.error(kw->name, "no value after '='; expected " + std::string(type_name(kw->type())) +
                            " value(s)");
    return;
  }
  Target target;
  if (!resolve_target(*kw, a, ctx, target)) return;
  std::vector<Value> values;
  if (!convert_values(*kw, a, ctx, values)) return;

  std::vector<Index> elements;
  if (target.is_slice) {
    if (values.size() > target.slice.size()) {
      ctx.error(kw->name, std::to_string(values.size()) + " values for the " +
                              std::to_string(target.slice.size()) + " elements of " + kw->name + "(" +
                              *a.indices + ")");
      return;
    }
    if (values.size() < target.slice.size())
      ctx.warning(kw->name, std::to_string(values.size()) + " value(s) for the " +
                                std::to_string(target.slice.size()) + " elements of " + kw->name +
                                "(" + *a.indices + "): only the first " +
                                std::to_string(values.size()) + " are set (write " +
                                std::to_string(target.slice.size()) + "*value to set all)");
    elements.assign(target.slice.begin(), target.slice.begin() + static_cast<long>(values.size()));
  } else {
    const std::size_t first = Deck::linear_position(*kw, target.start);
    if (first + values.size() > kw->element_count()) {
      ctx.error(kw->name, std::to_string(values.size()) + " values starting at " + kw->name +
                              target.start.to_string(kw->dims.size()) + " run past the end of " +
                              kw->name + kw->shape_text());
      return;
    }
    for (std::size_t n = 0; n < values.size(); ++n) elements.push_back(Deck::index_at(*kw, first + n));
  }
  if (kw->status() == TFX_KW_IGNORED && !kw->accepted.empty()) {
    // Only the values TriboFIX already behaves as are harmless: the others ask for a model
    // that is not here, and running on would silently change the physics.
    for (const Value& v : values) {
      if (std::find(kw->accepted.begin(), kw->accepted.end(), v) != kw->accepted.end()) continue;
      std::string accepted;
      for (const Value& harmless : kw->accepted)
        accepted += (accepted.empty() ? "" : " or ") + to_mfix_syntax(harmless);
      ctx.error(kw->name, "MFIX keyword " + kw->name + " = " + to_mfix_syntax(v) + " is not implemented here" +
                              (note.empty() ? "" : " (" + note + ")") + "; TriboFIX runs as with " + kw->name +
                              " = " + accepted);
      return;
    }
  } else if (kw->status() == TFX_KW_IGNORED) {
    ctx.warning(kw->name, "MFIX keyword accepted but has no effect here" +
                              (note.empty() ? std::string() : ": " + note));
  }
  for (std::size_t n = 0; n < elements.size(); ++n) {
    const std::optional<SourceLocation> previous = ctx.deck->set(*kw, elements[n], values[n], ctx.where);
    if (previous && !ctx.command_line && !previous->is_default() && previous->file == ctx.where.file)
      ctx.warning(kw->name, kw->name + elements[n].to_string(kw->dims.size()) +
                                " is set again (first at line " + std::to_string(previous->line) +
                                "); the later value wins");
  }
}

void parse_line(std::string_view raw, const LineContext& base) {
  LineContext ctx = base;
  std::string text(raw);
  if (!text.empty() && text.back() == '\r') text.pop_back();
  const std::size_t comment = text.find_first_of("#!");
  if (comment != std::string::npos) {
    text.erase(comment);
    ctx.comment_cut = true;
  }
  for (char& c : text)
    if (c == '\t') c = ' ';
  if (text.find_first_not_of(' ') == std::string::npos) return;
  std::vector<Token> tokens;
  if (!tokenize(text, ctx, tokens)) drop_broken_assignment(tokens);
  std::vector<Assignment> assignments;
  if (!group(tokens, ctx, assignments)) return;
  for (const Assignment& a : assignments) apply(a, ctx);
}

std::string squeeze_upper(std::string_view text) {
  std::string out;
  for (char c : text)
    if (c != ' ' && c != '\t' && c != '\r') out += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace

void parse_mfix_text(std::string_view text, const std::string& file_label, Deck& deck,
                     Diagnostics& diagnostics) {
  // Checked here rather than in parse_mfix_file so that text from anywhere (the input fuzzer,
  // tests/fuzz) takes exactly the path of a file.
  if (text.find('\0') != std::string_view::npos) {
    diagnostics.error({file_label, 0}, "", "the file contains NUL bytes: not an mfix.dat text file");
    return;
  }
  LineContext ctx;
  ctx.deck = &deck;
  ctx.diagnostics = &diagnostics;
  int line_number = 0;
  std::optional<SourceLocation> reaction_block;  // where an open @(RXNS) block started
  std::string reaction_block_name;
  bool reaction_content = false;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    const std::string_view line = text.substr(pos, end - pos);
    ++line_number;
    ctx.where = {file_label, line_number};
    pos = end + 1;
    if (end == text.size() && line.empty()) break;

    // MFIX checks columns 1-11 of the raw line: case-sensitive, column 1.
    if (line.rfind("THERMO DATA", 0) == 0) break;
    const std::string_view uncommented = line.substr(0, std::min(line.find_first_of("#!"), line.size()));
    const std::string squeezed = squeeze_upper(uncommented);
    if (reaction_block) {
      if (squeezed == "@(END)") {
        if (reaction_content)
          diagnostics.error(*reaction_block, reaction_block_name,
                            "chemical reaction blocks are not implemented here (TriboFIX solves "
                            "no species); remove the block");
        reaction_block.reset();
      } else if (!squeezed.empty()) {
        reaction_content = true;
      }
      continue;
    }
    if (squeezed == "@(RXNS)" || squeezed == "@(DES_RXNS)") {
      reaction_block = ctx.where;
      reaction_block_name = squeezed;
      reaction_content = false;
      continue;
    }
    if (line.size() > static_cast<std::size_t>(kMfixMaxColumns))
      diagnostics.warning(ctx.where, "", "line is longer than MFIX's " + std::to_string(kMfixMaxColumns) +
                                             " columns; MFIX would refuse this file");
    parse_line(line, ctx);
  }
  if (reaction_block)
    diagnostics.error(*reaction_block, reaction_block_name, "reaction block is never closed with @(END)");
}

void parse_mfix_file(const std::filesystem::path& path, Deck& deck, Diagnostics& diagnostics) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    diagnostics.error({path.string(), 0}, "", "cannot open the input file (does it exist, is it readable?)");
    return;
  }
  std::ostringstream content;
  content << in.rdbuf();
  parse_mfix_text(content.str(), path.string(), deck, diagnostics);
}

void parse_override(std::string_view argument, int argno, Deck& deck, Diagnostics& diagnostics) {
  LineContext ctx;
  ctx.deck = &deck;
  ctx.diagnostics = &diagnostics;
  ctx.command_line = true;
  ctx.where = {"<command line>", argno};
  // The shell has eaten the quotes of RUN_NAME='x': quote a bare string value again, keeping its
  // case and characters (paths) exactly as typed.
  const std::size_t equals = argument.find('=');
  if (equals != std::string_view::npos) {
    std::string name;
    for (char c : argument.substr(0, equals))
      if (c != ' ') name += c;
    const std::size_t paren = name.find('(');
    const Keyword* kw = deck.registry().find(name.substr(0, paren));
    std::string_view value = argument.substr(equals + 1);
    while (!value.empty() && value.front() == ' ') value.remove_prefix(1);
    if (kw && kw->type() == TFX_KW_STRING && !value.empty() && value.front() != '\'' &&
        value.front() != '"' && value.find('*') == std::string_view::npos) {
      std::string quoted = std::string(argument.substr(0, equals + 1)) + "'";
      for (char c : value) {
        quoted += c;
        if (c == '\'') quoted += '\'';
      }
      parse_line(quoted + "'", ctx);
      return;
    }
  }
  parse_line(argument, ctx);
}

}  // namespace tribofix::input

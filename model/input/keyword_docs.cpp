#include "model/input/keyword_docs.h"

#include <algorithm>
#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace tribofix::input {
namespace {

std::string default_text(const Keyword& kw) {
  return kw.spec->default_value ? kw.spec->default_value : "UNDEFINED";
}

std::string values_text(const Keyword& kw) {
  if (!kw.allowed.empty()) {
    std::string text;
    for (const std::string& a : kw.allowed) text += (text.empty() ? "" : " | ") + a;
    return text;
  }
  return kw.range.text;
}

std::string escape_markdown(std::string text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += "\\|";
    else out += c;
  }
  return out;
}

}  // namespace

void write_keyword_docs(const KeywordRegistry& registry, DocFormat format, std::ostream& out) {
  std::map<std::string, std::vector<const Keyword*>> by_category;
  std::map<tfx_keyword_status, int> by_status;
  for (const Keyword* kw : registry.sorted()) {
    by_category[kw->spec->category].push_back(kw);
    ++by_status[kw->status()];
  }
  if (format == DocFormat::Markdown) {
    out << "# TriboFIX keywords\n\n"
        << "Generated from the keyword registry by `cmake --build build --target docs` "
           "(`tribofix --keywords --format markdown`); do not edit by hand. A test fails when this "
           "file is stale.\n\n"
        << "Syntax is MFIX's (`mfix.dat` or `.mfx`): one `KEY = value` group per line, `#`/`!` "
           "comments, `KEY(i,j)` indices, slices `KEY(1:3)`, repeats `3*0.5`, `@( ... )` "
           "arithmetic. Status: *implemented*; *TriboFIX extension* (not in MFIX); *accepted, no "
           "effect* (a warning says why); *not implemented* (an error names it); *deprecated in "
           "MFIX* (an error names the replacement).\n\n"
        << registry.size() << " keywords:";
    for (const auto& [status, count] : by_status) out << " " << count << " " << status_name(status) << ";";
    out << "\n\n";
    for (const auto& [category, keywords] : by_category) {
      out << "## " << category << "\n\n"
          << "| Keyword | Type | Indices | Unit | Default | Range / values | Status | Description |\n"
          << "|---|---|---|---|---|---|---|---|\n";
      for (const Keyword* kw : keywords) {
        std::string doc = kw->spec->doc;
        if (kw->spec->note && *kw->spec->note) doc += " — " + std::string(kw->spec->note);
        out << "| `" << kw->name << "` | " << type_name(kw->type()) << " | " << kw->shape_text() << " | "
            << escape_markdown(kw->spec->unit ? kw->spec->unit : "") << " | `"
            << escape_markdown(default_text(*kw)) << "` | " << escape_markdown(values_text(*kw)) << " | "
            << status_name(kw->status()) << " | " << escape_markdown(doc) << " |\n";
      }
      out << "\n";
    }
    return;
  }
  for (const auto& [category, keywords] : by_category) {
    out << "== " << category << " ==\n";
    for (const Keyword* kw : keywords) {
      out << "  " << kw->name << kw->shape_text() << "  [" << type_name(kw->type());
      if (kw->spec->unit && *kw->spec->unit) out << ", " << kw->spec->unit;
      out << "]  default " << default_text(*kw);
      if (const std::string v = values_text(*kw); !v.empty()) out << "  range " << v;
      out << "  (" << status_name(kw->status()) << ")\n      " << kw->spec->doc;
      if (kw->spec->note && *kw->spec->note) out << " — " << kw->spec->note;
      out << "\n";
    }
  }
}

}  // namespace tribofix::input

#include "model/run/run_validation.h"

#include <cctype>
#include <cstdio>

#include "model/input/validation.h"
#include "model/run/resource_limits.h"

namespace tribofix::run {

using input::location_of;

namespace {
// Of two conflicting keywords, the one to blame: the one the user wrote (the later line if both).
std::string later_of(const input::Deck& deck, const std::string& a, const std::string& b) {
  const input::SourceLocation wa = deck.where(a);
  const input::SourceLocation wb = deck.where(b);
  if (wa.is_default()) return b;
  if (wb.is_default()) return a;
  if (wa.file != wb.file) return wa.file == "<command line>" ? a : b;
  return wa.line >= wb.line ? a : b;
}
// The value as a message can show it: control characters as \t, \n or \xNN (printed raw, they
// would garble the terminal).
std::string printable(const std::string& text) {
  std::string out;
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\t') out += "\\t";
    else if (c == '\n') out += "\\n";
    else if (u < 0x20 || u == 0x7f) {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\x%02X", u);
      out += buffer;
    } else out += c;
  }
  return out;
}

// A folder keyword's value (VTU_DIR, VTP_DIR) that stays inside the run folder: a relative path
// of names made of letters, digits, '_', '-' and '.', none of them '..'. Empty when fine, else
// what is wrong.
std::string unsafe_folder(const std::string& folder) {
  if (folder.size() > 200) return "is longer than 200 characters";
  if (!folder.empty() && folder.front() == '/') return "is an absolute path";
  std::size_t start = 0;
  while (start <= folder.size() && !folder.empty()) {
    const std::size_t slash = folder.find('/', start);
    const std::string part = folder.substr(start, slash == std::string::npos ? std::string::npos : slash - start);
    if (part == "..") return "climbs out of the run folder with '..'";
    if (part.empty() && slash != std::string::npos) return "has an empty folder name ('//')";
    for (char c : part) {
      const auto u = static_cast<unsigned char>(c);
      if (u < 0x20 || u == 0x7f) return "holds a control character";
      if (!(std::isalnum(u) || c == '_' || c == '-' || c == '.')) return std::string("holds the character '") + c + "'";
    }
    if (!part.empty() && part.front() == '-') return "has a folder name starting with '-'";
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  return {};
}

}  // namespace

std::array<double, 3> gravity_vector(const input::Deck& deck) {
  // MFIX resolves each component on its own: GRAVITY_X = 0, GRAVITY_Y = -GRAVITY, GRAVITY_Z = 0
  // unless given.
  return {deck.real_if_defined("GRAVITY_X").value_or(0.0),
          deck.real_if_defined("GRAVITY_Y").value_or(-deck.real("GRAVITY")),
          deck.real_if_defined("GRAVITY_Z").value_or(0.0)};
}

void validate_run_control(const input::Deck& deck, const std::string& file, input::Diagnostics& diagnostics) {
  const auto error = [&](const std::string& keyword, const std::string& message) {
    diagnostics.error(location_of(deck, keyword, file), keyword, message);
  };

  if (deck.defined("RUN_NAME")) {
    const std::string name = deck.string("RUN_NAME");
    bool safe = !name.empty() && name.size() <= 60 && name.front() != '.' && name.front() != '-';
    for (char c : name) safe = safe && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.');
    if (!safe)
      error("RUN_NAME", "'" + printable(name) + "' cannot name output files; expected 1 to 60 letters, digits, '_', '-' "
                        "or '.', not starting with '.' or '-' (outputs are written in the run folder only)");
  }
  // Every keyword that names a written file or folder stays inside the run folder (RUN_NAME above;
  // VTK_FILEBASE in des/io/output_validation.cpp; USR_LIBRARY is only read).
  for (const char* folder_keyword : {"VTU_DIR", "VTP_DIR"}) {
    if (!deck.registry().find(folder_keyword) || !deck.defined(folder_keyword)) continue;
    const std::string folder = deck.string(folder_keyword);
    const std::string problem = unsafe_folder(folder);
    if (!problem.empty())
      error(folder_keyword, "'" + printable(folder) + "' " + problem + "; expected a folder inside the run folder: a relative "
                            "path of names made of letters, digits, '_', '-' and '.', e.g. 'VTK' or 'out/vtk' "
                            "(outputs are written in the run folder only)");
  }
  validate_resource_limits(deck, file, diagnostics);
  if (deck.defined("RUN_TYPE") && deck.string("RUN_TYPE") == "RESTART_2")
    error("RUN_TYPE", "RESTART_2 (a new run started from another run's restart) is not implemented yet; "
                      "use 'NEW' or 'RESTART_1'");
  if (deck.defined("UNITS") && deck.string("UNITS") == "CGS")
    error("UNITS", "CGS units are not supported (MFIX deprecated them too); convert the file to SI: lengths "
                   "cm -> m (x0.01), densities g/cm^3 -> kg/m^3 (x1000), viscosities poise -> Pa.s (x0.1), "
                   "pressures barye -> Pa (x0.1), gravity 980.665 cm/s^2 -> 9.80665 m/s^2, stiffness "
                   "dyne/cm -> N/m (x0.001), then set UNITS = 'SI'");
  const bool granular = deck.defined("RO_G0") && deck.real("RO_G0") == 0.0;
  if (!deck.defined("DT") && !granular)
    error("DT", "DT is undefined, which MFIX reads as a steady-state run; TriboFIX runs transient only: "
                "give DT, e.g. DT = 1.0E-4");
  if (!deck.defined("TSTOP"))
    error("TSTOP", "required keyword missing: the stop time of the run, e.g. TSTOP = 1.0");
  if (deck.defined("TSTOP") && deck.real("TSTOP") < deck.real("TIME"))
    error("TSTOP", "TSTOP = " + input::message_number(deck.real("TSTOP")) + " is before TIME = " +
                       input::message_number(deck.real("TIME")) + "; expected TSTOP >= TIME");
  if (deck.real("DT_MIN") > deck.real("DT_MAX"))
    error(later_of(deck, "DT_MIN", "DT_MAX"),
          "conflicting keywords: DT_MIN = " + input::message_number(deck.real("DT_MIN")) + " is larger than DT_MAX = " +
              input::message_number(deck.real("DT_MAX")) + "; expected DT_MIN <= DT_MAX");
  if (deck.defined("DT") && deck.real("DT") < deck.real("DT_MIN"))
    error("DT", "DT = " + input::message_number(deck.real("DT")) + " is below DT_MIN = " + input::message_number(deck.real("DT_MIN")) +
                    "; expected DT >= DT_MIN (or lower DT_MIN)");
  if (deck.defined("DT") && deck.real("DT") > deck.real("DT_MAX"))
    error("DT", "DT = " + input::message_number(deck.real("DT")) + " is above DT_MAX = " + input::message_number(deck.real("DT_MAX")) +
                    "; expected DT <= DT_MAX (or raise DT_MAX)");

  if (deck.defined("GRAVITY_Y") && !deck.where("GRAVITY").is_default())
    error("GRAVITY", "conflicting keywords: GRAVITY and GRAVITY_Y (at " + location_of(deck, "GRAVITY_Y", file).to_string() +
                         ") are both given, and GRAVITY_Y wins; give one of them");
  if ((deck.defined("GRAVITY_X") || deck.defined("GRAVITY_Z")) && !deck.defined("GRAVITY_Y")) {
    const char* component = deck.defined("GRAVITY_X") ? "GRAVITY_X" : "GRAVITY_Z";
    diagnostics.warning(location_of(deck, component, file), component,
                        std::string(component) + " is given but GRAVITY_Y is not, so GRAVITY_Y = -GRAVITY = " +
                            input::message_number(-deck.real("GRAVITY")) + " m/s^2 applies too (MFIX's rule); set GRAVITY_Y = 0.0 "
                            "if gravity has no y part");
  }
  if (deck.logical("CHK_BATCHQ_END") && deck.real("TERM_BUFFER") >= deck.real("BATCH_WALLCLOCK"))
    error(later_of(deck, "TERM_BUFFER", "BATCH_WALLCLOCK"),
          "conflicting keywords: TERM_BUFFER = " + input::message_number(deck.real("TERM_BUFFER")) +
              " s >= BATCH_WALLCLOCK = " + input::message_number(deck.real("BATCH_WALLCLOCK")) +
              " s leaves no time to run; expected TERM_BUFFER < BATCH_WALLCLOCK");
  if (deck.defined("USR_LIBRARY") && !deck.logical("CALL_USR"))
    error("USR_LIBRARY", "conflicting keywords: USR_LIBRARY is given but CALL_USR = .F., so it would never be "
                         "loaded; set CALL_USR = .T. or remove USR_LIBRARY");
}

}  // namespace tribofix::run
